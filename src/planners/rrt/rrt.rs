//! RRT (LaValle, "Rapidly-exploring random trees: a new tool for path
//! planning", TR 98-11, 1998) with goal bias: one tree from the start extends
//! by at most `range` towards a sample (the goal with probability
//! `goal_bias`); a node within `range` of the goal whose edge to it is free
//! ends the search.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::error::Result;
use crate::planners::rrt::ctx::Ctx;
use crate::planners::rrt::tree::Tree;
use crate::planners::solve;
use crate::planners::{Planner, Problem, SearchGraph, Solution, Stop, Termination};

/// Settings of [`Rrt`].
#[derive(Debug, Clone, PartialEq)]
pub struct RrtSettings {
    /// Longest extension; `None`: [`crate::planners::ompl_range`].
    pub range: Option<f64>,
    /// Probability of sampling the goal.
    pub goal_bias: f64,
    /// Seed.
    pub seed: u64,
}

impl Default for RrtSettings {
    fn default() -> Self {
        RrtSettings {
            range: None,
            goal_bias: 0.05,
            seed: 1,
        }
    }
}

/// The RRT planner.
#[derive(Debug, Clone, Default)]
pub struct Rrt {
    /// Its settings.
    pub settings: RrtSettings,
}

impl Rrt {
    /// A planner with `settings`.
    pub fn new(settings: RrtSettings) -> Self {
        Rrt { settings }
    }
}

impl Planner for Rrt {
    fn name(&self) -> &'static str {
        "rrt"
    }

    fn solve(&self, problem: &Problem, stop: &Stop) -> Result<Solution> {
        let (started, mut ctx) = Ctx::open(problem, self.settings.range)?;
        let start: Vec<f32> = problem.start.iter().map(|&v| v as f32).collect();
        let goal: Vec<f32> = problem.goal.iter().map(|&v| v as f32).collect();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(self.settings.seed);
        let mut tree = Tree::new(&start);
        let mut sample = vec![0.0f32; start.len()];
        let mut iter = 0u64;
        let (path, termination) = loop {
            if let Some(t) = stop.reason(iter) {
                break (None, t);
            }
            iter += 1;
            if rng.random_bool(self.settings.goal_bias.clamp(0.0, 1.0)) {
                sample.copy_from_slice(&goal);
            } else {
                ctx.sample(&mut rng, &mut sample);
            }
            let near = tree.nearest(ctx.space.weights(), &sample);
            if ctx.advance(tree.node(near), &sample).is_none() {
                continue;
            }
            let i = tree.push(&ctx.q_new, near);
            let q_new = tree.node(i);
            let d = ctx.space.distance(q_new, &goal);
            if d <= ctx.range && ctx.edge(q_new, &goal) {
                let mut path = tree.path_to(i);
                if d > 0.0 {
                    path.push(problem.goal.clone());
                }
                problem.pin_endpoints(&mut path);
                break (Some(path), Termination::Exact);
            }
        };
        let stats = solve::stats(started, iter, tree.len(), ctx.checks());
        let trees = SearchGraph::Trees(vec![tree]);
        Ok(solve::searched(path, termination, stats, trees))
    }
}
