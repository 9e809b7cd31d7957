//! What the RRT family's searches share: a checker with its scratch, the
//! sampler over the joint-limit box, steering by at most `range`, and the
//! edge check, all in f32 (the trees' precision).

use std::time::Instant;

use rand_xoshiro::Xoshiro256PlusPlus;

use crate::collision::{CheckScratch, CollisionChecker};
use crate::error::Result;
use crate::planners::ompl_range;
use crate::planners::solve;
use crate::planners::solve::Checks;
use crate::planners::Problem;
use crate::space::Space32;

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
    /// The space in f32: box, metric, steering.
    pub space: Space32,
    /// Longest extension.
    pub range: f32,
}

impl Ctx {
    /// The opening of a tree planner's `solve` ([`solve::open`]: clock,
    /// validation, the run's own checker) and its context, extending by at
    /// most `range` ([`ompl_range`] when `None`).
    pub fn open(problem: &Problem, range: Option<f64>) -> Result<(Instant, Ctx)> {
        let (started, checker) = solve::open(problem)?;
        let range = range.unwrap_or_else(|| ompl_range(&problem.space));
        Ok((started, Ctx::new(checker, problem, range)))
    }

    /// A context checking with `checker` in `problem`'s space, extending by
    /// at most `range`.
    pub fn new(checker: CollisionChecker, problem: &Problem, range: f64) -> Ctx {
        let scratch = checker.scratch();
        let dof = problem.start.len();
        Ctx {
            checker,
            scratch,
            tmp: vec![0.0; dof],
            q_new: vec![0.0; dof],
            range: range as f32,
            space: Space32::of(&problem.space),
        }
    }

    /// A uniform sample of the joint-limit box into `out`.
    pub fn sample(&self, rng: &mut Xoshiro256PlusPlus, out: &mut [f32]) {
        self.space.sample(rng, out);
    }

    /// Whether the straight edge `a → b` is free (counted).
    pub fn edge(&mut self, a: &[f32], b: &[f32]) -> bool {
        self.checker
            .is_motion_valid32(a, b, &mut self.scratch, &mut self.tmp)
    }

    /// q_new = from + (to − from)·min(1, range/d) ([`Space32::steer`]);
    /// returns whether `to` was reached.
    pub fn steer(&mut self, from: &[f32], to: &[f32]) -> bool {
        self.space.steer(from, to, self.range, &mut self.q_new)
    }

    /// One extension: steers from `from` toward `target` into
    /// [`Ctx::q_new`] and checks the edge `from → q_new`. `None` when it
    /// collides, else whether `target` was reached. Allocates nothing.
    pub fn advance(&mut self, from: &[f32], target: &[f32]) -> Option<bool> {
        let reached = self.space.steer(from, target, self.range, &mut self.q_new);
        self.checker
            .is_motion_valid32(from, &self.q_new, &mut self.scratch, &mut self.tmp)
            .then_some(reached)
    }

    /// The checks this search made so far.
    pub fn checks(&self) -> Checks {
        Checks::of(&self.checker)
    }
}
