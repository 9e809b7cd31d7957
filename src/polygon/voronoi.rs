//! Voronoi roadmap: the generalized Voronoi diagram of the obstacles, the
//! paths of maximum clearance (C. Ó'Dúnlaing & C. K. Yap, "A retraction
//! method for planning the motion of a disc", J. Algorithms 6, 1985;
//! H. Choset et al., *Principles of Robot Motion*, 2005, §5.2).
//!
//! The diagram of line segments is approximated by the Voronoi diagram of
//! points sampled along every obstacle edge and the box's sides, spacing
//! `δ` apart (Delaunay triangulation by the `spade` crate; each Voronoi
//! vertex is a triangle's circumcentre, each Voronoi edge the dual of a
//! Delaunay edge). A Voronoi edge is kept when the two samples it separates
//! lie on edges that are neither the same nor neighbours on one ring (the
//! rest are the short bisectors between samples of one edge or round one
//! corner) and the edge is free. As `δ → 0` the kept edges converge to the
//! generalized Voronoi diagram; a kept vertex's clearance is its
//! circumradius, within `δ/2` of the exact clearance. Start and goal are
//! retracted onto the roadmap by a straight, free leg to the nearest
//! roadmap vertices they see; A* ([`crate::graph::astar_indexed`]) then
//! finds the shortest path on it.

use std::collections::HashMap;

use spade::handles::VoronoiVertex;
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

use super::geometry::dist;
use super::{roadmap_query, Point, PolygonMap, PolygonPath};
use crate::{Error, Result};

/// A boundary sample: where it lies and which ring edge it came from.
#[derive(Debug, Clone, Copy)]
struct Site {
    p: Point2<f64>,
    /// (obstacle + 1, or 0 for the box; ring; edge; ring length).
    from: (usize, usize, usize, usize),
}

impl HasPosition for Site {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.p
    }
}

/// Whether two samples come from the same or neighbouring edges of a ring.
fn neighbours(a: (usize, usize, usize, usize), b: (usize, usize, usize, usize)) -> bool {
    if (a.0, a.1) != (b.0, b.1) {
        return false;
    }
    let n = a.3;
    let d = a.2.abs_diff(b.2);
    d <= 1 || d == n - 1
}

/// The Voronoi roadmap of a map.
#[derive(Debug, Clone)]
pub struct VoronoiRoadmap {
    map: PolygonMap,
    nodes: Vec<Point>,
    clearance: Vec<f64>,
    adj: Vec<Vec<(usize, f64)>>,
    edges: usize,
}

impl VoronoiRoadmap {
    /// The roadmap of `map` from boundary samples `spacing` apart (must be
    /// positive; [`VoronoiRoadmap::default_spacing`] is a fair choice).
    pub fn build(map: &PolygonMap, spacing: f64) -> Result<Self> {
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(Error::InvalidArgument {
                what: "Voronoi sample spacing".into(),
                value: spacing.to_string(),
                reason: "must be a positive number".into(),
            });
        }
        let [x0, y0, x1, y1] = map.bounds();
        let mut rings: Vec<(usize, usize, &[Point])> = Vec::new();
        let boxed = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
        rings.push((0, 0, &boxed));
        for (k, o) in map.obstacles().iter().enumerate() {
            for (r, ring) in o.rings().iter().enumerate() {
                rings.push((k + 1, r, ring));
            }
        }
        let mut dt: DelaunayTriangulation<Site> = DelaunayTriangulation::new();
        for (o, r, ring) in rings {
            let n = ring.len();
            for i in 0..n {
                let (a, b) = (ring[i], ring[(i + 1) % n]);
                let m = (dist(a, b) / spacing).ceil().max(1.0) as usize;
                for s in 0..m {
                    let t = s as f64 / m as f64;
                    let p = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
                    if p.0 < x0 || p.0 > x1 || p.1 < y0 || p.1 > y1 {
                        continue; // grown pieces reach past the box
                    }
                    let site = Site {
                        p: Point2::new(p.0, p.1),
                        from: (o, r, i, n),
                    };
                    dt.insert(site).map_err(|e| Error::InvalidArgument {
                        what: "Voronoi sample".into(),
                        value: format!("({}, {})", p.0, p.1),
                        reason: format!("the triangulation refused it: {e:?}"),
                    })?;
                }
            }
        }
        let mut index: HashMap<usize, usize> = HashMap::new();
        let mut nodes = Vec::new();
        let mut clearance = Vec::new();
        let mut adj: Vec<Vec<(usize, f64)>> = Vec::new();
        let mut edges = 0;
        for e in dt.undirected_voronoi_edges() {
            let [sa, sb] = e.as_delaunay_edge().vertices();
            if neighbours(sa.data().from, sb.data().from) {
                continue;
            }
            let [VoronoiVertex::Inner(fa), VoronoiVertex::Inner(fb)] = e.vertices() else {
                continue;
            };
            let (ca, cb) = (fa.circumcenter(), fb.circumcenter());
            let (pa, pb) = ((ca.x, ca.y), (cb.x, cb.y));
            if !(map.is_free(pa) && map.is_free(pb) && map.segment_free(pa, pb)) {
                continue;
            }
            let mut node = |face: usize, p: Point, r: f64| {
                *index.entry(face).or_insert_with(|| {
                    nodes.push(p);
                    clearance.push(r);
                    adj.push(Vec::new());
                    nodes.len() - 1
                })
            };
            let ra = {
                let v = fa.vertices()[0].position();
                dist(pa, (v.x, v.y))
            };
            let rb = {
                let v = fb.vertices()[0].position();
                dist(pb, (v.x, v.y))
            };
            let ia = node(fa.fix().index(), pa, ra);
            let ib = node(fb.fix().index(), pb, rb);
            if ia != ib {
                let c = dist(pa, pb);
                adj[ia].push((ib, c));
                adj[ib].push((ia, c));
                edges += 1;
            }
        }
        Ok(VoronoiRoadmap {
            map: map.clone(),
            nodes,
            clearance,
            adj,
            edges,
        })
    }

    /// A sample spacing of 1/200 of the box's longer side.
    pub fn default_spacing(map: &PolygonMap) -> f64 {
        let [x0, y0, x1, y1] = map.bounds();
        ((x1 - x0).max(y1 - y0) / 200.0).max(1e-6)
    }

    /// The roadmap's vertices.
    pub fn nodes(&self) -> &[Point] {
        &self.nodes
    }

    /// Each vertex's clearance (its distance to the nearest sample).
    pub fn clearances(&self) -> &[f64] {
        &self.clearance
    }

    /// Number of roadmap edges.
    pub fn edge_count(&self) -> usize {
        self.edges
    }

    /// Every roadmap edge, once, as end points.
    pub fn edges(&self) -> Vec<(Point, Point)> {
        let mut out = Vec::new();
        for (i, a) in self.adj.iter().enumerate() {
            for &(j, _) in a {
                if i < j {
                    out.push((self.nodes[i], self.nodes[j]));
                }
            }
        }
        out
    }

    /// The nearest roadmap vertices `p` sees (up to 4 of the 64 nearest).
    fn retract(&self, p: Point) -> Vec<(usize, f64)> {
        let mut order: Vec<usize> = (0..self.nodes.len()).collect();
        order.sort_by(|&a, &b| dist(p, self.nodes[a]).total_cmp(&dist(p, self.nodes[b])));
        order
            .into_iter()
            .take(64)
            .filter(|&k| self.map.segment_free(p, self.nodes[k]))
            .take(4)
            .map(|k| (k, dist(p, self.nodes[k])))
            .collect()
    }

    /// The shortest roadmap path from `start` to `goal`, each retracted onto
    /// the roadmap; [`Error::NoPath`] when the roadmap does not connect them.
    pub fn query(&self, start: Point, goal: Point) -> Result<PolygonPath> {
        self.map.check_free("start", start)?;
        self.map.check_free("goal", goal)?;
        roadmap_query(
            &self.nodes,
            &self.adj,
            (start, goal),
            &self.retract(start),
            &self.retract(goal),
            None,
        )
    }
}
