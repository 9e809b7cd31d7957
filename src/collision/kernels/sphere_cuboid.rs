//! Sphere–oriented-box overlap (Arvo 1990, "A simple method for box-sphere
//! intersection testing", Graphics Gems): express the sphere centre in the box
//! frame, clamp it to the box, compare the squared distance with r².

use super::{Real, SphereBatch};

/// One oriented box: centre, rotation columns (axes), half extents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cuboid {
    /// Centre (m).
    pub center: [f32; 3],
    /// Unit axes: `axes[j]` is the box's local axis j in world coordinates.
    pub axes: [[f32; 3]; 3],
    /// Half extents (m).
    pub half: [f32; 3],
}

/// Squared distance from `p` to the box (0 inside): the one formula.
#[inline(always)]
pub(crate) fn cuboid_dist2<T: Real>(p: [T; 3], b: &Cuboid) -> T {
    let d = [
        p[0] - T::splat(b.center[0]),
        p[1] - T::splat(b.center[1]),
        p[2] - T::splat(b.center[2]),
    ];
    let mut dist2 = T::splat(0.0);
    for j in 0..3 {
        let a = b.axes[j];
        let l = T::dot3(d, a.map(T::splat));
        let q = (l.abs() - T::splat(b.half[j])).max(T::splat(0.0));
        dist2 = q.mul_add(q, dist2);
    }
    dist2
}

/// Bit `k` set when sphere `k` of `batch` (a real sphere, radius ≥ 0) overlaps box `b`.
#[inline(always)]
pub fn cuboid_mask_vs_batch(b: &Cuboid, batch: &SphereBatch) -> u32 {
    // Padding lanes have r = -1 (r² = 1 would match): `within` masks them.
    batch.within(cuboid_dist2(batch.centres(), b), batch.r)
}

/// Scalar sphere–box test (touching counts as overlap).
#[inline]
pub fn sphere_cuboid_one(p: [f32; 3], r: f32, b: &Cuboid) -> bool {
    cuboid_dist2(p, b) <= r * r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::kernels::tests_support::{
        assert_matches_parry, axes_of, one_sphere, ParryShape,
    };

    #[test]
    fn both_forms_match_parry_hits_and_misses() {
        assert_matches_parry(3000, 2, |case| {
            let half = case.size.map(|v| v.abs() * 0.5 + 0.01);
            let cub = Cuboid {
                center: case.pos,
                axes: axes_of(case.rot),
                half,
            };
            (
                ParryShape::Cuboid(half),
                sphere_cuboid_one(case.c, case.r, &cub),
                cuboid_mask_vs_batch(&cub, &one_sphere(case.c, case.r)),
            )
        });
    }

    #[test]
    fn known_answers() {
        let b = Cuboid {
            center: [0.0; 3],
            axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            half: [1.0, 1.0, 1.0],
        };
        assert!(sphere_cuboid_one([1.5, 0.0, 0.0], 0.5, &b));
        assert!(!sphere_cuboid_one([1.5, 1.5, 0.0], 0.7, &b)); // corner distance 0.707
        assert!(sphere_cuboid_one([1.5, 1.5, 0.0], 0.71, &b));
        assert!(sphere_cuboid_one([0.0, 0.0, 0.0], 0.01, &b)); // inside
                                                               // Padding lanes never hit, even at the box centre's distance.
        let empty = SphereBatch::from_spheres(&[]);
        assert_eq!(cuboid_mask_vs_batch(&b, &empty), 0);
    }
}
