//! Triangle meshes in a link frame: sampling, inside test, distances.

use nalgebra::Point3;
use rand::RngExt;

use super::bvh::Bvh;
use rand_xoshiro::Xoshiro256PlusPlus;

type P = Point3<f64>;

/// A triangle mesh in the link frame with the queries spherizing needs.
pub(super) struct LinkMesh {
    pub(super) tris: Vec<[P; 3]>,
    /// Cumulative triangle areas, for area-weighted sampling.
    cumulative: Vec<f64>,
    pub(super) area: f64,
    lo: P,
    hi: P,
    bvh: Bvh,
}

impl LinkMesh {
    pub(super) fn new(tris: Vec<[P; 3]>) -> LinkMesh {
        let mut cumulative = Vec::with_capacity(tris.len());
        let mut area = 0.0;
        let mut lo = P::from([f64::INFINITY; 3]);
        let mut hi = P::from([f64::NEG_INFINITY; 3]);
        for t in &tris {
            area += (t[1] - t[0]).cross(&(t[2] - t[0])).norm() / 2.0;
            cumulative.push(area);
            for p in t {
                lo = lo.inf(p);
                hi = hi.sup(p);
            }
        }
        let bvh = Bvh::build(&tris);
        LinkMesh {
            bvh,
            tris,
            cumulative,
            area,
            lo,
            hi,
        }
    }

    /// Largest edge of the bounding box (m); 0 for an empty mesh.
    pub(super) fn extent(&self) -> f64 {
        if self.tris.is_empty() {
            return 0.0;
        }
        (self.hi - self.lo).max()
    }

    pub(super) fn sample_surface(&self, n: usize, rng: &mut Xoshiro256PlusPlus) -> Vec<P> {
        if self.area <= 0.0 {
            return Vec::new();
        }
        (0..n)
            .map(|_| {
                let a = rng.random_range(0.0..self.area);
                let i = self
                    .cumulative
                    .partition_point(|&c| c <= a)
                    .min(self.tris.len() - 1);
                let t = &self.tris[i];
                let (u, v): (f64, f64) = (rng.random_range(0.0..=1.0), rng.random_range(0.0..=1.0));
                let su = u.sqrt();
                t[0] + (t[1] - t[0]) * (su * (1.0 - v)) + (t[2] - t[0]) * (su * v)
            })
            .collect()
    }

    /// Up to `n` points inside, by rejection in the bounding box (at most `8n` tries).
    pub(super) fn sample_interior(&self, n: usize, rng: &mut Xoshiro256PlusPlus) -> Vec<P> {
        let mut out = Vec::with_capacity(n);
        let extent = self.hi - self.lo;
        if !(extent.iter().all(|e| *e > 0.0)) {
            return out;
        }
        for _ in 0..8 * n {
            if out.len() == n {
                break;
            }
            let p = P::new(
                self.lo.x + extent.x * rng.random_range(0.0..1.0),
                self.lo.y + extent.y * rng.random_range(0.0..1.0),
                self.lo.z + extent.z * rng.random_range(0.0..1.0),
            );
            if self.inside(&p) {
                out.push(p);
            }
        }
        out
    }

    /// Generalized winding number test (either orientation): `|w| > 1/2`
    /// (fast approximation, see [`Bvh::winding`]).
    pub(super) fn inside(&self, p: &P) -> bool {
        if (0..3).any(|k| p[k] < self.lo[k] || p[k] > self.hi[k]) {
            return false;
        }
        self.bvh.winding(&self.tris, p).abs() > 0.5
    }

    /// Distance (m) to the nearest triangle; 0 inside.
    pub(super) fn distance(&self, p: &P) -> f64 {
        if self.inside(p) {
            return 0.0;
        }
        self.surface_distance(p)
    }

    /// Distance (m) to the nearest triangle, inside or out.
    pub(super) fn surface_distance(&self, p: &P) -> f64 {
        self.bvh.nearest(&self.tris, p)
    }
}

/// Distance from `p` to a triangle: to its plane when the projection falls
/// inside, else to the nearest edge.
pub(super) fn point_triangle_distance(p: &P, t: &[P; 3]) -> f64 {
    let n = (t[1] - t[0]).cross(&(t[2] - t[0]));
    let nn = n.norm_squared();
    if nn > 0.0 {
        let d = (p - t[0]).dot(&n) / nn;
        let q = p - n * d;
        let inside = (0..3).all(|i| {
            let (a, b) = (t[i], t[(i + 1) % 3]);
            (b - a).cross(&(q - a)).dot(&n) >= 0.0
        });
        if inside {
            return (p - q).norm();
        }
    }
    (0..3)
        .map(|i| point_segment_distance(p, &t[i], &t[(i + 1) % 3]))
        .fold(f64::INFINITY, f64::min)
}

pub(super) fn point_segment_distance(p: &P, a: &P, b: &P) -> f64 {
    let ab = b - a;
    let l2 = ab.norm_squared();
    let s = if l2 > 0.0 {
        ((p - a).dot(&ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * s)).norm()
}
