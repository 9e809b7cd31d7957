//! A probabilistic roadmap (Kavraki, Švestka, Latombe & Overmars,
//! "Probabilistic roadmaps for path planning in high-dimensional
//! configuration spaces", IEEE T-RA 1996): built once, queried many times,
//! saved to and loaded from a file.
//!
//! Nodes are stored flat (`Vec<f32>`, stride = dof), edges as index pairs
//! with their length and whether they were checked, plus per-node adjacency
//! (intrusive lists of half-edges in two flat arrays, so a large roadmap is
//! a handful of allocations, quick to build and to drop) and a union-find of
//! the components ([`crate::graph::UnionFind`]).
//!
//! This module holds the types and the graph's bookkeeping; construction is
//! in `build.rs`, queries in `query.rs`, the file in `file.rs`.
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

mod build;
mod file;
mod query;

use serde::{Deserialize, Serialize};

use crate::graph::UnionFind;
use crate::nn::KdTree;
use crate::space::{JointSpace, Space32};

pub(crate) use query::{QueryCache, QueryOutcome};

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

/// A roadmap: nodes, edges, adjacency. See the module docs.
#[derive(Debug, Clone)]
pub struct Roadmap {
    dof: usize,
    seed: u64,
    lazy: bool,
    connection: Connection,
    /// The space in f32: the box samples come from, the metric.
    space: Space32,
    attempts: u64,
    work: RoadmapWork,
    nodes: Vec<f32>,
    edges: Vec<Edge>,
    /// First half-edge of each node's list (`NONE` when empty); half-edge
    /// `2e` belongs to edge `e`'s end `a`, `2e + 1` to its end `b`.
    head: Vec<u32>,
    /// Next half-edge in the same node's list.
    next: Vec<u32>,
    /// Connected components, over unchecked edges too.
    uf: UnionFind,
    tree: KdTree,
}

/// The end of a half-edge list.
const NONE: u32 = u32::MAX;

impl Roadmap {
    /// An empty roadmap over `space`'s bounds.
    pub fn empty(space: &JointSpace, connection: Connection, lazy: bool, seed: u64) -> Roadmap {
        let space = Space32::of(space);
        let tree = KdTree::build(&[], space.dim(), space.weights());
        Roadmap {
            dof: space.dim(),
            seed,
            lazy,
            connection,
            space,
            attempts: 0,
            work: RoadmapWork::default(),
            nodes: Vec::new(),
            edges: Vec::new(),
            head: Vec::new(),
            next: Vec::new(),
            uf: UnionFind::default(),
            tree,
        }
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
        self.uf.union(a as usize, b as usize);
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
}
