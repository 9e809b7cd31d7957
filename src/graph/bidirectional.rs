//! Bidirectional Dijkstra (I. Pohl, "Bi-directional search", Machine
//! Intelligence 6, 1971): a forward search from the start and a backward
//! search from the goal, stopped when the two smallest open keys together
//! reach the best meeting cost found (Goldberg & Harrelson's criterion).

use std::collections::{BinaryHeap, HashMap};
use std::hash::Hash;

use super::heap::Entry;
use super::SearchResult;

struct Side<N> {
    nodes: Vec<N>,
    index: HashMap<N, usize>,
    g: Vec<f64>,
    parent: Vec<usize>,
    closed: Vec<bool>,
    open: BinaryHeap<Entry>,
}

impl<N: Copy + Eq + Hash> Side<N> {
    fn new(root: N) -> Self {
        Side {
            nodes: vec![root],
            index: HashMap::from([(root, 0)]),
            g: vec![0.0],
            parent: vec![usize::MAX],
            closed: vec![false],
            open: BinaryHeap::from([Entry {
                f: 0.0,
                g: 0.0,
                node: 0,
            }]),
        }
    }

    fn top(&mut self) -> f64 {
        while let Some(e) = self.open.peek() {
            if self.closed[e.node] {
                self.open.pop();
            } else {
                return e.f;
            }
        }
        f64::INFINITY
    }

    fn dist(&self, n: &N) -> Option<f64> {
        self.index.get(n).map(|&i| self.g[i])
    }

    fn chain(&self, n: N) -> Vec<N> {
        let mut out = vec![n];
        let mut i = self.index[&n];
        while self.parent[i] != usize::MAX {
            i = self.parent[i];
            out.push(self.nodes[i]);
        }
        out
    }
}

/// Cheapest path from `start` to `goal` by searching from both ends.
///
/// `successors(n)` yields the edges leaving `n`, `predecessors(n)` the edges
/// entering `n` (for an undirected graph, the same closure twice), each as
/// `(neighbour, cost)` with finite costs `>= 0`. `None` when unreachable.
///
/// ```
/// use armplan::graph::bidirectional_dijkstra;
///
/// let next = |n: i64| [(n + 1, 1.0), (n - 1, 1.0)];
/// let r = bidirectional_dijkstra(0, 6, next, next).unwrap();
/// assert_eq!(r.cost, 6.0);
/// assert_eq!(r.path, (0..=6).collect::<Vec<_>>());
/// ```
pub fn bidirectional_dijkstra<
    N: Copy + Eq + Hash,
    IS: IntoIterator<Item = (N, f64)>,
    IP: IntoIterator<Item = (N, f64)>,
>(
    start: N,
    goal: N,
    mut successors: impl FnMut(N) -> IS,
    mut predecessors: impl FnMut(N) -> IP,
) -> Option<SearchResult<N>> {
    if start == goal {
        return Some(SearchResult {
            path: vec![start],
            cost: 0.0,
            expansions: 0,
        });
    }
    let mut fw = Side::new(start);
    let mut bw = Side::new(goal);
    let mut best = f64::INFINITY;
    let mut meet: Option<N> = None;
    let mut expansions = 0;
    loop {
        let (tf, tb) = (fw.top(), bw.top());
        if tf + tb >= best || (tf.is_infinite() && tb.is_infinite()) {
            break;
        }
        let forward = tf <= tb;
        let (side, other) = if forward {
            (&mut fw, &bw)
        } else {
            (&mut bw, &fw)
        };
        let Some(Entry { node: i, .. }) = side.open.pop() else {
            break;
        };
        side.closed[i] = true;
        expansions += 1;
        let n = side.nodes[i];
        let gi = side.g[i];
        let edges: Vec<(N, f64)> = if forward {
            successors(n).into_iter().collect()
        } else {
            predecessors(n).into_iter().collect()
        };
        for (m, c) in edges {
            let ng = gi + c;
            let j = match side.index.get(&m) {
                Some(&j) => {
                    if side.closed[j] || ng >= side.g[j] {
                        continue;
                    }
                    side.g[j] = ng;
                    side.parent[j] = i;
                    j
                }
                None => {
                    let j = side.nodes.len();
                    side.index.insert(m, j);
                    side.nodes.push(m);
                    side.g.push(ng);
                    side.parent.push(i);
                    side.closed.push(false);
                    j
                }
            };
            side.open.push(Entry {
                f: ng,
                g: ng,
                node: j,
            });
            if let Some(d) = other.dist(&m) {
                if ng + d < best {
                    best = ng + d;
                    meet = Some(m);
                }
            }
        }
    }
    let m = meet?;
    let mut path = fw.chain(m);
    path.reverse();
    let back = bw.chain(m);
    path.extend_from_slice(&back[1..]);
    Some(SearchResult {
        path,
        cost: best,
        expansions,
    })
}
