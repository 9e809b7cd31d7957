//! PRM* (Karaman & Frazzoli, "Sampling-based algorithms for optimal motion
//! planning", IJRR 2011, algorithm 4 in its k-nearest form): PRM whose
//! neighbour count grows with the roadmap, `k = ⌈e (1 + 1/d) ln n⌉`, the
//! smallest that keeps the roadmap's shortest paths asymptotically optimal.

use crate::error::Result;
use crate::planners::prm::{solve_growing, Connection, PrmSettings};
use crate::planners::{Planner, Problem, Solution, Stop};

/// The PRM* planner. [`PrmSettings::k`] is ignored.
#[derive(Debug, Clone, Default)]
pub struct PrmStar {
    /// Its settings.
    pub settings: PrmSettings,
}

impl PrmStar {
    /// A planner with `settings`.
    pub fn new(settings: PrmSettings) -> Self {
        PrmStar { settings }
    }
}

impl Planner for PrmStar {
    fn name(&self) -> &'static str {
        "prm-star"
    }

    fn solve(&self, problem: &Problem, stop: &Stop) -> Result<Solution> {
        solve_growing(problem, stop, &self.settings, Connection::Star, false)
    }
}
