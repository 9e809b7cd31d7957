//! RRT-Connect (Kuffner & LaValle, "RRT-Connect: An efficient approach to
//! single-query path planning", ICRA 2000).
//!
//! Two trees, rooted at start and goal, take turns: one EXTENDs by at most
//! `range` towards a uniform sample, the other CONNECTs greedily towards the
//! new node, step after step, until it reaches it (a path) or is blocked.
//! Before the loop the direct edge start → goal is tried. Nodes live in flat
//! f32 arenas with parent indices; nearest neighbours are a linear scan;
//! edges are checked 8 states at a time, the far end in the first group,
//! then coarse to fine.

use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::collision::CollisionChecker;
use crate::error::Result;
use crate::planners::goal::{initial_goals, unreached};
use crate::planners::rrt::ctx::Ctx;
use crate::planners::rrt::tree::Tree;
use crate::planners::solve;
use crate::planners::{
    default_range, Goal, GoalSolution, Planner, Problem, SearchGraph, Solution, Stop, Termination,
};

/// Settings of [`RrtConnect`].
#[derive(Debug, Clone, PartialEq)]
pub struct RrtConnectSettings {
    /// Longest extension (joint-space metric); `None`: [`default_range`].
    pub range: Option<f64>,
    /// Seed of the sampler.
    pub seed: u64,
    /// Try the straight edge start → goal first.
    pub try_direct: bool,
}

impl Default for RrtConnectSettings {
    fn default() -> Self {
        RrtConnectSettings {
            range: None,
            seed: 1,
            try_direct: true,
        }
    }
}

/// The RRT-Connect planner.
#[derive(Debug, Clone, Default)]
pub struct RrtConnect {
    /// Its settings.
    pub settings: RrtConnectSettings,
}

impl RrtConnect {
    /// A planner with `settings`.
    pub fn new(settings: RrtConnectSettings) -> Self {
        RrtConnect { settings }
    }
}

enum Step {
    Reached(usize),
    Advanced(usize),
    Trapped,
}

fn extend(ctx: &mut Ctx, tree: &mut Tree, target: &[f32]) -> Step {
    let near = tree.nearest(ctx.space.weights(), target);
    let Some(reached) = ctx.advance(tree.node(near), target) else {
        return Step::Trapped;
    };
    let i = tree.push(&ctx.q_new, near);
    if reached {
        Step::Reached(i)
    } else {
        Step::Advanced(i)
    }
}

/// Greedy CONNECT: repeated extensions from the last node added.
fn connect(ctx: &mut Ctx, tree: &mut Tree, target: &[f32]) -> Option<usize> {
    let mut last = tree.nearest(ctx.space.weights(), target);
    loop {
        let reached = ctx.advance(tree.node(last), target)?;
        last = tree.push(&ctx.q_new, last);
        if reached {
            return Some(last);
        }
    }
}

/// What one slice of an RRT-Connect run ended with.
pub(crate) enum RunState {
    /// Start and goal trees met: the path (f64, endpoints exact).
    Solved(Vec<Vec<f64>>),
    /// `stop` fired.
    Stopped(Termination),
    /// The slice's iterations are used up; call again.
    Running,
}

/// An RRT-Connect search that can be advanced a few iterations at a time
/// (the parallel planner runs several in lock-step rounds).
pub(crate) struct ConnectRun {
    pub ctx: Ctx,
    rng: Xoshiro256PlusPlus,
    ta: Tree,
    tb: Tree,
    a_is_start: bool,
    sample: Vec<f32>,
    /// Iterations done so far.
    pub iter: u64,
}

impl ConnectRun {
    /// A run checking (and counting) on `checker`, extending by at most
    /// `range` ([`default_range`] when `None`), trees at start and goal.
    pub fn new(
        checker: CollisionChecker,
        problem: &Problem,
        range: Option<f64>,
        seed: u64,
    ) -> ConnectRun {
        let range = range.unwrap_or_else(|| default_range(&problem.space));
        let ctx = Ctx::new(checker, problem, range);
        let start: Vec<f32> = problem.start.iter().map(|&v| v as f32).collect();
        let goal: Vec<f32> = problem.goal.iter().map(|&v| v as f32).collect();
        ConnectRun {
            ctx,
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            ta: Tree::new(&start),
            tb: Tree::new(&goal),
            a_is_start: true,
            sample: vec![0.0; start.len()],
            iter: 0,
        }
    }

    /// Nodes in both trees.
    pub fn nodes(&self) -> usize {
        self.ta.len() + self.tb.len()
    }

    /// The start tree and the goal tree, in that order (moved out).
    pub fn into_trees(self) -> [Tree; 2] {
        if self.a_is_start {
            [self.ta, self.tb]
        } else {
            [self.tb, self.ta]
        }
    }

    /// Runs until solved, stopped, or `slice` more iterations are done.
    pub fn advance(&mut self, problem: &Problem, stop: &Stop, slice: u64) -> RunState {
        let end = self.iter.saturating_add(slice);
        while self.iter < end {
            if let Some(t) = stop.reason(self.iter) {
                return RunState::Stopped(t);
            }
            self.iter += 1;
            self.ctx.sample(&mut self.rng, &mut self.sample);
            let new = match extend(&mut self.ctx, &mut self.ta, &self.sample) {
                Step::Trapped => None,
                Step::Reached(i) | Step::Advanced(i) => Some(i),
            };
            if let Some(i) = new {
                if let Some(j) = connect(&mut self.ctx, &mut self.tb, self.ta.node(i)) {
                    let mut pa = self.ta.path_to(i);
                    let mut pb = self.tb.path_to(j);
                    pb.pop(); // same configuration as the end of pa
                    pb.reverse();
                    pa.extend(pb);
                    if !self.a_is_start {
                        pa.reverse();
                    }
                    // Endpoints exactly as given (f64), not their f32 copies.
                    problem.pin_endpoints(&mut pa);
                    return RunState::Solved(pa);
                }
            }
            std::mem::swap(&mut self.ta, &mut self.tb);
            self.a_is_start = !self.a_is_start;
        }
        RunState::Running
    }
}

/// Iterations between two draws of a goal sampler during the search.
const GOAL_DRAW_EVERY: u64 = 32;

impl RrtConnect {
    /// RRT-Connect to a goal region: the goal tree is a forest rooted at
    /// every goal configuration known, and a sampler is drawn from every
    /// [`GOAL_DRAW_EVERY`] iterations while the search runs, each new
    /// configuration becoming one more root. The straight edges from the
    /// start to the first goals are tried first (`try_direct`).
    fn solve_goal_region(
        &self,
        problem: &Problem,
        goal: &Goal,
        stop: &Stop,
    ) -> Result<GoalSolution> {
        let (mut goals, mut draws) = initial_goals(problem, goal, stop)?;
        let Some(first) = goals.first().cloned() else {
            problem
                .checker
                .robot()
                .check_configuration(&problem.start)?;
            return Ok(unreached(None, stop, 0));
        };
        let p0 = Problem {
            goal: first,
            ..problem.clone()
        };
        let (started, checker) = solve::open(&p0)?;
        if self.settings.try_direct {
            for (i, g) in goals.iter().enumerate() {
                let pi = Problem {
                    goal: g.clone(),
                    ..p0.clone()
                };
                if let Some(s) = solve::direct(&pi, &checker, started, true) {
                    return Ok(GoalSolution {
                        solution: s,
                        goal: Some(g.clone()),
                        goal_index: Some(i),
                        goals_known: goals.len(),
                    });
                }
            }
        }
        let to32 = |q: &[f64]| q.iter().map(|&v| v as f32).collect::<Vec<f32>>();
        let range = self
            .settings
            .range
            .unwrap_or_else(|| default_range(&p0.space));
        let mut ctx = Ctx::new(checker, &p0, range);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(self.settings.seed);
        let mut ta = Tree::new(&to32(&p0.start));
        let mut tb = Tree::new(&to32(&goals[0]));
        // Root node of each goal configuration, in the goal tree.
        let mut roots = vec![0usize];
        for g in &goals[1..] {
            roots.push(tb.push_root(&to32(g)));
        }
        let mut a_is_start = true;
        let mut sample = vec![0.0f32; p0.start.len()];
        let mut iter = 0u64;
        let (path, reached, termination) = loop {
            if let Some(t) = stop.reason(iter) {
                break (None, None, t);
            }
            iter += 1;
            if let (Goal::Sampler(s), 0) = (goal, iter % GOAL_DRAW_EVERY) {
                if let Some(q) = s.sample(draws) {
                    let goal_tree = if a_is_start { &mut tb } else { &mut ta };
                    roots.push(goal_tree.push_root(&to32(&q)));
                    goals.push(q);
                }
                draws += 1;
            }
            ctx.sample(&mut rng, &mut sample);
            let target = sample.clone();
            let new = match extend(&mut ctx, &mut ta, &target) {
                Step::Trapped => None,
                Step::Reached(i) | Step::Advanced(i) => Some(i),
            };
            if let Some(i) = new {
                let target = ta.node(i).to_vec();
                if let Some(j) = connect(&mut ctx, &mut tb, &target) {
                    let (start_tree, goal_tree, si, gj) = if a_is_start {
                        (&ta, &tb, i, j)
                    } else {
                        (&tb, &ta, j, i)
                    };
                    let mut pa = start_tree.path_to(si);
                    let mut pb = goal_tree.path_to(gj);
                    pb.pop(); // same configuration as the end of pa
                    pb.reverse();
                    pa.extend(pb);
                    let root = goal_tree.root_of(gj);
                    let k = roots.iter().position(|&r| r == root).unwrap_or(0);
                    if let Some(f) = pa.first_mut() {
                        f.clone_from(&p0.start);
                    }
                    if let Some(l) = pa.last_mut() {
                        l.clone_from(&goals[k]);
                    }
                    break (Some(pa), Some(k), Termination::Exact);
                }
            }
            std::mem::swap(&mut ta, &mut tb);
            a_is_start = !a_is_start;
        };
        let stats = solve::stats(started, iter, ta.len() + tb.len(), ctx.checks());
        let trees = if a_is_start { [ta, tb] } else { [tb, ta] };
        let solution = solve::searched(path, termination, stats, SearchGraph::Trees(trees.into()));
        Ok(GoalSolution {
            goal: reached.map(|k| goals[k].clone()),
            goal_index: reached,
            goals_known: goals.len(),
            solution,
        })
    }
}

impl Planner for RrtConnect {
    fn name(&self) -> &'static str {
        "rrt-connect"
    }

    fn solve_goal(&self, problem: &Problem, goal: &Goal, stop: &Stop) -> Result<GoalSolution> {
        self.solve_goal_region(problem, goal, stop)
    }

    fn solve(&self, problem: &Problem, stop: &Stop) -> Result<Solution> {
        let (started, checker) = solve::open(problem)?;
        if let Some(s) = solve::direct(problem, &checker, started, self.settings.try_direct) {
            return Ok(s);
        }
        let mut run = ConnectRun::new(checker, problem, self.settings.range, self.settings.seed);
        let (path, termination) = loop {
            match run.advance(problem, stop, u64::MAX) {
                RunState::Running => continue,
                RunState::Solved(p) => break (Some(p), Termination::Exact),
                RunState::Stopped(t) => break (None, t),
            }
        };
        let stats = solve::stats(started, run.iter, run.nodes(), run.ctx.checks());
        let trees = SearchGraph::Trees(run.into_trees().into());
        Ok(solve::searched(path, termination, stats, trees))
    }
}
