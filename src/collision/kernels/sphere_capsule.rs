//! Sphere–capsule overlap: the distance from the sphere centre to the
//! capsule's segment, `|c − (p₀ + t·d)|` with `t = clamp(((c − p₀)·d) / |d|², 0, 1)`,
//! against the sum of radii.

use super::{Real, SphereBatch};

/// A capsule: segment `p0 → p0 + d` swept by a ball of `radius`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capsule {
    /// Segment start (m).
    pub p0: [f32; 3],
    /// Segment vector (m).
    pub d: [f32; 3],
    /// Radius (m).
    pub radius: f32,
}

/// Squared distance from `p` to the capsule's segment: the one formula.
#[inline(always)]
pub(crate) fn segment_dist2<T: Real>(p: [T; 3], c: &Capsule) -> T {
    let l2 = c.d[0] * c.d[0] + c.d[1] * c.d[1] + c.d[2] * c.d[2];
    let inv = if l2 > 0.0 { 1.0 / l2 } else { 0.0 };
    let w = [
        p[0] - T::splat(c.p0[0]),
        p[1] - T::splat(c.p0[1]),
        p[2] - T::splat(c.p0[2]),
    ];
    let dv = c.d.map(T::splat);
    let t = (T::dot3(w, dv) * T::splat(inv))
        .max(T::splat(0.0))
        .min(T::splat(1.0));
    let e = [w[0] - t * dv[0], w[1] - t * dv[1], w[2] - t * dv[2]];
    T::dot3(e, e)
}

/// Bit `k` set when sphere `k` of `batch` (a real sphere, radius ≥ 0) overlaps capsule `c`.
#[inline(always)]
pub fn capsule_mask_vs_batch(c: &Capsule, batch: &SphereBatch) -> u32 {
    let reach = batch.r + wide::f32x8::splat(c.radius);
    batch.within(segment_dist2(batch.centres(), c), reach)
}

/// Scalar sphere–capsule test (touching counts as overlap).
#[inline]
pub fn sphere_capsule_one(p: [f32; 3], r: f32, c: &Capsule) -> bool {
    let reach = r + c.radius;
    segment_dist2(p, c) <= reach * reach
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::kernels::tests_support::{
        assert_matches_parry, axes_of, one_sphere, ParryShape,
    };

    #[test]
    fn both_forms_match_parry_hits_and_misses() {
        assert_matches_parry(3000, 3, |case| {
            let radius = case.size[0].abs() * 0.3 + 0.01;
            let half_len = case.size[1].abs() * 0.5 + 0.01;
            let z = axes_of(case.rot)[2];
            let p0 = std::array::from_fn(|k| case.pos[k] - z[k] * half_len);
            let d = z.map(|v| v * 2.0 * half_len);
            let cap = Capsule { p0, d, radius };
            (
                ParryShape::Capsule(half_len, radius),
                sphere_capsule_one(case.c, case.r, &cap),
                capsule_mask_vs_batch(&cap, &one_sphere(case.c, case.r)),
            )
        });
    }

    #[test]
    fn a_degenerate_segment_is_a_ball() {
        let cap = Capsule {
            p0: [0.0; 3],
            d: [0.0; 3],
            radius: 0.5,
        };
        assert!(sphere_capsule_one([1.0, 0.0, 0.0], 0.5, &cap));
        assert!(!sphere_capsule_one([1.01, 0.0, 0.0], 0.5, &cap));
    }
}
