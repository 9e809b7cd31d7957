//! Primitives: exact distances, surface sampling and covering layouts.

use nalgebra::Vector3;
use rand::RngExt;
use rand_xoshiro::Xoshiro256PlusPlus;

use super::geometry::{pt, sphere};
use crate::robot::model::Shape;
use crate::robot::spheres::Sphere;

/// Outside distance (m) from `p` (shape frame) to a primitive; 0 inside.
pub(super) fn primitive_distance(shape: &Shape, p: [f64; 3]) -> f64 {
    match *shape {
        Shape::Box { size } => (0..3)
            .map(|k| (p[k].abs() - size[k] / 2.0).max(0.0).powi(2))
            .sum::<f64>()
            .sqrt(),
        Shape::Sphere { radius } => (pt(p).coords.norm() - radius).max(0.0),
        Shape::Cylinder { radius, length } => {
            let dr = (p[0].hypot(p[1]) - radius).max(0.0);
            let dz = (p[2].abs() - length / 2.0).max(0.0);
            dr.hypot(dz)
        }
        Shape::Capsule { radius, length } => {
            let z = p[2].clamp(-length / 2.0, length / 2.0);
            (Vector3::new(p[0], p[1], p[2] - z).norm() - radius).max(0.0)
        }
        Shape::Mesh { .. } => 0.0,
    }
}

/// Exactly how far a ball (centre `c` in the shape frame, radius `r`) reaches
/// outside a primitive (m).
///
/// For a convex set `G` and a centre inside it at depth `d` (distance to the
/// boundary), the worst point is `r − d` out, straight through the nearest
/// boundary point: the ball of radius `d` around `c` lies in `G`, so no point
/// of the ball is farther than `r − d` from `G`, and the supporting plane at
/// the nearest boundary point shows `r − d` is reached. For a centre outside
/// at distance `e`, the same argument gives `e + r`.
pub(super) fn primitive_protrusion(shape: &Shape, c: [f64; 3], r: f64) -> f64 {
    let outside = primitive_distance(shape, c);
    if outside > 0.0 {
        return outside + r;
    }
    let depth = match *shape {
        Shape::Box { size } => (0..3)
            .map(|k| size[k] / 2.0 - c[k].abs())
            .fold(f64::INFINITY, f64::min),
        Shape::Sphere { radius } => radius - pt(c).coords.norm(),
        Shape::Cylinder { radius, length } => {
            (radius - c[0].hypot(c[1])).min(length / 2.0 - c[2].abs())
        }
        Shape::Capsule { radius, length } => {
            let z = c[2].clamp(-length / 2.0, length / 2.0);
            radius - Vector3::new(c[0], c[1], c[2] - z).norm()
        }
        Shape::Mesh { .. } => 0.0,
    };
    (r - depth.max(0.0)).max(0.0)
}

pub(super) fn primitive_area(shape: &Shape) -> f64 {
    use std::f64::consts::PI;
    match *shape {
        Shape::Box { size: [a, b, c] } => 2.0 * (a * b + b * c + a * c),
        Shape::Sphere { radius } => 4.0 * PI * radius * radius,
        Shape::Cylinder { radius, length } => 2.0 * PI * radius * (radius + length),
        Shape::Capsule { radius, length } => 2.0 * PI * radius * (2.0 * radius + length),
        Shape::Mesh { .. } => 0.0,
    }
}

/// A uniformly random point on a primitive's surface (shape frame).
pub(super) fn sample_primitive_surface(shape: &Shape, rng: &mut Xoshiro256PlusPlus) -> [f64; 3] {
    use std::f64::consts::PI;
    let unit = |rng: &mut Xoshiro256PlusPlus| {
        let z: f64 = rng.random_range(-1.0..=1.0);
        let phi: f64 = rng.random_range(0.0..2.0 * PI);
        let r = (1.0 - z * z).sqrt();
        [r * phi.cos(), r * phi.sin(), z]
    };
    let u = |rng: &mut Xoshiro256PlusPlus| rng.random_range(-0.5..=0.5f64);
    match *shape {
        Shape::Box { size } => {
            let areas = [size[1] * size[2], size[0] * size[2], size[0] * size[1]];
            let total: f64 = areas.iter().sum();
            let mut pick = rng.random_range(0.0..=total.max(f64::MIN_POSITIVE));
            let mut axis = 2;
            for (k, a) in areas.iter().enumerate() {
                if pick <= *a {
                    axis = k;
                    break;
                }
                pick -= a;
            }
            let mut p = [u(rng) * size[0], u(rng) * size[1], u(rng) * size[2]];
            p[axis] = if rng.random_range(0..2) == 0 {
                -0.5
            } else {
                0.5
            } * size[axis];
            p
        }
        Shape::Sphere { radius } => unit(rng).map(|v| v * radius),
        Shape::Cylinder { radius, length } => {
            let side = 2.0 * PI * radius * length;
            let caps = 2.0 * PI * radius * radius;
            let phi: f64 = rng.random_range(0.0..2.0 * PI);
            if rng.random_range(0.0..=(side + caps).max(f64::MIN_POSITIVE)) <= side {
                [radius * phi.cos(), radius * phi.sin(), u(rng) * length]
            } else {
                let r = radius * rng.random_range(0.0..=1.0f64).sqrt();
                let z = if rng.random_range(0..2) == 0 {
                    -0.5
                } else {
                    0.5
                } * length;
                [r * phi.cos(), r * phi.sin(), z]
            }
        }
        Shape::Capsule { radius, length } => {
            let side = 2.0 * PI * radius * length;
            let ball = 4.0 * PI * radius * radius;
            if rng.random_range(0.0..=(side + ball).max(f64::MIN_POSITIVE)) <= side {
                let phi: f64 = rng.random_range(0.0..2.0 * PI);
                [radius * phi.cos(), radius * phi.sin(), u(rng) * length]
            } else {
                let d = unit(rng);
                let z = if d[2] >= 0.0 {
                    length / 2.0
                } else {
                    -length / 2.0
                };
                [radius * d[0], radius * d[1], radius * d[2] + z]
            }
        }
        Shape::Mesh { .. } => [0.0; 3],
    }
}

/// Every covering layout of a primitive with exactly `n` spheres (shape frame).
pub(super) fn primitive_layouts(shape: &Shape, n: usize) -> Vec<Vec<Sphere>> {
    match *shape {
        Shape::Sphere { radius } if n == 1 => vec![vec![sphere([0.0; 3], radius)]],
        Shape::Sphere { .. } => Vec::new(),
        Shape::Capsule { radius, length } => {
            if n == 1 {
                return vec![vec![sphere([0.0; 3], radius + length / 2.0)]];
            }
            let d = length / (n - 1) as f64;
            let r = radius.hypot(d / 2.0);
            vec![(0..n)
                .map(|i| sphere([0.0, 0.0, -length / 2.0 + d * i as f64], r))
                .collect()]
        }
        Shape::Box { size } => {
            let mut out = Vec::new();
            for nx in 1..=n {
                if !n.is_multiple_of(nx) {
                    continue;
                }
                for ny in 1..=n / nx {
                    if !(n / nx).is_multiple_of(ny) {
                        continue;
                    }
                    let nz = n / nx / ny;
                    out.push(box_grid(size, [nx, ny, nz]));
                }
            }
            out
        }
        Shape::Cylinder { radius, length } => {
            let mut out = Vec::new();
            for slabs in 1..=n {
                if !n.is_multiple_of(slabs) {
                    continue;
                }
                let per = n / slabs;
                let mut discs = vec![DiscLayout::Disc];
                if per == 1 {
                    // the row
                } else {
                    if per <= 16 {
                        discs.push(DiscLayout::Pie(per));
                    }
                    if (4..=17).contains(&per) {
                        discs.push(DiscLayout::Ring(per - 1));
                    }
                    discs.remove(0);
                }
                for layout in discs {
                    out.push(cylinder_layout(radius, length, slabs, layout));
                }
            }
            // Capped layouts: 2 end slabs of `per` cells, the rest a row.
            for per in 2..=17usize {
                if 2 * per >= n {
                    break;
                }
                let middle = n - 2 * per;
                let mut ends = Vec::new();
                if per <= 16 {
                    ends.push(DiscLayout::Pie(per));
                }
                if per >= 4 {
                    ends.push(DiscLayout::Ring(per - 1));
                }
                for layout in ends {
                    for f in END_SLABS {
                        let t = f * radius;
                        if 2.0 * t < length {
                            out.push(capped_cylinder_layout(radius, length, layout, t, middle));
                        }
                    }
                }
            }
            out
        }
        Shape::Mesh { .. } => Vec::new(),
    }
}

/// End-slab thicknesses of capped cylinder layouts, in radii.
const END_SLABS: [f64; 4] = [0.5, 0.75, 1.0, 1.25];

/// Circumscribed spheres of an `nx × ny × nz` grid of cells over a box.
pub(super) fn box_grid(size: [f64; 3], n: [usize; 3]) -> Vec<Sphere> {
    let cell = [0, 1, 2].map(|k| size[k] / n[k] as f64);
    let r = Vector3::from(cell).norm() / 2.0;
    let mut out = Vec::with_capacity(n[0] * n[1] * n[2]);
    let at = |k: usize, i: usize| -size[k] / 2.0 + cell[k] * (i as f64 + 0.5);
    for i in 0..n[0] {
        for j in 0..n[1] {
            for l in 0..n[2] {
                out.push(sphere([at(0, i), at(1, j), at(2, l)], r));
            }
        }
    }
    out
}

/// How one slab of a cylinder is split in its cross-section.
#[derive(Debug, Clone, Copy)]
pub(super) enum DiscLayout {
    /// One sphere on the axis.
    Disc,
    /// `m` pie sectors.
    Pie(usize),
    /// A central disc and a ring of `m` sectors.
    Ring(usize),
}

/// Cells of one slab's cross-section: (distance of the centre from the axis,
/// its angle, 2D enclosing radius).
fn disc_cells(radius: f64, layout: DiscLayout) -> Vec<(f64, f64, f64)> {
    use std::f64::consts::PI;
    let mut cells = Vec::new();
    match layout {
        DiscLayout::Disc => cells.push((0.0, 0.0, radius)),
        DiscLayout::Pie(m) => {
            let (c, r2) = sector_circle(0.0, radius, PI / m as f64);
            for j in 0..m {
                cells.push((c, 2.0 * PI * j as f64 / m as f64, r2));
            }
        }
        DiscLayout::Ring(m) => {
            let alpha = PI / m as f64;
            // Inner radius where the inner disc and the sectors need the same radius.
            let (mut lo, mut hi) = (0.0, radius);
            for _ in 0..60 {
                let mid = (lo + hi) / 2.0;
                if mid < sector_circle(mid, radius, alpha).1 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let inner = hi;
            cells.push((0.0, 0.0, inner));
            let (c, r2) = sector_circle(inner, radius, alpha);
            for j in 0..m {
                cells.push((c, 2.0 * PI * j as f64 / m as f64, r2));
            }
        }
    }
    cells
}

/// Spheres enclosing the cells of a slab `z0 ≤ z ≤ z1`.
fn slab(cells: &[(f64, f64, f64)], z0: f64, z1: f64, out: &mut Vec<Sphere>) {
    let (z, h) = ((z0 + z1) / 2.0, z1 - z0);
    for &(c, a, r2) in cells {
        out.push(sphere([c * a.cos(), c * a.sin(), z], r2.hypot(h / 2.0)));
    }
}

/// `slabs` equal slabs, each split by `layout`.
pub(super) fn cylinder_layout(
    radius: f64,
    length: f64,
    slabs: usize,
    layout: DiscLayout,
) -> Vec<Sphere> {
    let h = length / slabs as f64;
    let cells = disc_cells(radius, layout);
    let mut out = Vec::with_capacity(slabs * cells.len());
    for s in 0..slabs {
        let z0 = -length / 2.0 + h * s as f64;
        slab(&cells, z0, z0 + h, &mut out);
    }
    out
}

/// Two end slabs of thickness `t` split by `ends`, and `middle` equal slabs
/// of one sphere each between them: small spheres along the rims of the flat
/// caps, where a row of spheres on the axis must bulge out.
pub(super) fn capped_cylinder_layout(
    radius: f64,
    length: f64,
    ends: DiscLayout,
    t: f64,
    middle: usize,
) -> Vec<Sphere> {
    let cells = disc_cells(radius, ends);
    let mut out = Vec::with_capacity(2 * cells.len() + middle);
    slab(&cells, -length / 2.0, -length / 2.0 + t, &mut out);
    slab(&cells, length / 2.0 - t, length / 2.0, &mut out);
    let disc = disc_cells(radius, DiscLayout::Disc);
    let h = (length - 2.0 * t) / middle as f64;
    for s in 0..middle {
        let z0 = -length / 2.0 + t + h * s as f64;
        slab(&disc, z0, z0 + h, &mut out);
    }
    out
}

/// Smallest circle enclosing the annular sector `inner ≤ ρ ≤ outer`,
/// `|θ| ≤ alpha`: its centre's distance from the axis (on the bisector) and
/// radius. The farthest sector points from a centre `(c, 0)`, `c ≥ 0`, are the
/// corners, so the radius is `max_s √(s² + c² − 2sc·cos α)`, `s ∈ {inner, outer}`,
/// a convex function of `c`, minimised by ternary search.
pub(super) fn sector_circle(inner: f64, outer: f64, alpha: f64) -> (f64, f64) {
    let f = |c: f64| {
        let g = |s: f64| s * s + c * c - 2.0 * s * c * alpha.cos();
        g(inner).max(g(outer)).max(0.0).sqrt()
    };
    let (mut lo, mut hi) = (0.0, outer);
    for _ in 0..100 {
        let m1 = lo + (hi - lo) / 3.0;
        let m2 = hi - (hi - lo) / 3.0;
        if f(m1) <= f(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    let c = (lo + hi) / 2.0;
    // Tiny round-off margin: the cells must be enclosed.
    (c, f(c) * (1.0 + 1e-12) + 1e-12)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    /// One primitive of each kind: a flat disc-like cylinder, a capsule, a
    /// box, a sphere.
    fn test_shapes() -> Vec<Shape> {
        vec![
            Shape::Cylinder {
                radius: 0.1,
                length: 0.02,
            },
            Shape::Capsule {
                radius: 0.04,
                length: 0.3,
            },
            Shape::Box {
                size: [0.3, 0.1, 0.05],
            },
            Shape::Sphere { radius: 0.07 },
        ]
    }

    /// Every layout of every count covers its primitive as a solid: surface
    /// points (rims and corners included) and interior points.
    #[test]
    fn every_layout_covers_its_primitive() {
        let mut shapes = test_shapes();
        for (radius, length) in [(0.05, 0.4), (0.06, 0.12)] {
            shapes.push(Shape::Cylinder { radius, length });
        }
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
        let mut layouts = 0;
        for shape in &shapes {
            let mut points: Vec<[f64; 3]> = (0..3000)
                .map(|_| sample_primitive_surface(shape, &mut rng))
                .collect();
            // Rims and corners exactly.
            match *shape {
                Shape::Cylinder { radius, length } => {
                    for i in 0..360 {
                        let a = (i as f64).to_radians();
                        for z in [-length / 2.0, length / 2.0] {
                            points.push([radius * a.cos(), radius * a.sin(), z]);
                        }
                    }
                }
                Shape::Box { size } => {
                    for i in 0..8 {
                        points.push([0, 1, 2].map(|k| {
                            if i >> k & 1 == 1 {
                                size[k] / 2.0
                            } else {
                                -size[k] / 2.0
                            }
                        }));
                    }
                }
                _ => {}
            }
            // Interior: shrink surface points towards the centre.
            let inner: Vec<[f64; 3]> = points
                .iter()
                .take(2000)
                .map(|p| {
                    let f = rng.random_range(0.0..1.0);
                    p.map(|v| v * f)
                })
                .collect();
            points.extend(inner);
            for n in 1..=24 {
                for layout in primitive_layouts(shape, n) {
                    assert_eq!(layout.len(), n, "{shape:?}");
                    layouts += 1;
                    for p in &points {
                        let inside = layout
                            .iter()
                            .any(|s| (pt(*p) - pt(s.center)).norm() <= s.radius + 1e-12);
                        assert!(inside, "{shape:?} n={n}: {p:?} outside {layout:?}");
                    }
                }
            }
        }
        assert!(layouts > 200, "{layouts}");
    }

    /// The closed form is never below a dense probe of the ball's surface,
    /// and equals it up to the probe resolution.
    #[test]
    fn exact_protrusion_matches_probing() {
        let shapes = test_shapes();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(8);
        let unit = Shape::Sphere { radius: 1.0 };
        for shape in &shapes {
            for _ in 0..200 {
                let c = sample_primitive_surface(shape, &mut rng)
                    .map(|v| v * rng.random_range(0.0..1.2));
                let r = rng.random_range(0.0..0.2);
                let exact = primitive_protrusion(shape, c, r);
                let mut probed: f64 = 0.0;
                for _ in 0..20_000 {
                    let u = sample_primitive_surface(&unit, &mut rng);
                    probed = probed.max(primitive_distance(
                        shape,
                        [0, 1, 2].map(|k| c[k] + r * u[k]),
                    ));
                }
                assert!(
                    probed <= exact + 1e-12,
                    "{shape:?} {c:?} {r}: {probed} > {exact}"
                );
                assert!(
                    exact - probed < 0.02 * r + 1e-9,
                    "{shape:?} {c:?} {r}: {probed} ≪ {exact}"
                );
            }
        }
    }

    #[test]
    fn sector_circle_known_answers() {
        use std::f64::consts::PI;
        // Half disc (α = 90°): its diameter is the longest chord, so the
        // circle is centred on the axis with radius 1.
        let (c, r) = sector_circle(0.0, 1.0, PI / 2.0);
        assert!(c.abs() < 1e-6 && (r - 1.0).abs() < 1e-6, "{c} {r}");
        // 120° pie: chord √3, centre at 1/2, radius √3/2.
        let (c, r) = sector_circle(0.0, 1.0, PI / 3.0);
        assert!(
            (c - 0.5).abs() < 1e-6 && (r - 3f64.sqrt() / 2.0).abs() < 1e-6,
            "{c} {r}"
        );
    }
}
