//! RRT-Connect (Kuffner & LaValle, "RRT-Connect: An efficient approach to
//! single-query path planning", ICRA 2000).
//!
//! Two trees, rooted at start and goal, take turns: one EXTENDs by at most
//! `range` towards a sample, the other CONNECTs greedily towards the
//! new node, step after step, until it reaches it (a path) or is blocked.
//! Before the loop the direct edge start → goal is tried. By default the
//! turns are balanced ([`DEFAULT_BALANCE`]: a tree far larger than the
//! other waits); samples are uniform or Halton ([`crate::space::Sampling`]),
//! optionally filtered by a dynamic domain ([`DynamicDomain`]). Nodes live in flat
//! f32 arenas with parent indices; nearest neighbours are a linear scan;
//! edges are checked 8 states at a time, the far end in the first group,
//! then coarse to fine.

use crate::collision::CollisionChecker;
use crate::error::Result;
use crate::planners::goal::{initial_goals, unreached};
use crate::planners::rrt::ctx::Ctx;
use crate::planners::rrt::tree::Tree;
use crate::planners::solve;
use crate::planners::{
    default_range, Goal, GoalSolution, Planner, Problem, SearchGraph, Solution, Stop, Termination,
};
use crate::space::{Sampler, Sampling};

/// Settings of [`RrtConnect`].
#[derive(Debug, Clone, PartialEq)]
pub struct RrtConnectSettings {
    /// Longest extension (joint-space metric); `None`: [`default_range`].
    pub range: Option<f64>,
    /// Seed of the sampler.
    pub seed: u64,
    /// Try the straight edge start → goal first.
    pub try_direct: bool,
    /// The samples' sequence: uniform (the default) or Halton.
    pub sampling: Sampling,
    /// Dynamic-domain sampling ([`DynamicDomain`]); `None` (the default):
    /// every sample is extended toward.
    pub dynamic_domain: Option<DynamicDomain>,
    /// Tree balance: with `Some(r)`, a tree with more than `1 + r` times
    /// the other's nodes does not extend until the other catches up (the
    /// smaller one extends every iteration); `None`: the trees take turns.
    /// Default [`DEFAULT_BALANCE`].
    pub balance: Option<f64>,
}

/// RRT-Connect's default tree balance: the trees take turns while neither
/// has more than 1.5 times the other's nodes, else the smaller extends (the
/// balanced form of Kuffner & LaValle 2000; VAMP balances too, at 2×).
/// On the 700 MotionBenchMaker Panda problems (seeds 1–3) it cut the
/// planning median by 31–44 %, the p95 by 68–78 % and the mean by 66–74 %
/// against strict turns, with fewer iterations (median 51 → 34, seed 1;
/// docs/benchmarks.md).
pub const DEFAULT_BALANCE: Option<f64> = Some(0.5);

impl Default for RrtConnectSettings {
    fn default() -> Self {
        RrtConnectSettings {
            range: None,
            seed: 1,
            try_direct: true,
            sampling: Sampling::Uniform,
            dynamic_domain: None,
            balance: DEFAULT_BALANCE,
        }
    }
}

/// Dynamic-domain sampling (Yershova, Jaillet, Siméon & LaValle,
/// "Dynamic-Domain RRTs: Efficient Exploration by Controlling the Sampling
/// Domain", ICRA 2005), with the adaptive radius of Jaillet, Yershova,
/// LaValle & Siméon ("Adaptive Tuning of the Sampling Domain for
/// Dynamic-Domain RRTs", IROS 2005).
///
/// Every node has a radius, infinite at first. A sample farther than its
/// nearest node's radius from it is dropped (that iteration extends
/// nothing), so nodes next to obstacles stop drawing extensions from the
/// whole space's Voronoi region. When an extension from a node collides,
/// its radius becomes `radius`, or shrinks by the factor `1 − alpha` (not
/// below `min_radius`) if it was already finite; when one succeeds from a
/// node with a finite radius, the radius grows by `1 + alpha`. The defaults
/// are VAMP's (`radius` 4, `alpha` 1e-4, `min_radius` 1; KavrakiLab/vamp,
/// `rrtc_settings.hh`), in the joint-space metric (rad for arms).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DynamicDomain {
    /// Radius a node gets at its first failed extension.
    pub radius: f64,
    /// Relative change of a finite radius per extension.
    pub alpha: f64,
    /// Smallest radius.
    pub min_radius: f64,
}

impl Default for DynamicDomain {
    fn default() -> Self {
        DynamicDomain {
            radius: 4.0,
            alpha: 1e-4,
            min_radius: 1.0,
        }
    }
}

impl DynamicDomain {
    /// The f32 form the trees use.
    fn lanes(&self) -> Domain32 {
        Domain32 {
            radius: self.radius as f32,
            shrink: (1.0 - self.alpha) as f32,
            grow: (1.0 + self.alpha) as f32,
            min_radius: self.min_radius as f32,
        }
    }
}

/// [`DynamicDomain`] in f32, as factors.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Domain32 {
    radius: f32,
    shrink: f32,
    grow: f32,
    min_radius: f32,
}

/// How an RRT-Connect search grows: extension range, seed, sampling,
/// dynamic domain and balance ([`RrtConnectSettings`] less `try_direct`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Growth {
    pub range: Option<f64>,
    pub seed: u64,
    pub sampling: Sampling,
    pub domain: Option<DynamicDomain>,
    pub balance: Option<f64>,
}

impl Growth {
    /// Uniform samples, no dynamic domain, `balance`.
    pub fn uniform(range: Option<f64>, seed: u64, balance: Option<f64>) -> Growth {
        Growth {
            range,
            seed,
            sampling: Sampling::Uniform,
            domain: None,
            balance,
        }
    }

    /// Errors ([`crate::Error::InvalidArgument`], naming the setting and
    /// its value) for a range that is not a positive number, a balance
    /// that is not a finite number ≥ 0, and a dynamic domain whose radii
    /// are not positive numbers or whose `alpha` is outside `[0, 1)`.
    pub fn check(&self) -> Result<()> {
        let bad = |what: &str, value: f64, reason: &str| {
            Err(crate::Error::InvalidArgument {
                what: format!("RRT-Connect setting '{what}'"),
                value: value.to_string(),
                reason: reason.into(),
            })
        };
        if let Some(r) = self.range {
            if !(r.is_finite() && r > 0.0) {
                return bad("range", r, "expected a finite number > 0");
            }
        }
        if let Some(b) = self.balance {
            if !(b.is_finite() && b >= 0.0) {
                return bad("balance", b, "expected a finite number ≥ 0");
            }
        }
        if let Some(d) = self.domain {
            for (what, v) in [
                ("dynamic_domain.radius", d.radius),
                ("dynamic_domain.min_radius", d.min_radius),
            ] {
                if !(v.is_finite() && v > 0.0) {
                    return bad(what, v, "expected a finite number > 0");
                }
            }
            if !(0.0..1.0).contains(&d.alpha) {
                return bad(
                    "dynamic_domain.alpha",
                    d.alpha,
                    "expected a number in [0, 1)",
                );
            }
        }
        Ok(())
    }

    fn of(s: &RrtConnectSettings) -> Growth {
        Growth {
            range: s.range,
            seed: s.seed,
            sampling: s.sampling,
            domain: s.dynamic_domain,
            balance: s.balance,
        }
    }
}

/// Whether the trees swap roles after an iteration: always, unless
/// balancing and the tree that just extended (`a` nodes) is the one far
/// behind the other (`b`).
fn swap_after(balance: Option<f64>, a: usize, b: usize) -> bool {
    match balance {
        Some(r) => (b as f64) <= (1.0 + r) * a as f64,
        None => true,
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
    /// Outside the nearest node's dynamic domain: nothing tried.
    Dropped,
}

fn extend(ctx: &mut Ctx, tree: &mut Tree, target: &[f32], domain: Option<Domain32>) -> Step {
    let near = tree.nearest(ctx.space.weights(), target);
    let r = tree.radius[near];
    if domain.is_some() && r.is_finite() && ctx.space.distance(tree.node(near), target) > r {
        return Step::Dropped;
    }
    let Some(reached) = ctx.advance(tree.node(near), target) else {
        if let Some(d) = domain {
            tree.radius[near] = if r.is_finite() {
                (r * d.shrink).max(d.min_radius)
            } else {
                d.radius
            };
        }
        return Step::Trapped;
    };
    if let (Some(d), true) = (domain, r.is_finite()) {
        tree.radius[near] = r * d.grow;
    }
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
    sampler: Sampler,
    domain: Option<Domain32>,
    balance: Option<f64>,
    ta: Tree,
    tb: Tree,
    a_is_start: bool,
    sample: Vec<f32>,
    /// Iterations done so far.
    pub iter: u64,
}

impl ConnectRun {
    /// A run checking (and counting) on `checker`, growing as `growth`
    /// says (range [`default_range`] when `None`), trees at start and goal.
    pub fn new(checker: CollisionChecker, problem: &Problem, growth: Growth) -> ConnectRun {
        let range = growth
            .range
            .unwrap_or_else(|| default_range(&problem.space));
        let ctx = Ctx::new(checker, problem, range);
        let start: Vec<f32> = problem.start.iter().map(|&v| v as f32).collect();
        let goal: Vec<f32> = problem.goal.iter().map(|&v| v as f32).collect();
        ConnectRun {
            ctx,
            sampler: Sampler::new(growth.sampling, growth.seed, start.len()),
            domain: growth.domain.map(|d| d.lanes()),
            balance: growth.balance,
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
            self.sampler.sample(&self.ctx.space, &mut self.sample);
            let new = match extend(&mut self.ctx, &mut self.ta, &self.sample, self.domain) {
                Step::Trapped | Step::Dropped => None,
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
            if swap_after(self.balance, self.ta.len(), self.tb.len()) {
                std::mem::swap(&mut self.ta, &mut self.tb);
                self.a_is_start = !self.a_is_start;
            }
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
        Growth::of(&self.settings).check()?;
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
        let growth = Growth::of(&self.settings);
        let mut sampler = Sampler::new(growth.sampling, growth.seed, p0.start.len());
        let domain = growth.domain.map(|d| d.lanes());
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
            sampler.sample(&ctx.space, &mut sample);
            let target = sample.clone();
            let new = match extend(&mut ctx, &mut ta, &target, domain) {
                Step::Trapped | Step::Dropped => None,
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
            if swap_after(growth.balance, ta.len(), tb.len()) {
                std::mem::swap(&mut ta, &mut tb);
                a_is_start = !a_is_start;
            }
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
        Growth::of(&self.settings).check()?;
        let (started, checker) = solve::open(problem)?;
        if let Some(s) = solve::direct(problem, &checker, started, self.settings.try_direct) {
            return Ok(s);
        }
        let mut run = ConnectRun::new(checker, problem, Growth::of(&self.settings));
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

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use super::*;
    use crate::collision::world::{Obstacle, ObstacleShape};
    use crate::collision::{AllowedCollisionMatrix, World};
    use crate::math::pose_rpy;
    use crate::robot::generate::{generate_arm, ArmKind, ArmSpec};
    use crate::robot::{Robot, Sphere, SphereModel};

    /// A planar 2-link arm whose first link hits a ball at angle 0.
    fn walled_planar() -> Arc<CollisionChecker> {
        let text = generate_arm(&ArmSpec {
            dof: 2,
            kind: ArmKind::Planar,
            reach: 1.0,
        })
        .unwrap();
        let robot = Arc::new(Robot::from_urdf_str(&text, ".").unwrap());
        let mut per_link = vec![Vec::new(); robot.links().len()];
        for l in ["link1", "link2"] {
            per_link[robot.link_index(l).unwrap()] = vec![Sphere {
                center: [0.25, 0.0, 0.0],
                radius: 0.13,
            }];
        }
        let spheres = SphereModel::from_link_spheres(&per_link);
        let acm = AllowedCollisionMatrix::adjacent(&robot, |l| !spheres.ranges[l].is_empty());
        let wall = Obstacle::new(
            "wall",
            pose_rpy([0.25, 0.0, 0.0], [0.0; 3]),
            ObstacleShape::Sphere { radius: 0.05 },
        );
        let world = Arc::new(World::new(vec![wall], "<test>").unwrap());
        Arc::new(CollisionChecker::new(robot, spheres, world, acm).unwrap())
    }

    /// Known radii: infinite at first; `radius` at the first failed
    /// extension; a sample beyond it dropped without a check; shrunk by
    /// `1 − alpha` (not below `min_radius`) at the next failure, grown by
    /// `1 + alpha` at a success; new nodes infinite.
    #[test]
    fn dynamic_domain_radii_follow_the_extensions() {
        let checker = walled_planar();
        let problem = Problem::new(checker.clone(), vec![1.0, 0.0], vec![2.0, 0.0]);
        let mut ctx = Ctx::new(checker.as_ref().clone(), &problem, 1.0);
        let mut tree = Tree::new(&[1.0, 0.0]);
        let d = DynamicDomain {
            radius: 4.0,
            alpha: 0.5,
            min_radius: 2.5,
        }
        .lanes();
        // 1 rad toward −1: link 1 at angle 0, in the ball.
        assert!(matches!(
            extend(&mut ctx, &mut tree, &[-1.0, 0.0], Some(d)),
            Step::Trapped
        ));
        assert_eq!(tree.radius[0], 4.0);
        let checks = ctx.checks();
        // Distance √(3.5² + 3²) ≈ 4.6 > 4: dropped, nothing checked.
        assert!(matches!(
            extend(&mut ctx, &mut tree, &[-2.5, -3.0], Some(d)),
            Step::Dropped
        ));
        assert_eq!(ctx.checks(), checks);
        assert!(matches!(
            extend(&mut ctx, &mut tree, &[-1.0, 0.0], Some(d)),
            Step::Trapped
        ));
        assert_eq!(tree.radius[0], 2.5); // max(4 · 0.5, 2.5)
        assert!(matches!(
            extend(&mut ctx, &mut tree, &[1.8, 0.5], Some(d)),
            Step::Reached(1)
        ));
        assert_eq!(tree.radius, vec![3.75, f32::INFINITY]);
        // Without a domain nothing is dropped and no radius changes.
        let mut plain = Tree::new(&[1.0, 0.0]);
        assert!(matches!(
            extend(&mut ctx, &mut plain, &[-1.0, 0.0], None),
            Step::Trapped
        ));
        assert!(matches!(
            extend(&mut ctx, &mut plain, &[-1.0, 0.0], None),
            Step::Trapped
        ));
        assert_eq!(plain.radius, vec![f32::INFINITY]);
    }

    #[test]
    fn bad_settings_are_named_errors() {
        let checker = walled_planar();
        let problem = Problem::new(checker, vec![1.0, 0.0], vec![2.0, 0.0]);
        let stop = Stop::iterations(10);
        let cases: Vec<(RrtConnectSettings, &str)> = vec![
            (
                RrtConnectSettings {
                    range: Some(0.0),
                    ..Default::default()
                },
                "'range'",
            ),
            (
                RrtConnectSettings {
                    range: Some(f64::NAN),
                    ..Default::default()
                },
                "'range'",
            ),
            (
                RrtConnectSettings {
                    balance: Some(-0.5),
                    ..Default::default()
                },
                "'balance'",
            ),
            (
                RrtConnectSettings {
                    balance: Some(f64::INFINITY),
                    ..Default::default()
                },
                "'balance'",
            ),
            (
                RrtConnectSettings {
                    dynamic_domain: Some(DynamicDomain {
                        radius: -1.0,
                        ..Default::default()
                    }),
                    ..Default::default()
                },
                "'dynamic_domain.radius'",
            ),
            (
                RrtConnectSettings {
                    dynamic_domain: Some(DynamicDomain {
                        min_radius: 0.0,
                        ..Default::default()
                    }),
                    ..Default::default()
                },
                "'dynamic_domain.min_radius'",
            ),
            (
                RrtConnectSettings {
                    dynamic_domain: Some(DynamicDomain {
                        alpha: 1.0,
                        ..Default::default()
                    }),
                    ..Default::default()
                },
                "'dynamic_domain.alpha'",
            ),
        ];
        for (settings, name) in cases {
            let p = RrtConnect::new(settings);
            for e in [
                p.solve(&problem, &stop).unwrap_err(),
                p.solve_goal(&problem, &Goal::Configuration(vec![2.0, 0.0]), &stop)
                    .unwrap_err(),
            ] {
                assert!(matches!(e, crate::Error::InvalidArgument { .. }), "{e}");
                assert!(e.to_string().contains(name), "{e}");
            }
        }
        // The defaults and every option within bounds are fine.
        let ok = RrtConnectSettings {
            sampling: Sampling::Halton,
            dynamic_domain: Some(DynamicDomain::default()),
            balance: Some(0.0),
            ..Default::default()
        };
        assert!(RrtConnect::new(ok).solve(&problem, &stop).is_ok());
    }

    #[test]
    fn balance_keeps_the_smaller_tree_extending() {
        // Turns without balance; with it, the tree that just extended goes
        // on only while the other has more than (1 + r) times its nodes.
        assert!(swap_after(None, 1, 100));
        assert!(swap_after(Some(0.0), 5, 5));
        assert!(swap_after(Some(0.0), 6, 5));
        assert!(!swap_after(Some(0.0), 5, 6));
        assert!(swap_after(Some(1.0), 5, 10));
        assert!(!swap_after(Some(1.0), 5, 11));
    }
}
