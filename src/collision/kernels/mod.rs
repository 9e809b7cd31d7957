//! Sphere-vs-primitive kernels, one file per shape pair.
//!
//! Each formula is written once, generic over [`Real`]: `f32` for one robot
//! sphere (`sphere_*_one`, used for link bounding spheres and reports) and
//! `wide::f32x8` for 8 robot spheres at once (`*_mask_vs_batch`, the hot
//! path of both the single-configuration and the 8-configuration checks:
//! 8 spheres of one link, or one sphere in 8 configurations). Both forms run
//! the same operations in the same order, so they agree bit for bit — the
//! approach of VAMP's `collision/sphere_*.hh`, which serve scalar and SIMD
//! from one template (Thomason et al., ICRA 2024).
//!
//! ## Adding an obstacle shape
//! 1. A kernel file here: the shape's f32 struct, one generic function
//!    giving the squared distance from a point to the shape (or the
//!    squared distance and the reach to compare it with), its `_one` and
//!    `_mask_vs_batch` forms, and a test of both against parry3d
//!    (`tests_support::parry_intersects`) — hits and misses.
//! 2. An arm of `Primitive` in `collision/world.rs` (its `touches` and
//!    `mask` methods) and of `World::new`'s shape match, with the
//!    obstacle's bounding sphere for the coarse pass.
//! 3. The shape in `ObstacleShape`, the scene loaders (`scene/`), parry's
//!    exact form (`collision/parry.rs`, `ParryShapeKind`) and docs/formats.md.

pub mod sphere_capsule;
pub mod sphere_cuboid;
pub mod sphere_cylinder;
pub mod sphere_points;
pub mod sphere_sphere;

use std::ops::{Add, Mul, Sub};

/// Lanes per batch.
pub const LANES: usize = 8;

/// Coordinate of padding entries: far from anything a robot reaches.
pub(crate) const FAR: f32 = 1.0e6;

/// The number types the kernels are written over: `f32` (one sphere) and
/// `wide::f32x8` (eight).
pub trait Real: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> {
    /// The value `v` (in every lane).
    fn splat(v: f32) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Larger of the two (lane by lane).
    fn max(self, o: Self) -> Self;
    /// Smaller of the two (lane by lane).
    fn min(self, o: Self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// `self·a + b`, fused where the CPU has FMA ([`crate::math::fmadd`]:
    /// the scalar and the 8-lane forms round alike).
    fn mul_add(self, a: Self, b: Self) -> Self;
    /// `x·x + y·y + z·z`, fused from the first product on.
    #[inline(always)]
    fn dot3(x: [Self; 3], y: [Self; 3]) -> Self {
        x[2].mul_add(y[2], x[1].mul_add(y[1], x[0] * y[0]))
    }
}

impl Real for f32 {
    #[inline(always)]
    fn splat(v: f32) -> Self {
        v
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f32::abs(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        f32::max(self, o)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        f32::min(self, o)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f32::sqrt(self)
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        crate::math::fmadd(self, a, b)
    }
}

impl Real for wide::f32x8 {
    #[inline(always)]
    fn splat(v: f32) -> Self {
        wide::f32x8::splat(v)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        wide::f32x8::abs(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        wide::f32x8::max(self, o)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        wide::f32x8::min(self, o)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        wide::f32x8::sqrt(self)
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        crate::math::fmadd8(self, a, b)
    }
}

/// `|p − c|²` for a point `p` and a fixed point `c`.
#[inline(always)]
pub(crate) fn dist2_to_point<R: Real>(p: [R; 3], c: [f32; 3]) -> R {
    let d = [
        p[0] - R::splat(c[0]),
        p[1] - R::splat(c[1]),
        p[2] - R::splat(c[2]),
    ];
    R::dot3(d, d)
}

/// Up to 8 robot spheres (world frame) in 8-lane registers, padded with
/// spheres that can never touch anything.
#[derive(Debug, Clone, Copy)]
pub struct SphereBatch {
    /// Centres x.
    pub x: wide::f32x8,
    /// Centres y.
    pub y: wide::f32x8,
    /// Centres z.
    pub z: wide::f32x8,
    /// Radii.
    pub r: wide::f32x8,
}

impl SphereBatch {
    /// Lanes `k` with `d2[k] ≤ reach[k]²` among the real spheres (padding
    /// lanes, radius −1, never count): bit `k` of the result.
    #[inline(always)]
    pub fn within(&self, d2: wide::f32x8, reach: wide::f32x8) -> u32 {
        d2.simd_le(reach * reach).to_bitmask() & self.r.simd_ge(wide::f32x8::ZERO).to_bitmask()
    }

    /// The centres as a point of lanes.
    #[inline(always)]
    pub fn centres(&self) -> [wide::f32x8; 3] {
        [self.x, self.y, self.z]
    }

    /// Loads spheres `start..start + 8` (or fewer) of the slices.
    #[inline(always)]
    pub fn load(xs: &[f32], ys: &[f32], zs: &[f32], rs: &[f32], start: usize) -> SphereBatch {
        let n = (xs.len() - start).min(LANES);
        let mut b = ([FAR; LANES], [FAR; LANES], [FAR; LANES], [-1.0f32; LANES]);
        b.0[..n].copy_from_slice(&xs[start..start + n]);
        b.1[..n].copy_from_slice(&ys[start..start + n]);
        b.2[..n].copy_from_slice(&zs[start..start + n]);
        b.3[..n].copy_from_slice(&rs[start..start + n]);
        SphereBatch {
            x: b.0.into(),
            y: b.1.into(),
            z: b.2.into(),
            r: b.3.into(),
        }
    }

    /// Spheres `(centre, radius)`, at most 8, padded.
    pub fn from_spheres(spheres: &[([f32; 3], f32)]) -> SphereBatch {
        let col = |k: usize| spheres.iter().map(|s| s.0[k]).collect::<Vec<_>>();
        let r: Vec<f32> = spheres.iter().map(|s| s.1).collect();
        SphereBatch::load(&col(0), &col(1), &col(2), &r, 0)
    }
}

#[cfg(test)]
pub(crate) mod tests_support {
    //! Random cases and parry3d's answer, for the kernels' tests.
    use rand::{RngExt, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    use crate::collision::parry::parry_pose;
    pub use crate::collision::parry::ParryShapeKind;

    /// Checks a kernel against parry3d on `n` random cases: `ours(case)`
    /// gives parry's form of the obstacle, the scalar verdict for the case's
    /// sphere and the 8-lane mask of a batch holding only that sphere
    /// ([`one_sphere`]). Both forms must agree with parry on every case it
    /// decides, and both hits and misses must occur.
    pub fn assert_matches_parry(
        n: usize,
        seed: u64,
        ours: impl Fn(&Case) -> (ParryShapeKind, bool, u32),
    ) {
        let (mut hits, mut misses) = (0, 0);
        for case in random_cases(n, seed) {
            let (shape, one, mask) = ours(&case);
            if let Some(w) = parry_intersects(case.c, case.r, &shape, case.pos, case.rot) {
                assert_eq!(one, w, "scalar form: {case:?}");
                assert_eq!(mask, u32::from(w), "8-lane form: {case:?}");
                if w {
                    hits += 1
                } else {
                    misses += 1
                }
            }
        }
        assert!(hits > 100 && misses > 100, "{hits} hits / {misses} misses");
    }

    /// A batch holding only `(c, r)` in lane 0 (the others are padding).
    pub fn one_sphere(c: [f32; 3], r: f32) -> super::SphereBatch {
        super::SphereBatch::from_spheres(&[(c, r)])
    }

    #[derive(Debug, Clone, Copy)]
    pub struct Case {
        pub c: [f32; 3],
        pub r: f32,
        pub pos: [f32; 3],
        pub rot: [f32; 4],
        pub size: [f32; 3],
    }

    pub type ParryShape = ParryShapeKind;

    /// Random robot spheres around random obstacles: penetrating, touching and separated.
    pub fn random_cases(n: usize, seed: u64) -> Vec<Case> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        (0..n)
            .map(|_| {
                let mut q: [f32; 4] = std::array::from_fn(|_| rng.random_range(-1.0f32..1.0));
                let n = q.iter().map(|v| v * v).sum::<f32>().sqrt().max(1e-3);
                q.iter_mut().for_each(|v| *v /= n);
                Case {
                    c: std::array::from_fn(|_| rng.random_range(-0.8f32..0.8)),
                    r: rng.random_range(0.01f32..0.3),
                    pos: std::array::from_fn(|_| rng.random_range(-0.3f32..0.3)),
                    rot: q,
                    size: std::array::from_fn(|_| rng.random_range(-0.6f32..0.6)),
                }
            })
            .collect()
    }

    /// Columns of the rotation of unit quaternion `q = [x, y, z, w]`.
    pub fn axes_of(q: [f32; 4]) -> [[f32; 3]; 3] {
        let quat = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            q[3], q[0], q[1], q[2],
        ));
        let m = quat.to_rotation_matrix();
        std::array::from_fn(|j| std::array::from_fn(|i| m[(i, j)]))
    }

    /// parry3d's verdict on a ball `(c, r)` against `shape` at `(pos, rot)`;
    /// `None` when the signed distance is within 1e-4 m of touching (float
    /// noise decides) or parry gives no answer.
    pub fn parry_intersects(
        c: [f32; 3],
        r: f32,
        shape: &ParryShapeKind,
        pos: [f32; 3],
        rot: [f32; 4],
    ) -> Option<bool> {
        let ball = parry3d::shape::Ball::new(r);
        let ball_pose = parry_pose(
            [c[0] as f64, c[1] as f64, c[2] as f64],
            [0.0, 0.0, 0.0, 1.0],
        );
        let p = [pos[0] as f64, pos[1] as f64, pos[2] as f64];
        let q = [rot[0] as f64, rot[1] as f64, rot[2] as f64, rot[3] as f64];
        let (shape, pose) = shape.build(p, q);
        // Signed distance (negative: penetration depth); parry's `distance`
        // is 0 for every overlap, which would leave hits untested.
        let d = parry3d::query::contact(&ball_pose, &ball, &pose, shape.as_ref(), 10.0)
            .ok()??
            .dist;
        if d.abs() < 1e-4 {
            None
        } else {
            Some(d <= 0.0)
        }
    }
}
