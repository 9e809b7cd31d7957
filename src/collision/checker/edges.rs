//! Edge (motion) checks of the sphere checker: the far end and the
//! interior states in bisection order, 8 at a time.

use std::sync::atomic::Ordering;

use crate::collision::motion::BisectionOrder;

use super::{motion_steps, CheckScratch, CheckScratchX8, CollisionChecker, EdgeCheck, SCRATCH};

impl CollisionChecker {
    /// Edge check in f32. With [`EdgeCheck::Certified`] it is
    /// [`Self::certify_motion32`] (free at every configuration) without
    /// testing `a` again. Otherwise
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
        self.edge_valid32(a, b, s, q, false)
    }

    /// [`Self::is_motion_valid32`] that tests the start `a` too, in the
    /// first 8-lane group with the far end (for segments whose start is not
    /// known valid, as in shortcutting): the verdict of
    /// `is_valid32(a) && is_motion_valid32(a, b)` without the separate
    /// single-state check.
    pub fn is_segment_valid32(
        &self,
        a: &[f32],
        b: &[f32],
        s: &mut CheckScratch,
        q: &mut [f32],
    ) -> bool {
        self.edge_valid32(a, b, s, q, true)
    }

    fn edge_valid32(
        &self,
        a: &[f32],
        b: &[f32],
        s: &mut CheckScratch,
        q: &mut [f32],
        with_start: bool,
    ) -> bool {
        self.motions.fetch_add(1, Ordering::Relaxed);
        if self.edges == EdgeCheck::Certified {
            // The start only when asked, as the discrete check.
            return self.certify_from32(a, b, s, with_start).is_free();
        }
        let n = motion_steps(a, b, self.resolution);
        if n <= 1 || q.len() != a.len() || b.len() != a.len() {
            return (!with_start || self.is_valid32(a, s)) && self.is_valid32(b, s);
        }
        // The far end (k = n), and the start (k = 0) when asked, ride in the
        // first 8-lane group with the coarsest interior states.
        let x8 = s.x8.get_or_insert_with(|| Box::new(self.scratch_x8()));
        let mut group = [0usize; 8];
        group[0] = n;
        let mut g = 1;
        if with_start {
            group[1] = 0;
            g = 2;
        }
        for k in BisectionOrder::new(n) {
            group[g] = k;
            g += 1;
            if g == 8 {
                if !self.rake(a, b, n, &group, x8) {
                    return false;
                }
                g = 0;
            }
        }
        g == 0 || self.rake(a, b, n, &group[..g], x8)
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
    ) -> bool {
        use wide::f32x8;
        self.validity.fetch_add(ks.len() as u64, Ordering::Relaxed);
        self.fit_x8(x8);
        let d = a.len();
        if x8.lanes.len() != d || b.len() != d {
            // Not the checker's dof: no such state is valid.
            return false;
        }
        // Lane `l` holds state `ks[l]` (short groups repeat their last one):
        // its fraction t, and whether it is the far end itself (taken as `b`,
        // not a + 1·(b − a), which may round).
        let mut t = [0.0f32; 8];
        let mut end = [0.0f32; 8];
        for lane in 0..8 {
            let k = ks[lane.min(ks.len() - 1)];
            t[lane] = k as f32 / n as f32;
            if k == n {
                end[lane] = f32::NAN;
            }
        }
        let t = f32x8::from(t);
        let end = f32x8::from(end).simd_ne(f32x8::from(end));
        for (j, lane) in x8.lanes.iter_mut().enumerate() {
            // The scalar interpolation a + t(b − a), term for term, per lane.
            let (aj, bj) = (f32x8::splat(a[j]), f32x8::splat(b[j]));
            *lane = end.bitselect(bj, aj + t * (bj - aj));
        }
        let lanes = std::mem::take(&mut x8.lanes);
        // Short groups repeat their last state, so every lane is wanted.
        let valid = self.lanes_all_valid(&lanes, x8);
        x8.lanes = lanes;
        valid
    }

    /// [`Self::is_segment_valid32`] from f64 states with a per-thread scratch:
    /// both ends and the interior states at the resolution.
    pub fn is_segment_valid_f64(&self, a: &[f64], b: &[f64]) -> bool {
        self.edge_valid_f64(a, b, true)
    }

    /// Edge check from f64 states with a per-thread scratch.
    pub fn is_motion_valid_f64(&self, a: &[f64], b: &[f64]) -> bool {
        self.edge_valid_f64(a, b, false)
    }

    /// [`Self::edge_valid32`] from f64 states: a wrong length is invalid.
    fn edge_valid_f64(&self, a: &[f64], b: &[f64], with_start: bool) -> bool {
        if a.len() != self.m.lower.len() || b.len() != self.m.lower.len() {
            self.motions.fetch_add(1, Ordering::Relaxed);
            return false;
        }
        SCRATCH.with(|cell| {
            let mut s = cell.borrow_mut();
            // a, b and the interpolation buffer in one reused vector.
            let mut buf = std::mem::take(&mut s.ends32);
            buf.clear();
            buf.extend(a.iter().chain(b).chain(a).map(|&v| v as f32));
            let (a32, rest) = buf.split_at_mut(a.len());
            let (b32, q) = rest.split_at_mut(a.len());
            let valid = self.edge_valid32(a32, b32, &mut s, q, with_start);
            s.ends32 = buf;
            valid
        })
    }
}
