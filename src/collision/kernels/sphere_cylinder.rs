//! Sphere–cylinder overlap (solid cylinder, flat caps): in the cylinder frame
//! the closest point is found by clamping the axial coordinate to `[-h, h]`
//! and the radial distance to `[0, R]`; overlap when the squared distance
//! `max(|a| − h, 0)² + max(ρ − R, 0)²` is at most r².

use super::{to_blocks, Lane, FAR, LANES};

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

/// Cylinders, struct-of-arrays in blocks of 8.
#[derive(Debug, Clone, Default)]
pub struct CylinderSoa {
    /// Centres.
    pub c: [Vec<Lane>; 3],
    /// Unit axes.
    pub u: [Vec<Lane>; 3],
    /// Half lengths.
    pub h: Vec<Lane>,
    /// Radii.
    pub r: Vec<Lane>,
    /// Number of real entries.
    pub len: usize,
}

impl CylinderSoa {
    /// Packs cylinders.
    pub fn new(cyls: &[Cylinder]) -> Self {
        CylinderSoa {
            c: std::array::from_fn(|k| {
                to_blocks(&cyls.iter().map(|c| c.center[k]).collect::<Vec<_>>(), FAR)
            }),
            u: std::array::from_fn(|k| {
                to_blocks(
                    &cyls.iter().map(|c| c.axis[k]).collect::<Vec<_>>(),
                    if k == 2 { 1.0 } else { 0.0 },
                )
            }),
            h: to_blocks(&cyls.iter().map(|c| c.half_length).collect::<Vec<_>>(), 0.0),
            r: to_blocks(&cyls.iter().map(|c| c.radius).collect::<Vec<_>>(), 0.0),
            len: cyls.len(),
        }
    }

    /// `true` when sphere `(p, r)` overlaps any cylinder.
    #[inline]
    pub fn any(&self, p: [f32; 3], r: f32) -> bool {
        (0..self.r.len()).any(|b| self.block(b, p, r))
    }

    /// Tests the 8 cylinders of block `b`.
    #[inline(always)]
    pub fn block(&self, b: usize, p: [f32; 3], r: f32) -> bool {
        let mut hit = false;
        for k in 0..LANES {
            let d = [
                p[0] - self.c[0][b][k],
                p[1] - self.c[1][b][k],
                p[2] - self.c[2][b][k],
            ];
            let a = d[0] * self.u[0][b][k] + d[1] * self.u[1][b][k] + d[2] * self.u[2][b][k];
            let rho = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - a * a)
                .max(0.0)
                .sqrt();
            let qa = (a.abs() - self.h[b][k]).max(0.0);
            let qr = (rho - self.r[b][k]).max(0.0);
            hit |= qa * qa + qr * qr <= r * r;
        }
        hit
    }

    /// Index of the first cylinder that overlaps `(p, r)`.
    pub fn first(&self, p: [f32; 3], r: f32) -> Option<usize> {
        (0..self.len).find(|&i| {
            let (b, k) = (i / LANES, i % LANES);
            let c = Cylinder {
                center: [self.c[0][b][k], self.c[1][b][k], self.c[2][b][k]],
                axis: [self.u[0][b][k], self.u[1][b][k], self.u[2][b][k]],
                half_length: self.h[b][k],
                radius: self.r[b][k],
            };
            sphere_cylinder_one(p, r, &c)
        })
    }
}

/// Bit `k` set when sphere `k` of `batch` (a real sphere, radius ≥ 0) overlaps cylinder `c`.
#[inline(always)]
pub fn cylinder_mask_vs_batch(c: &Cylinder, batch: &super::SphereBatch) -> u32 {
    use wide::f32x8;
    let d = [
        batch.x - f32x8::splat(c.center[0]),
        batch.y - f32x8::splat(c.center[1]),
        batch.z - f32x8::splat(c.center[2]),
    ];
    let a = d[0] * f32x8::splat(c.axis[0])
        + d[1] * f32x8::splat(c.axis[1])
        + d[2] * f32x8::splat(c.axis[2]);
    let rho = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - a * a)
        .max(f32x8::ZERO)
        .sqrt();
    let qa = (a.abs() - f32x8::splat(c.half_length)).max(f32x8::ZERO);
    let qr = (rho - f32x8::splat(c.radius)).max(f32x8::ZERO);
    batch.within(qa * qa + qr * qr, batch.r)
}

/// Any robot sphere of `batch` overlapping `c`.
#[inline(always)]
pub fn cylinder_vs_batch(c: &Cylinder, batch: &super::SphereBatch) -> bool {
    cylinder_mask_vs_batch(c, batch) != 0
}

/// Scalar sphere–cylinder test (touching counts as overlap).
pub fn sphere_cylinder_one(p: [f32; 3], r: f32, c: &Cylinder) -> bool {
    let d = [p[0] - c.center[0], p[1] - c.center[1], p[2] - c.center[2]];
    let a = d[0] * c.axis[0] + d[1] * c.axis[1] + d[2] * c.axis[2];
    let rho = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - a * a)
        .max(0.0)
        .sqrt();
    let qa = (a.abs() - c.half_length).max(0.0);
    let qr = (rho - c.radius).max(0.0);
    qa * qa + qr * qr <= r * r
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::kernels::tests_support::{
        axes_of, parry_intersects, random_cases, ParryShape,
    };

    #[test]
    fn matches_parry() {
        for case in random_cases(3000, 4) {
            let radius = case.size[0].abs() * 0.4 + 0.01;
            let half_length = case.size[1].abs() * 0.5 + 0.01;
            let cyl = Cylinder {
                center: case.pos,
                axis: axes_of(case.rot)[2],
                half_length,
                radius,
            };
            let soa = CylinderSoa::new(&[cyl]);
            let want = parry_intersects(
                case.c,
                case.r,
                &ParryShape::Cylinder(half_length, radius),
                case.pos,
                case.rot,
            );
            if let Some(w) = want {
                assert_eq!(soa.any(case.c, case.r), w, "{case:?}");
                assert_eq!(sphere_cylinder_one(case.c, case.r, &cyl), w);
            }
        }
    }
}
