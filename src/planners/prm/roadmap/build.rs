//! Growing a roadmap: sampling, k-nearest candidate edges and edge checks
//! in batches, on the rayon pool (module docs of [`super`]: why the result
//! does not depend on the thread count).

use std::sync::atomic::{AtomicU64, Ordering};

use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::collision::{CheckScratch, CollisionChecker, MotionChecker, StateChecker};
use crate::error::{Error, Result};
use crate::nn::{KdTree, Neighbours};
use crate::planners::{Stop, Termination};
use crate::space::{ConfigSpace, JointSpace};
use crate::util::splitmix64;

use super::{Connection, EdgeState, Roadmap, RoadmapSettings, NONE};

/// Where workers add their checkers' counters when they finish.
#[derive(Debug, Default)]
struct WorkSink {
    validity: AtomicU64,
    motions: AtomicU64,
}

/// One worker's state: its own checker copy (so that the counters each
/// check increments are not a cache line both cores write), scratch, buffer.
struct Worker<'a> {
    checker: CollisionChecker,
    scratch: CheckScratch,
    q: Vec<f32>,
    sink: &'a WorkSink,
}

impl<'a> Worker<'a> {
    fn new(checker: &CollisionChecker, sink: &'a WorkSink) -> Worker<'a> {
        let checker = checker.clone();
        let scratch = checker.scratch();
        Worker {
            q: vec![0.0; checker.robot().dof()],
            checker,
            scratch,
            sink,
        }
    }
}

impl Drop for Worker<'_> {
    fn drop(&mut self) {
        self.sink
            .validity
            .fetch_add(self.checker.validity_checks(), Ordering::Relaxed);
        self.sink
            .motions
            .fetch_add(self.checker.motion_checks(), Ordering::Relaxed);
    }
}

/// `f(state, i)` for `i in 0..n`, results in index order, or the first
/// error (the remaining items are skipped); `init` makes one state (scratch
/// buffers) per worker. On the rayon pool with the `parallel` feature and
/// `parallel`; on the calling thread otherwise (same results).
fn map_indexed<T, S, I, F>(
    parallel: bool,
    n: usize,
    init: I,
    f: F,
) -> std::result::Result<Vec<T>, Termination>
where
    T: Send,
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, usize) -> std::result::Result<T, Termination> + Sync + Send,
{
    #[cfg(feature = "parallel")]
    if parallel {
        use rayon::prelude::*;
        return (0..n)
            .into_par_iter()
            .with_min_len(4)
            .map_init(init, f)
            .collect();
    }
    let _ = parallel;
    let mut s = init();
    (0..n).map(|i| f(&mut s, i)).collect()
}

impl Roadmap {
    /// A PRM roadmap of `n` valid nodes, each connected to its
    /// [`Connection::default_k`] nearest by checked edges.
    pub fn build(
        space: &JointSpace,
        checker: &CollisionChecker,
        n: usize,
        seed: u64,
    ) -> Result<Roadmap> {
        Roadmap::build_with(
            space,
            checker,
            &RoadmapSettings {
                nodes: n,
                connection: Connection::Nearest(Connection::default_k(space.dim())),
                lazy: false,
                seed,
            },
        )
    }

    /// A roadmap as `settings` say (one batch of `settings.nodes`).
    pub fn build_with(
        space: &JointSpace,
        checker: &CollisionChecker,
        settings: &RoadmapSettings,
    ) -> Result<Roadmap> {
        if space.dim() != checker.robot().dof() || space.dim() == 0 {
            return Err(Error::InvalidArgument {
                what: "roadmap space".into(),
                value: space.dim().to_string(),
                reason: format!("the checker's robot has {} joints", checker.robot().dof()),
            });
        }
        let mut r = Roadmap::empty(space, settings.connection, settings.lazy, settings.seed);
        r.grow(checker, settings.nodes, &Stop::never());
        Ok(r)
    }

    fn sample_at(&self, i: u64, out: &mut [f32]) {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(splitmix64(self.seed ^ splitmix64(i)));
        self.space.sample(&mut rng, out);
    }

    /// Adds `count` valid nodes and their edges (one batch). Returns why it
    /// stopped early, if it did; the roadmap is then unchanged, or, when the
    /// stop came while edges were being inserted, holds the batch's nodes
    /// with part of their edges (still a valid roadmap).
    pub fn grow(
        &mut self,
        checker: &CollisionChecker,
        count: usize,
        stop: &Stop,
    ) -> Option<Termination> {
        self.grow_on(checker, count, stop, true)
    }

    /// [`Roadmap::grow`] on the rayon pool (`parallel`) or on the calling
    /// thread; the roadmap is the same.
    pub(crate) fn grow_on(
        &mut self,
        checker: &CollisionChecker,
        count: usize,
        stop: &Stop,
        parallel: bool,
    ) -> Option<Termination> {
        let dof = self.dof;
        if dof == 0 || count == 0 {
            return None;
        }
        let sink = WorkSink::default();
        let out = self.sample_and_add(checker, count, stop, parallel, &sink);
        self.work.attempts = self.attempts;
        self.work.validity_checks += sink.validity.load(Ordering::Relaxed);
        self.work.motion_checks += sink.motions.load(Ordering::Relaxed);
        out
    }

    fn sample_and_add(
        &mut self,
        checker: &CollisionChecker,
        count: usize,
        stop: &Stop,
        parallel: bool,
        sink: &WorkSink,
    ) -> Option<Termination> {
        let dof = self.dof;
        // 1. Samples.
        let mut fresh: Vec<f32> = Vec::with_capacity(count * dof);
        let mut got = 0usize;
        while got < count {
            let chunk = ((count - got) * 2).max(64);
            let base = self.attempts;
            let this = &*self;
            let res = map_indexed(
                parallel,
                chunk,
                || Worker::new(checker, sink),
                |w: &mut Worker, i| {
                    if let Some(t) = stop.reason(base + i as u64) {
                        return Err(t);
                    }
                    this.sample_at(base + i as u64, &mut w.q);
                    Ok(w.checker
                        .is_valid32(&w.q, &mut w.scratch)
                        .then(|| w.q.clone()))
                },
            );
            let res = match res {
                Ok(r) => r,
                Err(t) => return Some(t),
            };
            let mut used = chunk;
            for (i, q) in res.into_iter().enumerate() {
                if let Some(q) = q {
                    fresh.extend_from_slice(&q);
                    got += 1;
                    if got == count {
                        used = i + 1;
                        break;
                    }
                }
            }
            self.attempts = base + used as u64;
        }
        self.add_nodes(checker, &fresh, stop, parallel, sink)
    }

    /// Appends `fresh` (flat, valid) and connects them (steps 2 and 3).
    fn add_nodes(
        &mut self,
        checker: &CollisionChecker,
        fresh: &[f32],
        stop: &Stop,
        parallel: bool,
        sink: &WorkSink,
    ) -> Option<Termination> {
        let dof = self.dof;
        let n_old = self.len();
        let mut nodes = self.nodes.clone();
        nodes.extend_from_slice(fresh);
        let attempts = self.attempts;
        let fired = || stop.reason(attempts);
        let Some(tree) =
            KdTree::build_until(&nodes, dof, self.space.weights(), &|| fired().is_some())
        else {
            return Some(fired().unwrap_or(Termination::Timeout));
        };
        let n = nodes.len() / dof;
        let k = self.connection.k(n, dof).min(n.saturating_sub(1));
        // 2. Candidate edges: each new node to its k nearest. A pair of two
        // new nodes that chose each other is kept once, by the smaller.
        let knn = map_indexed(
            parallel,
            n - n_old,
            || (),
            |_, j| {
                if j % 16 == 0 {
                    if let Some(t) = fired() {
                        return Err(t);
                    }
                }
                let i = (n_old + j) as u32;
                let mut nb = Neighbours::new(k + 1);
                tree.knn_into(tree.point(i as usize), &mut nb);
                Ok(nb
                    .items()
                    .iter()
                    .filter(|x| x.1 != i)
                    .take(k)
                    .map(|&(d2, o)| (o, d2.sqrt()))
                    .collect::<Vec<_>>())
            },
        );
        let knn = match knn {
            Ok(l) => l,
            Err(t) => return Some(t),
        };
        let lists = map_indexed(
            parallel,
            n - n_old,
            || (),
            |_, j| {
                let i = (n_old + j) as u32;
                Ok(knn[j]
                    .iter()
                    .filter(|&&(o, _)| {
                        (o as usize) < n_old
                            || o > i
                            || !knn[o as usize - n_old].iter().any(|x| x.0 == i)
                    })
                    .map(|&(o, len)| (i.min(o), i.max(o), len))
                    .collect::<Vec<_>>())
            },
        );
        let cands: Vec<(u32, u32, f32)> = match lists {
            Ok(l) => l.into_iter().flatten().collect(),
            Err(t) => return Some(t),
        };
        // 3. Edge checks (eager roadmaps).
        let keep: Vec<Option<EdgeState>> = if self.lazy {
            vec![Some(EdgeState::Unchecked); cands.len()]
        } else {
            let nodes = &nodes;
            let cands = &cands;
            let res = map_indexed(
                parallel,
                cands.len(),
                || Worker::new(checker, sink),
                |w: &mut Worker, e| {
                    if let Some(t) = stop.reason(attempts) {
                        return Err(t);
                    }
                    let (a, b, _) = cands[e];
                    let qa = &nodes[a as usize * dof..(a as usize + 1) * dof];
                    let qb = &nodes[b as usize * dof..(b as usize + 1) * dof];
                    Ok(w.checker
                        .is_motion_valid32(qa, qb, &mut w.scratch, &mut w.q))
                },
            );
            match res {
                Ok(r) => r
                    .into_iter()
                    .map(|ok| ok.then_some(EdgeState::Valid))
                    .collect(),
                Err(t) => return Some(t),
            }
        };
        self.nodes = nodes;
        self.tree = tree;
        self.head.resize(n, NONE);
        for _ in n_old..n {
            self.uf.push();
        }
        for (e, (&(a, b, len), st)) in cands.iter().zip(keep).enumerate() {
            if e % 1024 == 1023 {
                // A stop here leaves the batch's nodes with part of their
                // edges: still a valid roadmap.
                if let Some(t) = fired() {
                    return Some(t);
                }
            }
            if let Some(state) = st {
                self.push_edge(a, b, len, state);
            }
        }
        None
    }
}
