//! Planning among polygonal obstacles: polygon maps, their exact conversion
//! from occupancy grids, a disc robot's obstacles grown by its radius, the
//! roadmaps that search them, and a potential field that descends them.
//!
//! # Conventions
//!
//! * A [`PolygonMap`] is a bounding box `[xmin, ymin, xmax, ymax]` and
//!   obstacles. Each obstacle is one or more closed rings (an outer boundary
//!   and, for maps converted from grids, holes), stored with the obstacle on
//!   the **left** of every directed edge (`a → b`, [`geometry::orient`] > 0
//!   for the obstacle's points), plus convex pieces that cover it exactly
//!   (used to grow it by a radius).
//! * Free space is **closed**: the box minus the open interiors of the
//!   obstacles. With radius 0 a path may touch corners and run along edges.
//!   Two obstacles that overlap block the union of their interiors; two that
//!   only share an edge leave that edge free (maps converted from grids merge
//!   touching cells into one obstacle, so this never happens there).
//! * [`PolygonMap::simplified`] drops corners conservatively (Douglas–Peucker
//!   where the simplified obstacle still contains the original, at most the
//!   tolerance beyond it): for maps converted from large grids.
//! * From an occupancy grid ([`PolygonMap::from_grid`]), cell `(x, y)` is the
//!   square `[x, x+1] × [y, y+1]` (y grows down the rows, as in the grid),
//!   the box is `[0, 0, width, height]` and every occupied or unknown cell
//!   lies in exactly one obstacle. Start and goal cells stand for their
//!   centres `(x + 0.5, y + 0.5)`; lengths are in cells.
//!
//! # Planners (one file each)
//!
//! | type | algorithm |
//! |---|---|
//! | [`VisibilityGraph`] (full) | visibility graph, exact Euclidean shortest paths (Lozano-Pérez & Wesley 1979) |
//! | [`VisibilityGraph`] (reduced) | only edges tangent at both ends (supporting and separating lines) |
//! | [`VoronoiRoadmap`] | generalized Voronoi diagram (maximum clearance) from sampled boundaries |
//! | [`CellDecomposition`] | trapezoidal (vertical) decomposition, path through shared-side midpoints |
//! | [`Boustrophedon`] | boustrophedon decomposition (Choset & Pignon 1997): cells split only where the sweep line's connectivity changes; a coverage path, not a start–goal path |
//! | [`potential_descent`] ([`PotentialField`]) | artificial potential field: gradient descent, local minima reported, random-walk or visibility-graph escape (Khatib 1986; Choset et al. 2005, §4.1) |
//!
//! [`PolygonAlgorithm`] names them for the command line; the potential
//! field may stop short of the goal, which [`PolygonPlan::outcome`] says.

mod algorithm;
mod boustrophedon;
mod cells;
mod from_grid;
pub mod geometry;
mod grow;
mod io;
mod potential;
mod simplify;
mod sweep;
mod visibility;
mod voronoi;

pub use algorithm::{PolygonAlgorithm, PolygonOutcome, PolygonPlan};
pub use boustrophedon::{Boustrophedon, CoveragePath, MAX_LANES};
pub use cells::CellDecomposition;
pub use grow::ARC_SEGMENTS;
pub use potential::{potential_descent, PotentialField};
pub use visibility::VisibilityGraph;
pub use voronoi::VoronoiRoadmap;

use crate::{Error, Result};

/// A point `(x, y)` of the map plane.
pub type Point = (f64, f64);

/// One obstacle: closed rings with the obstacle on their left, and convex
/// pieces whose union is the obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Its name in errors (`name` in a map file; `cells at (x, y)` from a grid).
    pub name: String,
    rings: Vec<Vec<Point>>,
    pieces: Vec<Vec<Point>>,
    pub(crate) bbox: [f64; 4],
}

impl Obstacle {
    /// An obstacle from rings (each with the obstacle on its left, at least
    /// three points) and convex pieces (counter-clockwise in the sense of
    /// [`geometry::orient`]) that cover it. Callers check the rings.
    pub(crate) fn new(name: String, rings: Vec<Vec<Point>>, pieces: Vec<Vec<Point>>) -> Self {
        let mut bbox = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        for &(x, y) in rings.iter().flatten() {
            bbox = [
                bbox[0].min(x),
                bbox[1].min(y),
                bbox[2].max(x),
                bbox[3].max(y),
            ];
        }
        Obstacle {
            name,
            rings,
            pieces,
            bbox,
        }
    }

    /// The rings: outer boundary first for file obstacles; for grid
    /// obstacles every boundary loop. The obstacle is on the left of each
    /// edge `ring[i] → ring[i + 1]` (cyclically).
    pub fn rings(&self) -> &[Vec<Point>] {
        &self.rings
    }

    /// Convex pieces covering the obstacle exactly (rectangles of cells for
    /// grid obstacles, ear-clipping triangles for non-convex file polygons).
    pub fn pieces(&self) -> &[Vec<Point>] {
        &self.pieces
    }

    /// Every directed ring edge `(a, b)`.
    pub fn edges(&self) -> impl Iterator<Item = (Point, Point)> + '_ {
        self.rings
            .iter()
            .flat_map(|r| (0..r.len()).map(move |i| (r[i], r[(i + 1) % r.len()])))
    }
}

/// Obstacles in a bounding box.
#[derive(Debug, Clone, PartialEq)]
pub struct PolygonMap {
    bounds: [f64; 4],
    obstacles: Vec<Obstacle>,
    radius: f64,
}

impl PolygonMap {
    /// A map from a box `[xmin, ymin, xmax, ymax]` and obstacles.
    pub(crate) fn from_parts(bounds: [f64; 4], obstacles: Vec<Obstacle>) -> Self {
        PolygonMap {
            bounds,
            obstacles,
            radius: 0.0,
        }
    }

    /// The box `[xmin, ymin, xmax, ymax]` the robot's centre must stay in
    /// (shrunk by the radius on a grown map).
    pub fn bounds(&self) -> [f64; 4] {
        self.bounds
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// The radius the obstacles were grown by (0 for a map as read).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Whether `p` is in the closed free space: inside the box and in no
    /// obstacle's open interior.
    pub fn is_free(&self, p: Point) -> bool {
        self.blocker(p).is_none() && self.in_bounds(p)
    }

    fn in_bounds(&self, p: Point) -> bool {
        let [x0, y0, x1, y1] = self.bounds;
        p.0 >= x0 && p.0 <= x1 && p.1 >= y0 && p.1 <= y1
    }

    /// The first obstacle whose open interior holds `p`.
    fn blocker(&self, p: Point) -> Option<&Obstacle> {
        self.obstacles
            .iter()
            .find(|o| geometry::strictly_inside(o, p))
    }

    /// Whether the straight segment `p q` stays in the free space (its ends
    /// must be free; the box is convex, so only the obstacles are checked).
    pub fn segment_free(&self, p: Point, q: Point) -> bool {
        self.obstacles
            .iter()
            .all(|o| geometry::segment_clear(o, p, q))
    }

    /// Checks that `p` (the query's `what`: `start` or `goal`) is free;
    /// [`Error::InvalidArgument`] naming the point and the obstacle or the
    /// box otherwise.
    pub fn check_free(&self, what: &str, p: Point) -> Result<()> {
        if !(p.0.is_finite() && p.1.is_finite()) {
            return Err(Error::InvalidArgument {
                what: what.into(),
                value: format!("({}, {})", p.0, p.1),
                reason: "must be finite".into(),
            });
        }
        let grown = if self.radius > 0.0 {
            format!(" grown by the radius {}", self.radius)
        } else {
            String::new()
        };
        if !self.in_bounds(p) {
            let [x0, y0, x1, y1] = self.bounds;
            return Err(Error::InvalidArgument {
                what: what.into(),
                value: format!("({}, {})", p.0, p.1),
                reason: format!("outside the map's box [{x0}, {y0}] – [{x1}, {y1}]{grown}"),
            });
        }
        if let Some(o) = self.blocker(p) {
            return Err(Error::InvalidArgument {
                what: what.into(),
                value: format!("({}, {})", p.0, p.1),
                reason: format!("inside obstacle '{}'{grown}", o.name),
            });
        }
        Ok(())
    }
}

/// A path among polygons.
#[derive(Debug, Clone, PartialEq)]
pub struct PolygonPath {
    /// From start to goal, both included; consecutive points see each other.
    pub points: Vec<Point>,
    /// Euclidean length (cells on maps converted from grids).
    pub length: f64,
    /// Roadmap nodes the search expanded.
    pub expansions: usize,
}

/// [`Error::NoPath`] between two points of a polygon map.
pub(crate) fn no_path(start: Point, goal: Point) -> Error {
    Error::NoPath {
        from: format!("point ({}, {})", start.0, start.1),
        to: format!("point ({}, {})", goal.0, goal.1),
    }
}

/// The shortest path from `start` to `goal` over a roadmap of `nodes` with
/// adjacency `adj` (each edge listed from both ends, with its length), the
/// start joined to the nodes of `from_start` and the goal to those of
/// `to_goal` (node, length), and straight to the goal when `direct` (its
/// length) is given: A* ([`crate::graph::astar_indexed`]) with the
/// Euclidean distance to the goal as heuristic; [`Error::NoPath`] when the
/// roadmap does not connect them. The one query of the visibility graph
/// and the Voronoi roadmap.
pub(crate) fn roadmap_query(
    nodes: &[Point],
    adj: &[Vec<(usize, f64)>],
    (start, goal): (Point, Point),
    from_start: &[(usize, f64)],
    to_goal: &[(usize, f64)],
    direct: Option<f64>,
) -> Result<PolygonPath> {
    let n = nodes.len();
    let (s, t) = (n, n + 1);
    let mut first = from_start.to_vec();
    first.extend(direct.map(|c| (t, c)));
    let mut last = vec![None; n];
    for &(k, c) in to_goal {
        last[k] = Some(c);
    }
    let pt = |u: usize| match u {
        u if u == s => start,
        u if u == t => goal,
        u => nodes[u],
    };
    let r = crate::graph::astar_indexed(
        n + 2,
        s,
        |u| {
            let base: &[(usize, f64)] = match u {
                u if u == s => &first,
                u if u < n => &adj[u],
                _ => &[],
            };
            let extra = if u < n { last[u].map(|c| (t, c)) } else { None };
            base.iter().copied().chain(extra)
        },
        |u| geometry::dist(pt(u), goal),
        |u| u == t,
    )
    .ok_or_else(|| no_path(start, goal))?;
    Ok(PolygonPath {
        points: r.path.iter().map(|&u| pt(u)).collect(),
        length: r.cost,
        expansions: r.expansions,
    })
}

/// Euclidean length of a polyline.
pub fn polyline_length(points: &[Point]) -> f64 {
    points.windows(2).map(|w| geometry::dist(w[0], w[1])).sum()
}
