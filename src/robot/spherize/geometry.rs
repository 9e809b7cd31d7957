//! Shared geometry of spherizing: covering points and triangles, rounding,
//! and the protrusion estimate.

use nalgebra::{Point3, Vector3};

use crate::robot::spheres::Sphere;

type P = Point3<f64>;

/// Fibonacci directions per sphere for the protrusion estimate.
const PROBE_FIBONACCI: usize = 128;
/// Largest subdivision of one mesh triangle per edge in the cover step.
const MAX_SUBDIVISION: usize = 64;
/// Grid of sphere centres and radii (m): 1 µm, the precision of sphere files.
pub(super) const QUANTUM: f64 = 1e-6;

pub(super) fn pt(c: [f64; 3]) -> P {
    Point3::new(c[0], c[1], c[2])
}

pub(super) fn sphere(c: [f64; 3], radius: f64) -> Sphere {
    Sphere { center: c, radius }
}

/// Grows spheres so that every point lies in one (the one needing least growth).
pub(super) fn cover_points<'a>(spheres: &mut [Sphere], points: impl Iterator<Item = &'a P>) {
    let mut last = 0;
    for p in points {
        last = cover(spheres, std::slice::from_ref(p), last);
    }
}

/// Makes each sub-triangle (edges ≤ `cell`) of every triangle lie inside one
/// sphere, so the whole surface is covered.
pub(super) fn cover_triangles(spheres: &mut [Sphere], tris: &[[P; 3]], cell: f64) {
    let mut last = 0;
    for t in tris {
        let longest = (t[1] - t[0])
            .norm()
            .max((t[2] - t[1]).norm())
            .max((t[0] - t[2]).norm());
        let m = ((longest / cell).ceil() as usize).clamp(1, MAX_SUBDIVISION);
        let at = |i: usize, j: usize| {
            t[0] + (t[1] - t[0]) * (i as f64 / m as f64) + (t[2] - t[0]) * (j as f64 / m as f64)
        };
        for i in 0..m {
            for j in 0..m - i {
                last = cover(spheres, &[at(i, j), at(i + 1, j), at(i, j + 1)], last);
                if i + j + 1 < m {
                    let c = [at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)];
                    last = cover(spheres, &c, last);
                }
            }
        }
    }
}

/// Makes one sphere contain all of `points`: nothing when one does already
/// (the sphere `hint` is tried first, as neighbours share spheres), else the
/// one needing the least growth grows. Returns the sphere that contains them.
fn cover(spheres: &mut [Sphere], points: &[P], hint: usize) -> usize {
    let need = |s: &Sphere| {
        let o = pt(s.center);
        points.iter().map(|p| (p - o).norm()).fold(0.0, f64::max) - s.radius
    };
    match spheres.get(hint) {
        Some(s) if need(s) <= 0.0 => return hint,
        None if spheres.is_empty() => return 0,
        _ => {}
    }
    let mut best = (f64::INFINITY, 0);
    for (i, s) in spheres.iter().enumerate() {
        let n = need(s);
        if n <= 0.0 {
            return i;
        }
        if n < best.0 {
            best = (n, i);
        }
    }
    spheres[best.1].radius += best.0;
    best.1
}

/// Rounds centres to [`QUANTUM`] and radii up (plus one quantum), keeping
/// every sphere's old ball inside. Values are `n / 10⁶` computed by one
/// correctly rounded division, so they equal what parsing their 6-decimal
/// text gives back: a written file reads back exactly.
pub(super) fn quantize(spheres: &mut [Sphere]) {
    let per_metre = 1e6; // 1 / QUANTUM, exactly
    for s in spheres {
        let old = pt(s.center);
        for v in &mut s.center {
            *v = (*v * per_metre).round() / per_metre;
        }
        let grown = s.radius + (pt(s.center) - old).norm();
        s.radius = ((grown * per_metre).ceil() + 1.0) / per_metre;
    }
}

/// The probe directions of the protrusion estimate.
pub(super) fn probe_directions() -> &'static [Vector3<f64>] {
    static DIRS: std::sync::OnceLock<Vec<Vector3<f64>>> = std::sync::OnceLock::new();
    DIRS.get_or_init(|| {
        let mut d = Vec::with_capacity(PROBE_FIBONACCI + 14);
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        for i in 0..PROBE_FIBONACCI {
            let z = 1.0 - (2.0 * i as f64 + 1.0) / PROBE_FIBONACCI as f64;
            let r = (1.0 - z * z).sqrt();
            let phi = golden * i as f64;
            d.push(Vector3::new(r * phi.cos(), r * phi.sin(), z));
        }
        for k in 0..3 {
            for sign in [1.0, -1.0] {
                let mut v = Vector3::zeros();
                v[k] = sign;
                d.push(v);
            }
        }
        for sx in [1.0, -1.0] {
            for sy in [1.0, -1.0] {
                for sz in [1.0, -1.0] {
                    d.push(Vector3::new(sx, sy, sz).normalize());
                }
            }
        }
        d
    })
}

/// Largest `distance` over probe points on the sphere's surface.
pub(super) fn protrusion(s: &Sphere, distance: impl Fn(&P) -> f64) -> f64 {
    let c = pt(s.center);
    probe_directions()
        .iter()
        .map(|d| distance(&(c + d * s.radius)))
        .fold(0.0, f64::max)
}
