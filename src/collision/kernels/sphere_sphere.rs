//! Sphere–sphere overlap: `|c₁ − c₂|² ≤ (r₁ + r₂)²`.

use super::{dist2_to_point, Real, SphereBatch};

/// `|p − c|²` and the reach `r + R` to compare its root with: the one
/// formula behind both forms below.
#[inline(always)]
fn overlap_terms<T: Real>(p: [T; 3], r: T, c: [f32; 3], big_r: f32) -> (T, T) {
    (dist2_to_point(p, c), r + T::splat(big_r))
}

/// Bit `k` set when sphere `k` of `batch` overlaps `(c, r)`; padding lanes
/// (radius −1) never set.
#[inline(always)]
pub fn sphere_mask_vs_batch(c: [f32; 3], r: f32, batch: &SphereBatch) -> u32 {
    let (d2, reach) = overlap_terms(batch.centres(), batch.r, c, r);
    batch.within(d2, reach)
}

/// [`sphere_mask_vs_batch`] for a batch with no padding lanes (every lane
/// a real sphere, as the link bounds of the 8-configuration check): the
/// same test without the padding mask.
#[inline(always)]
pub(crate) fn sphere_mask_vs_full_batch(c: [f32; 3], r: f32, batch: &SphereBatch) -> u32 {
    let (d2, reach) = overlap_terms(batch.centres(), batch.r, c, r);
    d2.simd_le(reach * reach).to_bitmask()
}

/// Any robot sphere of `batch` overlapping the sphere `(c, r)`.
#[inline(always)]
pub fn sphere_vs_batch(c: [f32; 3], r: f32, batch: &SphereBatch) -> bool {
    sphere_mask_vs_batch(c, r, batch) != 0
}

/// Scalar sphere–sphere overlap test (touching counts as overlap).
#[inline]
pub fn sphere_sphere_one(c1: [f32; 3], r1: f32, c2: [f32; 3], r2: f32) -> bool {
    let (d2, reach) = overlap_terms(c1, r1, c2, r2);
    d2 <= reach * reach
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::kernels::tests_support::{assert_matches_parry, one_sphere, ParryShape};

    #[test]
    fn both_forms_match_parry_hits_and_misses() {
        assert_matches_parry(2000, 1, |case| {
            let r2 = case.size[0].abs() * 0.8 + 0.05;
            (
                ParryShape::Ball(r2),
                sphere_sphere_one(case.c, case.r, case.pos, r2),
                sphere_mask_vs_batch(case.pos, r2, &one_sphere(case.c, case.r)),
            )
        });
    }

    #[test]
    fn touching_counts_and_padding_never_hits() {
        assert!(sphere_sphere_one([2.0, 0.0, 0.0], 1.0, [0.0; 3], 1.0));
        assert!(!sphere_sphere_one([2.001, 0.0, 0.0], 1.0, [0.0; 3], 1.0));
        // A batch of padding only: nothing, however large the obstacle.
        let empty = SphereBatch::from_spheres(&[]);
        assert_eq!(sphere_mask_vs_batch([0.0; 3], 10.0, &empty), 0);
    }
}
