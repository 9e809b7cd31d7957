//! Edge (motion) checks of the sphere checker: the far end and the
//! interior states in bisection order, 8 at a time.

use std::sync::atomic::Ordering;

use crate::collision::motion::BisectionOrder;

use super::{motion_steps, CheckScratch, CheckScratchX8, CollisionChecker, EdgeCheck, SCRATCH};

impl CollisionChecker {
    /// Edge check in f32. With [`EdgeCheck::Certified`] it is
    /// [`Self::certify_motion32`] (free at every configuration). Otherwise
    /// (discrete): `b` (in the first group), then the interior states at the
    /// resolution, coarse to fine (states whose index has the most factors of
    /// two first, a bisection order without a queue), 8 states at a time
    /// through the 8-lane checker (the "rake" of vectorized planners): the
    /// verdict is the scalar one, found with a fraction of the work. `a` is
    /// assumed valid; `q` is a buffer of the dof's length. Counts one validity
    /// check per state tested.
    pub fn is_motion_valid32(
        &self,
        a: &[f32],
        b: &[f32],
        s: &mut CheckScratch,
        q: &mut [f32],
    ) -> bool {
        self.motions.fetch_add(1, Ordering::Relaxed);
        if self.edges == EdgeCheck::Certified {
            return self.certify_motion32(a, b, s).is_free();
        }
        let n = motion_steps(a, b, self.resolution);
        if n <= 1 || q.len() != a.len() || b.len() != a.len() {
            return self.is_valid32(b, s);
        }
        // The far end (k = n) rides in the first 8-lane group with the
        // coarsest interior states.
        let x8 = s.x8.get_or_insert_with(|| Box::new(self.scratch_x8()));
        let mut group = [0usize; 8];
        group[0] = n;
        let mut g = 1;
        for k in BisectionOrder::new(n) {
            group[g] = k;
            g += 1;
            if g == 8 {
                if !self.rake(a, b, n, &group, x8, q) {
                    return false;
                }
                g = 0;
            }
        }
        g == 0 || self.rake(a, b, n, &group[..g], x8, q)
    }

    /// The states `a + (k/n)(b − a)` for the `ks` (1 to 8) in one 8-lane
    /// check (short groups repeat their last state); `true` when all are valid.
    pub(super) fn rake(
        &self,
        a: &[f32],
        b: &[f32],
        n: usize,
        ks: &[usize],
        x8: &mut CheckScratchX8,
        q: &mut [f32],
    ) -> bool {
        self.validity.fetch_add(ks.len() as u64, Ordering::Relaxed);
        self.fit_x8(x8);
        let mut cols = [[0.0f32; 8]; 64];
        let d = a.len();
        if d > cols.len() {
            // More joints than the stack buffer holds: state by state.
            return ks.iter().all(|&k| {
                let t = k as f32 / n as f32;
                for j in 0..d {
                    q[j] = if k == n {
                        b[j]
                    } else {
                        a[j] + t * (b[j] - a[j])
                    };
                }
                self.m.robot.fk32(q, &mut x8.one.frames);
                self.within_limits32(q) && self.collision_free(&mut x8.one)
            });
        }
        for lane in 0..8 {
            let k = ks[lane.min(ks.len() - 1)];
            if k == n {
                // The far end itself, not a + 1·(b − a) (which may round).
                for j in 0..d {
                    cols[j][lane] = b[j];
                }
                continue;
            }
            let t = k as f32 / n as f32;
            // The scalar interpolation, term for term.
            for j in 0..d {
                q[j] = a[j] + t * (b[j] - a[j]);
                cols[j][lane] = q[j];
            }
        }
        for (lane, col) in x8.lanes.iter_mut().zip(&cols[..d]) {
            *lane = (*col).into();
        }
        let lanes = std::mem::take(&mut x8.lanes);
        // Short groups repeat their last state, so every lane is wanted.
        let valid = self.lanes_all_valid(&lanes, x8);
        x8.lanes = lanes;
        valid
    }

    /// Edge check from f64 states with a per-thread scratch.
    pub fn is_motion_valid_f64(&self, a: &[f64], b: &[f64]) -> bool {
        if a.len() != self.m.lower.len() || b.len() != self.m.lower.len() {
            self.motions.fetch_add(1, Ordering::Relaxed);
            return false;
        }
        let a32: Vec<f32> = a.iter().map(|&v| v as f32).collect();
        let b32: Vec<f32> = b.iter().map(|&v| v as f32).collect();
        let mut q = a32.clone();
        SCRATCH.with(|cell| {
            let mut s = cell.borrow_mut();
            self.is_motion_valid32(&a32, &b32, &mut s, &mut q)
        })
    }
}
