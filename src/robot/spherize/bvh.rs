//! A bounding-volume hierarchy over a link mesh's triangles for the two
//! queries spherizing repeats: the distance to the nearest triangle and the
//! generalized winding number.
//!
//! - Nearest triangle: branch and bound on axis-aligned boxes, nearer child first.
//! - Winding number: the fast approximation of Barill, Dickson, Schmidt,
//!   Levin & Jacobson, "Fast winding numbers for soups and clouds" (SIGGRAPH
//!   2018), first order: a node farther than `BETA ×` its reach from the query
//!   contributes as a dipole `N·(c − p) / |c − p|³` (its area-weighted normal
//!   `N` at its area centroid `c`); nearer nodes recurse down to exact solid
//!   angles (Van Oosterom & Strackee 1983). Only the test `|w| > ½` is used.

use nalgebra::{Point3, Vector3};

use super::mesh::point_triangle_distance;

type P = Point3<f64>;

/// Far-field acceptance ratio (distance / reach) of the winding number.
const BETA: f64 = 2.5;
/// Most triangles in a leaf.
const LEAF_SIZE: usize = 4;

struct Node {
    lo: P,
    hi: P,
    /// Area-weighted centroid of the node's triangles.
    centre: P,
    /// Largest distance from `centre` to a vertex of the node.
    reach: f64,
    /// Sum of the triangles' area vectors `(b − a) × (c − a) / 2`.
    normal: Vector3<f64>,
    /// Children (inner node) or a range of `order` (leaf).
    kind: Kind,
}

enum Kind {
    Inner(u32, u32),
    Leaf(u32, u32),
}

/// The hierarchy; triangle indices refer to the slice it was built from.
pub(super) struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

impl Bvh {
    /// Builds the hierarchy by median splits along the longest axis of the
    /// triangle centroids (deterministic).
    pub(super) fn build(tris: &[[P; 3]]) -> Bvh {
        let mut bvh = Bvh {
            nodes: Vec::with_capacity(2 * tris.len() / LEAF_SIZE + 1),
            order: (0..tris.len() as u32).collect(),
        };
        if !tris.is_empty() {
            bvh.build_node(tris, 0, tris.len());
        }
        bvh
    }

    fn build_node(&mut self, tris: &[[P; 3]], start: usize, end: usize) -> u32 {
        let ids = &mut self.order[start..end];
        let centroid = |i: u32| {
            let t = &tris[i as usize];
            P::from((t[0].coords + t[1].coords + t[2].coords) / 3.0)
        };
        let mut lo = P::from([f64::INFINITY; 3]);
        let mut hi = P::from([f64::NEG_INFINITY; 3]);
        let (mut clo, mut chi) = (lo, hi);
        let mut normal = Vector3::zeros();
        let mut weighted = Vector3::zeros();
        let mut area = 0.0;
        for &i in ids.iter() {
            let t = &tris[i as usize];
            for p in t {
                lo = lo.inf(p);
                hi = hi.sup(p);
            }
            let c = centroid(i);
            clo = clo.inf(&c);
            chi = chi.sup(&c);
            let n = (t[1] - t[0]).cross(&(t[2] - t[0])) / 2.0;
            let a = n.norm();
            normal += n;
            weighted += c.coords * a;
            area += a;
        }
        let centre = if area > 0.0 {
            P::from(weighted / area)
        } else {
            P::from((clo.coords + chi.coords) / 2.0)
        };
        let reach = ids
            .iter()
            .flat_map(|&i| tris[i as usize].iter())
            .map(|p| (p - centre).norm())
            .fold(0.0, f64::max);
        let index = self.nodes.len() as u32;
        self.nodes.push(Node {
            lo,
            hi,
            centre,
            reach,
            normal,
            kind: Kind::Leaf(start as u32, end as u32),
        });
        if end - start > LEAF_SIZE {
            let extent = chi - clo;
            let axis = if extent.x >= extent.y && extent.x >= extent.z {
                0
            } else if extent.y >= extent.z {
                1
            } else {
                2
            };
            let mid = (end - start) / 2;
            ids.select_nth_unstable_by(mid, |&a, &b| {
                centroid(a)[axis]
                    .total_cmp(&centroid(b)[axis])
                    .then(a.cmp(&b))
            });
            let left = self.build_node(tris, start, start + mid);
            let right = self.build_node(tris, start + mid, end);
            self.nodes[index as usize].kind = Kind::Inner(left, right);
        }
        index
    }

    /// Distance from `p` to the nearest triangle (infinite without triangles).
    pub(super) fn nearest(&self, tris: &[[P; 3]], p: &P) -> f64 {
        let mut best = f64::INFINITY;
        if self.nodes.is_empty() {
            return best;
        }
        let mut stack = vec![0u32];
        while let Some(n) = stack.pop() {
            let node = &self.nodes[n as usize];
            if box_distance(node, p) >= best {
                continue;
            }
            match node.kind {
                Kind::Leaf(s, e) => {
                    for &i in &self.order[s as usize..e as usize] {
                        best = best.min(point_triangle_distance(p, &tris[i as usize]));
                    }
                }
                Kind::Inner(a, b) => {
                    let (da, db) = (
                        box_distance(&self.nodes[a as usize], p),
                        box_distance(&self.nodes[b as usize], p),
                    );
                    // Nearer child on top of the stack.
                    if da <= db {
                        stack.push(b);
                        stack.push(a);
                    } else {
                        stack.push(a);
                        stack.push(b);
                    }
                }
            }
        }
        best
    }

    /// The (approximate) generalized winding number of `p`: about ±1 inside
    /// a closed mesh, 0 outside.
    pub(super) fn winding(&self, tris: &[[P; 3]], p: &P) -> f64 {
        if self.nodes.is_empty() {
            return 0.0;
        }
        let mut omega = 0.0;
        let mut stack = vec![0u32];
        while let Some(n) = stack.pop() {
            let node = &self.nodes[n as usize];
            let d = node.centre - p;
            let dist = d.norm();
            if dist > BETA * node.reach {
                omega += node.normal.dot(&d) / (dist * dist * dist);
                continue;
            }
            match node.kind {
                Kind::Leaf(s, e) => {
                    for &i in &self.order[s as usize..e as usize] {
                        omega += solid_angle(&tris[i as usize], p);
                    }
                }
                Kind::Inner(a, b) => {
                    stack.push(a);
                    stack.push(b);
                }
            }
        }
        omega / (4.0 * std::f64::consts::PI)
    }
}

fn box_distance(node: &Node, p: &P) -> f64 {
    (0..3)
        .map(|k| (node.lo[k] - p[k]).max(p[k] - node.hi[k]).max(0.0).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Signed solid angle of a triangle seen from `p` (Van Oosterom & Strackee 1983).
pub(super) fn solid_angle(t: &[P; 3], p: &P) -> f64 {
    let (a, b, c) = (t[0] - p, t[1] - p, t[2] - p);
    let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
    let num = a.dot(&b.cross(&c));
    let den = la * lb * lc + a.dot(&b) * lc + a.dot(&c) * lb + b.dot(&c) * la;
    2.0 * num.atan2(den)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed axis-aligned cube mesh [-1, 1]³ (outward normals), finely split.
    fn cube(n: usize) -> Vec<[P; 3]> {
        let mut tris = Vec::new();
        for axis in 0..3 {
            for sign in [-1.0, 1.0] {
                let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
                let at = |i: usize, j: usize| {
                    let mut p = [0.0; 3];
                    p[axis] = sign;
                    p[u] = -1.0 + 2.0 * i as f64 / n as f64;
                    p[v] = -1.0 + 2.0 * j as f64 / n as f64;
                    P::from(p)
                };
                for i in 0..n {
                    for j in 0..n {
                        let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                        if sign > 0.0 {
                            tris.push([a, b, c]);
                            tris.push([a, c, d]);
                        } else {
                            tris.push([a, c, b]);
                            tris.push([a, d, c]);
                        }
                    }
                }
            }
        }
        tris
    }

    #[test]
    fn queries_match_brute_force() {
        let tris = cube(12);
        let bvh = Bvh::build(&tris);
        let mut x = 0.123_f64;
        for _ in 0..500 {
            // A deterministic scatter over [-2, 2]³.
            let mut q = [0.0; 3];
            for v in &mut q {
                x = (x * 997.0 + 0.377).fract();
                *v = 4.0 * x - 2.0;
            }
            let p = P::from(q);
            let brute = tris
                .iter()
                .map(|t| point_triangle_distance(&p, t))
                .fold(f64::INFINITY, f64::min);
            assert!((bvh.nearest(&tris, &p) - brute).abs() < 1e-12);
            let exact: f64 =
                tris.iter().map(|t| solid_angle(t, &p)).sum::<f64>() / (4.0 * std::f64::consts::PI);
            let inside = q.iter().all(|v| v.abs() < 1.0);
            assert_eq!(exact.abs() > 0.5, inside, "{p}");
            assert_eq!(bvh.winding(&tris, &p).abs() > 0.5, inside, "{p}");
        }
    }
}
