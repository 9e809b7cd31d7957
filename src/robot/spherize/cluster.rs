//! Clustering points into enclosing spheres (meshes).

use nalgebra::{Point3, Vector3};

use super::geometry::sphere;
use crate::robot::spheres::Sphere;

type P = Point3<f64>;

/// Lloyd iterations of the mesh clustering.
const LLOYD_ITERATIONS: usize = 20;
/// Bădoiu–Clarkson iterations of the enclosing-ball step.
const BALL_ITERATIONS: usize = 100;
/// Candidate centres tried per cluster and iteration of [`deep_cluster`].
const DEEP_CANDIDATES: usize = 96;
/// Iterations of [`deep_cluster`].
const DEEP_ITERATIONS: usize = 8;

/// `k` spheres enclosing the surface points, centred at interior samples.
///
/// A sphere centred `D` deep inside a convex region with radius `R` reaches
/// about `R − D` outside it, so a surface point `p` costs `|p − c| − D(c)` for
/// centre `c`. Seeding: the deepest sample, then, for the costliest point so
/// far, the sample minimising its cost (a farthest-point rule under this
/// cost). Iterations: assign every point to its cheapest centre, then move
/// each centre to the sample (among up to 96 of those nearest the cluster
/// under the same cost) minimising the cluster's largest cost. Empty when
/// there are no interior samples (open meshes).
pub(super) fn deep_cluster(surface: &[P], interior: &[P], depth: &[f64], k: usize) -> Vec<Sphere> {
    if interior.is_empty() || surface.is_empty() {
        return Vec::new();
    }
    let cost = |p: &P, c: usize| (p - interior[c]).norm() - depth[c];
    let deepest = (0..interior.len())
        .max_by(|&a, &b| depth[a].total_cmp(&depth[b]).then(b.cmp(&a)))
        .unwrap_or(0);
    let mut centres = vec![deepest];
    let mut used = vec![false; interior.len()];
    used[deepest] = true;
    let mut worst: Vec<f64> = surface.iter().map(|p| cost(p, deepest)).collect();
    while centres.len() < k.min(interior.len()) {
        let far = (0..surface.len())
            .max_by(|&a, &b| worst[a].total_cmp(&worst[b]).then(b.cmp(&a)))
            .unwrap_or(0);
        let pick = (0..interior.len()).filter(|&c| !used[c]).min_by(|&a, &b| {
            cost(&surface[far], a)
                .total_cmp(&cost(&surface[far], b))
                .then(a.cmp(&b))
        });
        let Some(pick) = pick else { break };
        centres.push(pick);
        used[pick] = true;
        for (w, p) in worst.iter_mut().zip(surface) {
            *w = w.min(cost(p, pick));
        }
    }
    let cheapest = |p: &P, centres: &[usize]| {
        (0..centres.len())
            .min_by(|&a, &b| {
                cost(p, centres[a])
                    .total_cmp(&cost(p, centres[b]))
                    .then(a.cmp(&b))
            })
            .unwrap_or(0)
    };
    let mut assign: Vec<usize> = surface.iter().map(|p| cheapest(p, &centres)).collect();
    for _ in 0..DEEP_ITERATIONS {
        let mut moved = false;
        let owner: Vec<usize> = interior.iter().map(|p| cheapest(p, &centres)).collect();
        for (j, centre) in centres.iter_mut().enumerate() {
            let members: Vec<&P> = assign
                .iter()
                .zip(surface)
                .filter(|(a, _)| **a == j)
                .map(|(_, p)| p)
                .collect();
            if members.is_empty() {
                continue;
            }
            let own: Vec<usize> = (0..interior.len()).filter(|&c| owner[c] == j).collect();
            let stride = own.len().div_ceil(DEEP_CANDIDATES).max(1);
            let score = |c: usize| {
                members
                    .iter()
                    .map(|p| cost(p, c))
                    .fold(f64::NEG_INFINITY, f64::max)
            };
            let mut best = (score(*centre), *centre);
            for &c in own.iter().step_by(stride) {
                let s = score(c);
                if s < best.0 {
                    best = (s, c);
                }
            }
            if best.1 != *centre {
                *centre = best.1;
                moved = true;
            }
        }
        let next: Vec<usize> = surface.iter().map(|p| cheapest(p, &centres)).collect();
        if !moved && next == assign {
            break;
        }
        assign = next;
    }
    let mut out = Vec::with_capacity(centres.len());
    for (j, &c) in centres.iter().enumerate() {
        let r = assign
            .iter()
            .zip(surface)
            .filter(|(a, _)| **a == j)
            .map(|(_, p)| (p - interior[c]).norm())
            .fold(f64::NEG_INFINITY, f64::max);
        if r.is_finite() {
            let o = interior[c];
            out.push(sphere([o.x, o.y, o.z], r));
        }
    }
    out
}

/// `k` spheres enclosing `points`: farthest-point seeding, Lloyd iterations,
/// then each cluster's approximate minimum enclosing ball.
pub(super) fn cluster(points: &[P], k: usize) -> Vec<Sphere> {
    if points.is_empty() {
        return Vec::new();
    }
    let k = k.min(points.len());
    let n = points.len() as f64;
    let mean = points
        .iter()
        .fold(Vector3::zeros(), |acc, p| acc + p.coords)
        / n;
    let first = (0..points.len())
        .min_by(|&a, &b| {
            (points[a].coords - mean)
                .norm_squared()
                .total_cmp(&(points[b].coords - mean).norm_squared())
        })
        .unwrap_or(0);
    let mut centers = vec![points[first]];
    let mut nearest: Vec<f64> = points
        .iter()
        .map(|p| (p - centers[0]).norm_squared())
        .collect();
    while centers.len() < k {
        let far = (0..points.len())
            .max_by(|&a, &b| nearest[a].total_cmp(&nearest[b]).then(b.cmp(&a)))
            .unwrap_or(0);
        let c = points[far];
        centers.push(c);
        for (d, p) in nearest.iter_mut().zip(points) {
            *d = d.min((p - c).norm_squared());
        }
    }
    let mut assign = vec![0usize; points.len()];
    for it in 0..=LLOYD_ITERATIONS {
        let mut changed = false;
        for (a, p) in assign.iter_mut().zip(points) {
            let best = (0..centers.len())
                .min_by(|&x, &y| {
                    (p - centers[x])
                        .norm_squared()
                        .total_cmp(&(p - centers[y]).norm_squared())
                })
                .unwrap_or(0);
            if *a != best || it == 0 {
                changed |= *a != best;
                *a = best;
            }
        }
        if !changed && it > 0 || it == LLOYD_ITERATIONS {
            break;
        }
        let mut sum = vec![Vector3::zeros(); centers.len()];
        let mut cnt = vec![0usize; centers.len()];
        for (a, p) in assign.iter().zip(points) {
            sum[*a] += p.coords;
            cnt[*a] += 1;
        }
        for j in 0..centers.len() {
            if cnt[j] > 0 {
                centers[j] = P::from(sum[j] / cnt[j] as f64);
            }
        }
    }
    let mut out = Vec::with_capacity(centers.len());
    for (j, centre) in centers.iter().enumerate() {
        let members: Vec<&P> = assign
            .iter()
            .zip(points)
            .filter(|(a, _)| **a == j)
            .map(|(_, p)| p)
            .collect();
        if members.is_empty() {
            continue;
        }
        let radius_at = |c: &P| members.iter().map(|p| (*p - c).norm()).fold(0.0, f64::max);
        let mut c = *centre;
        let mut best = (radius_at(&c), c);
        for i in 1..=BALL_ITERATIONS {
            let far = members
                .iter()
                .max_by(|a, b| {
                    (**a - c)
                        .norm_squared()
                        .total_cmp(&(**b - c).norm_squared())
                })
                .copied()
                .unwrap_or(&c);
            c += (far - c) / (i as f64 + 1.0);
            let r = radius_at(&c);
            if r < best.0 {
                best = (r, c);
            }
        }
        out.push(sphere([best.1.x, best.1.y, best.1.z], best.0));
    }
    out
}
