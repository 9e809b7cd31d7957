//! What LRTA* and RTAA* share: the learned heuristic, the bounded A*
//! lookahead around the robot, the move to the lookahead's best frontier
//! state, and repeated trials from the start that keep what was learned.
//!
//! Each step: A* from the robot's cell with the learned `h` expands at most
//! `lookahead` states (stopping early when the goal comes off the open
//! list); `s̄` is the goal if it did, else the open state with the smallest
//! `f = g + h` (ties: the larger `g`). The rule of the algorithm then raises
//! `h` on the expanded states ([`super::lrta`], [`super::rtaa`]), and the
//! robot walks the lookahead tree's path to `s̄`. `h` starts as the octile
//! distance (Manhattan on 4-connected grids), admissible and consistent;
//! both rules keep it so, which is why repeated trials converge to an
//! optimal path (R. E. Korf, "Real-time heuristic search", Artificial
//! Intelligence 42, 1990).
//!
//! **Unknown maps** ([`LocalSettings::reveal`]`= Some(r)`): the robot knows
//! only the cells within distance `r` (cells, centre to centre) of the
//! cells it has stood on, and plans under the freespace assumption (every
//! cell it has not seen is free), as in Koenig & Likhachev's experiments.
//! It senses after every move and stops following the lookahead's path as
//! soon as the next move is blocked in what it knows; what it has seen is
//! kept across trials with `h`, which stays admissible (discovered
//! obstacles only lengthen paths), so the trials still converge to an
//! optimal path of the true map. `r` must be at least 1.5 so that every
//! neighbour of the robot (and the corners a diagonal move passes) is seen
//! before it moves.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::local::{LocalRun, LocalSettings, Outcome, Trial};
use super::search::{key, key_node, no_path};
use super::{moves, octile, Cell, CellState, Connectivity, GridPath, GridSettings, OccupancyGrid};
use crate::Result;

/// How the expanded states' `h` is updated after a lookahead.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Rule {
    /// LSS-LRTA*: a Dijkstra pass from the frontier inward.
    Lrta,
    /// RTAA*: `h(s) = f(s̄) − g(s)`.
    Rtaa,
}

/// The lookahead's records, per padded cell, stamped per search: a stamp
/// of `gen` means reached in this search, `gen + 1` expanded.
pub(crate) struct Lookahead {
    pub g: Vec<f64>,
    pub parent: Vec<u32>,
    pub stamp: Vec<u32>,
    pub gen: u32,
    pub open: BinaryHeap<Reverse<u128>>,
    pub closed: Vec<usize>,
}

/// The learned heuristic and the lookahead's workspace.
pub(crate) struct Learner<'a> {
    /// The map as the robot knows it: the true map, or (on unknown maps)
    /// what it has sensed, unseen cells free.
    pub grid: std::borrow::Cow<'a, OccupancyGrid>,
    pub settings: GridSettings,
    pub goal: usize,
    pub h: Vec<f64>,
    pub la: Lookahead,
}

impl<'a> Learner<'a> {
    fn new(grid: &'a OccupancyGrid, goal: Cell, settings: &GridSettings) -> Self {
        let n = grid.pass.len();
        let pw = grid.pw();
        let t = grid.pidx(goal.0, goal.1);
        let (tx, ty) = ((t % pw) as f64, (t / pw) as f64);
        let four = settings.connectivity == Connectivity::Four;
        let h = (0..n)
            .map(|i| {
                let (dx, dy) = ((i % pw) as f64 - tx, (i / pw) as f64 - ty);
                if four {
                    dx.abs() + dy.abs()
                } else {
                    octile(dx, dy)
                }
            })
            .collect();
        Learner {
            grid: std::borrow::Cow::Borrowed(grid),
            settings: *settings,
            goal: t,
            h,
            la: Lookahead {
                g: vec![0.0; n],
                parent: vec![u32::MAX; n],
                stamp: vec![0; n],
                gen: 0,
                open: BinaryHeap::new(),
                closed: Vec::new(),
            },
        }
    }

    /// A* from `s` expanding at most `k` states: `(s̄, expansions)`, or
    /// `None` when the open list runs dry (the goal is not reachable).
    fn lookahead(&mut self, s: usize, k: usize) -> Option<(usize, usize)> {
        let la = &mut self.la;
        la.gen += 2;
        la.open.clear();
        la.closed.clear();
        la.g[s] = 0.0;
        la.parent[s] = u32::MAX;
        la.stamp[s] = la.gen;
        la.open.push(key(self.h[s], 0.0, s));
        let mut expansions = 0;
        while let Some(top) = la.open.peek().copied() {
            let u = key_node(top);
            if la.stamp[u] == la.gen + 1 {
                la.open.pop();
                continue;
            }
            if u == self.goal || expansions == k {
                return Some((u, expansions));
            }
            la.open.pop();
            la.stamp[u] = la.gen + 1;
            la.closed.push(u);
            expansions += 1;
            let gu = la.g[u];
            for (v, c) in moves(&self.grid, &self.settings, u) {
                if la.stamp[v] == la.gen + 1 {
                    continue;
                }
                let ng = gu + c;
                if la.stamp[v] < la.gen || ng < la.g[v] {
                    la.g[v] = ng;
                    la.parent[v] = u as u32;
                    la.stamp[v] = la.gen;
                    la.open.push(key(ng + self.h[v], ng, v));
                }
            }
        }
        None
    }
}

/// Copies into `known` the true state of every cell of `truth` within
/// distance `r` of `at`.
fn sense(truth: &OccupancyGrid, known: &mut OccupancyGrid, at: Cell, r: f64) {
    let k = r.floor() as i64;
    for dy in -k..=k {
        for dx in -k..=k {
            let (x, y) = (at.0 as i64 + dx, at.1 as i64 + dy);
            if ((dx * dx + dy * dy) as f64) <= r * r && truth.contains(x, y) {
                let (x, y) = (x as usize, y as usize);
                if truth.state(x, y) != Some(CellState::Free) {
                    // Inside the grid: `set` cannot fail.
                    let _ = known.set(x, y, CellState::Occupied);
                }
            }
        }
    }
}

/// Runs `ls.trials` trials of a real-time search with `rule`.
pub(crate) fn run(
    grid: &OccupancyGrid,
    start: Cell,
    goal: Cell,
    s: &GridSettings,
    ls: &LocalSettings,
    rule: Rule,
) -> Result<LocalRun> {
    ls.validate()?;
    grid.check_free("start", start)?;
    grid.check_free("goal", goal)?;
    // The map is known: refuse an unreachable goal up front (the agent
    // would otherwise raise h without bound and walk forever).
    super::GridSearch::new().search(super::GridAlgorithm::Bfs, grid, start, goal, s)?;
    let mut learner = Learner::new(grid, goal, s);
    if let Some(r) = ls.reveal {
        let free = OccupancyGrid::new(grid.width(), grid.height())?;
        learner.grid = std::borrow::Cow::Owned(free);
        sense(grid, learner.grid.to_mut(), start, r);
    }
    let limit = ls.step_limit(grid.width() * grid.height());
    let s0 = grid.pidx(start.0, start.1);
    let mut trials = Vec::new();
    let mut last = GridPath {
        cells: vec![start],
        length: 0.0,
        expansions: 0,
    };
    let mut outcome = Outcome::Reached;
    for _ in 0..ls.trials {
        let mut at = s0;
        let mut cells = vec![start];
        let (mut length, mut expansions, mut steps) = (0.0, 0usize, 0usize);
        while at != learner.goal {
            let (bar, e) = learner
                .lookahead(at, ls.lookahead)
                .ok_or_else(|| no_path(start, goal))?;
            expansions += e;
            match rule {
                Rule::Lrta => super::lrta::update(&mut learner),
                Rule::Rtaa => super::rtaa::update(&mut learner, bar),
            }
            // Walk the lookahead tree from the robot to s̄.
            let mut leg = vec![bar];
            let mut k = bar;
            while learner.la.parent[k] != u32::MAX {
                k = learner.la.parent[k] as usize;
                leg.push(k);
            }
            leg.reverse();
            for w in leg.windows(2) {
                let (a, b) = (grid.pcell(w[0]), grid.pcell(w[1]));
                if ls.reveal.is_some() && !moves(&learner.grid, s, w[0]).any(|(v, _)| v == w[1]) {
                    // Sensed blocked since the lookahead: plan again from here.
                    break;
                }
                length += super::boundary::dist(a, b);
                cells.push(b);
                steps += 1;
                at = w[1];
                if let Some(r) = ls.reveal {
                    sense(grid, learner.grid.to_mut(), b, r);
                }
            }
            if steps > limit {
                outcome = Outcome::StepLimit { at: grid.pcell(at) };
                break;
            }
        }
        trials.push(Trial {
            length,
            steps,
            expansions,
            cells: cells.clone(),
        });
        last = GridPath {
            cells,
            length,
            expansions,
        };
        if outcome != Outcome::Reached {
            break;
        }
    }
    let mut run = LocalRun::walk(outcome, Vec::new(), 0);
    run.path = last;
    run.trials = trials;
    Ok(run)
}
