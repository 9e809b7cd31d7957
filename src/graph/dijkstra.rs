//! Dijkstra's algorithm (E. W. Dijkstra, "A note on two problems in
//! connexion with graphs", Numerische Mathematik 1, 1959): to one goal, or
//! from one source to every reachable node.

use std::collections::{BinaryHeap, HashMap};
use std::hash::Hash;

use super::heap::Entry;
use super::{astar, SearchResult};

/// Cheapest path from `start` to the first node where `is_goal` holds.
/// Edge costs must be finite and non-negative. `None` when unreachable.
///
/// ```
/// use armplan::graph::dijkstra;
///
/// let edges = |n: char| match n {
///     'a' => vec![('b', 7.0), ('c', 9.0), ('f', 14.0)],
///     'c' => vec![('f', 2.0), ('d', 11.0)],
///     'f' => vec![('e', 9.0)],
///     _ => vec![],
/// };
/// let r = dijkstra('a', edges, |n| n == 'e').unwrap();
/// assert_eq!(r.path, vec!['a', 'c', 'f', 'e']);
/// assert_eq!(r.cost, 20.0);
/// ```
pub fn dijkstra<N, FS, IS, FG>(start: N, successors: FS, is_goal: FG) -> Option<SearchResult<N>>
where
    N: Copy + Eq + Hash,
    FS: FnMut(N) -> IS,
    IS: IntoIterator<Item = (N, f64)>,
    FG: FnMut(N) -> bool,
{
    astar(start, successors, |_| 0.0, is_goal)
}

/// Single-source cheapest-path distances over a closure-defined graph.
#[derive(Debug, Clone)]
pub struct ShortestPaths<N: Copy + Eq + Hash> {
    /// The source.
    pub source: N,
    /// Distance of every reachable node (the source has 0).
    pub dist: HashMap<N, f64>,
    /// Predecessor on a cheapest path, for every reachable node but the source.
    pub parent: HashMap<N, N>,
}

impl<N: Copy + Eq + Hash> ShortestPaths<N> {
    /// The cheapest path from the source to `target`, or `None` if unreachable.
    pub fn path_to(&self, target: N) -> Option<Vec<N>> {
        self.dist.get(&target)?;
        let mut path = vec![target];
        let mut n = target;
        while let Some(&p) = self.parent.get(&n) {
            path.push(p);
            n = p;
        }
        path.reverse();
        Some(path)
    }
}

/// Dijkstra from `source` to every reachable node.
///
/// ```
/// use armplan::graph::dijkstra_all;
///
/// let sp = dijkstra_all(0u32, |n| if n < 5 { vec![(n + 1, 2.0)] } else { vec![] });
/// assert_eq!(sp.dist[&5], 10.0);
/// assert_eq!(sp.path_to(3), Some(vec![0, 1, 2, 3]));
/// ```
pub fn dijkstra_all<N, FS, IS>(source: N, mut successors: FS) -> ShortestPaths<N>
where
    N: Copy + Eq + Hash,
    FS: FnMut(N) -> IS,
    IS: IntoIterator<Item = (N, f64)>,
{
    let mut nodes = vec![source];
    let mut index: HashMap<N, usize> = HashMap::from([(source, 0)]);
    let mut g = vec![0.0];
    let mut parent = vec![usize::MAX];
    let mut closed = vec![false];
    let mut open = BinaryHeap::from([Entry {
        f: 0.0,
        g: 0.0,
        node: 0,
    }]);
    while let Some(Entry { node: i, .. }) = open.pop() {
        if closed[i] {
            continue;
        }
        closed[i] = true;
        let gi = g[i];
        for (m, c) in successors(nodes[i]) {
            let ng = gi + c;
            let j = match index.get(&m) {
                Some(&j) => {
                    if closed[j] || ng >= g[j] {
                        continue;
                    }
                    g[j] = ng;
                    parent[j] = i;
                    j
                }
                None => {
                    let j = nodes.len();
                    index.insert(m, j);
                    nodes.push(m);
                    g.push(ng);
                    parent.push(i);
                    closed.push(false);
                    j
                }
            };
            open.push(Entry {
                f: ng,
                g: ng,
                node: j,
            });
        }
    }
    let dist = nodes.iter().zip(&g).map(|(&n, &d)| (n, d)).collect();
    let parent = nodes
        .iter()
        .zip(&parent)
        .filter(|(_, &p)| p != usize::MAX)
        .map(|(&n, &p)| (n, nodes[p]))
        .collect();
    ShortestPaths {
        source,
        dist,
        parent,
    }
}

/// Single-source cheapest-path distances on nodes `0..n`.
#[derive(Debug, Clone, PartialEq)]
pub struct ShortestPathTree {
    /// The source.
    pub source: usize,
    /// Distance per node; `f64::INFINITY` when unreachable.
    pub dist: Vec<f64>,
    /// Predecessor per node on a cheapest path; `usize::MAX` for the source
    /// and for unreachable nodes.
    pub parent: Vec<usize>,
}

impl ShortestPathTree {
    /// The cheapest path from the source to `target`, or `None` if unreachable.
    pub fn path_to(&self, target: usize) -> Option<Vec<usize>> {
        if !self.dist.get(target)?.is_finite() {
            return None;
        }
        Some(super::trace_parents(&self.parent, target))
    }
}

/// Dijkstra from `source` over nodes `0..node_count` with flat-vector state.
/// Successors outside the range are ignored.
///
/// ```
/// use armplan::graph::dijkstra_indexed;
///
/// let adj = vec![vec![(1, 4.0), (2, 1.0)], vec![(3, 1.0)], vec![(1, 2.0)], vec![]];
/// let t = dijkstra_indexed(4, 0, |u| adj[u].clone());
/// assert_eq!(t.dist, vec![0.0, 3.0, 1.0, 4.0]);
/// assert_eq!(t.path_to(3), Some(vec![0, 2, 1, 3]));
/// ```
pub fn dijkstra_indexed<FS, IS>(
    node_count: usize,
    source: usize,
    mut successors: FS,
) -> ShortestPathTree
where
    FS: FnMut(usize) -> IS,
    IS: IntoIterator<Item = (usize, f64)>,
{
    let mut dist = vec![f64::INFINITY; node_count];
    let mut parent = vec![usize::MAX; node_count];
    let mut closed = vec![false; node_count];
    let mut open = BinaryHeap::new();
    if source < node_count {
        dist[source] = 0.0;
        open.push(Entry {
            f: 0.0,
            g: 0.0,
            node: source,
        });
    }
    while let Some(Entry { node: u, .. }) = open.pop() {
        if closed[u] {
            continue;
        }
        closed[u] = true;
        let du = dist[u];
        for (v, c) in successors(u) {
            if v >= node_count || closed[v] {
                continue;
            }
            let nd = du + c;
            if nd < dist[v] {
                dist[v] = nd;
                parent[v] = u;
                open.push(Entry {
                    f: nd,
                    g: nd,
                    node: v,
                });
            }
        }
    }
    ShortestPathTree {
        source,
        dist,
        parent,
    }
}
