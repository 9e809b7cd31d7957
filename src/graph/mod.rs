//! Weighted graphs and best-first search.
//!
//! Two layers, in the style of the `pathfinding` crate:
//!
//! * **Closure-based searches**, generic over the node type
//!   `N: Copy + Eq + Hash`: [`bfs`], [`dijkstra`], [`dijkstra_all`],
//!   [`astar`], [`weighted_astar`] and [`bidirectional_dijkstra`] take the
//!   successor function (and heuristic) as closures, so any implicit graph —
//!   a topological map, a roadmap, a lattice — can be searched without
//!   building a graph type.
//! * **Index-based searches** for graphs whose nodes are `0..n`:
//!   [`astar_indexed`] and [`dijkstra_indexed`] keep their state in flat
//!   vectors instead of hash maps (several times faster), and [`Graph`] — an
//!   adjacency-list graph, directed or undirected — exposes all algorithms as
//!   methods that check their arguments and return typed errors.
//!
//! Costs are `f64` and must be non-negative (and finite); a heuristic must be
//! *admissible* (never above the true remaining cost) for A* to return an
//! optimal path, and *consistent* (`h(u) <= c(u, v) + h(v)`) for the first
//! expansion of every node to be final, which these implementations assume
//! (they do not reopen closed nodes). Every search reports the path, its cost
//! and the number of node expansions.
//!
//! Graph files for the CLI (`armplan graph`) are read by [`NamedGraph`];
//! [`UnionFind`] tracks connected components (e.g. of a roadmap).

mod astar;
mod bfs;
mod bidirectional;
mod dijkstra;
mod file;
mod heap;
mod union_find;

pub use astar::{astar, astar_indexed, weighted_astar};
pub use bfs::bfs;
pub use bidirectional::bidirectional_dijkstra;
pub use dijkstra::{dijkstra, dijkstra_all, dijkstra_indexed, ShortestPathTree, ShortestPaths};
pub use file::NamedGraph;
pub use union_find::UnionFind;

use crate::{Error, Result};

/// What a successful search returns.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchResult<N> {
    /// The nodes from start to goal, both included.
    pub path: Vec<N>,
    /// Sum of the edge costs along `path`.
    pub cost: f64,
    /// Nodes taken off the open list and expanded.
    pub expansions: usize,
}

/// A weighted graph on nodes `0..node_count()`, stored as adjacency lists.
///
/// Undirected graphs store each edge in both lists. Directed graphs also keep
/// the reverse lists, which [`Graph::bidirectional_dijkstra`] needs.
///
/// ```
/// use armplan::graph::Graph;
///
/// let mut g = Graph::undirected(4);
/// g.add_edge(0, 1, 1.0)?;
/// g.add_edge(1, 3, 1.0)?;
/// g.add_edge(0, 2, 1.5)?;
/// g.add_edge(2, 3, 1.0)?;
/// let r = g.dijkstra(0, 3)?;
/// assert_eq!(r.path, vec![0, 1, 3]);
/// assert_eq!(r.cost, 2.0);
/// # Ok::<(), armplan::Error>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct Graph {
    directed: bool,
    out: Vec<Vec<(usize, f64)>>,
    inc: Vec<Vec<(usize, f64)>>,
    edges: usize,
}

impl Graph {
    /// An undirected graph with `n` nodes and no edges.
    pub fn undirected(n: usize) -> Self {
        Self::with_nodes(n, false)
    }

    /// A directed graph with `n` nodes and no edges.
    pub fn directed(n: usize) -> Self {
        Self::with_nodes(n, true)
    }

    /// A graph with `n` nodes and no edges, directed or not.
    pub fn with_nodes(n: usize, directed: bool) -> Self {
        Graph {
            directed,
            out: vec![Vec::new(); n],
            inc: if directed {
                vec![Vec::new(); n]
            } else {
                Vec::new()
            },
            edges: 0,
        }
    }

    /// Whether edges are one-way.
    pub fn is_directed(&self) -> bool {
        self.directed
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.out.len()
    }

    /// Number of edges added (an undirected edge counts once).
    pub fn edge_count(&self) -> usize {
        self.edges
    }

    /// Adds a node without edges and returns its index.
    pub fn add_node(&mut self) -> usize {
        self.out.push(Vec::new());
        if self.directed {
            self.inc.push(Vec::new());
        }
        self.out.len() - 1
    }

    /// Adds an edge `from → to` (both ways when undirected).
    ///
    /// Fails with [`Error::InvalidArgument`] when a node is out of range or
    /// the cost is negative, NaN or infinite.
    pub fn add_edge(&mut self, from: usize, to: usize, cost: f64) -> Result<()> {
        self.check_node(from, "edge source")?;
        self.check_node(to, "edge target")?;
        if !(cost.is_finite() && cost >= 0.0) {
            return Err(Error::InvalidArgument {
                what: format!("cost of edge {from} -> {to}"),
                value: cost.to_string(),
                reason: "edge costs must be finite and non-negative".into(),
            });
        }
        self.out[from].push((to, cost));
        if self.directed {
            self.inc[to].push((from, cost));
        } else if from != to {
            self.out[to].push((from, cost));
        }
        self.edges += 1;
        Ok(())
    }

    /// The edges leaving `u` as `(neighbour, cost)` (empty when out of range).
    pub fn successors(&self, u: usize) -> &[(usize, f64)] {
        self.out.get(u).map_or(&[], |v| v.as_slice())
    }

    /// The edges entering `u` as `(neighbour, cost)` (empty when out of range).
    pub fn predecessors(&self, u: usize) -> &[(usize, f64)] {
        if self.directed {
            self.inc.get(u).map_or(&[], |v| v.as_slice())
        } else {
            self.successors(u)
        }
    }

    fn check_node(&self, u: usize, what: &str) -> Result<()> {
        if u < self.node_count() {
            Ok(())
        } else {
            Err(Error::IndexOutOfRange {
                what: what.into(),
                index: u,
                len: self.node_count(),
                of: "the graph (nodes)".into(),
            })
        }
    }

    fn no_path(from: usize, to: usize) -> Error {
        Error::NoPath {
            from: format!("node {from}"),
            to: format!("node {to}"),
        }
    }

    /// Why a cost search found nothing: [`Error::CostOverflow`] when `to` is
    /// reachable from `from` (so every path's cost summed to infinity),
    /// else [`Error::NoPath`].
    fn unreached(&self, from: usize, to: usize) -> Error {
        let reachable = bfs(
            from,
            |u| self.successors(u).iter().map(|e| e.0),
            |u| u == to,
        )
        .is_some();
        if reachable {
            Error::CostOverflow {
                from: format!("node {from}"),
                to: format!("node {to}"),
            }
        } else {
            Self::no_path(from, to)
        }
    }

    /// Cost of a path given as a node sequence (the cheapest parallel edge
    /// is taken between consecutive nodes); `None` when two consecutive nodes
    /// are not joined by an edge.
    pub fn path_cost(&self, path: &[usize]) -> Option<f64> {
        let mut total = 0.0;
        for w in path.windows(2) {
            let c = self
                .successors(w[0])
                .iter()
                .filter(|e| e.0 == w[1])
                .map(|e| e.1)
                .fold(f64::INFINITY, f64::min);
            if !c.is_finite() {
                return None;
            }
            total += c;
        }
        Some(total)
    }

    /// Fewest-edges path from `from` to `to` (breadth-first); `cost` is the
    /// sum of the edge weights along that path ([`Error::CostOverflow`] when
    /// that sum overflows `f64`).
    pub fn bfs(&self, from: usize, to: usize) -> Result<SearchResult<usize>> {
        self.check_node(from, "start node")?;
        self.check_node(to, "goal node")?;
        let mut r = bfs(
            from,
            |u| self.successors(u).iter().map(|e| e.0),
            |u| u == to,
        )
        .ok_or_else(|| Self::no_path(from, to))?;
        r.cost = self.path_cost(&r.path).unwrap_or(f64::NAN);
        if r.cost == f64::INFINITY {
            return Err(Error::CostOverflow {
                from: format!("node {from}"),
                to: format!("node {to}"),
            });
        }
        Ok(r)
    }

    /// Cheapest path from `from` to `to` by Dijkstra's algorithm.
    pub fn dijkstra(&self, from: usize, to: usize) -> Result<SearchResult<usize>> {
        self.astar(from, to, |_| 0.0)
    }

    /// Cheapest-path distances from `source` to every node.
    pub fn dijkstra_all(&self, source: usize) -> Result<ShortestPathTree> {
        self.check_node(source, "source node")?;
        Ok(dijkstra_indexed(self.node_count(), source, |u| {
            self.successors(u).iter().copied()
        }))
    }

    /// Cheapest path by A* with the heuristic `h(node)` = estimated cost from
    /// the node to `to`. `h` must be admissible for the result to be optimal.
    pub fn astar(
        &self,
        from: usize,
        to: usize,
        h: impl FnMut(usize) -> f64,
    ) -> Result<SearchResult<usize>> {
        self.weighted_astar(from, to, h, 1.0)
    }

    /// Weighted A*: `f = g + weight·h`. With an admissible `h` the cost is at
    /// most `weight` times the optimum; `weight` must be ≥ 1.
    ///
    /// Errors: [`Error::NoPath`] when `to` is not reachable from `from`,
    /// [`Error::CostOverflow`] when it is but every path's cost sums past
    /// `f64::MAX` (these searches, [`Graph::dijkstra`] and
    /// [`Graph::bidirectional_dijkstra`] never call such a goal unreachable).
    pub fn weighted_astar(
        &self,
        from: usize,
        to: usize,
        mut h: impl FnMut(usize) -> f64,
        weight: f64,
    ) -> Result<SearchResult<usize>> {
        self.check_node(from, "start node")?;
        self.check_node(to, "goal node")?;
        check_weight(weight)?;
        astar_indexed(
            self.node_count(),
            from,
            |u| self.successors(u).iter().copied(),
            |u| weight * h(u),
            |u| u == to,
        )
        .ok_or_else(|| self.unreached(from, to))
    }

    /// Cheapest path by Dijkstra's algorithm run from both ends at once.
    pub fn bidirectional_dijkstra(&self, from: usize, to: usize) -> Result<SearchResult<usize>> {
        self.check_node(from, "start node")?;
        self.check_node(to, "goal node")?;
        bidirectional_dijkstra(
            from,
            to,
            |u| self.successors(u).iter().copied(),
            |u| self.predecessors(u).iter().copied(),
        )
        .ok_or_else(|| self.unreached(from, to))
    }
}

/// The path from the root to `last` along `parent` links (`usize::MAX`
/// marks the root), root first.
pub(crate) fn trace_parents(parent: &[usize], last: usize) -> Vec<usize> {
    let mut path = vec![last];
    let mut k = last;
    while parent[k] != usize::MAX {
        k = parent[k];
        path.push(k);
    }
    path.reverse();
    path
}

pub(crate) fn check_weight(weight: f64) -> Result<()> {
    if weight.is_finite() && weight >= 1.0 {
        Ok(())
    } else {
        Err(Error::InvalidArgument {
            what: "heuristic weight".into(),
            value: weight.to_string(),
            reason: "weighted A* needs a finite weight >= 1".into(),
        })
    }
}
