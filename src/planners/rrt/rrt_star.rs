//! RRT* (Karaman & Frazzoli, "Sampling-based algorithms for optimal motion
//! planning", IJRR 2011, algorithm 6): RRT whose new node picks, among its
//! near neighbours, the parent giving the lowest cost-to-come (choose-parent),
//! then offers itself as a cheaper parent to those neighbours (rewire).
//! Near neighbours are the `k = ⌈e (1 + 1/d) ln n⌉` nearest (default) or the
//! nodes within the shrinking radius
//! `r = min(range, γ (ln n / n)^(1/d))`, `γ = 2 (1 + 1/d)^(1/d) (μ(X)/ζ_d)^(1/d)`
//! (μ(X) the volume of the joint-limit box, ζ_d the unit ball's).
//!
//! Anytime: after the first solution it keeps sampling and rewiring until
//! the [`Stop`] fires, records `(time s, best cost)` in
//! [`Solution::cost_history`] at every improvement, and returns the best
//! path (termination [`Termination::Exact`] when one was found). Cost is
//! path length in the joint-space metric (rad). Choose-parent checks
//! candidates cheapest first and stops at the first free edge (the lazy
//! order of Perez et al., "LQR-RRT*", and OMPL's `delayCC`). When the
//! straight edge start → goal is free it is optimal and is returned at once.
//!
//! Nodes are stored flat (f32) with parent, cost and child lists; near
//! neighbours come from a [`DynamicKdTree`].

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::error::Result;
use crate::nn::DynamicKdTree;
use crate::planners::prm::star_k;
use crate::planners::rrt::ctx::Ctx;
use crate::planners::rrt::tree::Tree;
use crate::planners::solve;
use crate::planners::{Planner, Problem, SearchGraph, SearchRecord, Solution, Stop, Termination};
use crate::space::ConfigSpace;

/// How RRT* picks the near neighbours of a new node.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NearSet {
    /// The `⌈e (1 + 1/d) ln n⌉` nearest.
    KNearest,
    /// Those within the shrinking radius (capped at the range).
    Radius,
}

/// Settings of [`RrtStar`].
#[derive(Debug, Clone, PartialEq)]
pub struct RrtStarSettings {
    /// Longest extension, also the largest goal-connection distance; `None`:
    /// [`crate::planners::ompl_range`] (as RRT: with one tree and a goal
    /// bias, the uncapped range reaches the goal sooner).
    pub range: Option<f64>,
    /// Probability of sampling the goal.
    pub goal_bias: f64,
    /// Near-neighbour rule.
    pub near: NearSet,
    /// Seed.
    pub seed: u64,
    /// Return the straight edge start → goal when it is free.
    pub try_direct: bool,
}

impl Default for RrtStarSettings {
    fn default() -> Self {
        RrtStarSettings {
            range: None,
            goal_bias: 0.05,
            near: NearSet::KNearest,
            seed: 1,
            try_direct: true,
        }
    }
}

/// The RRT* planner.
#[derive(Debug, Clone, Default)]
pub struct RrtStar {
    /// Its settings.
    pub settings: RrtStarSettings,
}

impl RrtStar {
    /// A planner with `settings`.
    pub fn new(settings: RrtStarSettings) -> Self {
        RrtStar { settings }
    }
}

/// Volume of the unit ball in `d` dimensions.
fn unit_ball_volume(d: usize) -> f64 {
    // V_0 = 1, V_1 = 2, V_k = V_{k-2} · 2π / k; v[k % 2] holds V_{k-2}.
    let mut v = [1.0f64, 2.0];
    for k in 2..=d {
        v[k % 2] *= std::f64::consts::TAU / k as f64;
    }
    v[d % 2]
}

/// RRT*'s tree: a [`Tree`] plus each node's cost-to-come and children,
/// which rewiring needs.
struct StarTree {
    tree: Tree,
    cost: Vec<f64>,
    children: Vec<Vec<u32>>,
}

impl StarTree {
    /// A tree with one root at cost 0.
    fn new(root: &[f32]) -> StarTree {
        StarTree {
            tree: Tree::new(root),
            cost: vec![0.0],
            children: vec![Vec::new()],
        }
    }

    /// Adds a node below `parent` at cost `cost`; returns its index.
    fn push(&mut self, q: &[f32], parent: usize, cost: f64) -> usize {
        let i = self.tree.push(q, parent);
        self.cost.push(cost);
        self.children.push(Vec::new());
        self.children[parent].push(i as u32);
        i
    }

    /// Makes `new_parent` the parent of `j` at cost `c`, updating the subtree.
    fn reparent(&mut self, j: usize, new_parent: usize, c: f64) {
        let old = self.tree.parent[j] as usize;
        self.children[old].retain(|&x| x as usize != j);
        self.children[new_parent].push(j as u32);
        self.tree.parent[j] = new_parent as u32;
        let delta = c - self.cost[j];
        let mut stack = vec![j as u32];
        while let Some(u) = stack.pop() {
            self.cost[u as usize] += delta;
            stack.extend_from_slice(&self.children[u as usize]);
        }
    }
}

impl Planner for RrtStar {
    fn name(&self) -> &'static str {
        "rrt-star"
    }

    fn solve(&self, problem: &Problem, stop: &Stop) -> Result<Solution> {
        let (started, mut ctx) = Ctx::open(problem, self.settings.range)?;
        let dof = problem.start.len();
        let start: Vec<f32> = problem.start.iter().map(|&v| v as f32).collect();
        let goal: Vec<f32> = problem.goal.iter().map(|&v| v as f32).collect();
        if let Some(mut s) = solve::direct(problem, &ctx.checker, started, self.settings.try_direct)
        {
            // The straight edge is optimal: one cost sample, its length.
            s.cost_history = vec![(s.stats.time_s, ctx.space.distance(&start, &goal) as f64)];
            return Ok(s);
        }
        let d = dof.max(1) as f64;
        let volume: f64 = problem
            .space
            .bounds()
            .iter()
            .map(|&(a, b)| (b - a).max(1e-9))
            .product();
        let gamma =
            2.0 * (1.0 + 1.0 / d).powf(1.0 / d) * (volume / unit_ball_volume(dof)).powf(1.0 / d);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(self.settings.seed);
        let mut tree = StarTree::new(&start);
        let mut nn = DynamicKdTree::new(dof, ctx.space.weights());
        nn.push(&start);
        // Nodes with a free edge to the goal: (node, edge length).
        let mut goal_links: Vec<(usize, f64)> = Vec::new();
        let mut best: Option<(usize, f64)> = None;
        let mut history = Vec::new();
        // `(time, validity checks)` at every improvement, for the trace.
        let mut checks = Vec::new();
        let mut sample = vec![0.0f32; dof];
        let mut iter = 0u64;
        let termination = 'main: loop {
            if let Some(t) = stop.reason(iter) {
                break t;
            }
            iter += 1;
            if rng.random_bool(self.settings.goal_bias.clamp(0.0, 1.0)) {
                sample.copy_from_slice(&goal);
            } else {
                ctx.sample(&mut rng, &mut sample);
            }
            let Some(nearest) = nn.nearest(&sample) else {
                continue;
            };
            let from = tree.tree.node(nearest).to_vec();
            ctx.steer(&from, &sample);
            let q_new = ctx.q_new.clone();
            let d_near = ctx.space.distance(&from, &q_new) as f64;
            if d_near <= 0.0 || !ctx.edge(&from, &q_new) {
                continue;
            }
            // Near set.
            let n = tree.tree.len() + 1;
            let near: Vec<(f32, u32)> = match self.settings.near {
                NearSet::KNearest => nn.knn(&q_new, star_k(n, dof)),
                NearSet::Radius => {
                    let r =
                        (gamma * ((n as f64).ln() / n as f64).powf(1.0 / d)).min(ctx.range as f64);
                    nn.within(&q_new, (r * r) as f32)
                }
            };
            // Choose parent: cheapest first, first free edge wins.
            let mut cands: Vec<(f64, usize, f64)> = near
                .iter()
                .map(|&(d2, j)| {
                    let dj = (d2 as f64).sqrt();
                    (tree.cost[j as usize] + dj, j as usize, dj)
                })
                .collect();
            cands.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let mut parent = (nearest, tree.cost[nearest] + d_near);
            for &(c, j, _) in &cands {
                if c >= parent.1 {
                    break;
                }
                if let Some(t) = stop.reason(iter) {
                    break 'main t;
                }
                let qj = tree.tree.node(j).to_vec();
                if ctx.edge(&qj, &q_new) {
                    parent = (j, c);
                    break;
                }
            }
            let new = tree.push(&q_new, parent.0, parent.1);
            nn.push(&q_new);
            // Rewire.
            for &(_, j, dj) in &cands {
                if j == parent.0 {
                    continue;
                }
                let c = tree.cost[new] + dj;
                if c + 1e-9 >= tree.cost[j] {
                    continue;
                }
                if stop.reason(iter).is_some() {
                    break;
                }
                let qj = tree.tree.node(j).to_vec();
                if ctx.edge(&q_new, &qj) {
                    tree.reparent(j, new, c);
                }
            }
            // Goal connection.
            let d_goal = ctx.space.distance(&q_new, &goal) as f64;
            if d_goal <= ctx.range as f64 && (d_goal == 0.0 || ctx.edge(&q_new, &goal)) {
                goal_links.push((new, d_goal));
            }
            let now_best = goal_links
                .iter()
                .map(|&(i, dg)| (i, tree.cost[i] + dg))
                .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
            if let Some((i, c)) = now_best {
                if best.is_none_or(|(_, b)| c < b) {
                    best = Some((i, c));
                    let t = started.elapsed().as_secs_f64();
                    history.push((t, c));
                    checks.push((t, ctx.checks().validity));
                }
            }
        };
        // Costs may have dropped by rewires after the last record.
        let best = goal_links
            .iter()
            .map(|&(i, dg)| (i, tree.cost[i] + dg, dg))
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        let stats = solve::stats(started, iter, tree.tree.len(), ctx.checks());
        checks.push((stats.time_s, stats.validity_checks));
        let found = best.map(|(i, c, dg)| (tree.tree.path_to(i), c, dg));
        let search = Some(SearchRecord {
            graph: SearchGraph::Trees(vec![tree.tree]),
            checks_over_time: checks,
        });
        let Some((mut path, c, dg)) = found else {
            return Ok(Solution {
                path: None,
                termination,
                stats,
                cost_history: history,
                search,
            });
        };
        if history.last().is_some_and(|&(_, h)| c < h) {
            history.push((started.elapsed().as_secs_f64(), c));
        }
        if dg > 0.0 {
            path.push(problem.goal.clone());
        }
        problem.pin_endpoints(&mut path);
        Ok(Solution {
            path: Some(path),
            termination: Termination::Exact,
            stats,
            cost_history: history,
            search,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::unit_ball_volume;

    #[test]
    fn unit_ball_volumes() {
        let pi = std::f64::consts::PI;
        for (d, v) in [(1, 2.0), (2, pi), (3, 4.0 / 3.0 * pi), (4, pi * pi / 2.0)] {
            assert!((unit_ball_volume(d) - v).abs() < 1e-12, "{d}");
        }
    }
}
