//! Goal regions: a configuration, a set of configurations, or a sampler
//! that draws configurations from a region (a pose and its tolerance, by
//! inverse kinematics).
//!
//! [`solve_goal`] plans to a [`Goal`]. RRT-Connect roots its goal tree at
//! every goal configuration known so far and keeps drawing new ones from a
//! sampler while it searches (the idea of OMPL's `GoalLazySamples`: the
//! region need not be sampled up front, and a goal the first samples miss
//! can still be reached through a later one). Other planners plan to the
//! goal configurations one after the other, sharing the time limit. The
//! [`GoalSolution`] says which goal configuration the path reached.

use std::sync::Arc;

use crate::collision::{CollisionChecker, StateChecker};
use crate::error::{Error, Result};
use crate::ik::{IkSettings, IkSolver, IkTarget};
use crate::planners::{Planner, Problem, Solution, Stop, Termination};

/// Draws goal configurations from a region.
pub trait GoalSampler: Send + Sync + std::fmt::Debug {
    /// Draw number `attempt` (0, 1, …: the same number gives the same
    /// answer): a valid configuration in the region, or `None` when this
    /// draw found none.
    fn sample(&self, attempt: u64) -> Option<Vec<f64>>;
}

/// Where a plan may end.
#[derive(Debug, Clone)]
pub enum Goal {
    /// One configuration.
    Configuration(Vec<f64>),
    /// Any of these configurations.
    Set(Vec<Vec<f64>>),
    /// Any configuration the sampler draws.
    Sampler(Arc<dyn GoalSampler>),
}

/// A plan to a [`Goal`].
#[derive(Debug, Clone)]
pub struct GoalSolution {
    /// The planner's result; its path ends at `goal` (exactly).
    pub solution: Solution,
    /// The goal configuration reached, when a path was found.
    pub goal: Option<Vec<f64>>,
    /// Its index among the goal configurations known to the run (the set's
    /// order; for a sampler, the order drawn).
    pub goal_index: Option<usize>,
    /// Goal configurations known when the run ended.
    pub goals_known: usize,
}

/// A pose region by inverse kinematics: each draw runs one IK call (its own
/// seed, time budget from the settings) with the checker, so every
/// configuration drawn is collision-free and within the tolerances.
#[derive(Debug)]
pub struct IkGoalSampler {
    checker: Arc<CollisionChecker>,
    target: IkTarget,
    settings: IkSettings,
}

impl IkGoalSampler {
    /// Draws for `target` (tolerances, budget and seed in `settings`).
    pub fn new(
        checker: Arc<CollisionChecker>,
        target: IkTarget,
        settings: IkSettings,
    ) -> IkGoalSampler {
        IkGoalSampler {
            checker,
            target,
            settings,
        }
    }

    /// The target.
    pub fn target(&self) -> &IkTarget {
        &self.target
    }
}

impl GoalSampler for IkGoalSampler {
    fn sample(&self, attempt: u64) -> Option<Vec<f64>> {
        let robot = self.checker.robot();
        let settings = IkSettings {
            seed: crate::util::splitmix64(self.settings.seed ^ attempt.wrapping_mul(0x9e37_79b9)),
            ..self.settings.clone()
        };
        let checker: &dyn StateChecker = self.checker.as_ref();
        let report = IkSolver::new(robot)
            .solve(&self.target, &settings, None, Some(checker))
            .ok()?;
        report.solutions.into_iter().next().map(|s| s.q)
    }
}

/// Draws a sampler gets, at least, to find its first configuration.
const FIRST_DRAWS: u64 = 8;

/// The goal configurations to start from: the set (each checked), or the
/// first one a sampler draws (`None` if `stop` fired first).
pub(crate) fn initial_goals(
    problem: &Problem,
    goal: &Goal,
    stop: &Stop,
) -> Result<(Vec<Vec<f64>>, u64)> {
    match goal {
        Goal::Configuration(q) => Ok((vec![q.clone()], 0)),
        Goal::Set(qs) => {
            if qs.is_empty() {
                return Err(Error::InvalidArgument {
                    what: "goal set".into(),
                    value: "[]".into(),
                    reason: "needs at least one configuration".into(),
                });
            }
            for q in qs {
                let p = Problem {
                    goal: q.clone(),
                    ..problem.clone()
                };
                p.validate()?;
            }
            Ok((qs.clone(), 0))
        }
        Goal::Sampler(s) => {
            // Until one is found: at least FIRST_DRAWS draws, then until `stop`.
            let mut draws = 0u64;
            while draws < FIRST_DRAWS || stop.reason(0).is_none() {
                let q = s.sample(draws);
                draws += 1;
                if let Some(q) = q {
                    return Ok((vec![q], draws));
                }
            }
            Ok((Vec::new(), draws))
        }
    }
}

/// Plans from `problem.start` to `goal` (`problem.goal` is not used) with
/// `planner` ([`Planner::solve_goal`]: RRT-Connect grows one goal tree
/// from every goal configuration; the others plan to each in turn).
pub fn solve_goal(
    planner: &dyn Planner,
    problem: &Problem,
    goal: &Goal,
    stop: &Stop,
) -> Result<GoalSolution> {
    planner.solve_goal(problem, goal, stop)
}

/// The default [`Planner::solve_goal`]: `planner.solve` to each goal
/// configuration in turn (drawing more from a sampler when the known ones
/// are used up), each for a quarter of the time left, until a path is
/// found or `stop` fires. (`stop`'s iteration cap applies to each
/// `solve`, not to their sum.)
pub(crate) fn solve_in_turn<P: Planner + ?Sized>(
    planner: &P,
    problem: &Problem,
    goal: &Goal,
    stop: &Stop,
) -> Result<GoalSolution> {
    let (mut goals, mut draws) = initial_goals(problem, goal, stop)?;
    let mut last = None;
    let mut i = 0;
    loop {
        if stop.reason(0).is_some() && last.is_some() {
            break;
        }
        if i >= goals.len() {
            match goal {
                Goal::Sampler(s) if stop.reason(0).is_none() => {
                    if let Some(q) = s.sample(draws) {
                        goals.push(q);
                    }
                    draws += 1;
                    continue;
                }
                _ => break,
            }
        }
        let p = Problem {
            goal: goals[i].clone(),
            ..problem.clone()
        };
        let sol = planner.solve(&p, &slice(stop))?;
        if sol.path.is_some() {
            return Ok(GoalSolution {
                solution: sol,
                goal: Some(goals[i].clone()),
                goal_index: Some(i),
                goals_known: goals.len(),
            });
        }
        last = Some(sol);
        i += 1;
    }
    Ok(unreached(last, stop, goals.len()))
}

/// The stop for one goal configuration of [`solve_in_turn`]: a quarter of
/// the time left (at least 0.25 s), sharing `stop`'s cancel flag; with no
/// deadline, `stop` itself.
fn slice(stop: &Stop) -> Stop {
    let Some(d) = stop.deadline() else {
        return stop.clone();
    };
    let left = d.saturating_duration_since(std::time::Instant::now());
    let share = (left / 4)
        .max(std::time::Duration::from_millis(250))
        .min(left);
    Stop::after(share).with_cancel(stop.cancel_flag())
}

/// The answer of a run that reached no goal.
pub(crate) fn unreached(last: Option<Solution>, stop: &Stop, goals_known: usize) -> GoalSolution {
    let solution = last.unwrap_or_else(|| Solution {
        path: None,
        termination: stop.reason(0).unwrap_or(Termination::Timeout),
        stats: Default::default(),
        cost_history: Vec::new(),
        search: None,
    });
    GoalSolution {
        solution,
        goal: None,
        goal_index: None,
        goals_known,
    }
}
