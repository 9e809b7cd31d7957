//! Small numeric kernels shared by the hot paths.

/// `(sin x, cos x)` in `f32`, about 2× faster than `f32::sin_cos`.
///
/// Reduces `x` to `r ∈ [-π/4, π/4]` with `x = k·π/2 + r` (π/2 split in two
/// parts, Cody & Waite 1980), evaluates the Taylor polynomials of sin to r⁹
/// and cos to r⁸ (truncation error < 3e-8 on that interval), then rotates by
/// the quadrant `k mod 4`. Absolute error ≤ 2e-7 for |x| ≤ 100 rad, which is
/// far below what joint angles need. Not for huge arguments.
#[inline(always)]
pub fn sin_cos_f32(x: f32) -> (f32, f32) {
    const TWO_OVER_PI: f32 = std::f32::consts::FRAC_2_PI;
    // π/2 = PIO2_HI + PIO2_LO, PIO2_HI exactly representable with few bits.
    const PIO2_HI: f32 = 1.570_312_5;
    const PIO2_LO: f32 = 4.838_268e-4;
    // Round to nearest by the 1.5·2²³ trick (no libm call, |x| < 2²² assumed).
    const MAGIC: f32 = 12_582_912.0;
    let k = (x * TWO_OVER_PI + MAGIC) - MAGIC;
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let r2 = r * r;
    // Horner's scheme, one fused step per coefficient.
    let h = |cs: &[f32]| cs.iter().rev().fold(0.0f32, |acc, &k| fmadd(acc, r2, k));
    let s = r * h(&[1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362_880.0]);
    let c = h(&[1.0, -0.5, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40_320.0]);
    match (k as i32) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `a·b + c` rounded once (fused multiply-add) when the build targets a
/// CPU with FMA (`target_feature = "fma"`: the x86-64-v3 build of
/// `.cargo/config.toml`), else `a·b` then `+ c`; always
/// the same as each lane of [`fmadd8`], so scalar and 8-lane formulas that
/// use them agree bit for bit.
#[inline(always)]
pub fn fmadd(a: f32, b: f32, c: f32) -> f32 {
    #[cfg(target_feature = "fma")]
    {
        a.mul_add(b, c)
    }
    #[cfg(not(target_feature = "fma"))]
    {
        a * b + c
    }
}

/// [`fmadd`] on 8 lanes.
#[inline(always)]
pub fn fmadd8(a: wide::f32x8, b: wide::f32x8, c: wide::f32x8) -> wide::f32x8 {
    #[cfg(target_feature = "fma")]
    {
        a.mul_add(b, c)
    }
    #[cfg(not(target_feature = "fma"))]
    {
        a * b + c
    }
}

/// [`sin_cos_f32`] on 8 lanes at once (the same reduction and polynomials,
/// operation for operation, so each lane equals the scalar result bit for
/// bit); the quadrant rotation is done with lane selects.
#[inline(always)]
pub fn sin_cos_f32x8(x: wide::f32x8) -> (wide::f32x8, wide::f32x8) {
    use wide::f32x8;
    let k = (x * f32x8::splat(std::f32::consts::FRAC_2_PI) + f32x8::splat(12_582_912.0))
        - f32x8::splat(12_582_912.0);
    let r = (x - k * f32x8::splat(1.570_312_5)) - k * f32x8::splat(4.838_268e-4);
    let r2 = r * r;
    let h = |cs: &[f32]| {
        cs.iter()
            .rev()
            .fold(f32x8::ZERO, |acc, &k| fmadd8(acc, r2, f32x8::splat(k)))
    };
    let s = r * h(&[1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362_880.0]);
    let c = h(&[1.0, -0.5, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40_320.0]);
    // k mod 4 from the fractional parts of k/2 and k/4 (k is integral).
    let half = k * f32x8::splat(0.5);
    let swap = (half - half.floor()).simd_ne(f32x8::ZERO);
    let quarter = k * f32x8::splat(0.25);
    let negate = (quarter - quarter.floor()).simd_ge(f32x8::splat(0.5));
    let (a, b) = (swap.bitselect(c, s), swap.bitselect(-s, c));
    (negate.bitselect(-a, a), negate.bitselect(-b, b))
}

/// A pose from a position and fixed-axis roll-pitch-yaw (URDF convention).
pub fn pose_rpy(position: [f64; 3], rpy: [f64; 3]) -> nalgebra::Isometry3<f64> {
    crate::robot::urdf::pose_to_isometry(position, rpy)
}

/// A pose from a position and a quaternion `[x, y, z, w]` (normalized here).
pub fn pose_quat(position: [f64; 3], q_xyzw: [f64; 4]) -> nalgebra::Isometry3<f64> {
    let q = nalgebra::Quaternion::new(q_xyzw[3], q_xyzw[0], q_xyzw[1], q_xyzw[2]);
    nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::from(nalgebra::Vector3::from(position)),
        nalgebra::UnitQuaternion::from_quaternion(q),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_matches_std() {
        let mut worst = 0.0f64;
        let mut x = -100.0f64;
        while x <= 100.0 {
            let (s, c) = sin_cos_f32(x as f32);
            let xs = x as f32 as f64;
            worst = worst
                .max((s as f64 - xs.sin()).abs())
                .max((c as f64 - xs.cos()).abs());
            x += 0.000_731;
        }
        assert!(worst < 2e-7, "worst error {worst}");
    }

    #[test]
    fn lanes_equal_the_scalar_form() {
        let mut x = -50.0f32;
        while x <= 50.0 {
            let xs: [f32; 8] = std::array::from_fn(|i| x + i as f32 * 0.377);
            let (s8, c8) = sin_cos_f32x8(xs.into());
            let (s8, c8) = (s8.to_array(), c8.to_array());
            for i in 0..8 {
                let (s, c) = sin_cos_f32(xs[i]);
                assert_eq!(
                    (s.to_bits(), c.to_bits()),
                    (s8[i].to_bits(), c8[i].to_bits()),
                    "{}",
                    xs[i]
                );
            }
            x += 0.0913;
        }
    }
}
