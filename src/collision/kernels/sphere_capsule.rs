//! Sphere–capsule overlap: the distance from the sphere centre to the
//! capsule's segment, `|c − (p₀ + t·d)|` with `t = clamp(((c − p₀)·d) / |d|², 0, 1)`,
//! against the sum of radii.

use super::{to_blocks, Lane, FAR, LANES};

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

/// Capsules, struct-of-arrays in blocks of 8.
#[derive(Debug, Clone, Default)]
pub struct CapsuleSoa {
    /// Segment starts.
    pub p0: [Vec<Lane>; 3],
    /// Segment vectors.
    pub d: [Vec<Lane>; 3],
    /// `1 / |d|²` (0 for a degenerate segment).
    pub inv_len2: Vec<Lane>,
    /// Radii.
    pub r: Vec<Lane>,
    /// Number of real entries.
    pub len: usize,
}

impl CapsuleSoa {
    /// Packs capsules.
    pub fn new(caps: &[Capsule]) -> Self {
        let p0 = std::array::from_fn(|k| {
            to_blocks(&caps.iter().map(|c| c.p0[k]).collect::<Vec<_>>(), FAR)
        });
        let d = std::array::from_fn(|k| {
            to_blocks(&caps.iter().map(|c| c.d[k]).collect::<Vec<_>>(), 0.0)
        });
        let inv: Vec<f32> = caps
            .iter()
            .map(|c| {
                let l2 = c.d[0] * c.d[0] + c.d[1] * c.d[1] + c.d[2] * c.d[2];
                if l2 > 0.0 {
                    1.0 / l2
                } else {
                    0.0
                }
            })
            .collect();
        CapsuleSoa {
            p0,
            d,
            inv_len2: to_blocks(&inv, 0.0),
            r: to_blocks(&caps.iter().map(|c| c.radius).collect::<Vec<_>>(), 0.0),
            len: caps.len(),
        }
    }

    /// `true` when sphere `(p, r)` overlaps any capsule.
    #[inline]
    pub fn any(&self, p: [f32; 3], r: f32) -> bool {
        (0..self.r.len()).any(|b| self.block(b, p, r))
    }

    /// Tests the 8 capsules of block `b`.
    #[inline(always)]
    pub fn block(&self, b: usize, p: [f32; 3], r: f32) -> bool {
        let mut hit = false;
        for k in 0..LANES {
            let w = [
                p[0] - self.p0[0][b][k],
                p[1] - self.p0[1][b][k],
                p[2] - self.p0[2][b][k],
            ];
            let d = [self.d[0][b][k], self.d[1][b][k], self.d[2][b][k]];
            let t =
                ((w[0] * d[0] + w[1] * d[1] + w[2] * d[2]) * self.inv_len2[b][k]).clamp(0.0, 1.0);
            let e = [w[0] - t * d[0], w[1] - t * d[1], w[2] - t * d[2]];
            let s = self.r[b][k] + r;
            hit |= e[0] * e[0] + e[1] * e[1] + e[2] * e[2] <= s * s;
        }
        hit
    }

    /// Index of the first capsule that overlaps `(p, r)`.
    pub fn first(&self, p: [f32; 3], r: f32) -> Option<usize> {
        (0..self.len).find(|&i| {
            let (b, k) = (i / LANES, i % LANES);
            let c = Capsule {
                p0: [self.p0[0][b][k], self.p0[1][b][k], self.p0[2][b][k]],
                d: [self.d[0][b][k], self.d[1][b][k], self.d[2][b][k]],
                radius: self.r[b][k],
            };
            sphere_capsule_one(p, r, &c)
        })
    }
}

/// Bit `k` set when sphere `k` of `batch` (a real sphere, radius ≥ 0) overlaps capsule `c`.
#[inline(always)]
pub fn capsule_mask_vs_batch(c: &Capsule, batch: &super::SphereBatch) -> u32 {
    use wide::f32x8;
    let l2 = c.d[0] * c.d[0] + c.d[1] * c.d[1] + c.d[2] * c.d[2];
    let inv = if l2 > 0.0 { 1.0 / l2 } else { 0.0 };
    let w = [
        batch.x - f32x8::splat(c.p0[0]),
        batch.y - f32x8::splat(c.p0[1]),
        batch.z - f32x8::splat(c.p0[2]),
    ];
    let dv = c.d.map(f32x8::splat);
    let t = ((w[0] * dv[0] + w[1] * dv[1] + w[2] * dv[2]) * f32x8::splat(inv))
        .max(f32x8::ZERO)
        .min(f32x8::ONE);
    let e = [w[0] - t * dv[0], w[1] - t * dv[1], w[2] - t * dv[2]];
    let s = batch.r + f32x8::splat(c.radius);
    batch.within(e[0] * e[0] + e[1] * e[1] + e[2] * e[2], s)
}

/// Any robot sphere of `batch` overlapping `c`.
#[inline(always)]
pub fn capsule_vs_batch(c: &Capsule, batch: &super::SphereBatch) -> bool {
    capsule_mask_vs_batch(c, batch) != 0
}

/// Scalar sphere–capsule test (touching counts as overlap).
pub fn sphere_capsule_one(p: [f32; 3], r: f32, c: &Capsule) -> bool {
    let w = [p[0] - c.p0[0], p[1] - c.p0[1], p[2] - c.p0[2]];
    let l2 = c.d[0] * c.d[0] + c.d[1] * c.d[1] + c.d[2] * c.d[2];
    let t = if l2 > 0.0 {
        ((w[0] * c.d[0] + w[1] * c.d[1] + w[2] * c.d[2]) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let e = [w[0] - t * c.d[0], w[1] - t * c.d[1], w[2] - t * c.d[2]];
    let s = c.radius + r;
    e[0] * e[0] + e[1] * e[1] + e[2] * e[2] <= s * s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::kernels::tests_support::{
        axes_of, parry_intersects, random_cases, ParryShape,
    };

    #[test]
    fn matches_parry() {
        for case in random_cases(3000, 3) {
            let radius = case.size[0].abs() * 0.3 + 0.01;
            let half_len = case.size[1].abs() * 0.5 + 0.01;
            let z = axes_of(case.rot)[2];
            let p0 = std::array::from_fn(|k| case.pos[k] - z[k] * half_len);
            let d = z.map(|v| v * 2.0 * half_len);
            let cap = Capsule { p0, d, radius };
            let soa = CapsuleSoa::new(&[cap]);
            let want = parry_intersects(
                case.c,
                case.r,
                &ParryShape::Capsule(half_len, radius),
                case.pos,
                case.rot,
            );
            if let Some(w) = want {
                assert_eq!(soa.any(case.c, case.r), w, "{case:?}");
                assert_eq!(sphere_capsule_one(case.c, case.r, &cap), w);
            }
        }
    }
}
