//! The PRM family: PRM, PRM* and lazy PRM over one [`Roadmap`] type.
//!
//! As single-query planners (`solve`) they grow a roadmap in batches —
//! [`PrmSettings::initial_batch`] valid nodes, doubling each round — and
//! query it after every batch, until start and goal connect or the
//! [`Stop`] fires. For many queries in one scene,
//! build a [`Roadmap`] once and call [`Roadmap::query`] on it.

pub mod lazy_prm;
// One planner per file in its family folder (docs/design.md), as `rrt/rrt.rs`.
#[allow(clippy::module_inception)]
pub mod prm;
pub mod prm_star;
pub mod roadmap;

use std::time::Instant;

pub use roadmap::{star_k, Connection, EdgeState, Roadmap, RoadmapSettings};

use crate::error::Result;
use crate::planners::solve::{self, Checks};
use crate::planners::{Problem, SearchGraph, Solution, Stop, Termination};
use roadmap::{QueryCache, QueryOutcome};

/// Settings shared by [`prm::Prm`], [`prm_star::PrmStar`] and [`lazy_prm::LazyPrm`].
#[derive(Debug, Clone, PartialEq)]
pub struct PrmSettings {
    /// Neighbours per node for PRM and lazy PRM; `None`:
    /// [`Connection::default_k`] of the space (PRM* ignores it).
    pub k: Option<usize>,
    /// Sampler seed.
    pub seed: u64,
    /// Valid nodes in the first batch; each later batch doubles.
    pub initial_batch: usize,
    /// Try the straight edge start → goal first.
    pub try_direct: bool,
}

impl Default for PrmSettings {
    fn default() -> Self {
        PrmSettings {
            k: None,
            seed: 1,
            initial_batch: 32,
            try_direct: true,
        }
    }
}

/// Time before the deadline from which batches run on the calling thread.
const SERIAL_TAIL: std::time::Duration = std::time::Duration::from_millis(30);

/// Largest batch of the single-query loop (valid nodes).
pub const MAX_BATCH: usize = 512;

/// The single-query loop of the family.
pub(crate) fn solve_growing(
    problem: &Problem,
    stop: &Stop,
    settings: &PrmSettings,
    connection: Connection,
    lazy: bool,
) -> Result<Solution> {
    let (started, checker) = solve::open(problem)?;
    if let Some(s) = solve::direct(problem, &checker, started, settings.try_direct) {
        return Ok(s);
    }
    // Construction counts on the workers' checker copies (roadmap.work()),
    // queries on `checker`.
    let done = |path, termination, roadmap: Roadmap| {
        let w = roadmap.work();
        let checks = Checks::of(&checker) + Checks::from(w);
        let stats = solve::stats(started, w.attempts, roadmap.len(), checks);
        let graph = SearchGraph::Roadmap(Box::new(roadmap));
        Ok(solve::searched(path, termination, stats, graph))
    };
    let mut roadmap = Roadmap::empty(&problem.space, connection, lazy, settings.seed);
    let mut cache = QueryCache::default();
    let mut batch = settings.initial_batch.max(1);
    loop {
        if let Some(t) = stop.reason(roadmap.attempts()) {
            return done(None, t, roadmap);
        }
        // Within the last few milliseconds before the deadline work stays on
        // this thread: on a loaded machine waking pool workers can cost a
        // scheduler slice (~4 ms), more than the stop's tolerance.
        let parallel = stop
            .deadline()
            .is_none_or(|d| d.saturating_duration_since(Instant::now()) > SERIAL_TAIL);
        if let Some(t) = roadmap.grow_on(&checker, batch, stop, parallel) {
            return done(None, t, roadmap);
        }
        match roadmap.query_cached(&checker, &problem.start, &problem.goal, &mut cache, stop) {
            QueryOutcome::Found(path) => return done(Some(path), Termination::Exact, roadmap),
            QueryOutcome::Stopped(t) => return done(None, t, roadmap),
            QueryOutcome::NotConnected => {}
        }
        // Doubling keeps the kd-tree rebuilds O(n log n) in all; the cap
        // bounds the serial tail of a batch (edge insertion), so a stop is
        // met within a few milliseconds.
        batch = batch.saturating_mul(2).min(MAX_BATCH);
    }
}
