//! Sphere–sphere overlap: `|c₁ − c₂|² ≤ (r₁ + r₂)²`.

use super::{to_blocks, Lane, FAR, LANES};

/// Sphere obstacles, struct-of-arrays in blocks of 8.
#[derive(Debug, Clone, Default)]
pub struct SphereSoa {
    /// Centres x (m).
    pub x: Vec<Lane>,
    /// Centres y.
    pub y: Vec<Lane>,
    /// Centres z.
    pub z: Vec<Lane>,
    /// Radii (m).
    pub r: Vec<Lane>,
    /// Number of real (non-padding) entries.
    pub len: usize,
}

impl SphereSoa {
    /// Packs spheres `(centre, radius)`.
    pub fn new(spheres: &[([f32; 3], f32)]) -> Self {
        let col = |k: usize| spheres.iter().map(|s| s.0[k]).collect::<Vec<_>>();
        SphereSoa {
            x: to_blocks(&col(0), FAR),
            y: to_blocks(&col(1), FAR),
            z: to_blocks(&col(2), FAR),
            r: to_blocks(&spheres.iter().map(|s| s.1).collect::<Vec<_>>(), 0.0),
            len: spheres.len(),
        }
    }

    /// `true` when the sphere `(c, r)` overlaps any obstacle sphere.
    #[inline]
    pub fn any(&self, c: [f32; 3], r: f32) -> bool {
        (0..self.x.len()).any(|b| self.block(b, c, r))
    }

    /// Lane mask test of block `b`.
    #[inline(always)]
    pub fn block(&self, b: usize, c: [f32; 3], r: f32) -> bool {
        let (x, y, z, rr) = (&self.x[b], &self.y[b], &self.z[b], &self.r[b]);
        let mut hit = false;
        for k in 0..LANES {
            let dx = x[k] - c[0];
            let dy = y[k] - c[1];
            let dz = z[k] - c[2];
            let s = rr[k] + r;
            hit |= dx * dx + dy * dy + dz * dz <= s * s;
        }
        hit
    }

    /// Bit `k` set when lane `k` of block `b` overlaps `(c, r)`.
    #[inline(always)]
    pub fn block_mask(&self, b: usize, c: [f32; 3], r: f32) -> u32 {
        use wide::f32x8;
        let dx = f32x8::from(self.x[b]) - f32x8::splat(c[0]);
        let dy = f32x8::from(self.y[b]) - f32x8::splat(c[1]);
        let dz = f32x8::from(self.z[b]) - f32x8::splat(c[2]);
        let s = f32x8::from(self.r[b]) + f32x8::splat(r);
        (dx * dx + dy * dy + dz * dz).simd_le(s * s).to_bitmask()
    }

    /// Index of the first obstacle sphere that overlaps `(c, r)`.
    pub fn first(&self, c: [f32; 3], r: f32) -> Option<usize> {
        (0..self.len).find(|&i| {
            let (b, k) = (i / LANES, i % LANES);
            sphere_sphere_one(
                c,
                r,
                [self.x[b][k], self.y[b][k], self.z[b][k]],
                self.r[b][k],
            )
        })
    }
}

/// Any robot sphere of `batch` overlapping the sphere `(c, r)`.
#[inline(always)]
pub fn sphere_vs_batch(c: [f32; 3], r: f32, batch: &super::SphereBatch) -> bool {
    use wide::f32x8;
    let dx = batch.x - f32x8::splat(c[0]);
    let dy = batch.y - f32x8::splat(c[1]);
    let dz = batch.z - f32x8::splat(c[2]);
    let s = batch.r + f32x8::splat(r);
    (dx * dx + dy * dy + dz * dz).simd_le(s * s).any()
}

/// Bit `k` set when sphere `k` of `batch` overlaps `(c, r)`; padding lanes
/// (radius −1) never set.
#[inline(always)]
pub fn sphere_mask_vs_batch(c: [f32; 3], r: f32, batch: &super::SphereBatch) -> u32 {
    use wide::f32x8;
    let dx = batch.x - f32x8::splat(c[0]);
    let dy = batch.y - f32x8::splat(c[1]);
    let dz = batch.z - f32x8::splat(c[2]);
    let s = batch.r + f32x8::splat(r);
    batch.within(dx * dx + dy * dy + dz * dz, s)
}

/// Scalar sphere–sphere overlap test (touching counts as overlap).
#[inline]
pub fn sphere_sphere_one(c1: [f32; 3], r1: f32, c2: [f32; 3], r2: f32) -> bool {
    let d = [c1[0] - c2[0], c1[1] - c2[1], c1[2] - c2[2]];
    let s = r1 + r2;
    d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= s * s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::kernels::tests_support::{parry_intersects, random_cases, ParryShape};

    #[test]
    fn matches_parry() {
        for case in random_cases(2000, 1) {
            let r2 = case.size[0].abs() * 0.3 + 0.01;
            let soa = SphereSoa::new(&[(case.pos, r2)]);
            let want = parry_intersects(case.c, case.r, &ParryShape::Ball(r2), case.pos, case.rot);
            if let Some(w) = want {
                assert_eq!(soa.any(case.c, case.r), w, "{case:?}");
                assert_eq!(soa.first(case.c, case.r).is_some(), w);
            }
        }
    }

    #[test]
    fn touching_counts_and_padding_never_hits() {
        let soa = SphereSoa::new(&[([0.0, 0.0, 0.0], 1.0)]);
        assert!(soa.any([2.0, 0.0, 0.0], 1.0));
        assert!(!soa.any([2.001, 0.0, 0.0], 1.0));
        assert!(!SphereSoa::new(&[]).any([0.0; 3], 10.0));
    }
}
