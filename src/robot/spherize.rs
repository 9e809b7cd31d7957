//! Sphere models generated from a robot's collision geometry (`armplan spherize`).
//!
//! [`spherize`] turns every link's collision elements into spheres in the link
//! frame, the input of the sphere-based collision checker (see
//! [`crate::robot::spheres`]).
//!
//! # Guarantee
//! The spheres of a link **cover** its geometry:
//! - primitives (box, sphere, cylinder, capsule) are covered exactly, as solids:
//!   every sphere encloses one cell of a decomposition of the primitive;
//! - a mesh's whole surface is covered: each triangle is cut into sub-triangles
//!   and each sub-triangle is made to lie inside one sphere, which (a ball
//!   being convex) covers every point of it, vertices included. The interior is
//!   covered at the interior samples used for clustering.
//!
//! Centres are rounded to 1 µm as written by [`crate::robot::spheres::write_sphere_toml`], and
//! radii grown (rounded up) so that rounding keeps the guarantee.
//!
//! # Method
//! - **Sphere**: the sphere itself.
//! - **Capsule**: a row of `n` equal spheres whose centres run from one end of
//!   the segment to the other (radius `√(r² + (d/2)²)` for spacing `d`).
//! - **Cylinder**: `n` slabs along the axis; each slab is one disc, `m` pie
//!   sectors, or a central disc plus a ring of `m` sectors; each cell gets its
//!   smallest enclosing sphere (computed in closed form up to a 1D convex
//!   minimisation). Every layout with at most the allowed number of spheres is
//!   tried; the one with the least protrusion wins. Flat cylinders (bases) use
//!   the sector layouts, long ones a row.
//! - **Box**: an `nx × ny × nz` grid of cells, each enclosed by its
//!   circumscribed sphere; every grid with at most the allowed count is tried.
//! - **Mesh** (STL/OBJ/DAE through [`crate::mesh::load_mesh`], found with
//!   [`Robot::resolve_mesh`]): the vertices, an area-weighted random sample of
//!   the surface (`samples_per_m2`, seeded [`Xoshiro256PlusPlus`]) and interior
//!   samples (rejection sampling in the bounding box with a generalized
//!   winding-number inside test, Jacobson et al. 2013) are clustered into `k`
//!   groups: farthest-point seeding (Gonzalez 1985) and Lloyd iterations
//!   (k-means), then each group's approximate minimum enclosing ball
//!   (Bădoiu & Clarkson 2003). The surface cover step above then grows radii
//!   where needed.
//!
//! # Budget
//! A link's budget, [`SpherizeSettings::max_per_link`], is shared by its
//! collision elements. Each element starts with one sphere; the element with
//! the worst protrusion gets more until every element is within
//! [`SpherizeSettings::tolerance`] or the budget is spent. Each element's fit
//! for `k` spheres is the best fit with at most `k`, so more budget never
//! makes a link's protrusion worse. A link with more elements than the
//! budget starts from one sphere per element and merges the pair whose
//! enclosing sphere is smallest until the budget is met.
//!
//! # Protrusion
//! How far the spheres reach outside the geometry: the largest distance from a
//! point on a sphere's surface to the element the sphere was fitted for
//! (merged spheres: to the union of their elements), 0 inside. It is an upper
//! bound of the distance to the link's whole geometry, as another element may
//! fill what one element leaves out. It is estimated at 142 points per sphere
//! (128 Fibonacci-lattice directions, the 6 axis and 8 diagonal directions):
//! for primitives with the exact distance to the primitive, for meshes with
//! the exact distance to the nearest triangle (0 where the winding number
//! says the point is inside).

use nalgebra::{Isometry3, Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::error::{Error, Result};
use crate::mesh::load_mesh;
use crate::robot::model::{Geometry, Robot, Shape};
use crate::robot::spheres::{Sphere, SphereMap};

type P = Point3<f64>;

/// The largest [`SpherizeSettings::max_per_link`] accepted.
pub const MAX_SPHERES_PER_LINK: usize = 64;
/// Surface samples per element are clamped to this range.
const SURFACE_SAMPLES: (usize, usize) = (256, 20_000);
/// Lloyd iterations of the mesh clustering.
const LLOYD_ITERATIONS: usize = 20;
/// Bădoiu–Clarkson iterations of the enclosing-ball step.
const BALL_ITERATIONS: usize = 100;
/// Fibonacci directions per sphere for the protrusion estimate.
const PROBE_FIBONACCI: usize = 128;
/// Largest subdivision of one mesh triangle per edge in the cover step.
const MAX_SUBDIVISION: usize = 64;
/// Grid of sphere centres and radii (m): 1 µm, the precision of sphere files.
const QUANTUM: f64 = 1e-6;

/// Settings of [`spherize`].
#[derive(Debug, Clone, PartialEq)]
pub struct SpherizeSettings {
    /// Most spheres per link, shared by its collision elements (1 to
    /// [`MAX_SPHERES_PER_LINK`]). Default 8.
    pub max_per_link: usize,
    /// Protrusion (m) at which a link stops getting more spheres. Default 0.01.
    pub tolerance: f64,
    /// Density of random surface samples (per m²) for meshes and for the
    /// coverage check of primitives. Default 20 000 (about 7 mm apart). Each
    /// element gets between 256 and 20 000 samples.
    pub samples_per_m2: f64,
    /// Seed of the sampling RNG; the same seed gives the same spheres. Default 1.
    pub seed: u64,
}

impl Default for SpherizeSettings {
    fn default() -> Self {
        SpherizeSettings {
            max_per_link: 8,
            tolerance: 0.01,
            samples_per_m2: 20_000.0,
            seed: 1,
        }
    }
}

impl SpherizeSettings {
    /// Checks every setting's domain ([`Error::InvalidArgument`] otherwise).
    pub fn validate(&self) -> Result<()> {
        let bad = |what: &str, value: String, reason: &str| {
            Err(Error::InvalidArgument {
                what: what.into(),
                value,
                reason: reason.into(),
            })
        };
        if self.max_per_link == 0 || self.max_per_link > MAX_SPHERES_PER_LINK {
            return bad(
                "max_per_link",
                self.max_per_link.to_string(),
                "need 1 to 64 spheres per link",
            );
        }
        if !(self.tolerance.is_finite() && self.tolerance >= 0.0) {
            return bad(
                "tolerance",
                self.tolerance.to_string(),
                "need a finite number of metres ≥ 0",
            );
        }
        if !(self.samples_per_m2.is_finite() && self.samples_per_m2 > 0.0) {
            return bad(
                "samples_per_m2",
                self.samples_per_m2.to_string(),
                "need a finite density > 0",
            );
        }
        Ok(())
    }
}

/// What [`spherize`] made of one link.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkReport {
    /// The link name.
    pub link: String,
    /// Number of spheres generated.
    pub spheres: usize,
    /// Worst protrusion (m), see the module docs.
    pub worst_protrusion: f64,
    /// `true` when the final check found every vertex and surface sample of
    /// the link's geometry inside some sphere (always, unless a bug).
    pub covered: bool,
}

/// Generates spheres for every link with collision geometry.
///
/// Returns the spheres per link name (links without collision geometry are
/// left out) and one [`LinkReport`] per link with spheres, in link order.
///
/// Errors: [`Error::InvalidArgument`] for settings out of their domain or a
/// primitive with a negative or non-finite size; [`Error::MeshNotFound`],
/// [`Error::Io`] and [`Error::Format`] from locating and loading meshes.
///
/// ```
/// use armplan::robot::spherize::{spherize, SpherizeSettings};
///
/// let robot = armplan::Robot::from_urdf_file("robots/gen/arm_2dof.urdf")?;
/// let (spheres, report) = spherize(&robot, &SpherizeSettings::default())?;
/// assert_eq!(spheres.len(), report.len());
/// assert!(report.iter().all(|r| r.covered && r.spheres <= 8));
/// # Ok::<(), armplan::Error>(())
/// ```
pub fn spherize(robot: &Robot, settings: &SpherizeSettings) -> Result<(SphereMap, Vec<LinkReport>)> {
    settings.validate()?;
    let mut map = SphereMap::new();
    let mut reports = Vec::new();
    for (li, link) in robot.links().iter().enumerate() {
        if link.collision.is_empty() {
            continue;
        }
        let mut parts = Vec::with_capacity(link.collision.len());
        for (gi, g) in link.collision.iter().enumerate() {
            let seed = mix(settings.seed, li as u64, gi as u64);
            parts.push(Part::new(robot, &link.name, g, settings, seed)?);
        }
        let (mut spheres, owners) = fit_link(&mut parts, settings);
        quantize(&mut spheres);
        let covered = parts.iter().all(|p| {
            p.coverage_points()
                .all(|q| spheres.iter().any(|s| contains(s, q, 0.0)))
        });
        let worst_protrusion = owners
            .iter()
            .zip(&spheres)
            .map(|(own, s)| protrusion(s, |q| own.iter().map(|&i| parts[i].distance(q)).fold(f64::INFINITY, f64::min)))
            .fold(0.0, f64::max);
        reports.push(LinkReport {
            link: link.name.clone(),
            spheres: spheres.len(),
            worst_protrusion,
            covered,
        });
        map.insert(link.name.clone(), spheres);
    }
    Ok((map, reports))
}

/// A seed per (link, element), independent of the order of work.
fn mix(seed: u64, a: u64, b: u64) -> u64 {
    let mut z = seed ^ a.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ b.wrapping_mul(0xC2B2_AE3D_27D4_EB4F);
    // splitmix64 finaliser
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

// ------------------------------------------------------------------ budget

/// Spheres of one link and, per sphere, the elements it was fitted for.
fn fit_link(parts: &mut [Part], settings: &SpherizeSettings) -> (Vec<Sphere>, Vec<Vec<usize>>) {
    let budget = settings.max_per_link;
    if parts.len() > budget {
        return merge_to_budget(parts, budget);
    }
    let mut counts = vec![1usize; parts.len()];
    let mut saturated = vec![false; parts.len()];
    loop {
        let used: usize = counts.iter().sum();
        let worst = (0..parts.len())
            .filter(|&i| !saturated[i])
            .map(|i| (i, parts[i].best(counts[i]).protrusion))
            .filter(|&(_, p)| p > settings.tolerance)
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)));
        let Some((i, current)) = worst else { break };
        if used >= budget {
            break;
        }
        // The fewest extra spheres that improve this element, if any.
        let mut improved = false;
        for extra in 1..=budget - used {
            if parts[i].best(counts[i] + extra).protrusion < current - 1e-12 {
                counts[i] += extra;
                improved = true;
                break;
            }
        }
        if !improved {
            saturated[i] = true;
        }
    }
    let mut spheres = Vec::new();
    let mut owners = Vec::new();
    for (i, part) in parts.iter_mut().enumerate() {
        let fit = part.best(counts[i]);
        owners.extend(std::iter::repeat_n(vec![i], fit.spheres.len()));
        spheres.extend_from_slice(&fit.spheres);
    }
    (spheres, owners)
}

/// More elements than budget: one sphere each, then merge the pair with the
/// smallest enclosing sphere until `budget` remain.
fn merge_to_budget(parts: &mut [Part], budget: usize) -> (Vec<Sphere>, Vec<Vec<usize>>) {
    let mut spheres: Vec<Sphere> = Vec::new();
    let mut owners: Vec<Vec<usize>> = Vec::new();
    for (i, part) in parts.iter_mut().enumerate() {
        for s in &part.best(1).spheres {
            spheres.push(*s);
            owners.push(vec![i]);
        }
    }
    while spheres.len() > budget {
        let mut best = (f64::INFINITY, 0, 0);
        for a in 0..spheres.len() {
            for b in a + 1..spheres.len() {
                let r = enclose_two(&spheres[a], &spheres[b]).radius;
                if r < best.0 {
                    best = (r, a, b);
                }
            }
        }
        let (_, a, b) = best;
        spheres[a] = enclose_two(&spheres[a], &spheres[b]);
        let ob = owners.remove(b);
        spheres.remove(b);
        owners[a].extend(ob);
        owners[a].sort_unstable();
        owners[a].dedup();
    }
    (spheres, owners)
}

/// The smallest sphere enclosing two spheres.
fn enclose_two(a: &Sphere, b: &Sphere) -> Sphere {
    let (ca, cb) = (pt(a.center), pt(b.center));
    let d = (cb - ca).norm();
    if d + b.radius <= a.radius {
        return *a;
    }
    if d + a.radius <= b.radius {
        return *b;
    }
    let radius = (d + a.radius + b.radius) / 2.0;
    let c = ca + (cb - ca) * ((radius - a.radius) / d);
    Sphere {
        center: [c.x, c.y, c.z],
        radius,
    }
}

// ------------------------------------------------------------------ elements

/// A fit of one element: its spheres (link frame) and their protrusion.
#[derive(Debug, Clone)]
struct Fit {
    spheres: Vec<Sphere>,
    protrusion: f64,
}

enum Kind {
    /// A primitive and its pose in the link frame.
    Primitive { shape: Shape, origin: Isometry3<f64> },
    /// A mesh in the link frame.
    Mesh {
        mesh: LinkMesh,
        vertices: Vec<P>,
        interior: Vec<P>,
        /// Distance (m) from each interior sample to the surface.
        depth: Vec<f64>,
        /// Edge length of the sub-triangles of the cover step (m).
        cell: f64,
    },
}

/// One collision element prepared for fitting.
struct Part {
    kind: Kind,
    /// Random surface samples (link frame).
    samples: Vec<P>,
    /// `memo[k - 1]`: the best fit with at most `k` spheres.
    memo: Vec<Fit>,
}

impl Part {
    fn new(robot: &Robot, link: &str, g: &Geometry, settings: &SpherizeSettings, seed: u64) -> Result<Part> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let count = |area: f64| {
            ((area * settings.samples_per_m2).ceil() as usize).clamp(SURFACE_SAMPLES.0, SURFACE_SAMPLES.1)
        };
        match &g.shape {
            Shape::Mesh { uri, scale } => {
                let path = robot.resolve_mesh(link, uri)?;
                let raw = load_mesh(&path, *scale)?;
                let to_link = |v: &[f32; 3]| g.origin * Point3::new(v[0] as f64, v[1] as f64, v[2] as f64);
                let vertices: Vec<P> = raw.vertices.iter().map(to_link).collect();
                let tris: Vec<[P; 3]> = raw
                    .triangles
                    .iter()
                    .map(|t| [vertices[t[0] as usize], vertices[t[1] as usize], vertices[t[2] as usize]])
                    .collect();
                let mesh = LinkMesh::new(tris);
                let n = count(mesh.area);
                let samples = mesh.sample_surface(n, &mut rng);
                let interior = mesh.sample_interior(n / 2, &mut rng);
                let depth = interior.iter().map(|p| mesh.surface_distance(p)).collect();
                let cell = 0.5 / settings.samples_per_m2.sqrt();
                Ok(Part {
                    kind: Kind::Mesh {
                        mesh,
                        vertices,
                        interior,
                        depth,
                        cell,
                    },
                    samples,
                    memo: Vec::new(),
                })
            }
            shape => {
                check_primitive(robot, link, shape)?;
                let n = count(primitive_area(shape));
                let samples = (0..n)
                    .map(|_| g.origin * pt(sample_primitive_surface(shape, &mut rng)))
                    .collect();
                Ok(Part {
                    kind: Kind::Primitive {
                        shape: shape.clone(),
                        origin: g.origin,
                    },
                    samples,
                    memo: Vec::new(),
                })
            }
        }
    }

    /// Outside distance (m) from `p` (link frame) to the element; 0 inside.
    fn distance(&self, p: &P) -> f64 {
        match &self.kind {
            Kind::Primitive { shape, origin } => {
                let l = origin.inverse_transform_point(p);
                primitive_distance(shape, [l.x, l.y, l.z])
            }
            Kind::Mesh { mesh, .. } => mesh.distance(p),
        }
    }

    /// Points that must lie inside the spheres (vertices and surface samples).
    fn coverage_points(&self) -> impl Iterator<Item = &P> + '_ {
        let vertices: &[P] = match &self.kind {
            Kind::Mesh { vertices, .. } => vertices,
            Kind::Primitive { .. } => &[],
        };
        vertices.iter().chain(&self.samples)
    }

    /// The best fit with at most `k` spheres (memoised, so monotone in `k`).
    fn best(&mut self, k: usize) -> &Fit {
        while self.memo.len() < k {
            let n = self.memo.len() + 1;
            let mut fit = self.fit_exactly(n);
            if let Some(prev) = self.memo.last() {
                if fit.as_ref().is_none_or(|f| f.protrusion >= prev.protrusion) {
                    fit = Some(prev.clone());
                }
            }
            // n = 1 always yields a fit.
            self.memo.push(fit.unwrap_or(Fit {
                spheres: Vec::new(),
                protrusion: 0.0,
            }));
        }
        &self.memo[k - 1]
    }

    /// The best fit with exactly `n` spheres, if this element has one.
    fn fit_exactly(&self, n: usize) -> Option<Fit> {
        match &self.kind {
            Kind::Primitive { shape, origin } => {
                let mut best: Option<Fit> = None;
                for local in primitive_layouts(shape, n) {
                    let p = local
                        .iter()
                        .map(|s| protrusion(s, |q| primitive_distance(shape, [q.x, q.y, q.z])))
                        .fold(0.0, f64::max);
                    if best.as_ref().is_none_or(|b| p < b.protrusion) {
                        best = Some(Fit {
                            spheres: local,
                            protrusion: p,
                        });
                    }
                }
                let mut fit = best?;
                for s in &mut fit.spheres {
                    let c = origin * pt(s.center);
                    s.center = [c.x, c.y, c.z];
                }
                // Floating-point noise only: the layouts cover exactly.
                cover_points(&mut fit.spheres, self.samples.iter());
                Some(fit)
            }
            Kind::Mesh {
                mesh,
                vertices,
                interior,
                depth,
                cell,
            } => {
                let surface: Vec<P> = vertices.iter().chain(&self.samples).copied().collect();
                let all: Vec<P> = surface.iter().chain(interior).copied().collect();
                let mut best: Option<Fit> = None;
                for mut spheres in [deep_cluster(&surface, interior, depth, n), cluster(&all, n)] {
                    if spheres.is_empty() {
                        continue;
                    }
                    cover_triangles(&mut spheres, &mesh.tris, *cell);
                    cover_points(&mut spheres, all.iter());
                    let p = spheres
                        .iter()
                        .map(|s| protrusion(s, |q| mesh.distance(q)))
                        .fold(0.0, f64::max);
                    if best.as_ref().is_none_or(|b| p < b.protrusion) {
                        best = Some(Fit {
                            spheres,
                            protrusion: p,
                        });
                    }
                }
                best
            }
        }
    }
}

fn check_primitive(robot: &Robot, link: &str, shape: &Shape) -> Result<()> {
    let dims: Vec<f64> = match *shape {
        Shape::Box { size } => size.to_vec(),
        Shape::Sphere { radius } => vec![radius],
        Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => vec![radius, length],
        Shape::Mesh { .. } => Vec::new(),
    };
    match dims.iter().find(|d| !(d.is_finite() && **d >= 0.0)) {
        Some(d) => Err(Error::InvalidArgument {
            what: format!("collision geometry of link '{link}' in {}", robot.source()),
            value: d.to_string(),
            reason: "primitive sizes must be finite and ≥ 0".into(),
        }),
        None => Ok(()),
    }
}

// ------------------------------------------------------------------ geometry helpers

fn pt(c: [f64; 3]) -> P {
    Point3::new(c[0], c[1], c[2])
}

fn sphere(c: [f64; 3], radius: f64) -> Sphere {
    Sphere { center: c, radius }
}

fn contains(s: &Sphere, p: &P, tol: f64) -> bool {
    (p - pt(s.center)).norm() <= s.radius + tol
}

/// Grows spheres so that every point lies in one (the one needing least growth).
fn cover_points<'a>(spheres: &mut [Sphere], points: impl Iterator<Item = &'a P>) {
    if spheres.is_empty() {
        return;
    }
    for p in points {
        let mut best = (f64::INFINITY, 0);
        for (i, s) in spheres.iter().enumerate() {
            let need = (p - pt(s.center)).norm() - s.radius;
            if need <= 0.0 {
                best = (need, i);
                break;
            }
            if need < best.0 {
                best = (need, i);
            }
        }
        if best.0 > 0.0 {
            spheres[best.1].radius += best.0;
        }
    }
}

/// Makes each sub-triangle (edges ≤ `cell`) of every triangle lie inside one
/// sphere, so the whole surface is covered.
fn cover_triangles(spheres: &mut [Sphere], tris: &[[P; 3]], cell: f64) {
    if spheres.is_empty() {
        return;
    }
    for t in tris {
        let longest = (t[1] - t[0]).norm().max((t[2] - t[1]).norm()).max((t[0] - t[2]).norm());
        let m = ((longest / cell).ceil() as usize).clamp(1, MAX_SUBDIVISION);
        let at = |i: usize, j: usize| t[0] + (t[1] - t[0]) * (i as f64 / m as f64) + (t[2] - t[0]) * (j as f64 / m as f64);
        for i in 0..m {
            for j in 0..m - i {
                cover_corners(spheres, [at(i, j), at(i + 1, j), at(i, j + 1)]);
                if i + j + 1 < m {
                    cover_corners(spheres, [at(i + 1, j), at(i, j + 1), at(i + 1, j + 1)]);
                }
            }
        }
    }
}

fn cover_corners(spheres: &mut [Sphere], c: [P; 3]) {
    let mut best = (f64::INFINITY, 0);
    for (i, s) in spheres.iter().enumerate() {
        let o = pt(s.center);
        let need = c.iter().map(|p| (p - o).norm()).fold(0.0, f64::max) - s.radius;
        if need <= 0.0 {
            return;
        }
        if need < best.0 {
            best = (need, i);
        }
    }
    spheres[best.1].radius += best.0;
}

/// Rounds centres to [`QUANTUM`] and radii up, keeping every sphere's old ball inside.
fn quantize(spheres: &mut [Sphere]) {
    for s in spheres {
        let old = pt(s.center);
        for v in &mut s.center {
            *v = (*v / QUANTUM).round() * QUANTUM;
        }
        let grown = s.radius + (pt(s.center) - old).norm();
        s.radius = ((grown / QUANTUM).ceil() + 1.0) * QUANTUM;
    }
}

/// The probe directions of the protrusion estimate.
fn probe_directions() -> &'static [Vector3<f64>] {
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
fn protrusion(s: &Sphere, distance: impl Fn(&P) -> f64) -> f64 {
    let c = pt(s.center);
    probe_directions()
        .iter()
        .map(|d| distance(&(c + d * s.radius)))
        .fold(0.0, f64::max)
}

// ------------------------------------------------------------------ primitives

/// Outside distance (m) from `p` (shape frame) to a primitive; 0 inside.
fn primitive_distance(shape: &Shape, p: [f64; 3]) -> f64 {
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

fn primitive_area(shape: &Shape) -> f64 {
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
fn sample_primitive_surface(shape: &Shape, rng: &mut Xoshiro256PlusPlus) -> [f64; 3] {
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
            p[axis] = if rng.random_range(0..2) == 0 { -0.5 } else { 0.5 } * size[axis];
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
                let z = if rng.random_range(0..2) == 0 { -0.5 } else { 0.5 } * length;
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
                let z = if d[2] >= 0.0 { length / 2.0 } else { -length / 2.0 };
                [radius * d[0], radius * d[1], radius * d[2] + z]
            }
        }
        Shape::Mesh { .. } => [0.0; 3],
    }
}

/// Every covering layout of a primitive with exactly `n` spheres (shape frame).
fn primitive_layouts(shape: &Shape, n: usize) -> Vec<Vec<Sphere>> {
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
                if n % nx != 0 {
                    continue;
                }
                for ny in 1..=n / nx {
                    if (n / nx) % ny != 0 {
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
                if n % slabs != 0 {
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
            out
        }
        Shape::Mesh { .. } => Vec::new(),
    }
}

/// Circumscribed spheres of an `nx × ny × nz` grid of cells over a box.
fn box_grid(size: [f64; 3], n: [usize; 3]) -> Vec<Sphere> {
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
enum DiscLayout {
    /// One sphere on the axis.
    Disc,
    /// `m` pie sectors.
    Pie(usize),
    /// A central disc and a ring of `m` sectors.
    Ring(usize),
}

fn cylinder_layout(radius: f64, length: f64, slabs: usize, layout: DiscLayout) -> Vec<Sphere> {
    let h = length / slabs as f64;
    // (radial offset of centre, 2D radius) of the cells of one slab; offset 0 = on the axis.
    let mut cells: Vec<(f64, f64, f64)> = Vec::new(); // (offset, angle, 2D radius)
    match layout {
        DiscLayout::Disc => cells.push((0.0, 0.0, radius)),
        DiscLayout::Pie(m) => {
            let (c, r2) = sector_circle(0.0, radius, std::f64::consts::PI / m as f64);
            for j in 0..m {
                cells.push((c, 2.0 * std::f64::consts::PI * j as f64 / m as f64, r2));
            }
        }
        DiscLayout::Ring(m) => {
            let alpha = std::f64::consts::PI / m as f64;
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
                cells.push((c, 2.0 * std::f64::consts::PI * j as f64 / m as f64, r2));
            }
        }
    }
    let mut out = Vec::with_capacity(slabs * cells.len());
    for s in 0..slabs {
        let z = -length / 2.0 + h * (s as f64 + 0.5);
        for &(c, a, r2) in &cells {
            out.push(sphere([c * a.cos(), c * a.sin(), z], r2.hypot(h / 2.0)));
        }
    }
    out
}

/// Smallest circle enclosing the annular sector `inner ≤ ρ ≤ outer`,
/// `|θ| ≤ alpha`: its centre's distance from the axis (on the bisector) and
/// radius. The farthest sector points from a centre `(c, 0)`, `c ≥ 0`, are the
/// corners, so the radius is `max_s √(s² + c² − 2sc·cos α)`, `s ∈ {inner, outer}`,
/// a convex function of `c`, minimised by ternary search.
fn sector_circle(inner: f64, outer: f64, alpha: f64) -> (f64, f64) {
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

// ------------------------------------------------------------------ meshes

/// A triangle mesh in the link frame with the queries spherizing needs.
struct LinkMesh {
    tris: Vec<[P; 3]>,
    /// Cumulative triangle areas, for area-weighted sampling.
    cumulative: Vec<f64>,
    area: f64,
    lo: P,
    hi: P,
}

impl LinkMesh {
    fn new(tris: Vec<[P; 3]>) -> LinkMesh {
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
        LinkMesh {
            tris,
            cumulative,
            area,
            lo,
            hi,
        }
    }

    fn sample_surface(&self, n: usize, rng: &mut Xoshiro256PlusPlus) -> Vec<P> {
        if self.area <= 0.0 {
            return Vec::new();
        }
        (0..n)
            .map(|_| {
                let a = rng.random_range(0.0..self.area);
                let i = self.cumulative.partition_point(|&c| c <= a).min(self.tris.len() - 1);
                let t = &self.tris[i];
                let (u, v): (f64, f64) = (rng.random_range(0.0..=1.0), rng.random_range(0.0..=1.0));
                let su = u.sqrt();
                t[0] + (t[1] - t[0]) * (su * (1.0 - v)) + (t[2] - t[0]) * (su * v)
            })
            .collect()
    }

    /// Up to `n` points inside, by rejection in the bounding box (at most `8n` tries).
    fn sample_interior(&self, n: usize, rng: &mut Xoshiro256PlusPlus) -> Vec<P> {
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

    /// Generalized winding number test (either orientation): `|w| > 1/2`.
    fn inside(&self, p: &P) -> bool {
        if (0..3).any(|k| p[k] < self.lo[k] || p[k] > self.hi[k]) {
            return false;
        }
        let mut omega = 0.0;
        for t in &self.tris {
            let (a, b, c) = (t[0] - p, t[1] - p, t[2] - p);
            let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
            // Van Oosterom & Strackee (1983): solid angle of a triangle.
            let num = a.dot(&b.cross(&c));
            let den = la * lb * lc + a.dot(&b) * lc + a.dot(&c) * lb + b.dot(&c) * la;
            omega += 2.0 * num.atan2(den);
        }
        (omega / (4.0 * std::f64::consts::PI)).abs() > 0.5
    }

    /// Distance (m) to the nearest triangle; 0 inside.
    fn distance(&self, p: &P) -> f64 {
        if self.inside(p) {
            return 0.0;
        }
        self.surface_distance(p)
    }

    /// Distance (m) to the nearest triangle, inside or out.
    fn surface_distance(&self, p: &P) -> f64 {
        self.tris
            .iter()
            .map(|t| point_triangle_distance(p, t))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Distance from `p` to a triangle: to its plane when the projection falls
/// inside, else to the nearest edge.
fn point_triangle_distance(p: &P, t: &[P; 3]) -> f64 {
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

fn point_segment_distance(p: &P, a: &P, b: &P) -> f64 {
    let ab = b - a;
    let l2 = ab.norm_squared();
    let s = if l2 > 0.0 { ((p - a).dot(&ab) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + ab * s)).norm()
}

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
fn deep_cluster(surface: &[P], interior: &[P], depth: &[f64], k: usize) -> Vec<Sphere> {
    if interior.is_empty() || surface.is_empty() {
        return Vec::new();
    }
    let cost = |p: &P, c: usize| (p - interior[c]).norm() - depth[c];
    let deepest = (0..interior.len())
        .max_by(|&a, &b| depth[a].total_cmp(&depth[b]).then(b.cmp(&a)))
        .unwrap_or(0);
    let mut centres = vec![deepest];
    let mut worst: Vec<f64> = surface.iter().map(|p| cost(p, deepest)).collect();
    while centres.len() < k.min(interior.len()) {
        let far = (0..surface.len())
            .max_by(|&a, &b| worst[a].total_cmp(&worst[b]).then(b.cmp(&a)))
            .unwrap_or(0);
        let pick = (0..interior.len())
            .filter(|c| !centres.contains(c))
            .min_by(|&a, &b| cost(&surface[far], a).total_cmp(&cost(&surface[far], b)).then(a.cmp(&b)));
        let Some(pick) = pick else { break };
        centres.push(pick);
        for (w, p) in worst.iter_mut().zip(surface) {
            *w = w.min(cost(p, pick));
        }
    }
    let cheapest = |p: &P, centres: &[usize]| {
        (0..centres.len())
            .min_by(|&a, &b| cost(p, centres[a]).total_cmp(&cost(p, centres[b])).then(a.cmp(&b)))
            .unwrap_or(0)
    };
    let mut assign: Vec<usize> = surface.iter().map(|p| cheapest(p, &centres)).collect();
    for _ in 0..DEEP_ITERATIONS {
        let mut moved = false;
        let owner: Vec<usize> = interior.iter().map(|p| cheapest(p, &centres)).collect();
        for j in 0..centres.len() {
            let members: Vec<&P> = assign.iter().zip(surface).filter(|(a, _)| **a == j).map(|(_, p)| p).collect();
            if members.is_empty() {
                continue;
            }
            let own: Vec<usize> = (0..interior.len()).filter(|&c| owner[c] == j).collect();
            let stride = own.len().div_ceil(DEEP_CANDIDATES).max(1);
            let score = |c: usize| members.iter().map(|p| cost(p, c)).fold(f64::NEG_INFINITY, f64::max);
            let mut best = (score(centres[j]), centres[j]);
            for &c in own.iter().step_by(stride) {
                let s = score(c);
                if s < best.0 {
                    best = (s, c);
                }
            }
            if best.1 != centres[j] {
                centres[j] = best.1;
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
fn cluster(points: &[P], k: usize) -> Vec<Sphere> {
    if points.is_empty() {
        return Vec::new();
    }
    let k = k.min(points.len());
    let n = points.len() as f64;
    let mean = points.iter().fold(Vector3::zeros(), |acc, p| acc + p.coords) / n;
    let first = (0..points.len())
        .min_by(|&a, &b| {
            (points[a].coords - mean)
                .norm_squared()
                .total_cmp(&(points[b].coords - mean).norm_squared())
        })
        .unwrap_or(0);
    let mut centers = vec![points[first]];
    let mut nearest: Vec<f64> = points.iter().map(|p| (p - centers[0]).norm_squared()).collect();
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
                .min_by(|&x, &y| (p - centers[x]).norm_squared().total_cmp(&(p - centers[y]).norm_squared()))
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
    for j in 0..centers.len() {
        let members: Vec<&P> = assign.iter().zip(points).filter(|(a, _)| **a == j).map(|(_, p)| p).collect();
        if members.is_empty() {
            continue;
        }
        let radius_at = |c: &P| members.iter().map(|p| (*p - c).norm()).fold(0.0, f64::max);
        let mut c = centers[j];
        let mut best = (radius_at(&c), c);
        for i in 1..=BALL_ITERATIONS {
            let far = members
                .iter()
                .max_by(|a, b| (**a - c).norm_squared().total_cmp(&(**b - c).norm_squared()))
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

