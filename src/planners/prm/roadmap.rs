//! A probabilistic roadmap (Kavraki, Švestka, Latombe & Overmars,
//! "Probabilistic roadmaps for path planning in high-dimensional
//! configuration spaces", IEEE T-RA 1996): built once, queried many times,
//! saved to and loaded from a file.
//!
//! Nodes are stored flat (`Vec<f32>`, stride = dof), edges as index pairs
//! with their length and whether they were checked, plus per-node adjacency
//! (intrusive lists of half-edges in two flat arrays, so a large roadmap is
//! a handful of allocations, quick to build and to drop) and a union-find of
//! the components.
//!
//! # Construction, and why it does not depend on the thread count
//!
//! A roadmap grows in batches. Each batch
//! 1. draws sample attempts `i = attempts, attempts + 1, …`, attempt `i`
//!    from its own RNG seeded with `splitmix64(seed ⊕ splitmix64(i))`, keeps
//!    the valid ones in attempt order until the batch is full;
//! 2. rebuilds the [`KdTree`] over all nodes and connects every new node to
//!    its `k` nearest (ties by index; a pair of new nodes that chose each
//!    other once);
//! 3. checks the candidate edges (not for lazy roadmaps: they are checked
//!    when a query's shortest path uses them, Bohlin & Kavraki 2000).
//!
//! With the `parallel` feature (default) steps 1–3 run on the rayon pool,
//! each item a pure function of its index, results collected in index order:
//! the roadmap for a seed is the same whatever the number of threads.
//!
//! A query searches with the shared [`crate::graph::astar_indexed`]
//! (Hart, Nilsson & Raphael 1968), the straight-line joint-space distance to
//! the goal as its heuristic (consistent: edge costs are straight-line
//! lengths).
//!
//! # File format
//!
//! [`Roadmap::save`] writes JSON (`serde_json`), one object:
//! ```text
//! { "format": "armplan-roadmap", "version": 1,
//!   "dof": 7, "seed": 1, "attempts": 1234, "lazy": false,
//!   "connection": { "nearest": 10 } | "star",
//!   "lower": [..dof f32], "upper": [..dof f32],
//!   "nodes": [[..dof f32], ...],
//!   "edges": [[a, b, checked], ...] }
//! ```
//! `a`, `b` are node indices (0-based), `checked` is `true` for an edge
//! found collision-free and `false` for a lazy edge not yet checked. Floats
//! are written shortest-round-trip, so a loaded roadmap equals the saved one
//! bit for bit. Units: radians (metres for prismatic joints).

use std::collections::HashMap;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use crate::collision::{CheckScratch, CollisionChecker, MotionChecker, StateChecker};
use crate::error::{Error, Result};
use crate::graph::astar_indexed;
use crate::nn::{distance2, KdTree, Neighbours};
use crate::planners::sample::sample_box;
use crate::planners::{Stop, Termination};
use crate::space::{ConfigSpace, JointSpace};
use crate::util::splitmix64;

/// How each new node picks the nodes it tries to connect to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Connection {
    /// Its `k` nearest (PRM).
    Nearest(usize),
    /// Its `⌈e (1 + 1/d) ln n⌉` nearest, `n` the node count after the batch
    /// (PRM*, Karaman & Frazzoli 2011).
    Star,
}

impl Connection {
    /// PRM's default `k` for a space of dimension `d`: 10 (OMPL's default)
    /// or `d` when larger, so a 14-DoF arm tries 14 neighbours.
    pub fn default_k(d: usize) -> usize {
        d.max(10)
    }

    /// The number of neighbours for `n` nodes in dimension `d`.
    pub fn k(&self, n: usize, d: usize) -> usize {
        match *self {
            Connection::Nearest(k) => k,
            Connection::Star => star_k(n, d),
        }
    }
}

/// `⌈e (1 + 1/d) ln n⌉` (at least 1): the k-nearest count of PRM* and RRT*.
pub fn star_k(n: usize, d: usize) -> usize {
    let d = d.max(1) as f64;
    let n = n.max(2) as f64;
    ((std::f64::consts::E * (1.0 + 1.0 / d) * n.ln()).ceil() as usize).max(1)
}

/// What to build.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadmapSettings {
    /// Valid nodes to sample.
    pub nodes: usize,
    /// Neighbour selection.
    pub connection: Connection,
    /// Leave edges unchecked until a query uses them.
    pub lazy: bool,
    /// Sampler seed.
    pub seed: u64,
}

/// Whether an edge has been checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EdgeState {
    /// Collision-free at the checker's resolution.
    Valid,
    /// Not yet checked (lazy roadmaps).
    Unchecked,
}

#[derive(Debug, Clone, Copy)]
struct Edge {
    a: u32,
    b: u32,
    len: f32,
    state: EdgeState,
    removed: bool,
}

/// Counters of the work construction did (queries count on the caller's
/// checker).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RoadmapWork {
    /// Sample attempts.
    pub attempts: u64,
    /// State validity checks (samples and edge states).
    pub validity_checks: u64,
    /// Edge checks.
    pub motion_checks: u64,
}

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

/// A roadmap: nodes, edges, adjacency. See the module docs.
#[derive(Debug, Clone)]
pub struct Roadmap {
    dof: usize,
    seed: u64,
    lazy: bool,
    connection: Connection,
    lower: Vec<f32>,
    upper: Vec<f32>,
    weights: Vec<f32>,
    attempts: u64,
    work: RoadmapWork,
    nodes: Vec<f32>,
    edges: Vec<Edge>,
    /// First half-edge of each node's list (`NONE` when empty); half-edge
    /// `2e` belongs to edge `e`'s end `a`, `2e + 1` to its end `b`.
    head: Vec<u32>,
    /// Next half-edge in the same node's list.
    next: Vec<u32>,
    uf: Vec<u32>,
    tree: KdTree,
}

/// Edge checks already done from a query's start and goal, kept across the
/// growth rounds of one `solve`.
#[derive(Debug, Default)]
pub(crate) struct QueryCache {
    checked: [HashMap<u32, bool>; 2],
}

/// How a query ended.
#[derive(Debug)]
pub(crate) enum QueryOutcome {
    /// A path (f64, endpoints exactly the query's).
    Found(Vec<Vec<f64>>),
    /// Start and goal are not connected (yet).
    NotConnected,
    /// The stop fired.
    Stopped(Termination),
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

fn uf_find(uf: &mut [u32], mut x: u32) -> u32 {
    while uf[x as usize] != x {
        let p = uf[uf[x as usize] as usize];
        uf[x as usize] = p;
        x = p;
    }
    x
}

impl Roadmap {
    /// An empty roadmap over `space`'s bounds.
    pub fn empty(space: &JointSpace, connection: Connection, lazy: bool, seed: u64) -> Roadmap {
        let (lower, upper): (Vec<f32>, Vec<f32>) = space
            .bounds()
            .iter()
            .map(|&(a, b)| (a as f32, b as f32))
            .unzip();
        let dof = lower.len();
        Roadmap {
            dof,
            seed,
            lazy,
            connection,
            lower,
            upper,
            weights: vec![1.0; dof],
            attempts: 0,
            work: RoadmapWork::default(),
            nodes: Vec::new(),
            edges: Vec::new(),
            head: Vec::new(),
            next: Vec::new(),
            uf: Vec::new(),
            tree: KdTree::build(&[], dof, &vec![1.0; dof]),
        }
    }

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

    /// Coordinates per node.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len() / self.dof.max(1)
    }

    /// `true` without nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// All nodes, flat (stride [`Roadmap::dof`]).
    pub fn nodes(&self) -> &[f32] {
        &self.nodes
    }

    /// Node `i`.
    pub fn node(&self, i: usize) -> &[f32] {
        &self.nodes[i * self.dof..(i + 1) * self.dof]
    }

    /// The live edges `(a, b, state)` with `a < b`, in insertion order.
    pub fn edges(&self) -> Vec<(u32, u32, EdgeState)> {
        self.edges
            .iter()
            .filter(|e| !e.removed)
            .map(|e| (e.a, e.b, e.state))
            .collect()
    }

    /// Number of live edges.
    pub fn edge_count(&self) -> usize {
        self.edges.iter().filter(|e| !e.removed).count()
    }

    /// Neighbours of node `i` over live edges.
    pub fn neighbours(&self, i: usize) -> Vec<u32> {
        if i >= self.len() {
            return Vec::new();
        }
        self.incident(i).map(|(_, o)| o).collect()
    }

    /// `(edge id, other end)` of the live edges at node `u`.
    fn incident(&self, u: usize) -> impl Iterator<Item = (u32, u32)> + '_ {
        let mut h = self.head[u];
        std::iter::from_fn(move || {
            if h == NONE {
                return None;
            }
            let e = h / 2;
            let edge = &self.edges[e as usize];
            let other = if h.is_multiple_of(2) { edge.b } else { edge.a };
            h = self.next[h as usize];
            Some((e, other))
        })
    }

    /// `true` when edges are checked only when a query uses them.
    pub fn is_lazy(&self) -> bool {
        self.lazy
    }

    /// The checks construction did since this roadmap was made or loaded.
    pub fn work(&self) -> RoadmapWork {
        self.work
    }

    /// Sample attempts drawn so far (the next attempt's index).
    pub fn attempts(&self) -> u64 {
        self.attempts
    }

    fn sample_at(&self, i: u64, out: &mut [f32]) {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(splitmix64(self.seed ^ splitmix64(i)));
        sample_box(&mut rng, &self.lower, &self.upper, out);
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
        let Some(tree) = KdTree::build_until(&nodes, dof, &self.weights, &|| fired().is_some())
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
        self.uf.extend(n_old as u32..n as u32);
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

    fn push_edge(&mut self, a: u32, b: u32, len: f32, state: EdgeState) {
        let id = self.edges.len() as u32;
        self.edges.push(Edge {
            a,
            b,
            len,
            state,
            removed: false,
        });
        self.next.push(self.head[a as usize]);
        self.head[a as usize] = 2 * id;
        self.next.push(self.head[b as usize]);
        self.head[b as usize] = 2 * id + 1;
        let (ra, rb) = (uf_find(&mut self.uf, a), uf_find(&mut self.uf, b));
        if ra != rb {
            self.uf[ra.max(rb) as usize] = ra.min(rb);
        }
    }

    fn remove_edge(&mut self, id: u32) {
        let e = self.edges[id as usize];
        self.edges[id as usize].removed = true;
        for (node, h) in [(e.a, 2 * id), (e.b, 2 * id + 1)] {
            let after = self.next[h as usize];
            if self.head[node as usize] == h {
                self.head[node as usize] = after;
                continue;
            }
            let mut p = self.head[node as usize];
            while p != NONE {
                if self.next[p as usize] == h {
                    self.next[p as usize] = after;
                    break;
                }
                p = self.next[p as usize];
            }
        }
    }

    fn check_config(&self, which: &'static str, q: &[f64]) -> Result<Vec<f32>> {
        if q.len() != self.dof {
            return Err(Error::WrongJointCount {
                expected: self.dof,
                got: q.len(),
            });
        }
        if let Some((i, v)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::InvalidArgument {
                what: format!("roadmap query {which}"),
                value: v.to_string(),
                reason: format!("joint {i} is not finite"),
            });
        }
        Ok(q.iter().map(|&v| v as f32).collect())
    }

    /// Shortest roadmap path from `start` to `goal` (f64, endpoints exactly
    /// as given), `None` when they do not connect. Start and goal are joined
    /// to their `k` nearest nodes by checked edges, the roadmap itself is not
    /// changed by an eager query. On a lazy roadmap the edges the search
    /// uses are checked and the invalid ones removed for good (`&mut self`).
    pub fn query(
        &mut self,
        checker: &CollisionChecker,
        start: &[f64],
        goal: &[f64],
    ) -> Result<Option<Vec<Vec<f64>>>> {
        let s = self.check_config("start", start)?;
        let g = self.check_config("goal", goal)?;
        let mut scratch = checker.scratch();
        for (which, q) in [("start", &s), ("goal", &g)] {
            if !checker.is_valid32(q, &mut scratch) {
                return Err(Error::InvalidArgument {
                    what: format!("roadmap query {which}"),
                    value: format!("{q:?}"),
                    reason: "in collision or outside the joint limits".into(),
                });
            }
        }
        let mut cache = QueryCache::default();
        match self.query_cached(checker, start, goal, &mut cache, &Stop::never()) {
            QueryOutcome::Found(p) => Ok(Some(p)),
            _ => Ok(None),
        }
    }

    /// The query of [`Roadmap::query`] without input checks, reusing `cache`.
    pub(crate) fn query_cached(
        &mut self,
        checker: &CollisionChecker,
        start: &[f64],
        goal: &[f64],
        cache: &mut QueryCache,
        stop: &Stop,
    ) -> QueryOutcome {
        let dof = self.dof;
        let s32: Vec<f32> = start.iter().map(|&v| v as f32).collect();
        let g32: Vec<f32> = goal.iter().map(|&v| v as f32).collect();
        if s32 == g32 {
            return QueryOutcome::Found(vec![start.to_vec(), goal.to_vec()]);
        }
        let n = self.len();
        if n == 0 {
            return QueryOutcome::NotConnected;
        }
        let k = self.connection.k(n, dof).min(n);
        let mut scratch = checker.scratch();
        let mut tmp = vec![0.0f32; dof];
        // Links start → node and goal → node: (node, length); eager ones checked now.
        let mut links: [Vec<(u32, f32)>; 2] = [Vec::new(), Vec::new()];
        for (w, q) in [&s32, &g32].into_iter().enumerate() {
            for (d2, o) in self.tree.knn(q, k) {
                let ok = match cache.checked[w].get(&o) {
                    Some(&ok) => ok,
                    None if self.lazy => true,
                    None => {
                        if stop.reason(self.attempts).is_some() {
                            return QueryOutcome::Stopped(
                                stop.reason(self.attempts).unwrap_or(Termination::Timeout),
                            );
                        }
                        let ok = checker.is_motion_valid32(
                            q,
                            self.node(o as usize),
                            &mut scratch,
                            &mut tmp,
                        );
                        cache.checked[w].insert(o, ok);
                        ok
                    }
                };
                if ok {
                    links[w].push((o, d2.sqrt()));
                }
            }
        }
        let direct = distance2(&s32, &g32, &self.weights).sqrt();
        loop {
            // Union-find (over unchecked edges too: a superset) rules out
            // searches that cannot succeed.
            let roots: Vec<u32> = links[1]
                .iter()
                .map(|&(o, _)| uf_find(&mut self.uf, o))
                .collect();
            let connected = links[0]
                .iter()
                .any(|&(o, _)| roots.contains(&uf_find(&mut self.uf, o)));
            if !connected {
                return QueryOutcome::NotConnected;
            }
            let (sv, gv) = (n, n + 1);
            let goal_links: HashMap<u32, f32> = links[1].iter().copied().collect();
            let this = &*self;
            let mut aborted = None;
            // The shared A* of `crate::graph`; a stop is seen through the
            // goal test (polled every 256 expansions), its "path" discarded.
            let mut polls = 0u32;
            let found = astar_indexed(
                n + 2,
                sv,
                |u| {
                    let mut out: Vec<(usize, f64)> = Vec::new();
                    if u == sv {
                        out.extend(links[0].iter().map(|&(o, l)| (o as usize, l as f64)));
                    } else if u < n {
                        for (e, o) in this.incident(u) {
                            out.push((o as usize, this.edges[e as usize].len as f64));
                        }
                        if let Some(&l) = goal_links.get(&(u as u32)) {
                            out.push((gv, l as f64));
                        }
                    }
                    out
                },
                |v| {
                    if v == gv {
                        0.0
                    } else if v == sv {
                        direct as f64
                    } else {
                        distance2(this.node(v), &g32, &this.weights).sqrt() as f64
                    }
                },
                |u| {
                    polls += 1;
                    if polls.is_multiple_of(256) {
                        aborted = stop.reason(this.attempts);
                    }
                    u == gv || aborted.is_some()
                },
            )
            .map(|r| r.path);
            if let Some(t) = aborted {
                return QueryOutcome::Stopped(t);
            }
            let Some(path) = found else {
                return QueryOutcome::NotConnected;
            };
            if self.lazy {
                // Check the path's unchecked edges in order; drop the first
                // invalid one and search again.
                let mut invalid = false;
                for w in path.windows(2) {
                    if let Some(t) = stop.reason(self.attempts) {
                        return QueryOutcome::Stopped(t);
                    }
                    let (u, v) = (w[0], w[1]);
                    if u == sv || v == gv {
                        let (side, o, q) = if u == sv { (0, v, &s32) } else { (1, u, &g32) };
                        if cache.checked[side].contains_key(&(o as u32)) {
                            continue;
                        }
                        let ok = checker.is_motion_valid32(q, self.node(o), &mut scratch, &mut tmp);
                        cache.checked[side].insert(o as u32, ok);
                        if !ok {
                            links[side].retain(|&(x, _)| x as usize != o);
                            invalid = true;
                            break;
                        }
                        continue;
                    }
                    let id = self
                        .incident(u)
                        .find(|&(_, o)| o as usize == v)
                        .map(|(e, _)| e);
                    let Some(id) = id else { continue };
                    if self.edges[id as usize].state == EdgeState::Unchecked {
                        let (a, b) = (u.min(v), u.max(v));
                        let ok = checker.is_motion_valid32(
                            &self.nodes[a * dof..(a + 1) * dof],
                            &self.nodes[b * dof..(b + 1) * dof],
                            &mut scratch,
                            &mut tmp,
                        );
                        if ok {
                            self.edges[id as usize].state = EdgeState::Valid;
                        } else {
                            self.remove_edge(id);
                            invalid = true;
                            break;
                        }
                    }
                }
                if invalid {
                    continue;
                }
            }
            let mut out = Vec::with_capacity(path.len());
            for &v in &path {
                if v == sv {
                    out.push(start.to_vec());
                } else if v == gv {
                    out.push(goal.to_vec());
                } else {
                    out.push(self.node(v).iter().map(|&x| x as f64).collect());
                }
            }
            return QueryOutcome::Found(out);
        }
    }

    /// Writes the roadmap as JSON (format in the module docs).
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let text = self.to_json();
        std::fs::write(path, text).map_err(|e| Error::io(path, e))
    }

    /// The JSON text [`Roadmap::save`] writes.
    pub fn to_json(&self) -> String {
        let file = RoadmapFile {
            format: FORMAT.into(),
            version: 1,
            dof: self.dof,
            seed: self.seed,
            attempts: self.attempts,
            lazy: self.lazy,
            connection: self.connection,
            lower: self.lower.clone(),
            upper: self.upper.clone(),
            nodes: self
                .nodes
                .chunks_exact(self.dof.max(1))
                .map(|c| c.to_vec())
                .collect(),
            edges: self
                .edges
                .iter()
                .filter(|e| !e.removed)
                .map(|e| (e.a, e.b, e.state == EdgeState::Valid))
                .collect(),
        };
        serde_json::to_string(&file).unwrap_or_default()
    }

    /// Reads a roadmap written by [`Roadmap::save`].
    pub fn load(path: impl AsRef<Path>) -> Result<Roadmap> {
        let path = path.as_ref();
        let text = crate::fileio::read_text(path)?;
        Roadmap::from_json_str(&text, &path.display().to_string())
    }

    /// Parses the JSON of [`Roadmap::to_json`]; `file` names the source in errors.
    pub fn from_json_str(text: &str, file: &str) -> Result<Roadmap> {
        let bad = |message: String| Error::Format {
            file: file.to_string(),
            message,
        };
        let f: RoadmapFile =
            serde_json::from_str(text).map_err(|e| bad(format!("roadmap: {e}")))?;
        if f.format != FORMAT || f.version != 1 {
            return Err(bad(format!(
                "format '{}' version {}: expected '{FORMAT}' version 1",
                f.format, f.version
            )));
        }
        let dof = f.dof;
        if dof == 0 || f.lower.len() != dof || f.upper.len() != dof {
            return Err(bad(format!(
                "dof {dof} with {} lower and {} upper bounds",
                f.lower.len(),
                f.upper.len()
            )));
        }
        let mut nodes = Vec::with_capacity(f.nodes.len() * dof);
        for (i, q) in f.nodes.iter().enumerate() {
            if q.len() != dof || q.iter().any(|v| !v.is_finite()) {
                return Err(bad(format!(
                    "nodes[{i}]: expected {dof} finite numbers, got {q:?}"
                )));
            }
            nodes.extend_from_slice(q);
        }
        let n = f.nodes.len();
        let mut r = Roadmap {
            dof,
            seed: f.seed,
            lazy: f.lazy,
            connection: f.connection,
            lower: f.lower,
            upper: f.upper,
            weights: vec![1.0; dof],
            attempts: f.attempts,
            work: RoadmapWork::default(),
            tree: KdTree::build(&nodes, dof, &vec![1.0; dof]),
            nodes,
            edges: Vec::new(),
            head: vec![NONE; n],
            next: Vec::new(),
            uf: (0..n as u32).collect(),
        };
        for (i, &(a, b, checked)) in f.edges.iter().enumerate() {
            if a as usize >= n || b as usize >= n || a >= b {
                return Err(bad(format!(
                    "edges[{i}]: ({a}, {b}) needs two node indices a < b < {n}"
                )));
            }
            let len = distance2(r.node(a as usize), r.node(b as usize), &r.weights).sqrt();
            let state = if checked {
                EdgeState::Valid
            } else {
                EdgeState::Unchecked
            };
            r.push_edge(a, b, len, state);
        }
        Ok(r)
    }
}

const FORMAT: &str = "armplan-roadmap";
const NONE: u32 = u32::MAX;

#[derive(Serialize, Deserialize)]
struct RoadmapFile {
    format: String,
    version: u32,
    dof: usize,
    seed: u64,
    attempts: u64,
    lazy: bool,
    connection: Connection,
    lower: Vec<f32>,
    upper: Vec<f32>,
    nodes: Vec<Vec<f32>>,
    edges: Vec<(u32, u32, bool)>,
}
