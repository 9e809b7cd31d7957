//! LRTA* with a lookahead of k states (R. E. Korf, "Real-time heuristic
//! search", Artificial Intelligence 42, 1990), in the local-search-space
//! form LSS-LRTA* (S. Koenig & X. Sun, "Comparing real-time and incremental
//! heuristic search for real-time situated agents", JAAMAS 18, 2009).
//!
//! After a lookahead, every expanded state's `h` is set to the cheapest
//! `c(s, s') + h(s')` over paths through the expanded states to the
//! frontier: a Dijkstra pass that starts from the frontier (the open
//! states, keyed by their `h`) and works inward (`h` of the expanded states
//! first set to ∞). With lookahead 1 it is Korf's rule
//! `h(s) ← min_{s'} c(s, s') + h(s')`. The shared loop is in
//! [`super::realtime`].

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::local::{LocalRun, LocalSettings};
use super::realtime::Learner;
use super::search::{key, key_node};
use super::{moves, Cell, GridSettings, OccupancyGrid};
use crate::Result;

pub(crate) fn update(l: &mut Learner<'_>) {
    let gen = l.la.gen;
    let mut heap: BinaryHeap<Reverse<u128>> = BinaryHeap::new();
    for &s in &l.la.closed {
        l.h[s] = f64::INFINITY;
    }
    // The frontier: states reached but not expanded.
    for &s in &l.la.closed {
        for (v, _) in moves(&l.grid, &l.settings, s) {
            if l.la.stamp[v] == gen {
                heap.push(key(l.h[v], 0.0, v));
            }
        }
    }
    while let Some(k) = heap.pop() {
        let u = key_node(k);
        let hu = l.h[u];
        if f64::from_bits((k.0 >> 64) as u64) > hu {
            continue; // stale
        }
        // Moves are symmetric: the predecessors of u are its neighbours.
        for (s, c) in moves(&l.grid, &l.settings, u) {
            if l.la.stamp[s] == gen + 1 && l.h[s] > c + hu {
                l.h[s] = c + hu;
                heap.push(key(l.h[s], 0.0, s));
            }
        }
    }
}

/// LRTA* (LSS-LRTA*) from `start` to `goal`: `ls.trials` trials of
/// lookahead `ls.lookahead`, learning kept between trials.
pub fn lrta_star(
    grid: &OccupancyGrid,
    start: Cell,
    goal: Cell,
    s: &GridSettings,
    ls: &LocalSettings,
) -> Result<LocalRun> {
    super::realtime::run(grid, start, goal, s, ls, super::realtime::Rule::Lrta)
}
