//! A* search (Hart, Nilsson & Raphael, "A Formal Basis for the Heuristic
//! Determination of Minimum Cost Paths", IEEE Trans. SSC 4(2), 1968) and
//! weighted A* (Pohl, "Heuristic search viewed as path finding in a graph",
//! Artificial Intelligence 1(3), 1970).
//!
//! Closed nodes are never reopened, which is exact for a consistent
//! heuristic (and for Dijkstra, `h = 0`) and keeps weighted A* within its
//! factor of the optimum.

use std::collections::hash_map::Entry as MapEntry;
use std::collections::{BinaryHeap, HashMap};
use std::hash::Hash;

use super::heap::Entry;
use super::{trace_parents, SearchResult};

/// A* from `start` until `is_goal` holds, over any graph given by closures.
///
/// * `successors(n)` yields `(neighbour, cost)` with finite costs `>= 0`;
/// * `heuristic(n)` estimates the cost from `n` to the nearest goal and must
///   be admissible (never larger than the true cost) — and consistent — for
///   the returned path to be optimal;
/// * returns `None` when no goal is reachable.
///
/// ```
/// use armplan::graph::astar;
///
/// // Walk the integer line from 0 to 7 in steps of +1 (cost 1) or +3 (cost 2).
/// let r = astar(0i32, |n| [(n + 1, 1.0), (n + 3, 2.0)], |n| (7 - n).max(0) as f64 * 2.0 / 3.0, |n| n == 7)
///     .unwrap();
/// assert_eq!(r.cost, 5.0); // 0 → 3 → 6 → 7
/// assert_eq!(r.path, vec![0, 3, 6, 7]);
/// ```
pub fn astar<N: Copy + Eq + Hash, IS: IntoIterator<Item = (N, f64)>>(
    start: N,
    successors: impl FnMut(N) -> IS,
    heuristic: impl FnMut(N) -> f64,
    is_goal: impl FnMut(N) -> bool,
) -> Option<SearchResult<N>> {
    weighted_astar(start, successors, heuristic, 1.0, is_goal)
}

/// Weighted A*: like [`astar`] with `f = g + weight·h`. With an admissible
/// heuristic and `weight >= 1` the path costs at most `weight` times the
/// optimum; larger weights usually expand far fewer nodes.
///
/// ```
/// use armplan::graph::weighted_astar;
///
/// let r = weighted_astar(0i32, |n| [(n + 1, 1.0)], |n| (10 - n) as f64, 2.0, |n| n == 10).unwrap();
/// assert_eq!(r.cost, 10.0);
/// ```
pub fn weighted_astar<N: Copy + Eq + Hash, IS: IntoIterator<Item = (N, f64)>>(
    start: N,
    mut successors: impl FnMut(N) -> IS,
    mut heuristic: impl FnMut(N) -> f64,
    weight: f64,
    mut is_goal: impl FnMut(N) -> bool,
) -> Option<SearchResult<N>> {
    // Node table: index per node; g, parent and closed flag per index.
    let mut index: HashMap<N, usize> = HashMap::new();
    let mut nodes: Vec<N> = vec![start];
    let mut g: Vec<f64> = vec![0.0];
    let mut parent: Vec<usize> = vec![usize::MAX];
    let mut closed: Vec<bool> = vec![false];
    index.insert(start, 0);
    let mut open = BinaryHeap::new();
    open.push(Entry {
        f: weight * heuristic(start),
        g: 0.0,
        node: 0,
    });
    let mut expansions = 0;
    while let Some(Entry { node: i, .. }) = open.pop() {
        if closed[i] {
            continue;
        }
        closed[i] = true;
        let n = nodes[i];
        if is_goal(n) {
            return Some(SearchResult {
                path: trace_parents(&parent, i)
                    .into_iter()
                    .map(|k| nodes[k])
                    .collect(),
                cost: g[i],
                expansions,
            });
        }
        expansions += 1;
        let gi = g[i];
        for (m, c) in successors(n) {
            let ng = gi + c;
            let j = match index.entry(m) {
                MapEntry::Occupied(e) => {
                    let j = *e.get();
                    if closed[j] || ng >= g[j] {
                        continue;
                    }
                    g[j] = ng;
                    parent[j] = i;
                    j
                }
                MapEntry::Vacant(e) => {
                    let j = nodes.len();
                    e.insert(j);
                    nodes.push(m);
                    g.push(ng);
                    parent.push(i);
                    closed.push(false);
                    j
                }
            };
            open.push(Entry {
                f: ng + weight * heuristic(m),
                g: ng,
                node: j,
            });
        }
    }
    None
}

/// A* over nodes `0..node_count`, with flat-vector state (no hashing): the
/// fast form for roadmaps and other explicitly indexed graphs.
///
/// `heuristic` is taken as is (multiply it yourself for weighted A*).
/// Successors outside `0..node_count` are ignored.
///
/// ```
/// use armplan::graph::astar_indexed;
///
/// let adj: Vec<Vec<(usize, f64)>> = vec![vec![(1, 2.0), (2, 5.0)], vec![(2, 1.0)], vec![]];
/// let r = astar_indexed(3, 0, |u| adj[u].iter().copied(), |_| 0.0, |u| u == 2).unwrap();
/// assert_eq!((r.path, r.cost), (vec![0, 1, 2], 3.0));
/// ```
pub fn astar_indexed<IS: IntoIterator<Item = (usize, f64)>>(
    node_count: usize,
    start: usize,
    mut successors: impl FnMut(usize) -> IS,
    mut heuristic: impl FnMut(usize) -> f64,
    mut is_goal: impl FnMut(usize) -> bool,
) -> Option<SearchResult<usize>> {
    if start >= node_count {
        return None;
    }
    let mut g = vec![f64::INFINITY; node_count];
    let mut parent = vec![usize::MAX; node_count];
    let mut closed = vec![false; node_count];
    let mut open = BinaryHeap::new();
    g[start] = 0.0;
    open.push(Entry {
        f: heuristic(start),
        g: 0.0,
        node: start,
    });
    let mut expansions = 0;
    while let Some(Entry { node: u, .. }) = open.pop() {
        if closed[u] {
            continue;
        }
        closed[u] = true;
        if is_goal(u) {
            return Some(SearchResult {
                path: trace_parents(&parent, u),
                cost: g[u],
                expansions,
            });
        }
        expansions += 1;
        let gu = g[u];
        for (v, c) in successors(u) {
            if v >= node_count || closed[v] {
                continue;
            }
            let ng = gu + c;
            if ng < g[v] {
                g[v] = ng;
                parent[v] = u;
                open.push(Entry {
                    f: ng + heuristic(v),
                    g: ng,
                    node: v,
                });
            }
        }
    }
    None
}
