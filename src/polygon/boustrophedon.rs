//! Boustrophedon cellular decomposition and a coverage path over it
//! (H. Choset & P. Pignon, "Coverage path planning: the boustrophedon
//! cellular decomposition", *Field and Service Robotics*, 1997; H. Choset,
//! "Coverage of known spaces: the boustrophedon cellular decomposition",
//! *Autonomous Robots* 9, 2000).
//!
//! # Cells
//!
//! A vertical line sweeps the map left to right. Choset's cells change only
//! at *critical* slices, where the connectivity of the line's free part
//! changes: at an IN event (an obstacle's leftmost point) one free interval
//! splits into two, at an OUT event (its rightmost point) two merge into
//! one. A vertex where only the slope of a cell's floor or ceiling changes
//! ends no cell, unlike the trapezoidal decomposition (`cells.rs`), which
//! cuts at every vertex on a cell's boundary.
//!
//! The decomposition reuses the trapezoidal sweep (`sweep.rs`): free
//! trapezoids between event lines, and the pairs of neighbouring slabs that
//! touch along a vertical segment of positive length. Two touching
//! trapezoids merge when **each is the other's only neighbour on that
//! side**. That is Choset's rule: across such a line the sweep line's free
//! interval continues as one interval, neither splitting nor joining
//! another, so the slice is not critical for it; at an IN event the left
//! trapezoid touches two on its right, at an OUT event the right one
//! touches two on its left, and the merge stops there. Each cell is then a
//! run of trapezoids over consecutive slabs, x-monotone: its floor and
//! ceiling are polylines over `[x0, x1]` (with vertical steps where an
//! obstacle's vertical side bounds it), every vertical line meeting it in
//! one interval. Two cells are adjacent when two of their trapezoids touch.
//!
//! # Coverage path
//!
//! The cells are visited in depth-first order over the adjacency graph from
//! the start's cell (Choset 2000 visits them by a depth-first walk of the
//! same graph), each entered at whichever end of its own path is nearer,
//! with transit legs between them: shortest free paths on the reduced
//! visibility graph ([`super::VisibilityGraph`]). In a cell of
//! width `w`, `n = ⌈w / spacing⌉` gaps put `n + 1` vertical lanes at
//! `x0 + i·w/n`, `i = 0..=n`, each spanning the cell's whole vertical
//! extent there. The path runs round the cell first (floor from `x0` to
//! `x1`, up the side at `x1`, ceiling back, down the side at `x0`), then
//! back and forth over the inner lanes, each join following the floor or
//! the ceiling (its vertical steps included) between two lanes, so every
//! piece stays in the closed cell. Because the floor, the ceiling and every
//! lane are on the path and lanes are at most `spacing` apart, the
//! horizontal line through any point of a cell meets a piece of the path
//! within `spacing / 2` on one side or the other: every point of every
//! visited cell lies within `spacing / 2` of the path (the guarantee a tool
//! of width `spacing` needs). Going round each cell costs about one extra
//! floor and ceiling per cell; the plain back and forth would miss the
//! corners of cells whose floor or ceiling is steep between two lanes.
//!
//! Each piece is checked with [`PolygonMap::segment_free`] as the path is
//! laid; one that fails (the transit to the next cell, or, rarely, a piece
//! at a cell's pinch that float rounding pushes out of the free space) is
//! replaced by the shortest free detour on the visibility graph, so every
//! segment of the path is free.
//!
//! Every point of the path on an obstacle's edge is moved into the cell by
//! `1e-9` times the map's size (at most half the cell's height there), so
//! that the float predicates of [`PolygonMap::segment_free`] see every
//! piece free even where grown pieces overlap and event lines lie an ulp
//! apart; points on the box's bottom and top stay exact (the box is
//! convex, nothing rounds there). The coverage bound is then `spacing / 2`
//! plus that inset.
//!
//! Only the start's component is covered: cells meet across segments of
//! positive length, so free regions that touch at a single point are
//! separate components (as with 4-connected grid cells).

use super::geometry::dist;
use super::sweep::Sweep;
use super::{Point, PolygonMap, VisibilityGraph};
use crate::{Error, Result};

/// The most lanes [`Boustrophedon::coverage`] lays out (a spacing far
/// below the map's size is refused rather than filling the memory).
pub const MAX_LANES: usize = 1_000_000;

/// A coverage path: from the start through every cell of its component.
#[derive(Debug, Clone, PartialEq)]
pub struct CoveragePath {
    /// The path, start first; consecutive points are joined by free segments.
    pub points: Vec<Point>,
    /// Euclidean length (cells on maps converted from grids).
    pub length: f64,
    /// Vertical lanes laid, the cells' sides included.
    pub lanes: usize,
    /// The cells visited, in order (indices of [`Boustrophedon::outlines`]).
    pub order: Vec<usize>,
}

/// The boustrophedon decomposition of a map's free space.
#[derive(Debug, Clone)]
pub struct Boustrophedon {
    sweep: Sweep,
    cell_of: Vec<usize>,
    /// Per cell its trapezoids, left to right.
    cells: Vec<Vec<usize>>,
    /// Per cell its neighbours, ascending.
    adjacency: Vec<Vec<usize>>,
    /// How far lane ends move off a slanted edge.
    inset: f64,
}

impl Boustrophedon {
    /// Decomposes the free space of `map`.
    pub fn build(map: &PolygonMap) -> Self {
        let sw = Sweep::new(map);
        let (cell_of, mut cells) =
            sw.group(|t| sw.right_count[t.left] == 1 && sw.left_count[t.right] == 1);
        for c in &mut cells {
            c.sort_by(|&a, &b| sw.traps[a].x0.total_cmp(&sw.traps[b].x0));
        }
        let mut adjacency = vec![Vec::new(); cells.len()];
        for t in &sw.touch {
            let (a, b) = (cell_of[t.left], cell_of[t.right]);
            if a != b {
                adjacency[a].push(b);
                adjacency[b].push(a);
            }
        }
        for n in &mut adjacency {
            n.sort_unstable();
            n.dedup();
        }
        let [x0, y0, x1, y1] = map.bounds();
        let size = (x1 - x0).abs().max((y1 - y0).abs());
        let inset = if size.is_finite() && size > 0.0 {
            1e-9 * size
        } else {
            1e-9
        };
        Boustrophedon {
            sweep: sw,
            cell_of,
            cells,
            adjacency,
            inset,
        }
    }

    /// Number of cells.
    pub fn cell_count(&self) -> usize {
        self.cells.len()
    }

    /// Each cell's neighbours (cells whose sides share a segment), ascending.
    pub fn adjacency(&self) -> &[Vec<usize>] {
        &self.adjacency
    }

    /// The cell holding `p` (closed), if any.
    pub fn cell_at(&self, p: Point) -> Option<usize> {
        self.sweep.locate(p).map(|t| self.cell_of[t])
    }

    /// Each cell's outline: the floor left to right, then the ceiling right
    /// to left (consecutive repeats dropped), for drawing.
    pub fn outlines(&self) -> Vec<Vec<Point>> {
        self.cells
            .iter()
            .map(|ts| {
                let mut out: Vec<Point> = Vec::new();
                let mut push = |p: Point| {
                    if out.last() != Some(&p) {
                        out.push(p);
                    }
                };
                for &t in ts {
                    let (tr, e) = (
                        &self.sweep.traps[t],
                        &self.sweep.edges[self.sweep.traps[t].lo],
                    );
                    push((tr.x0, e.y(tr.x0)));
                    push((tr.x1, e.y(tr.x1)));
                }
                for &t in ts.iter().rev() {
                    let (tr, e) = (
                        &self.sweep.traps[t],
                        &self.sweep.edges[self.sweep.traps[t].hi],
                    );
                    push((tr.x1, e.y(tr.x1)));
                    push((tr.x0, e.y(tr.x0)));
                }
                if out.len() > 1 && out.first() == out.last() {
                    out.pop();
                }
                out
            })
            .collect()
    }

    /// Each cell's area (the sum of its trapezoids').
    pub fn areas(&self) -> Vec<f64> {
        self.cells
            .iter()
            .map(|ts| {
                ts.iter()
                    .map(|&t| {
                        let tr = &self.sweep.traps[t];
                        let (lo, hi) = (&self.sweep.edges[tr.lo], &self.sweep.edges[tr.hi]);
                        let h0 = hi.y(tr.x0) - lo.y(tr.x0);
                        let h1 = hi.y(tr.x1) - lo.y(tr.x1);
                        0.5 * (tr.x1 - tr.x0) * (h0 + h1)
                    })
                    .sum()
            })
            .collect()
    }

    /// The cells reachable from `first`, in depth-first preorder (smaller
    /// neighbours first).
    fn depth_first(&self, first: usize) -> Vec<usize> {
        let mut seen = vec![false; self.cells.len()];
        let mut order = Vec::new();
        let mut stack = vec![first];
        while let Some(c) = stack.pop() {
            if std::mem::replace(&mut seen[c], true) {
                continue;
            }
            order.push(c);
            stack.extend(self.adjacency[c].iter().rev().filter(|&&n| !seen[n]));
        }
        order
    }

    /// A coverage path from `start` (free in `map`, the map decomposed)
    /// over every cell of its component, lanes at most `spacing` apart (see
    /// the module notes): every point of those cells lies within
    /// `spacing / 2` of it. [`Error::NotPositive`] for a spacing that is not
    /// positive and finite, [`Error::InvalidArgument`] for a start outside
    /// the free space or a spacing that needs more than [`MAX_LANES`] lanes.
    /// A start on a free piece of zero area (an edge two obstacles share)
    /// covers nothing: the path is the start alone.
    pub fn coverage(&self, map: &PolygonMap, start: Point, spacing: f64) -> Result<CoveragePath> {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(Error::NotPositive {
                what: "spacing".into(),
                value: spacing,
                unit: "",
            });
        }
        map.check_free("start", start)?;
        let Some(first) = self.cell_at(start) else {
            return Ok(CoveragePath {
                points: vec![start],
                length: 0.0,
                lanes: 0,
                order: Vec::new(),
            });
        };
        let order = self.depth_first(first);
        let gaps: Vec<usize> = {
            let mut total = 0.0;
            let mut gaps = Vec::with_capacity(order.len());
            for &c in &order {
                let (x0, x1) = self.span(c);
                let n = ((x1 - x0) / spacing).ceil().max(1.0);
                total += n + 1.0;
                if total > MAX_LANES as f64 {
                    return Err(Error::InvalidArgument {
                        what: "spacing".into(),
                        value: spacing.to_string(),
                        reason: format!(
                            "needs more than {MAX_LANES} lanes to cover the start's component"
                        ),
                    });
                }
                gaps.push(n as usize);
            }
            gaps
        };
        let mut points = vec![start];
        let mut lanes = 0;
        let mut transit: Option<VisibilityGraph> = None;
        for (&c, &n) in order.iter().zip(&gaps) {
            let mut sweep = self.cell_path(c, n);
            lanes += n + 1;
            let from = *points.last().unwrap_or(&start);
            // Entered from whichever end is nearer (the path reversed is as good).
            if let (Some(&a), Some(&b)) = (sweep.first(), sweep.last()) {
                if dist(from, b) < dist(from, a) {
                    sweep.reverse();
                }
            }
            sweep.retain(|&p| map.is_free(p));
            for p in sweep {
                let Some(&from) = points.last() else { break };
                if dist(from, p) == 0.0 {
                    continue;
                }
                if map.segment_free(from, p) {
                    points.push(p);
                    continue;
                }
                // A transit leg, or a piece rounding pushed out of the
                // free space (at a cell's pinch): the shortest free detour.
                let vg = transit.get_or_insert_with(|| VisibilityGraph::build(map, true));
                match vg.query(from, p) {
                    Ok(leg) => points.extend(leg.points.into_iter().skip(1)),
                    // Only a pinch point the float predicates disconnect:
                    // leave it out.
                    Err(Error::NoPath { .. }) => {}
                    Err(e) => return Err(e),
                }
            }
        }
        let length = super::polyline_length(&points);
        Ok(CoveragePath {
            points,
            length,
            lanes,
            order,
        })
    }

    /// The x range of cell `c`.
    fn span(&self, c: usize) -> (f64, f64) {
        let ts = &self.cells[c];
        let first = ts.first().map_or(0.0, |&t| self.sweep.traps[t].x0);
        let last = ts.last().map_or(0.0, |&t| self.sweep.traps[t].x1);
        (first, last)
    }

    /// Cell `c`'s own path with `n` gaps: round the cell, then the inner
    /// lanes back and forth.
    fn cell_path(&self, c: usize, n: usize) -> Vec<Point> {
        let (x0, x1) = self.span(c);
        let lane_x = |i: usize| {
            if i == n {
                x1
            } else {
                x0 + (x1 - x0) * (i as f64 / n as f64)
            }
        };
        let mut out = Vec::new();
        push_all(&mut out, self.join(c, x0, x1, false));
        out.push((x1, self.extent(c, x1).1));
        let mut back = self.join(c, x0, x1, true);
        back.reverse();
        push_all(&mut out, back);
        out.push((x0, self.extent(c, x0).0));
        for i in 1..n {
            let (xa, xb) = (lane_x(i - 1), lane_x(i));
            let along_ceiling = i % 2 == 0;
            push_all(&mut out, self.join(c, xa, xb, along_ceiling));
            let (lo, hi) = self.extent(c, xb);
            out.push((xb, if along_ceiling { lo } else { hi }));
        }
        let mut dedup: Vec<Point> = Vec::with_capacity(out.len());
        push_all(&mut dedup, out);
        dedup
    }

    /// The lowest floor and highest ceiling point of cell `c` at `x` (over
    /// the one or two trapezoids there), inset.
    fn extent(&self, c: usize, x: f64) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for &t in &self.cells[c] {
            let tr = &self.sweep.traps[t];
            if tr.x0 <= x && x <= tr.x1 {
                let (f, g) = self.inset_at(t, x);
                lo = lo.min(f);
                hi = hi.max(g);
            }
        }
        (lo, hi)
    }

    /// Floor and ceiling of trapezoid `t` at `x`, moved inwards off a
    /// slanted edge (see the module notes).
    fn inset_at(&self, t: usize, x: f64) -> (f64, f64) {
        let tr = &self.sweep.traps[t];
        let (lo, hi) = (&self.sweep.edges[tr.lo], &self.sweep.edges[tr.hi]);
        let (f, g) = (lo.y(x), hi.y(x));
        let d = self.inset.min(0.5 * (g - f)).max(0.0);
        // Edges 0 and 1 are the box's bottom and top.
        (
            if tr.lo < 2 { f } else { f + d },
            if tr.hi < 2 { g } else { g - d },
        )
    }

    /// The path along cell `c`'s floor (or ceiling) from the lane at `xa`
    /// to the lane at `xb` (`xa < xb`): from the lane's lowest (highest)
    /// point, over every vertex and vertical step between, to the other
    /// lane's lowest (highest) point.
    fn join(&self, c: usize, xa: f64, xb: f64, ceiling: bool) -> Vec<Point> {
        let pick = |e: (f64, f64)| if ceiling { e.1 } else { e.0 };
        let mut out = vec![(xa, pick(self.extent(c, xa)))];
        for &t in &self.cells[c] {
            let tr = &self.sweep.traps[t];
            if tr.x1 <= xa || tr.x0 >= xb {
                continue;
            }
            let (a, b) = (tr.x0.max(xa), tr.x1.min(xb));
            out.push((a, pick(self.inset_at(t, a))));
            out.push((b, pick(self.inset_at(t, b))));
        }
        out.push((xb, pick(self.extent(c, xb))));
        out
    }
}

/// Appends `more` to `points`, dropping repeats of the last point.
fn push_all(points: &mut Vec<Point>, more: Vec<Point>) {
    for p in more {
        if points.last().is_none_or(|&q| dist(p, q) > 0.0) {
            points.push(p);
        }
    }
}
