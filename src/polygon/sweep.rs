//! The vertical sweep that the cell decompositions share: the map's
//! non-vertical edges, the free trapezoids of every slab between two
//! consecutive event lines, and which trapezoids of neighbouring slabs
//! touch. [`super::CellDecomposition`] and [`super::Boustrophedon`] differ
//! only in which touching trapezoids they merge into one cell.
//!
//! Vertical lines through every obstacle vertex and every crossing of two
//! edges (grown pieces overlap) cut the box into slabs; inside a slab no
//! edge starts, ends or crosses another, so the edges that span it are
//! ordered bottom to top and every free interval between two consecutive
//! ones is a trapezoid. The sweep costs O(e²) for e edges (the crossings)
//! plus O(e log e) per slab.

use super::{Point, PolygonMap};
use crate::graph::UnionFind;

/// A non-vertical line piece (`a.0 < b.0`): an obstacle edge or the box's
/// bottom / top.
#[derive(Debug, Clone, Copy)]
pub(super) struct Edge {
    pub a: Point,
    pub b: Point,
}

impl Edge {
    /// The edge's height at `x` (its end points exactly at their x).
    pub fn y(&self, x: f64) -> f64 {
        if x == self.a.0 {
            return self.a.1;
        }
        if x == self.b.0 {
            return self.b.1;
        }
        let t = (x - self.a.0) / (self.b.0 - self.a.0);
        self.a.1 + t * (self.b.1 - self.a.1)
    }
}

/// One free trapezoid of a slab: `x0 ≤ x ≤ x1` between edges `lo` and `hi`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Trap {
    pub x0: f64,
    pub x1: f64,
    pub lo: usize,
    pub hi: usize,
}

/// Two trapezoids of neighbouring slabs whose vertical sides overlap in a
/// segment of positive length: `left` ends at `x` where `right` begins;
/// `y` is the middle of the shared segment.
#[derive(Debug, Clone, Copy)]
pub(super) struct Touch {
    pub left: usize,
    pub right: usize,
    pub x: f64,
    pub y: f64,
}

/// The result of the sweep.
#[derive(Debug, Clone)]
pub(super) struct Sweep {
    pub edges: Vec<Edge>,
    pub traps: Vec<Trap>,
    pub touch: Vec<Touch>,
    /// Per trapezoid, how many trapezoids touch its right side.
    pub right_count: Vec<usize>,
    /// Per trapezoid, how many trapezoids touch its left side.
    pub left_count: Vec<usize>,
}

impl Sweep {
    /// Sweeps the free space of `map`.
    pub fn new(map: &PolygonMap) -> Self {
        let [x0, y0, x1, y1] = map.bounds();
        let mut edges = vec![
            Edge {
                a: (x0, y0),
                b: (x1, y0),
            },
            Edge {
                a: (x0, y1),
                b: (x1, y1),
            },
        ];
        for o in map.obstacles() {
            for (a, b) in o.edges() {
                if a.0 != b.0 {
                    let (a, b) = if a.0 < b.0 { (a, b) } else { (b, a) };
                    edges.push(Edge { a, b });
                }
            }
        }
        let mut xs = vec![x0, x1];
        for o in map.obstacles() {
            for (a, _) in o.edges() {
                xs.push(a.0);
            }
        }
        for i in 0..edges.len() {
            for j in i + 1..edges.len() {
                if let Some(x) = crossing_x(&edges[i], &edges[j]) {
                    xs.push(x);
                }
            }
        }
        xs.retain(|&x| x >= x0 && x <= x1);
        xs.sort_by(f64::total_cmp);
        xs.dedup();
        let mut traps = Vec::new();
        // Trapezoids per slab, bottom to top.
        let mut slabs: Vec<Vec<usize>> = Vec::new();
        for w in xs.windows(2) {
            let (xa, xb) = (w[0], w[1]);
            let xm = 0.5 * (xa + xb);
            let mut span: Vec<(f64, usize)> = edges
                .iter()
                .enumerate()
                .filter(|(_, e)| e.a.0 <= xa && e.b.0 >= xb)
                .map(|(k, e)| (e.y(xm), k))
                .filter(|&(y, _)| y >= y0 && y <= y1)
                .collect();
            span.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut slab = Vec::new();
            for p in span.windows(2) {
                let ((ya, lo), (yb, hi)) = (p[0], p[1]);
                if yb > ya && map.is_free((xm, 0.5 * (ya + yb))) {
                    slab.push(traps.len());
                    traps.push(Trap {
                        x0: xa,
                        x1: xb,
                        lo,
                        hi,
                    });
                }
            }
            slabs.push(slab);
        }
        let interval = |t: &Trap, x: f64| (edges[t.lo].y(x), edges[t.hi].y(x));
        let mut touch = Vec::new();
        for s in 0..slabs.len().saturating_sub(1) {
            for &i in &slabs[s] {
                for &j in &slabs[s + 1] {
                    let x = traps[i].x1;
                    let (a0, a1) = interval(&traps[i], x);
                    let (b0, b1) = interval(&traps[j], x);
                    let (lo, hi) = (a0.max(b0), a1.min(b1));
                    if hi > lo {
                        touch.push(Touch {
                            left: i,
                            right: j,
                            x,
                            y: 0.5 * (lo + hi),
                        });
                    }
                }
            }
        }
        let mut right_count = vec![0usize; traps.len()];
        let mut left_count = vec![0usize; traps.len()];
        for t in &touch {
            right_count[t.left] += 1;
            left_count[t.right] += 1;
        }
        Sweep {
            edges,
            traps,
            touch,
            right_count,
            left_count,
        }
    }

    /// The cells of the touching pairs that `merge` accepts: per trapezoid
    /// its cell, and per cell its trapezoids (in the order of their slabs,
    /// left to right).
    pub fn group(&self, merge: impl Fn(&Touch) -> bool) -> (Vec<usize>, Vec<Vec<usize>>) {
        let n = self.traps.len();
        let mut uf = UnionFind::new(n);
        for t in &self.touch {
            if merge(t) {
                uf.union(t.left, t.right);
            }
        }
        let mut id = vec![usize::MAX; n];
        let mut cells: Vec<Vec<usize>> = Vec::new();
        let mut cell_of = vec![0; n];
        for (t, c) in cell_of.iter_mut().enumerate() {
            let r = uf.find(t).unwrap_or(t);
            if id[r] == usize::MAX {
                id[r] = cells.len();
                cells.push(Vec::new());
            }
            *c = id[r];
            cells[id[r]].push(t);
        }
        (cell_of, cells)
    }

    /// The trapezoid holding `p` (closed), if any.
    pub fn locate(&self, p: Point) -> Option<usize> {
        self.traps.iter().position(|t| {
            p.0 >= t.x0
                && p.0 <= t.x1
                && p.1 >= self.edges[t.lo].y(p.0)
                && p.1 <= self.edges[t.hi].y(p.0)
        })
    }
}

/// The x of a proper crossing of two edges, if they cross.
fn crossing_x(e: &Edge, f: &Edge) -> Option<f64> {
    use super::geometry::orient;
    let (o1, o2) = (orient(e.a, e.b, f.a), orient(e.a, e.b, f.b));
    let (o3, o4) = (orient(f.a, f.b, e.a), orient(f.a, f.b, e.b));
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        let t = o3 / (o3 - o4);
        Some(e.a.0 + t * (e.b.0 - e.a.0))
    } else {
        None
    }
}
