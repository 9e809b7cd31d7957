//! What the RRT family's searches share: a checker with its scratch, the
//! sampler over the joint-limit box, steering by at most `range`, and the
//! edge check, all in f32 (the trees' precision).

use rand_xoshiro::Xoshiro256PlusPlus;

use crate::collision::{CheckScratch, CollisionChecker};
use crate::planners::sample::sample_box;
use crate::planners::solve::Checks;
use crate::planners::Problem;
use crate::space::ConfigSpace;

/// One search's working state. Owns its checker copy, whose counters are the
/// search's (see [`crate::planners::solve`] for why a copy).
pub(crate) struct Ctx {
    /// Checks this search's edges and counts them.
    pub checker: CollisionChecker,
    /// The checker's buffers.
    pub scratch: CheckScratch,
    /// Buffer of the edge check's interior states.
    pub tmp: Vec<f32>,
    /// The last [`Ctx::steer`] result.
    pub q_new: Vec<f32>,
    /// Metric weights (all 1: the plain Euclidean joint-space metric).
    pub weights: Vec<f32>,
    /// Longest extension.
    pub range: f32,
    /// Joint-limit box, lower corner.
    pub lower: Vec<f32>,
    /// Joint-limit box, upper corner.
    pub upper: Vec<f32>,
}

impl Ctx {
    /// A context checking with `checker` in `problem`'s space, extending by
    /// at most `range`.
    pub fn new(checker: CollisionChecker, problem: &Problem, range: f64) -> Ctx {
        let scratch = checker.scratch();
        let dof = problem.start.len();
        let (lower, upper): (Vec<f32>, Vec<f32>) = problem
            .space
            .bounds()
            .iter()
            .map(|&(a, b)| (a as f32, b as f32))
            .unzip();
        Ctx {
            checker,
            scratch,
            tmp: vec![0.0; dof],
            q_new: vec![0.0; dof],
            weights: vec![1.0; dof],
            range: range as f32,
            lower,
            upper,
        }
    }

    /// A uniform sample of the joint-limit box into `out`.
    pub fn sample(&self, rng: &mut Xoshiro256PlusPlus, out: &mut [f32]) {
        sample_box(rng, &self.lower, &self.upper, out);
    }

    /// Whether the straight edge `a → b` is free (counted).
    pub fn edge(&mut self, a: &[f32], b: &[f32]) -> bool {
        self.checker
            .is_motion_valid32(a, b, &mut self.scratch, &mut self.tmp)
    }

    /// q_new = from + (to − from)·min(1, range/d); returns whether `to` was reached.
    pub fn steer(&mut self, from: &[f32], to: &[f32]) -> bool {
        let d = crate::nn::distance2(from, to, &self.weights).sqrt();
        if d <= self.range {
            self.q_new.copy_from_slice(to);
            true
        } else {
            let t = self.range / d;
            for k in 0..from.len() {
                self.q_new[k] = from[k] + t * (to[k] - from[k]);
            }
            false
        }
    }

    /// The checks this search made so far.
    pub fn checks(&self) -> Checks {
        Checks::of(&self.checker)
    }
}
