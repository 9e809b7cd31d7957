//! The single-configuration check: limits, FK, sphere placement, then the
//! world and self tests with early exit.

use std::sync::atomic::Ordering;

use super::{CheckScratch, CollisionChecker, SCRATCH};
use crate::collision::kernels::sphere_sphere::sphere_vs_batch;
use crate::collision::kernels::{Real, SphereBatch};
use crate::error::Result;
use crate::robot::kinematics::Pose32x8;

impl CollisionChecker {
    /// `true` when `q` (f32, one value per active joint) is inside the limits
    /// (continuous joints unbounded) and collision-free. The fast path: no
    /// allocation, early exit. `q.len()` must equal the dof (else `false`).
    pub fn is_valid32(&self, q: &[f32], s: &mut CheckScratch) -> bool {
        self.validity.fetch_add(1, Ordering::Relaxed);
        if q.len() != self.m.lower32.len() {
            return false;
        }
        if !self.within_limits32(q) {
            return false;
        }
        self.fit(s);
        self.m.robot.fk32_by(&self.m.fk, q, &mut s.frames);
        self.collision_free(s)
    }

    /// Sphere positions and bounds from `s.frames`, then world and self tests.
    #[inline]
    pub(super) fn collision_free(&self, s: &mut CheckScratch) -> bool {
        self.collision_free_by::<false>(s)
    }

    /// [`Self::collision_free`] with, when `INFLATE`, every sphere of link
    /// `l` (and its bound) grown by `s.infl[l]` metres.
    pub(super) fn collision_free_by<const INFLATE: bool>(&self, s: &mut CheckScratch) -> bool {
        use wide::f32x8;
        if self.m.static_blocked {
            return false;
        }
        for &l in &self.m.env_links {
            let t = &s.frames[l];
            let mut bound = self.link_bound(t, l);
            let grow = if INFLATE { s.infl[l] } else { 0.0 };
            bound[3] += grow;
            s.bounds[l] = bound;
            let t8 = Pose32x8::splat(t);
            let range = self.m.chunk_ranges[l].clone();
            // Zipped slices: one bounds check per link, not per chunk.
            let chunks = s.batches[range.clone()]
                .iter_mut()
                .zip(&self.m.local_batches[range.clone()]);
            for (out, lb) in chunks {
                let [x, y, z] = t8.transform_lanes([lb.x, lb.y, lb.z]);
                *out = SphereBatch {
                    x,
                    y,
                    z,
                    // Padding lanes (radius −1) stay padding when inflated.
                    r: if INFLATE {
                        lb.r.simd_lt(f32x8::ZERO)
                            .select(lb.r, lb.r + f32x8::splat(grow))
                    } else {
                        lb.r
                    },
                };
            }
            if self.m.world_fixed[l] {
                continue;
            }
            let batches = &s.batches[range];
            // Grown bounds may reach primitives beyond the link's reach.
            let hits = if grow > 0.0 {
                self.m.world.link_hits_batches(bound, batches)
            } else {
                let (reach, within) = (&self.m.reach[l], self.m.reach_within[l]);
                self.m
                    .world
                    .link_hits_batches_near(bound, batches, reach, within)
            };
            if hits {
                return false;
            }
        }
        for &(a, b) in &self.m.self_pairs {
            let (ba, bb) = (s.bounds[a], s.bounds[b]);
            let d = [ba[0] - bb[0], ba[1] - bb[1], ba[2] - bb[2]];
            let rr = ba[3] + bb[3];
            // The kernels' squared distance, as the 8-lane check.
            if f32::dot3(d, d) > rr * rr {
                continue;
            }
            if self.batch_pair_hits(s, a, b) {
                return false;
            }
        }
        true
    }

    /// Self-collision of links `a` and `b` from the world batches: `a`'s
    /// spheres against `b`'s bounding sphere first (one 8-lane test), then
    /// only the spheres of `a` near `b` against `b`'s batches.
    pub(super) fn batch_pair_hits(&self, s: &CheckScratch, a: usize, b: usize) -> bool {
        use crate::collision::kernels::sphere_sphere::sphere_mask_vs_batch;
        let bb = s.bounds[b];
        for ka in self.m.chunk_ranges[a].clone() {
            let ba = &s.batches[ka];
            let mut near = sphere_mask_vs_batch([bb[0], bb[1], bb[2]], bb[3], ba);
            if near == 0 {
                continue;
            }
            let (x, y, z, r) = (
                ba.x.to_array(),
                ba.y.to_array(),
                ba.z.to_array(),
                ba.r.to_array(),
            );
            while near != 0 {
                let i = near.trailing_zeros() as usize;
                near &= near - 1;
                for kb in self.m.chunk_ranges[b].clone() {
                    if sphere_vs_batch([x[i], y[i], z[i]], r[i], &s.batches[kb]) {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// [`Self::is_valid32`] from an f64 configuration, with a per-thread scratch.
    pub fn is_valid_f64(&self, q: &[f64]) -> bool {
        if q.len() != self.m.lower.len() {
            self.validity.fetch_add(1, Ordering::Relaxed);
            return false;
        }
        let mut stack = [0f32; 64];
        let mut heap = Vec::new();
        let q32: &mut [f32] = if q.len() <= stack.len() {
            &mut stack[..q.len()]
        } else {
            heap.resize(q.len(), 0.0);
            &mut heap
        };
        for (d, v) in q32.iter_mut().zip(q) {
            *d = *v as f32;
        }
        SCRATCH.with(|cell| self.is_valid32(q32, &mut cell.borrow_mut()))
    }

    /// Checked validity: wrong length or NaN is an error, not `false`.
    pub fn check(&self, q: &[f64]) -> Result<bool> {
        self.m.robot.check_configuration(q)?;
        Ok(self.is_valid_f64(q))
    }

    /// Limits (and finiteness) of an f32 configuration, as [`Self::is_valid32`] tests them.
    pub(super) fn within_limits32(&self, q: &[f32]) -> bool {
        q.iter().enumerate().all(|(i, &v)| {
            v.is_finite()
                && (!self.m.bounded[i] || (v >= self.m.lower32[i] && v <= self.m.upper32[i]))
        })
    }
}
