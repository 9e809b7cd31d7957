//! Sampling-based planners: the contract (`Planner`, `Problem`, `Stop`,
//! `Solution`) and the RRT and PRM families.
//!
//! | name | planner | kind |
//! |---|---|---|
//! | `rrt-connect` | [`RrtConnect`] | bidirectional, single query |
//! | `rrt` | [`Rrt`] | one tree, goal bias |
//! | `rrt-star` | [`RrtStar`] | asymptotically optimal, anytime (runs until `Stop`) |
//! | `prm` | [`Prm`] | roadmap, k nearest |
//! | `prm-star` | [`PrmStar`] | roadmap, k = e(1 + 1/d) ln n |
//! | `lazy-prm` | [`LazyPrm`] | roadmap, edges checked on use |
//! | `parallel-rrt-connect` | [`ParallelRrtConnect`] | K RRT-Connects on the rayon pool |
//!
//! For many queries in one scene, build a [`prm::Roadmap`] once and query it.
//!
//! A planner answers `solve(&problem, &stop)`. Bad problems — wrong
//! dimension, NaN, start or goal outside the limits or in collision — are
//! errors, each its own [`Error`] variant; a problem with no solution found
//! before `stop` fires is an `Ok(Solution)` without a path and with the
//! reason it stopped.

pub mod goal;
pub mod prm;
pub mod rrt;
mod solve;
pub mod trace;

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use crate::collision::CollisionChecker;
use crate::error::{Error, Result};
use crate::space::{ConfigSpace, JointSpace};

pub use goal::{solve_goal, Goal, GoalSampler, GoalSolution, IkGoalSampler};
pub use prm::lazy_prm::LazyPrm;
pub use prm::prm::Prm;
pub use prm::prm_star::PrmStar;
pub use prm::{PrmSettings, Roadmap};
pub use rrt::parallel_rrt_connect::{ParallelRrtConnect, ParallelRrtConnectSettings};
pub use rrt::rrt::{Rrt, RrtSettings};
pub use rrt::rrt_connect::{DynamicDomain, RrtConnect, RrtConnectSettings, DEFAULT_BALANCE};
pub use rrt::rrt_star::{NearSet, RrtStar, RrtStarSettings};
pub use trace::{SearchGraph, SearchKind, SearchRecord, SearchTrace};

/// A planning problem: checker (robot + world), space, start and goal.
#[derive(Debug, Clone)]
pub struct Problem {
    /// The collision checker (robot, spheres, world, ACM, edge resolution).
    pub checker: Arc<CollisionChecker>,
    /// The configuration space (bounds, metric).
    pub space: JointSpace,
    /// Start configuration (active joints).
    pub start: Vec<f64>,
    /// Goal configuration.
    pub goal: Vec<f64>,
}

impl Problem {
    /// A problem in the robot's joint space.
    pub fn new(checker: Arc<CollisionChecker>, start: Vec<f64>, goal: Vec<f64>) -> Problem {
        let space = JointSpace::of_robot(checker.robot());
        Problem {
            checker,
            space,
            start,
            goal,
        }
    }

    /// Sets the first and last waypoints of `path` to the exact (f64) start
    /// and goal, replacing the f32 copies a planner searched with.
    pub fn pin_endpoints(&self, path: &mut [Vec<f64>]) {
        if let Some(first) = path.first_mut() {
            first.clone_from(&self.start);
        }
        if let Some(last) = path.last_mut() {
            last.clone_from(&self.goal);
        }
    }

    /// Checks dimension, finiteness, limits and validity of start and goal.
    pub fn validate(&self) -> Result<()> {
        let robot = self.checker.robot();
        for (which, q) in [("start", &self.start), ("goal", &self.goal)] {
            robot.check_configuration(q)?;
            if let Some((joint, value, lower, upper)) =
                self.checker.limit_violations(q)?.into_iter().next()
            {
                return Err(Error::OutOfLimits {
                    which,
                    joint,
                    value,
                    lower,
                    upper,
                });
            }
            // The full contact report only for a state the planners' own
            // check rejects (it costs as much as a few hundred checks); the
            // check is counted on a copy, not on the caller's checker.
            if self.checker.as_ref().clone().is_valid_f64(q) {
                continue;
            }
            let contacts = self.checker.contacts(q)?;
            if !contacts.is_empty() {
                let list: Vec<String> = contacts.iter().map(|c| c.to_string()).collect();
                return Err(Error::InCollision {
                    which,
                    contacts: list.join(", "),
                });
            }
        }
        Ok(())
    }
}

/// When to stop: a deadline, an iteration cap and a cancel flag another
/// thread can set (any of them).
#[derive(Debug, Clone)]
pub struct Stop {
    deadline: Option<Instant>,
    max_iterations: Option<u64>,
    cancel: Arc<AtomicBool>,
    /// The cancel flags of the stops this one was derived from ([`Stop::child`]).
    parent_cancel: Vec<Arc<AtomicBool>>,
}

impl Default for Stop {
    fn default() -> Self {
        Stop::after(Duration::from_secs(1))
    }
}

impl Stop {
    /// Stop `limit` from now (no deadline when that instant is not representable).
    pub fn after(limit: Duration) -> Stop {
        Stop {
            deadline: Instant::now().checked_add(limit),
            max_iterations: None,
            cancel: Arc::new(AtomicBool::new(false)),
            parent_cancel: Vec::new(),
        }
    }

    /// Stop after `n` iterations (no deadline).
    pub fn iterations(n: u64) -> Stop {
        Stop {
            deadline: None,
            max_iterations: Some(n),
            cancel: Arc::new(AtomicBool::new(false)),
            parent_cancel: Vec::new(),
        }
    }

    /// Never stops by itself (only its cancel flag stops it): for offline
    /// work such as building a roadmap.
    pub fn never() -> Stop {
        Stop {
            deadline: None,
            max_iterations: None,
            cancel: Arc::new(AtomicBool::new(false)),
            parent_cancel: Vec::new(),
        }
    }

    /// A stop with the same deadline and iteration cap that also fires when
    /// `self`'s cancel flag is set, plus its own flag (returned) that stops
    /// only the child: how a parallel planner cancels its workers without
    /// touching the caller's flag.
    pub fn child(&self) -> (Stop, Arc<AtomicBool>) {
        let flag = Arc::new(AtomicBool::new(false));
        let mut parent = self.parent_cancel.clone();
        parent.push(self.cancel.clone());
        (
            Stop {
                deadline: self.deadline,
                max_iterations: self.max_iterations,
                cancel: flag.clone(),
                parent_cancel: parent,
            },
            flag,
        )
    }

    /// A child ([`Stop::child`]) that also fires after `n` iterations, or
    /// after `self`'s cap if that is smaller: a share of the work of a
    /// larger task, under the task's own deadline and cancel flag.
    pub fn capped(&self, n: u64) -> Stop {
        let (mut s, _) = self.child();
        s.max_iterations = Some(self.max_iterations.map_or(n, |m| m.min(n)));
        s
    }

    /// The deadline, if any.
    pub fn deadline(&self) -> Option<Instant> {
        self.deadline
    }

    /// Also stop after `n` iterations.
    pub fn with_iterations(mut self, n: u64) -> Stop {
        self.max_iterations = Some(n);
        self
    }

    /// Shares `flag`: setting it to `true` stops the planner.
    pub fn with_cancel(mut self, flag: Arc<AtomicBool>) -> Stop {
        self.cancel = flag;
        self
    }

    /// The cancel flag.
    pub fn cancel_flag(&self) -> Arc<AtomicBool> {
        self.cancel.clone()
    }

    /// Sets the cancel flag.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Why to stop now after `iterations`, if at all. Reads the clock every
    /// call (about 25 ns; a planner iteration costs microseconds).
    pub fn reason(&self, iterations: u64) -> Option<Termination> {
        if self.is_cancelled() {
            return Some(Termination::Cancelled);
        }
        if let Some(m) = self.max_iterations {
            if iterations >= m {
                return Some(Termination::IterationLimit);
            }
        }
        if let Some(d) = self.deadline {
            if Instant::now() >= d {
                return Some(Termination::Timeout);
            }
        }
        None
    }

    fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
            || self.parent_cancel.iter().any(|p| p.load(Ordering::Relaxed))
    }
}

/// Why a planner stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    /// A path reaching the goal exactly was found (the only kind of path a
    /// planner returns: none stops short of the goal).
    Exact,
    /// The deadline passed.
    Timeout,
    /// The iteration cap was reached.
    IterationLimit,
    /// The cancel flag was set.
    Cancelled,
}

impl Termination {
    /// Lower-case name used in records (`exact`, `timeout`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            Termination::Exact => "exact",
            Termination::Timeout => "timeout",
            Termination::IterationLimit => "iteration_limit",
            Termination::Cancelled => "cancelled",
        }
    }
}

/// What a planner did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stats {
    /// Wall time of `solve` (s).
    pub time_s: f64,
    /// Iterations of the main loop.
    pub iterations: u64,
    /// Nodes in the tree(s) or roadmap.
    pub nodes: u64,
    /// Single-configuration validity checks.
    pub validity_checks: u64,
    /// Edge checks.
    pub motion_checks: u64,
}

/// The result of a planner run.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Waypoints from start to goal (None when no path was found).
    pub path: Option<Vec<Vec<f64>>>,
    /// Why the planner stopped.
    pub termination: Termination,
    /// Counters.
    pub stats: Stats,
    /// `(time s, best cost)` samples for anytime planners.
    pub cost_history: Vec<(f64, f64)>,
    /// The trees or roadmap the planner searched (`None` when it returned
    /// before searching, e.g. on a free straight edge start → goal).
    pub search: Option<SearchRecord>,
}

impl Solution {
    /// `true` when a path reaching the goal exactly was found.
    pub fn is_exact(&self) -> bool {
        self.path.is_some() && self.termination == Termination::Exact
    }
}

/// A motion planner.
pub trait Planner: Send + Sync {
    /// Name as used on the command line and in records.
    fn name(&self) -> &'static str;
    /// Plans from `problem.start` to `problem.goal` until a path is found or `stop` fires.
    fn solve(&self, problem: &Problem, stop: &Stop) -> Result<Solution>;
    /// `true` for a planner that spreads one run over the whole rayon pool
    /// (the bench runner then runs it alone on a pool of all its threads);
    /// `false` (the default) for one whose run belongs on one thread, even
    /// if it uses the pool it is given (PRM's roadmap construction).
    fn is_parallel(&self) -> bool {
        false
    }
    /// Plans from `problem.start` to any configuration of `goal`
    /// (`problem.goal` is not used). The default plans to each goal
    /// configuration in turn; RRT-Connect overrides it with one goal tree
    /// rooted at all of them (see [`goal`]).
    fn solve_goal(&self, problem: &Problem, goal: &Goal, stop: &Stop) -> Result<GoalSolution> {
        goal::solve_in_turn(self, problem, goal, stop)
    }
}

/// Names of the planners [`planner_by_name`] knows.
pub const PLANNERS: &[&str] = &[
    "rrt-connect",
    "rrt",
    "rrt-star",
    "prm",
    "prm-star",
    "lazy-prm",
    "parallel-rrt-connect",
];

/// A planner by its command-line name, with default settings and `seed`.
pub fn planner_by_name(name: &str, seed: u64) -> Result<Box<dyn Planner>> {
    match name {
        "rrt-connect" => Ok(Box::new(RrtConnect::new(RrtConnectSettings {
            seed,
            ..Default::default()
        }))),
        "rrt" => Ok(Box::new(Rrt::new(RrtSettings {
            seed,
            ..Default::default()
        }))),
        "rrt-star" => Ok(Box::new(RrtStar::new(RrtStarSettings {
            seed,
            ..Default::default()
        }))),
        "prm" => Ok(Box::new(Prm::new(PrmSettings {
            seed,
            ..Default::default()
        }))),
        "prm-star" => Ok(Box::new(PrmStar::new(PrmSettings {
            seed,
            ..Default::default()
        }))),
        "lazy-prm" => Ok(Box::new(LazyPrm::new(PrmSettings {
            seed,
            ..Default::default()
        }))),
        "parallel-rrt-connect" => Ok(Box::new(ParallelRrtConnect::new(
            ParallelRrtConnectSettings {
                seed,
                ..Default::default()
            },
        ))),
        other => Err(Error::unknown_name("", "planner", other, PLANNERS)),
    }
}

/// OMPL's default extension range: 0.2 × the length of the space's
/// bounding-box diagonal (RRT's default here).
pub fn ompl_range(space: &JointSpace) -> f64 {
    let d: f64 = space
        .bounds()
        .iter()
        .map(|&(a, b)| (b - a) * (b - a))
        .sum::<f64>()
        .sqrt();
    0.2 * d
}

/// RRT-Connect's default extension range: [`ompl_range`] capped at 1.0 (rad
/// for arms). On the 700 MBM Panda problems the cap cut RRT-Connect's mean
/// planning time about 4× and its median 1.4× against the uncapped 2.6 rad
/// (`examples/mbm.rs`); single-tree RRT does better without it.
pub fn default_range(space: &JointSpace) -> f64 {
    ompl_range(space).min(1.0)
}
