//! Trapezoidal (vertical) cell decomposition (J.-C. Latombe, *Robot Motion
//! Planning*, 1991, ch. 5; M. de Berg et al., *Computational Geometry*,
//! 3rd ed., 2008, ch. 6), built by a plain sweep.
//!
//! Vertical lines through every obstacle vertex and every crossing of two
//! edges (grown pieces overlap) cut the box into slabs; inside a slab no
//! edge starts, ends or crosses another, so the edges that span it are
//! ordered bottom to top and every free interval between two consecutive
//! ones is a trapezoid. A trapezoid and its neighbour across a slab line
//! merge when they lie between the same two edges and touch nothing else
//! there, which leaves the vertical decomposition: each cell bounded by two
//! edges (or the box) and two vertical extensions. The roadmap joins the
//! midpoints of the vertical segments two cells share, within each cell
//! (a trapezoid is convex, so these legs are free); start and goal join the
//! midpoints of their own cell. A* ([`crate::graph::astar_indexed`]) finds
//! the shortest path on it: a free path, not the shortest in the plane.
//! The sweep costs O(e²) for e edges (the crossings) plus O(e) per slab.

use super::geometry::dist;
use super::{Point, PolygonMap, PolygonPath};
use crate::graph::UnionFind;
use crate::Result;

/// A non-vertical line piece: an obstacle edge or the box's bottom / top.
#[derive(Debug, Clone, Copy)]
struct Edge {
    a: Point,
    b: Point,
}

impl Edge {
    fn y(&self, x: f64) -> f64 {
        let t = (x - self.a.0) / (self.b.0 - self.a.0);
        self.a.1 + t * (self.b.1 - self.a.1)
    }
}

/// One trapezoid of a slab.
#[derive(Debug, Clone, Copy)]
struct Trap {
    x0: f64,
    x1: f64,
    lo: usize,
    hi: usize,
}

/// The vertical decomposition of a map's free space.
#[derive(Debug, Clone)]
pub struct CellDecomposition {
    edges: Vec<Edge>,
    traps: Vec<Trap>,
    /// Cell (merged group) of each trapezoid.
    cell_of: Vec<usize>,
    /// Per cell, its trapezoids.
    cells: Vec<Vec<usize>>,
    /// Shared boundary segments: `(cell a, cell b, midpoint)`.
    portals: Vec<(usize, usize, Point)>,
}

impl CellDecomposition {
    /// Decomposes the free space of `map`.
    pub fn build(map: &PolygonMap) -> Self {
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
        // Touching trapezoids of neighbouring slabs.
        let interval = |t: &Trap, x: f64| (edges[t.lo].y(x), edges[t.hi].y(x));
        let mut touch: Vec<(usize, usize, f64, f64)> = Vec::new();
        for s in 0..slabs.len().saturating_sub(1) {
            for &i in &slabs[s] {
                for &j in &slabs[s + 1] {
                    let x = traps[i].x1;
                    let (a0, a1) = interval(&traps[i], x);
                    let (b0, b1) = interval(&traps[j], x);
                    let (lo, hi) = (a0.max(b0), a1.min(b1));
                    if hi > lo {
                        touch.push((i, j, x, 0.5 * (lo + hi)));
                    }
                }
            }
        }
        let mut right = vec![0usize; traps.len()];
        let mut left = vec![0usize; traps.len()];
        for &(i, j, _, _) in &touch {
            right[i] += 1;
            left[j] += 1;
        }
        let mut uf = UnionFind::new(traps.len());
        for &(i, j, _, _) in &touch {
            let same = traps[i].lo == traps[j].lo && traps[i].hi == traps[j].hi;
            if same && right[i] == 1 && left[j] == 1 {
                uf.union(i, j);
            }
        }
        let mut id = vec![usize::MAX; traps.len()];
        let mut cells: Vec<Vec<usize>> = Vec::new();
        let mut cell_of = vec![0; traps.len()];
        for (t, c) in cell_of.iter_mut().enumerate() {
            let r = uf.find(t).expect("in range");
            if id[r] == usize::MAX {
                id[r] = cells.len();
                cells.push(Vec::new());
            }
            *c = id[r];
            cells[id[r]].push(t);
        }
        let portals = touch
            .iter()
            .filter(|&&(i, j, _, _)| cell_of[i] != cell_of[j])
            .map(|&(i, j, x, y)| (cell_of[i], cell_of[j], (x, y)))
            .collect();
        CellDecomposition {
            edges,
            traps,
            cell_of,
            cells,
            portals,
        }
    }

    /// Number of cells.
    pub fn cell_count(&self) -> usize {
        self.cells.len()
    }

    /// Each cell's outline (a trapezoid: lower-left, lower-right,
    /// upper-right, upper-left), for drawing.
    pub fn outlines(&self) -> Vec<Vec<Point>> {
        self.cells
            .iter()
            .map(|ts| {
                let (first, last) = (self.traps[ts[0]], self.traps[*ts.last().unwrap_or(&ts[0])]);
                let (xa, xb) = (first.x0, last.x1);
                let (lo, hi) = (&self.edges[first.lo], &self.edges[first.hi]);
                vec![
                    (xa, lo.y(xa)),
                    (xb, lo.y(xb)),
                    (xb, hi.y(xb)),
                    (xa, hi.y(xa)),
                ]
            })
            .collect()
    }

    /// The roadmap's nodes: the midpoints of the shared vertical segments.
    pub fn portals(&self) -> Vec<Point> {
        self.portals.iter().map(|p| p.2).collect()
    }

    /// The cell holding `p` (closed), if any.
    fn locate(&self, p: Point) -> Option<usize> {
        self.traps
            .iter()
            .position(|t| {
                p.0 >= t.x0
                    && p.0 <= t.x1
                    && p.1 >= self.edges[t.lo].y(p.0)
                    && p.1 <= self.edges[t.hi].y(p.0)
            })
            .map(|t| self.cell_of[t])
    }

    /// The roadmap's edges within cells, as end points (for drawing).
    pub fn edges(&self) -> Vec<(Point, Point)> {
        let by_cell = self.portals_by_cell();
        let mut out = Vec::new();
        for ps in &by_cell {
            for (k, &a) in ps.iter().enumerate() {
                for &b in &ps[k + 1..] {
                    out.push((self.portals[a].2, self.portals[b].2));
                }
            }
        }
        out
    }

    fn portals_by_cell(&self) -> Vec<Vec<usize>> {
        let mut by_cell = vec![Vec::new(); self.cells.len()];
        for (k, &(a, b, _)) in self.portals.iter().enumerate() {
            by_cell[a].push(k);
            by_cell[b].push(k);
        }
        by_cell
    }

    /// A path from `start` to `goal` through portal midpoints (see the
    /// module notes). Both must be free in `map` (the map decomposed).
    pub fn query(&self, map: &PolygonMap, start: Point, goal: Point) -> Result<PolygonPath> {
        map.check_free("start", start)?;
        map.check_free("goal", goal)?;
        let no_path = || super::no_path(start, goal);
        let (Some(cs), Some(cg)) = (self.locate(start), self.locate(goal)) else {
            return Err(no_path());
        };
        let n = self.portals.len();
        let (s, t) = (n, n + 1);
        let by_cell = self.portals_by_cell();
        let pt = |u: usize| match u {
            u if u == s => start,
            u if u == t => goal,
            u => self.portals[u].2,
        };
        let r = crate::graph::astar_indexed(
            n + 2,
            s,
            |u| {
                let cells: Vec<usize> = if u == s {
                    vec![cs]
                } else if u == t {
                    Vec::new()
                } else {
                    vec![self.portals[u].0, self.portals[u].1]
                };
                let mut out: Vec<(usize, f64)> = Vec::new();
                for c in cells {
                    for &k in &by_cell[c] {
                        if k != u {
                            out.push((k, dist(pt(u), pt(k))));
                        }
                    }
                    if c == cg {
                        out.push((t, dist(pt(u), goal)));
                    }
                }
                out
            },
            |u| dist(pt(u), goal),
            |u| u == t,
        )
        .ok_or_else(no_path)?;
        let points: Vec<Point> = r.path.iter().map(|&u| pt(u)).collect();
        Ok(PolygonPath {
            length: r.cost,
            points,
            expansions: r.expansions,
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
