//! A small A* (Hart, Nilsson & Raphael, "A formal basis for the heuristic
//! determination of minimum cost paths", IEEE TSSC 1968) over a roadmap's
//! adjacency, with a binary heap and the Euclidean joint-space heuristic.
//!
//! Private to the PRM family and to be replaced by the shared `src/graph`
//! A*/Dijkstra search when that module lands (DESIGN.md: "A PRM roadmap
//! query and a grid query use the same A*/Dijkstra code").

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Heap entry: smallest `f` first, then smallest node (deterministic ties).
#[derive(Debug, Clone, Copy)]
struct Open {
    f: f64,
    node: usize,
}

impl PartialEq for Open {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Open {
    fn cmp(&self, o: &Self) -> Ordering {
        // Reversed: BinaryHeap is a max-heap.
        o.f.total_cmp(&self.f).then(o.node.cmp(&self.node))
    }
}

/// Shortest path from `start` to `goal` over nodes `0..n`.
///
/// `successors(u, out)` appends `(v, cost)` pairs with non-negative, finite
/// costs; `h(v)` must be admissible (never above the true remaining cost) —
/// the straight-line joint-space distance is, for edges costed by their
/// length. `abort()` is polled every 256 expansions; when it returns `true`
/// the search gives up (`None`). Returns the node sequence, start first.
pub(crate) fn astar(
    n: usize,
    start: usize,
    goal: usize,
    mut successors: impl FnMut(usize, &mut Vec<(usize, f64)>),
    h: impl Fn(usize) -> f64,
    mut abort: impl FnMut() -> bool,
) -> Option<Vec<usize>> {
    if start >= n || goal >= n {
        return None;
    }
    let mut g = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    let mut closed = vec![false; n];
    let mut heap = BinaryHeap::new();
    let mut succ = Vec::new();
    g[start] = 0.0;
    heap.push(Open {
        f: h(start),
        node: start,
    });
    let mut expanded = 0u64;
    while let Some(Open { node: u, .. }) = heap.pop() {
        if closed[u] {
            continue;
        }
        if u == goal {
            let mut path = vec![goal];
            let mut k = goal;
            while k != start {
                k = parent[k];
                path.push(k);
            }
            path.reverse();
            return Some(path);
        }
        closed[u] = true;
        expanded += 1;
        if expanded.is_multiple_of(256) && abort() {
            return None;
        }
        succ.clear();
        successors(u, &mut succ);
        for &(v, c) in &succ {
            if v >= n || closed[v] {
                continue;
            }
            let tentative = g[u] + c;
            if tentative < g[v] {
                g[v] = tentative;
                parent[v] = u;
                heap.push(Open {
                    f: tentative + h(v),
                    node: v,
                });
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_shortest_path() {
        // 0 -1- 1 -1- 3, 0 -5- 3, 0 -1- 2 -1- 3 (tie broken by the smaller node).
        let edges = [
            (0, 1, 1.0),
            (1, 3, 1.0),
            (0, 3, 5.0),
            (0, 2, 1.0),
            (2, 3, 1.0),
        ];
        let succ = |u: usize, out: &mut Vec<(usize, f64)>| {
            for &(a, b, c) in &edges {
                if a == u {
                    out.push((b, c));
                } else if b == u {
                    out.push((a, c));
                }
            }
        };
        let p = astar(5, 0, 3, succ, |_| 0.0, || false).unwrap();
        assert_eq!(p, vec![0, 1, 3]);
        assert_eq!(astar(5, 0, 4, succ, |_| 0.0, || false), None);
        assert_eq!(astar(5, 2, 2, succ, |_| 0.0, || false), Some(vec![2]));
    }
}
