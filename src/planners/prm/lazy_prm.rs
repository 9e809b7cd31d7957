//! Lazy PRM (Bohlin & Kavraki, "Path planning using lazy PRM", ICRA 2000):
//! the roadmap's edges are not checked when added; a query finds the
//! shortest path in the unchecked graph, checks only that path's edges,
//! removes the invalid ones for good and searches again, until a path is
//! all valid or start and goal fall apart (then the roadmap grows).
//! Samples are checked when drawn (the paper defers these too; a sphere
//! check costs about as much as one step of an edge check, and invalid
//! nodes would only make the searches longer).

use crate::error::Result;
use crate::planners::prm::{solve_growing, Connection, PrmSettings};
use crate::planners::{Planner, Problem, Solution, Stop};
use crate::space::ConfigSpace;

/// The lazy PRM planner.
#[derive(Debug, Clone, Default)]
pub struct LazyPrm {
    /// Its settings.
    pub settings: PrmSettings,
}

impl LazyPrm {
    /// A planner with `settings`.
    pub fn new(settings: PrmSettings) -> Self {
        LazyPrm { settings }
    }
}

impl Planner for LazyPrm {
    fn name(&self) -> &'static str {
        "lazy-prm"
    }

    fn solve(&self, problem: &Problem, stop: &Stop) -> Result<Solution> {
        let k = self
            .settings
            .k
            .unwrap_or_else(|| Connection::default_k(problem.space.dim()));
        solve_growing(problem, stop, &self.settings, Connection::Nearest(k), true)
    }
}
