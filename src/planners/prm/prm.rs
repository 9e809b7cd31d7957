//! PRM (Kavraki, Švestka, Latombe & Overmars, "Probabilistic roadmaps for
//! path planning in high-dimensional configuration spaces", IEEE T-RA 1996):
//! uniform valid samples, each connected to its `k` nearest nodes by checked
//! straight edges; a query joins start and goal to their `k` nearest and
//! searches the roadmap with A*. `k` defaults to [`Connection::default_k`].

use crate::error::Result;
use crate::planners::prm::{solve_growing, Connection, PrmSettings};
use crate::planners::{Planner, Problem, Solution, Stop};
use crate::space::ConfigSpace;

/// The PRM planner (single-query use of a growing [`super::Roadmap`]).
#[derive(Debug, Clone, Default)]
pub struct Prm {
    /// Its settings.
    pub settings: PrmSettings,
}

impl Prm {
    /// A planner with `settings`.
    pub fn new(settings: PrmSettings) -> Self {
        Prm { settings }
    }
}

impl Planner for Prm {
    fn name(&self) -> &'static str {
        "prm"
    }

    fn solve(&self, problem: &Problem, stop: &Stop) -> Result<Solution> {
        let k = self
            .settings
            .k
            .unwrap_or_else(|| Connection::default_k(problem.space.dim()));
        solve_growing(problem, stop, &self.settings, Connection::Nearest(k), false)
    }
}
