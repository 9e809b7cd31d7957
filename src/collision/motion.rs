//! Edge validation for any [`StateChecker`] in any [`ConfigSpace`]:
//! the far end first, then interior states at the space's resolution in a
//! coarse-to-fine (bisection) order, as OMPL's `DiscreteMotionValidator` does.

use std::sync::atomic::{AtomicU64, Ordering};

use crate::collision::{MotionChecker, StateChecker};
use crate::space::ConfigSpace;

/// Discrete edge checker over a state checker and a space.
#[derive(Debug)]
pub struct DiscreteMotionChecker<C, S> {
    checker: C,
    space: S,
    calls: AtomicU64,
}

impl<C: StateChecker, S: ConfigSpace> DiscreteMotionChecker<C, S> {
    /// An edge checker testing states of `space` with `checker`.
    pub fn new(checker: C, space: S) -> Self {
        DiscreteMotionChecker {
            checker,
            space,
            calls: AtomicU64::new(0),
        }
    }

    /// The state checker.
    pub fn checker(&self) -> &C {
        &self.checker
    }

    /// The space.
    pub fn space(&self) -> &S {
        &self.space
    }

    /// Interior states tested for an edge `a → b`: `n − 1` with
    /// `n = ceil(max_i |bᵢ − aᵢ| / resolution)`.
    pub fn segments(&self, a: &[f64], b: &[f64]) -> usize {
        let mut m = 0.0f64;
        let mut tmp = vec![0.0; a.len()];
        self.space.interpolate(a, b, 1.0, &mut tmp);
        for (x, y) in a.iter().zip(&tmp) {
            m = m.max((y - x).abs());
        }
        ((m / self.space.resolution()).ceil() as usize).max(1)
    }
}

impl<C: StateChecker, S: ConfigSpace> MotionChecker for DiscreteMotionChecker<C, S> {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        self.calls.fetch_add(1, Ordering::Relaxed);
        if a.len() != self.space.dim() || b.len() != self.space.dim() || !self.checker.is_valid(b) {
            return false;
        }
        let n = self.segments(a, b);
        let mut q = vec![0.0; a.len()];
        let mut step = if n > 1 {
            1usize << (usize::BITS - 1 - (n - 1).leading_zeros())
        } else {
            1
        };
        while step >= 1 {
            let mut k = step;
            while k < n {
                self.space.interpolate(a, b, k as f64 / n as f64, &mut q);
                if !self.checker.is_valid(&q) {
                    return false;
                }
                k += 2 * step;
            }
            step /= 2;
        }
        true
    }

    fn motion_checks(&self) -> u64 {
        self.calls.load(Ordering::Relaxed)
    }
}
