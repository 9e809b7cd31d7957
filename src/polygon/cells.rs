//! Trapezoidal (vertical) cell decomposition (J.-C. Latombe, *Robot Motion
//! Planning*, 1991, ch. 5; M. de Berg et al., *Computational Geometry*,
//! 3rd ed., 2008, ch. 6), built by a plain sweep.
//!
//! The shared sweep (`sweep.rs`) cuts the box into slabs at every vertex
//! and edge crossing, and each slab into free trapezoids. A trapezoid and
//! its neighbour across a slab line merge when they lie between the same two edges and touch nothing else
//! there, which leaves the vertical decomposition: each cell bounded by two
//! edges (or the box) and two vertical extensions. The roadmap joins the
//! midpoints of the vertical segments two cells share, within each cell
//! (a trapezoid is convex, so these legs are free); start and goal join the
//! midpoints of their own cell. A* ([`crate::graph::astar_indexed`]) finds
//! the shortest path on it: a free path, not the shortest in the plane.
//! The sweep costs O(e²) for e edges (the crossings) plus O(e log e) per
//! slab.

use super::geometry::dist;
use super::sweep::{Edge, Sweep, Trap};
use super::{Point, PolygonMap, PolygonPath};
use crate::Result;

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
        let sw = Sweep::new(map);
        // Same two bounding edges, and each the other's only neighbour there.
        let (cell_of, cells) = sw.group(|t| {
            let (a, b) = (&sw.traps[t.left], &sw.traps[t.right]);
            a.lo == b.lo
                && a.hi == b.hi
                && sw.right_count[t.left] == 1
                && sw.left_count[t.right] == 1
        });
        let portals = sw
            .touch
            .iter()
            .filter(|t| cell_of[t.left] != cell_of[t.right])
            .map(|t| (cell_of[t.left], cell_of[t.right], (t.x, t.y)))
            .collect();
        let Sweep { edges, traps, .. } = sw;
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
