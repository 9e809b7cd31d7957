//! What every planner's `solve` shares: the opening (the clock starts, the
//! problem is validated, a checker copy is taken), the free straight edge
//! start → goal, the counters, and the closing [`Solution`].
//!
//! # Why a checker copy per `solve`
//!
//! [`Stats`] reports the validity and motion checks of one run, and the
//! checker counts them in its own atomic counters. A run therefore checks
//! on a copy of the problem's checker (made by [`open`]; `Clone` starts the
//! copy's counters at zero; the robot, world and displacement bound are
//! shared through `Arc`s, the sphere model, pair lists and limits copied). Reading the shared
//! checker's counters before and after the run instead would be wrong: the
//! bench runner plans `T` runs of one case at once on one
//! `Arc<CollisionChecker>`, so the difference would include the other runs'
//! checks; and searches that run on several threads (parallel RRT-Connect,
//! the roadmap's workers) take a copy each anyway, so that no counter cache
//! line is written by two cores. Counters kept in the caller's
//! [`crate::collision::CheckScratch`] would make the copy unnecessary; the
//! checker does not offer them yet.

use std::iter::Sum;
use std::ops::Add;
use std::time::Instant;

use crate::collision::{CollisionChecker, MotionChecker, StateChecker};
use crate::error::Result;
use crate::planners::prm::roadmap::RoadmapWork;
use crate::planners::{Problem, SearchGraph, SearchRecord, Solution, Stats, Termination};

/// Validity and motion checks, as counted by checkers.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct Checks {
    /// Single-configuration validity checks.
    pub validity: u64,
    /// Edge checks.
    pub motions: u64,
}

impl Checks {
    /// The counters of `checker`.
    pub fn of(checker: &CollisionChecker) -> Checks {
        Checks {
            validity: checker.validity_checks(),
            motions: checker.motion_checks(),
        }
    }
}

impl From<RoadmapWork> for Checks {
    fn from(w: RoadmapWork) -> Checks {
        Checks {
            validity: w.validity_checks,
            motions: w.motion_checks,
        }
    }
}

impl Add for Checks {
    type Output = Checks;
    fn add(self, o: Checks) -> Checks {
        Checks {
            validity: self.validity + o.validity,
            motions: self.motions + o.motions,
        }
    }
}

impl Sum for Checks {
    fn sum<I: Iterator<Item = Checks>>(iter: I) -> Checks {
        iter.fold(Checks::default(), Add::add)
    }
}

/// The opening of every `solve`: the clock starts, `problem` is validated
/// ([`Problem::validate`]), and the run's checker is a copy of the
/// problem's with its counters at zero (module docs: why a copy).
pub(crate) fn open(problem: &Problem) -> Result<(Instant, CollisionChecker)> {
    let started = Instant::now();
    problem.validate()?;
    Ok((started, problem.checker.as_ref().clone()))
}

/// The run's [`Stats`]: wall time since `started`, `iterations`, `nodes` and
/// the `checks` made.
pub(crate) fn stats(started: Instant, iterations: u64, nodes: usize, checks: Checks) -> Stats {
    Stats {
        time_s: started.elapsed().as_secs_f64(),
        iterations,
        nodes: nodes as u64,
        validity_checks: checks.validity,
        motion_checks: checks.motions,
    }
}

/// When `try_direct` and the straight edge start → goal is free on
/// `checker` (counted there): the solution that is that edge (exact, no
/// iterations, 2 nodes, nothing searched).
pub(crate) fn direct(
    problem: &Problem,
    checker: &CollisionChecker,
    started: Instant,
    try_direct: bool,
) -> Option<Solution> {
    if !try_direct || !checker.is_motion_valid(&problem.start, &problem.goal) {
        return None;
    }
    Some(Solution {
        path: Some(vec![problem.start.clone(), problem.goal.clone()]),
        termination: Termination::Exact,
        stats: stats(started, 0, 2, Checks::of(checker)),
        cost_history: Vec::new(),
        search: None,
    })
}

/// The closing of a run that searched: `path` (or none) and why it
/// stopped, its `stats`, and `graph` moved into [`Solution::search`] with
/// one final `(time, validity checks)` sample.
pub(crate) fn searched(
    path: Option<Vec<Vec<f64>>>,
    termination: Termination,
    stats: Stats,
    graph: SearchGraph,
) -> Solution {
    let search = SearchRecord::new(graph, stats.time_s, stats.validity_checks);
    Solution {
        path,
        termination,
        stats,
        cost_history: Vec::new(),
        search: Some(search),
    }
}
