//! Sphere–oriented-box overlap (Arvo 1990, "A simple method for box-sphere
//! intersection testing", Graphics Gems): express the sphere centre in the box
//! frame, clamp it to the box, compare the squared distance with r².

use super::{to_blocks, Lane, FAR, LANES};

/// Oriented boxes, struct-of-arrays in blocks of 8.
///
/// For box `i`: centre `c`, unit axes `a₀ a₁ a₂` (columns of its rotation)
/// and half extents `h`.
#[derive(Debug, Clone, Default)]
pub struct CuboidSoa {
    /// Centre x, y, z.
    pub c: [Vec<Lane>; 3],
    /// Axis j, component k: `a[3·j + k]`.
    pub a: [Vec<Lane>; 9],
    /// Half extents along the three axes.
    pub h: [Vec<Lane>; 3],
    /// Number of real entries.
    pub len: usize,
}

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

impl CuboidSoa {
    /// Packs boxes.
    pub fn new(boxes: &[Cuboid]) -> Self {
        let c = std::array::from_fn(|k| {
            to_blocks(&boxes.iter().map(|b| b.center[k]).collect::<Vec<_>>(), FAR)
        });
        let a = std::array::from_fn(|i| {
            let (j, k) = (i / 3, i % 3);
            to_blocks(
                &boxes.iter().map(|b| b.axes[j][k]).collect::<Vec<_>>(),
                if j == k { 1.0 } else { 0.0 },
            )
        });
        let h = std::array::from_fn(|k| {
            to_blocks(&boxes.iter().map(|b| b.half[k]).collect::<Vec<_>>(), 0.0)
        });
        CuboidSoa {
            c,
            a,
            h,
            len: boxes.len(),
        }
    }

    /// `true` when sphere `(p, r)` overlaps any box.
    #[inline]
    pub fn any(&self, p: [f32; 3], r: f32) -> bool {
        let n = self.c[0].len();
        let mut b = 0;
        while b < n {
            if self.block(b, p, r) {
                return true;
            }
            b += 1;
        }
        false
    }

    /// Tests the 8 boxes of block `b`.
    #[inline(always)]
    pub fn block(&self, b: usize, p: [f32; 3], r: f32) -> bool {
        let mut hit = false;
        for k in 0..LANES {
            let d = [
                p[0] - self.c[0][b][k],
                p[1] - self.c[1][b][k],
                p[2] - self.c[2][b][k],
            ];
            let mut dist2 = 0.0f32;
            for j in 0..3 {
                let l = d[0] * self.a[3 * j][b][k]
                    + d[1] * self.a[3 * j + 1][b][k]
                    + d[2] * self.a[3 * j + 2][b][k];
                let q = (l.abs() - self.h[j][b][k]).max(0.0);
                dist2 += q * q;
            }
            hit |= dist2 <= r * r;
        }
        hit
    }

    /// Index of the first box that overlaps `(p, r)`.
    pub fn first(&self, p: [f32; 3], r: f32) -> Option<usize> {
        (0..self.len).find(|&i| {
            let (b, k) = (i / LANES, i % LANES);
            let cub = Cuboid {
                center: [self.c[0][b][k], self.c[1][b][k], self.c[2][b][k]],
                axes: std::array::from_fn(|j| std::array::from_fn(|m| self.a[3 * j + m][b][k])),
                half: [self.h[0][b][k], self.h[1][b][k], self.h[2][b][k]],
            };
            sphere_cuboid_one(p, r, &cub)
        })
    }
}

/// Bit `k` set when sphere `k` of `batch` (a real sphere, radius ≥ 0) overlaps box `b`.
#[inline(always)]
pub fn cuboid_mask_vs_batch(b: &Cuboid, batch: &super::SphereBatch) -> u32 {
    use wide::f32x8;
    let d = [
        batch.x - f32x8::splat(b.center[0]),
        batch.y - f32x8::splat(b.center[1]),
        batch.z - f32x8::splat(b.center[2]),
    ];
    let mut dist2 = f32x8::ZERO;
    for j in 0..3 {
        let a = b.axes[j];
        let l = d[0] * f32x8::splat(a[0]) + d[1] * f32x8::splat(a[1]) + d[2] * f32x8::splat(a[2]);
        let q = (l.abs() - f32x8::splat(b.half[j])).max(f32x8::ZERO);
        dist2 += q * q;
    }
    // Padding lanes have r = -1 (r² = 1 would match): `within` masks them.
    batch.within(dist2, batch.r)
}

/// Any robot sphere of `batch` overlapping `b`.
#[inline(always)]
pub fn cuboid_vs_batch(b: &Cuboid, batch: &super::SphereBatch) -> bool {
    cuboid_mask_vs_batch(b, batch) != 0
}

/// Scalar sphere–box test (touching counts as overlap).
pub fn sphere_cuboid_one(p: [f32; 3], r: f32, b: &Cuboid) -> bool {
    let d = [p[0] - b.center[0], p[1] - b.center[1], p[2] - b.center[2]];
    let mut dist2 = 0.0;
    for j in 0..3 {
        let l = d[0] * b.axes[j][0] + d[1] * b.axes[j][1] + d[2] * b.axes[j][2];
        let q = (l.abs() - b.half[j]).max(0.0);
        dist2 += q * q;
    }
    dist2 <= r * r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::kernels::tests_support::{
        axes_of, parry_intersects, random_cases, ParryShape,
    };

    #[test]
    fn matches_parry() {
        for case in random_cases(3000, 2) {
            let half = case.size.map(|v| v.abs() * 0.5 + 0.01);
            let cub = Cuboid {
                center: case.pos,
                axes: axes_of(case.rot),
                half,
            };
            let soa = CuboidSoa::new(&[cub, cub]);
            let want = parry_intersects(
                case.c,
                case.r,
                &ParryShape::Cuboid(half),
                case.pos,
                case.rot,
            );
            if let Some(w) = want {
                assert_eq!(soa.any(case.c, case.r), w, "{case:?}");
                assert_eq!(sphere_cuboid_one(case.c, case.r, &cub), w);
                assert_eq!(soa.first(case.c, case.r).is_some(), w);
            }
        }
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
    }
}
