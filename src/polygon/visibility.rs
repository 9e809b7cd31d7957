//! Visibility graphs (T. Lozano-Pérez & M. A. Wesley, "An algorithm for
//! planning collision-free paths among polyhedral obstacles", CACM 22(10),
//! 1979) and the reduced visibility graph (J.-C. Latombe, *Robot Motion
//! Planning*, 1991, ch. 4).
//!
//! Among polygons, a shortest path is a polyline that bends only at convex
//! obstacle corners, each leg a free straight segment. The graph's nodes are
//! those corners (the ones in free space); its edges join every pair that
//! sees each other ([`PolygonMap::segment_free`]), and a query joins start
//! and goal to the corners they see, then runs A* ([`crate::graph::astar_indexed`],
//! Euclidean heuristic, admissible and consistent). The answer is the exact
//! Euclidean shortest path of the closed free space.
//!
//! The **reduced** graph keeps only the edges whose line is tangent to the
//! obstacle at both ends (both corner neighbours on one side of the line:
//! supporting and separating tangents). A leg of a shortest path that bends
//! at a corner is tangent there, so the reduced graph gives the same length
//! with fewer edges. Building either graph costs O(n²·e) segment tests for
//! n corners and e obstacle edges.

use std::collections::HashMap;

use super::geometry::{dist, orient};
use super::{roadmap_query, Point, PolygonMap, PolygonPath};
use crate::Result;

/// A visibility graph of a [`PolygonMap`], built once and queried for any
/// start and goal.
///
/// ```
/// use armplan::polygon::{PolygonMap, VisibilityGraph};
///
/// // One 2 × 2 square in the middle of a 10 × 10 box.
/// let map = PolygonMap::from_toml_str(
///     "bounds = [0, 0, 10, 10]\n[[obstacle]]\npoints = [[4, 4], [6, 4], [6, 6], [4, 6]]\n",
///     "<string>",
/// )?;
/// let vg = VisibilityGraph::build(&map, false);
/// let p = vg.query((2.0, 5.0), (8.0, 5.0))?;
/// // Over a corner and along the side: two diagonals of √5 and the side of 2.
/// assert!((p.length - (2.0 * 5f64.sqrt() + 2.0)).abs() < 1e-12);
/// # Ok::<(), armplan::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct VisibilityGraph {
    map: PolygonMap,
    reduced: bool,
    nodes: Vec<Point>,
    /// Per node, the ring neighbours `(previous, next)` of each convex corner there.
    corners: Vec<Vec<(Point, Point)>>,
    adj: Vec<Vec<(usize, f64)>>,
    edges: usize,
}

impl VisibilityGraph {
    /// The graph of `map` (grow the map first for a disc robot); `reduced`
    /// keeps only the tangent edges.
    pub fn build(map: &PolygonMap, reduced: bool) -> Self {
        let mut index: HashMap<(u64, u64), usize> = HashMap::new();
        let mut nodes = Vec::new();
        let mut corners: Vec<Vec<(Point, Point)>> = Vec::new();
        for o in map.obstacles() {
            for ring in o.rings() {
                let n = ring.len();
                for k in 0..n {
                    let (a, v, b) = (ring[(k + n - 1) % n], ring[k], ring[(k + 1) % n]);
                    if orient(a, v, b) <= 0.0 || !map.is_free(v) {
                        continue;
                    }
                    let key = (v.0.to_bits(), v.1.to_bits());
                    let i = *index.entry(key).or_insert_with(|| {
                        nodes.push(v);
                        corners.push(Vec::new());
                        nodes.len() - 1
                    });
                    corners[i].push((a, b));
                }
            }
        }
        let mut g = VisibilityGraph {
            map: map.clone(),
            reduced,
            adj: vec![Vec::new(); nodes.len()],
            nodes,
            corners,
            edges: 0,
        };
        for i in 0..g.nodes.len() {
            for j in i + 1..g.nodes.len() {
                let (p, q) = (g.nodes[i], g.nodes[j]);
                if g.reduced && !(g.tangent(i, q) && g.tangent(j, p)) {
                    continue;
                }
                if g.map.segment_free(p, q) {
                    let c = dist(p, q);
                    g.adj[i].push((j, c));
                    g.adj[j].push((i, c));
                    g.edges += 1;
                }
            }
        }
        g
    }

    /// Whether the line from node `i` toward `w` is tangent to the obstacle
    /// at `i`: both ring neighbours of one of its corners on one side.
    fn tangent(&self, i: usize, w: Point) -> bool {
        if !self.reduced {
            return true;
        }
        let u = self.nodes[i];
        self.corners[i]
            .iter()
            .any(|&(a, b)| orient(u, w, a) * orient(u, w, b) >= 0.0)
    }

    /// Whether this is the reduced graph.
    pub fn is_reduced(&self) -> bool {
        self.reduced
    }

    /// The map it was built on.
    pub fn map(&self) -> &PolygonMap {
        &self.map
    }

    /// The corner nodes.
    pub fn nodes(&self) -> &[Point] {
        &self.nodes
    }

    /// Number of edges between corners.
    pub fn edge_count(&self) -> usize {
        self.edges
    }

    /// Every edge between corners, once, as its two end points.
    pub fn edges(&self) -> Vec<(Point, Point)> {
        let mut out = Vec::with_capacity(self.edges);
        for (i, a) in self.adj.iter().enumerate() {
            for &(j, _) in a {
                if i < j {
                    out.push((self.nodes[i], self.nodes[j]));
                }
            }
        }
        out
    }

    /// The shortest path from `start` to `goal`. Both must be free
    /// ([`PolygonMap::check_free`]); [`Error::NoPath`] when they are not
    /// connected.
    pub fn query(&self, start: Point, goal: Point) -> Result<PolygonPath> {
        self.map.check_free("start", start)?;
        self.map.check_free("goal", goal)?;
        let n = self.nodes.len();
        if start == goal {
            return Ok(PolygonPath {
                points: vec![start],
                length: 0.0,
                expansions: 0,
            });
        }
        let sees = |p: Point| -> Vec<(usize, f64)> {
            (0..n)
                .filter(|&k| self.tangent(k, p) && self.map.segment_free(p, self.nodes[k]))
                .map(|k| (k, dist(p, self.nodes[k])))
                .collect()
        };
        let direct = self
            .map
            .segment_free(start, goal)
            .then(|| dist(start, goal));
        roadmap_query(
            &self.nodes,
            &self.adj,
            (start, goal),
            &sees(start),
            &sees(goal),
            direct,
        )
    }
}
