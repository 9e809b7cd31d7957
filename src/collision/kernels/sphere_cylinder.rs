//! Sphere–cylinder overlap (solid cylinder, flat caps): in the cylinder frame
//! the closest point is found by clamping the axial coordinate to `[-h, h]`
//! and the radial distance to `[0, R]`; overlap when the squared distance
//! `max(|a| − h, 0)² + max(ρ − R, 0)²` is at most r².

use super::{Real, SphereBatch};

/// A solid cylinder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    /// Centre (m).
    pub center: [f32; 3],
    /// Unit axis.
    pub axis: [f32; 3],
    /// Half length along the axis (m).
    pub half_length: f32,
    /// Radius (m).
    pub radius: f32,
}

/// Squared distance from `p` to the solid cylinder (0 inside): the one formula.
#[inline(always)]
pub(crate) fn cylinder_dist2<T: Real>(p: [T; 3], c: &Cylinder) -> T {
    let zero = T::splat(0.0);
    let d = [
        p[0] - T::splat(c.center[0]),
        p[1] - T::splat(c.center[1]),
        p[2] - T::splat(c.center[2]),
    ];
    let a = T::dot3(d, c.axis.map(T::splat));
    let rho = (T::dot3(d, d) - a * a).max(zero).sqrt();
    let qa = (a.abs() - T::splat(c.half_length)).max(zero);
    let qr = (rho - T::splat(c.radius)).max(zero);
    qr.mul_add(qr, qa * qa)
}

/// Bit `k` set when sphere `k` of `batch` (a real sphere, radius ≥ 0) overlaps cylinder `c`.
#[inline(always)]
pub fn cylinder_mask_vs_batch(c: &Cylinder, batch: &SphereBatch) -> u32 {
    batch.within(cylinder_dist2(batch.centres(), c), batch.r)
}

/// Scalar sphere–cylinder test (touching counts as overlap).
#[inline]
pub fn sphere_cylinder_one(p: [f32; 3], r: f32, c: &Cylinder) -> bool {
    cylinder_dist2(p, c) <= r * r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::kernels::tests_support::{
        assert_matches_parry, axes_of, one_sphere, ParryShape,
    };

    #[test]
    fn both_forms_match_parry_hits_and_misses() {
        assert_matches_parry(3000, 4, |case| {
            let radius = case.size[0].abs() * 0.4 + 0.01;
            let half_length = case.size[1].abs() * 0.5 + 0.01;
            let cyl = Cylinder {
                center: case.pos,
                axis: axes_of(case.rot)[2],
                half_length,
                radius,
            };
            (
                ParryShape::Cylinder(half_length, radius),
                sphere_cylinder_one(case.c, case.r, &cyl),
                cylinder_mask_vs_batch(&cyl, &one_sphere(case.c, case.r)),
            )
        });
    }
}
