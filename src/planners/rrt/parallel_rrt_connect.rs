//! Parallel RRT-Connect: an OR-parallel portfolio of K independent
//! RRT-Connect searches (Kuffner & LaValle, ICRA 2000) with different seeds,
//! the first to connect wins — the scheme of "OR parallelism" in Carpin &
//! Pagello, "On parallel RRTs for multi-robot systems", 2002. The running time
//! of the portfolio is the minimum of K draws of RRT-Connect's, so its gain
//! is largest where that time varies most (narrow passages).
//!
//! Search 0 first runs [`ParallelRrtConnectSettings::solo`] iterations alone
//! (easy problems end there, without pool overhead); then the searches
//! advance in rounds of [`ParallelRrtConnectSettings::round`] iterations on
//! the rayon pool. When search `i` connects, the searches with
//! a higher index are cancelled at once (each has its own
//! [`Stop::child`] flag); those with a lower index finish the round, and the
//! lowest-indexed success of the round wins. For a seed and a number of
//! searches the answer is therefore the same whatever the number of threads
//! that run them (the default number of searches is the pool's thread
//! count: set `instances` for answers that do not depend on the machine).
//! Search 0 uses the seed itself, so with `instances = 1` this is
//! RRT-Connect.

use std::sync::atomic::{AtomicUsize, Ordering};

use crate::error::Result;
use crate::planners::rrt::rrt_connect::{ConnectRun, Growth, RunState, DEFAULT_BALANCE};
use crate::planners::solve::{self, Checks};
use crate::planners::{Planner, Problem, SearchGraph, Solution, Stop, Termination};
use crate::util::splitmix64;

/// Settings of [`ParallelRrtConnect`].
#[derive(Debug, Clone, PartialEq)]
pub struct ParallelRrtConnectSettings {
    /// Number of searches; `None`: the rayon pool's thread count (at least 2),
    /// so the answer for a seed depends on the pool size only through this
    /// default. A [`Stop`] iteration cap applies to each search; the reported
    /// iterations are their sum.
    pub instances: Option<usize>,
    /// Longest extension; `None`: [`crate::planners::default_range`].
    pub range: Option<f64>,
    /// Seed of search 0; search `i > 0` uses `splitmix64(seed ⊕ splitmix64(i))`.
    pub seed: u64,
    /// Iterations per search per round.
    pub round: u64,
    /// Iterations search 0 runs alone before the others start: easy
    /// problems (most bundled queries solve in under 100) then cost no
    /// thread-pool round trips. The answer is still the same for a seed.
    pub solo: u64,
    /// Try the straight edge start → goal first.
    pub try_direct: bool,
    /// Each search's tree balance, as [`crate::planners::RrtConnectSettings::balance`]
    /// (default [`DEFAULT_BALANCE`]).
    pub balance: Option<f64>,
}

impl Default for ParallelRrtConnectSettings {
    fn default() -> Self {
        ParallelRrtConnectSettings {
            instances: None,
            range: None,
            seed: 1,
            round: 32,
            solo: 64,
            try_direct: true,
            balance: DEFAULT_BALANCE,
        }
    }
}

/// The parallel RRT-Connect planner.
#[derive(Debug, Clone, Default)]
pub struct ParallelRrtConnect {
    /// Its settings.
    pub settings: ParallelRrtConnectSettings,
}

impl ParallelRrtConnect {
    /// A planner with `settings`.
    pub fn new(settings: ParallelRrtConnectSettings) -> Self {
        ParallelRrtConnect { settings }
    }

    fn instances(&self) -> usize {
        #[cfg(feature = "parallel")]
        let threads = rayon::current_num_threads();
        #[cfg(not(feature = "parallel"))]
        let threads = 1;
        self.settings.instances.unwrap_or(threads.max(2)).max(1)
    }
}

struct Slot {
    run: ConnectRun,
    stop: Stop,
    state: RunState,
}

impl Planner for ParallelRrtConnect {
    fn name(&self) -> &'static str {
        "parallel-rrt-connect"
    }

    fn is_parallel(&self) -> bool {
        true
    }

    fn solve(&self, problem: &Problem, stop: &Stop) -> Result<Solution> {
        Growth::uniform(
            self.settings.range,
            self.settings.seed,
            self.settings.balance,
        )
        .check()?;
        let (started, checker) = solve::open(problem)?;
        if let Some(s) = solve::direct(problem, &checker, started, self.settings.try_direct) {
            return Ok(s);
        }
        let k = self.instances();
        // Search 0 goes on with the direct check's checker (and its count).
        let mut first = Some(checker);
        let mut slots: Vec<Slot> = (0..k)
            .map(|i| {
                let seed = if i == 0 {
                    self.settings.seed
                } else {
                    splitmix64(self.settings.seed ^ splitmix64(i as u64))
                };
                // A checker copy per search: its own counters, on no cache
                // line another search's core writes.
                let checker = first
                    .take()
                    .unwrap_or_else(|| problem.checker.as_ref().clone());
                Slot {
                    run: ConnectRun::new(
                        checker,
                        problem,
                        Growth::uniform(self.settings.range, seed, self.settings.balance),
                    ),
                    stop: stop.child().0,
                    state: RunState::Running,
                }
            })
            .collect();
        let flags: Vec<_> = slots.iter().map(|s| s.stop.cancel_flag()).collect();
        let round = self.settings.round.max(1);
        // Search 0 alone first (its first iterations are the same either way).
        let solo = {
            let s0 = &mut slots[0];
            s0.state = s0.run.advance(problem, &s0.stop, self.settings.solo);
            match std::mem::replace(&mut s0.state, RunState::Running) {
                RunState::Solved(path) => Some((Some(path), Termination::Exact)),
                RunState::Stopped(t) => Some((None, t)),
                RunState::Running => None,
            }
        };
        let outcome = loop {
            if let Some(done) = solo {
                break done;
            }
            let winner = AtomicUsize::new(usize::MAX);
            let step = |i: usize, slot: &mut Slot| {
                slot.state = slot.run.advance(problem, &slot.stop, round);
                if matches!(slot.state, RunState::Solved(_)) {
                    winner.fetch_min(i, Ordering::Relaxed);
                    for f in &flags[i + 1..] {
                        f.store(true, Ordering::Relaxed);
                    }
                }
            };
            #[cfg(feature = "parallel")]
            {
                use rayon::prelude::*;
                slots
                    .par_iter_mut()
                    .enumerate()
                    .for_each(|(i, s)| step(i, s));
            }
            #[cfg(not(feature = "parallel"))]
            for (i, s) in slots.iter_mut().enumerate() {
                step(i, s);
            }
            let w = winner.load(Ordering::Relaxed);
            if w != usize::MAX {
                let state = std::mem::replace(&mut slots[w].state, RunState::Running);
                if let RunState::Solved(path) = state {
                    break (Some(path), Termination::Exact);
                }
            }
            // No success this round: every search stopped for the caller's
            // reason, or all keep going.
            if let Some(t) = slots.iter().find_map(|s| match s.state {
                RunState::Stopped(t) => Some(t),
                _ => None,
            }) {
                break (None, t);
            }
        };
        let checks: Checks = slots.iter().map(|s| s.run.ctx.checks()).sum();
        let iterations = slots.iter().map(|s| s.run.iter).sum();
        let nodes = slots.iter().map(|s| s.run.nodes()).sum();
        let stats = solve::stats(started, iterations, nodes, checks);
        let trees = slots.into_iter().flat_map(|s| s.run.into_trees()).collect();
        Ok(solve::searched(
            outcome.0,
            outcome.1,
            stats,
            SearchGraph::Trees(trees),
        ))
    }
}
