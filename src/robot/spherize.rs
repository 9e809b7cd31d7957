//! Sphere models generated from a robot's collision geometry (`armplan spherize`).
//!
//! [`spherize`] turns every link's collision elements into spheres in the link
//! frame (metres), the input of the sphere-based collision checker (see
//! [`crate::robot::spheres`]); [`evaluate`] measures any sphere model (ours,
//! hand-made, another tool's) against the same geometry.
//!
//! ```
//! use armplan::robot::spherize::{spherize, SpherizeSettings};
//! use armplan::robot::spheres::{write_sphere_toml, SphereModel};
//!
//! let robot = armplan::Robot::from_urdf_file("robots/gen/planar_3dof.urdf")?;
//! let settings = SpherizeSettings { max_per_link: 6, ..SpherizeSettings::default() };
//! let (map, reports) = spherize(&robot, &settings)?;
//! for r in &reports {
//!     assert!(r.covered && r.spheres <= 6);
//! }
//! let toml = write_sphere_toml(&map, "generated for the docs");
//! assert!(toml.contains("[collision_spheres]"));
//! let model = SphereModel::from_map(&robot, &map, "<docs>")?;
//! assert_eq!(model.len(), reports.iter().map(|r| r.spheres).sum::<usize>());
//! # Ok::<(), armplan::Error>(())
//! ```
//!
//! # Guarantee: coverage
//! The spheres of a link **cover** its geometry; the generator grows radii
//! rather than give this up, whatever the budget:
//! - primitives (box, sphere, cylinder, capsule) are covered exactly, as
//!   solids: each sphere encloses one cell of a decomposition of the primitive;
//! - a mesh's whole surface is covered: each triangle is cut into
//!   sub-triangles (edges ≤ half the sample spacing) and each sub-triangle is
//!   made to lie inside one sphere, which, a ball being convex, covers every
//!   point of it, vertices included. The interior is covered at the interior
//!   samples used for clustering (and so wherever it is near the surface).
//!
//! Centres are rounded to 1 µm, the precision
//! [`crate::robot::spheres::write_sphere_toml`] writes, and radii are grown by
//! the rounding and rounded up, so the written file keeps the guarantee.
//!
//! # Method per element
//! - **Sphere**: the sphere itself.
//! - **Capsule**: a row of `n` equal spheres whose centres run from one end of
//!   the segment to the other (radius `√(r² + (d/2)²)` for spacing `d`).
//! - **Cylinder**: `n` equal slabs along the axis, each one disc, `m` pie
//!   sectors, or a central disc plus a ring of `m` sectors; or two thin end
//!   slabs split into sectors with a row between them (a flat cap's rim is
//!   where a sphere on the axis must bulge out most: at least `(√2 − 1)·r`).
//!   Each cell gets its smallest enclosing sphere (closed form up to a 1D convex
//!   minimisation). Every layout with the allowed count is tried.
//! - **Box**: an `nx × ny × nz` grid of cells, each enclosed by its
//!   circumscribed sphere; every grid with the allowed count is tried.
//! - **Mesh** (STL/OBJ/DAE through [`crate::mesh::load_mesh`], found with
//!   [`Robot::resolve_mesh`]): the vertices, an area-weighted random sample of
//!   the surface (`samples_per_m2`, seeded [`Xoshiro256PlusPlus`]) and interior
//!   samples (rejection in the bounding box with a generalized winding-number
//!   test, Jacobson et al. 2013, evaluated fast after Barill et al. 2018) are
//!   clustered into `k` spheres two ways, and the one with less protrusion is
//!   kept: (1) centres at interior samples, costing a surface point
//!   `|p − c| − depth(c)`, farthest-point seeding (Gonzalez 1985) and
//!   Lloyd-style iterations under that cost; (2) plain k-means on all points
//!   with each cluster's approximate minimum enclosing ball (Bădoiu & Clarkson
//!   2003). One refinement pass then moves each sphere, worst first, to the
//!   nearby interior sample that protrudes least (measured, not estimated)
//!   while keeping the points it holds, and the surface cover step grows radii
//!   where needed.
//!
//! For each `k` the best fit with *at most* `k` spheres is kept, so an
//! element's protrusion never grows with `k`.
//!
//! # Budget per link
//! [`SpherizeSettings::max_per_link`] is shared by a link's elements. Each
//! starts with one sphere; the element with the worst protrusion gets the
//! fewest extra spheres (a mesh: up to 16 at a time, or as many as it has)
//! that lower it by at least
//! [`MIN_GAIN`] each (else it is left as it is), until every element is within
//! [`SpherizeSettings::tolerance`] or the budget is spent. Then each element
//! gives back spheres that lower no maximum: it keeps the fewest whose
//! protrusion stays within the link's worst. More budget therefore never makes
//! a link's reported protrusion worse. A link with more elements than budget
//! gets one sphere per element, then the pair whose enclosing sphere is
//! smallest is merged until the budget is met.
//!
//! # Protrusion (how far the spheres reach outside the geometry)
//! For each sphere, the largest distance from a point of the ball to the
//! element the sphere was fitted for (merged spheres: the largest over their
//! elements); 0 inside. It is an upper bound of the reach beyond the link's
//! whole geometry, since another element may fill what one leaves out
//! ([`evaluate`] measures against the union instead).
//! - Primitives: exact, in closed form. For a convex set and a ball of radius
//!   `r` whose centre lies at depth `d` inside, it is `r − d` (see
//!   `primitive_protrusion`); the layouts are compared with it too.
//! - Meshes: estimated at 142 points per sphere (128 Fibonacci-lattice
//!   directions, the 6 axis and 8 diagonal directions) as the exact distance
//!   to the nearest triangle (0 where the winding number says inside); a
//!   sampled maximum, so the true worst may be slightly larger.
//!
//! # Cost
//! Links are independent and run in parallel with the `parallel` feature; the
//! result does not depend on it. Mesh queries go through a bounding-volume
//! hierarchy. Vendor collision meshes of the Panda, UR5 and iiwa (a few
//! thousand triangles per link) take about 3–7 s of CPU in release with the
//! default settings; primitives take milliseconds.

use nalgebra::{Isometry3, Point3};
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

use crate::error::{Error, Result};
use crate::mesh::load_mesh;
use crate::robot::model::{Geometry, Robot, Shape};
use crate::robot::spheres::{Sphere, SphereMap};

mod bvh;
mod cluster;
mod geometry;
mod mesh;
mod primitive;

use cluster::{cluster, deep_cluster};
use geometry::{cover_points, cover_triangles, protrusion, pt, quantize, QUANTUM};
use mesh::LinkMesh;
use primitive::{
    primitive_area, primitive_distance, primitive_layouts, primitive_protrusion,
    sample_primitive_surface,
};

type P = Point3<f64>;

/// The largest [`SpherizeSettings::max_per_link`] accepted.
pub const MAX_SPHERES_PER_LINK: usize = 64;
/// Extra spheres tried at once for a mesh before it is left as it is (or as
/// many as it has, if more).
const MESH_LOOKAHEAD: usize = 16;
/// Least protrusion gain (m) per extra sphere worth spending budget on.
pub const MIN_GAIN: f64 = 2.5e-4;
/// Largest primitive size or mesh extent (m) accepted: beyond it sampling
/// densities and floating-point sums stop making sense.
const MAX_SIZE: f64 = 1e4;
/// Surface samples per element are clamped to this range.
const SURFACE_SAMPLES: (usize, usize) = (256, 20_000);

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
    /// Largest distance (m) from a vertex or surface sample to the nearest
    /// sphere, 0 when covered: how far an existing model misses the geometry
    /// (see [`evaluate`]).
    pub worst_gap: f64,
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
pub fn spherize(
    robot: &Robot,
    settings: &SpherizeSettings,
) -> Result<(SphereMap, Vec<LinkReport>)> {
    settings.validate()?;
    let links: Vec<usize> = (0..robot.links().len())
        .filter(|&l| !robot.links()[l].collision.is_empty())
        .collect();
    // Links are independent (own seeds), so the result does not depend on
    // the order of work; errors are reported for the first failing link.
    #[cfg(feature = "parallel")]
    let results: Vec<Result<(Vec<Sphere>, LinkReport)>> = {
        use rayon::prelude::*;
        links
            .par_iter()
            .map(|&l| spherize_link(robot, l, settings))
            .collect()
    };
    #[cfg(not(feature = "parallel"))]
    let results: Vec<Result<(Vec<Sphere>, LinkReport)>> = links
        .iter()
        .map(|&l| spherize_link(robot, l, settings))
        .collect();
    let mut map = SphereMap::new();
    let mut reports = Vec::with_capacity(results.len());
    for r in results {
        let (spheres, report) = r?;
        map.insert(report.link.clone(), spheres);
        reports.push(report);
    }
    Ok((map, reports))
}

/// Measures an existing sphere model (for instance a hand-made or another
/// tool's file) against `robot`'s collision geometry, with the samples and
/// probes [`spherize`] uses.
///
/// One report per link with collision geometry, in link order: its sphere
/// count, the worst protrusion measured against the union of the link's
/// elements (so it may be below what [`spherize`] reports for its own
/// spheres, which measures each sphere against its own element), and whether
/// every mesh vertex and surface sample lies inside some sphere (within
/// 1 µm). Links of `spheres` that `robot` lacks are ignored.
///
/// Errors: as [`spherize`].
pub fn evaluate(
    robot: &Robot,
    spheres: &SphereMap,
    settings: &SpherizeSettings,
) -> Result<Vec<LinkReport>> {
    settings.validate()?;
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
        let own = spheres.get(&link.name).map(Vec::as_slice).unwrap_or(&[]);
        let worst_gap = worst_gap(&parts, own);
        let covered = worst_gap <= QUANTUM;
        let worst_protrusion = own
            .iter()
            .map(|s| {
                protrusion(s, |q| {
                    parts
                        .iter()
                        .map(|p| p.distance(q))
                        .fold(f64::INFINITY, f64::min)
                })
            })
            .fold(0.0, f64::max);
        reports.push(LinkReport {
            link: link.name.clone(),
            spheres: own.len(),
            worst_protrusion,
            covered,
            worst_gap,
        });
    }
    Ok(reports)
}

/// Spheres and report of link `li` (which has collision geometry).
fn spherize_link(
    robot: &Robot,
    li: usize,
    settings: &SpherizeSettings,
) -> Result<(Vec<Sphere>, LinkReport)> {
    let link = &robot.links()[li];
    let mut parts = Vec::with_capacity(link.collision.len());
    for (gi, g) in link.collision.iter().enumerate() {
        let seed = mix(settings.seed, li as u64, gi as u64);
        parts.push(Part::new(robot, &link.name, g, settings, seed)?);
    }
    let (mut spheres, owners) = fit_link(&mut parts, settings);
    quantize(&mut spheres);
    let worst_gap = worst_gap(&parts, &spheres);
    let covered = worst_gap == 0.0;
    let worst_protrusion = owners
        .iter()
        .zip(&spheres)
        .map(|(own, s)| {
            own.iter()
                .map(|&i| parts[i].sphere_protrusion(s))
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    let report = LinkReport {
        link: link.name.clone(),
        spheres: spheres.len(),
        worst_protrusion,
        covered,
        worst_gap,
    };
    Ok((spheres, report))
}

/// Largest distance from a coverage point of `parts` to the nearest sphere
/// (0 when all are inside; infinite without spheres).
fn worst_gap(parts: &[Part], spheres: &[Sphere]) -> f64 {
    parts
        .iter()
        .flat_map(|p| p.coverage_points())
        .map(|q| {
            spheres
                .iter()
                .map(|s| ((q - pt(s.center)).norm() - s.radius).max(0.0))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

/// A seed per (link, element), independent of the order of work.
fn mix(seed: u64, a: u64, b: u64) -> u64 {
    crate::util::mix64(
        seed ^ a.wrapping_mul(crate::util::mix::GOLDEN_GAMMA)
            ^ b.wrapping_mul(0xC2B2_AE3D_27D4_EB4F),
    )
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
        // The fewest extra spheres that improve this element by at least
        // MIN_GAIN each, if any (meshes, whose fits are costly: up to
        // MESH_LOOKAHEAD at a time, or doubling the count).
        let mut improved = false;
        let lookahead = if parts[i].is_mesh() {
            MESH_LOOKAHEAD.max(counts[i])
        } else {
            budget
        };
        for extra in 1..=(budget - used).min(lookahead) {
            if parts[i].best(counts[i] + extra).protrusion <= current - MIN_GAIN * extra as f64 {
                counts[i] += extra;
                improved = true;
                break;
            }
        }
        if !improved {
            saturated[i] = true;
        }
    }
    // Give back what does not lower the link's worst protrusion (spheres an
    // element got while another element, which could not improve, kept the
    // worst): each element keeps the fewest spheres within that worst.
    let worst = (0..parts.len())
        .map(|i| parts[i].best(counts[i]).protrusion)
        .fold(settings.tolerance, f64::max);
    for (i, part) in parts.iter_mut().enumerate() {
        while counts[i] > 1 && part.best(counts[i] - 1).protrusion <= worst {
            counts[i] -= 1;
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
    Primitive {
        shape: Shape,
        origin: Isometry3<f64>,
    },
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
    fn new(
        robot: &Robot,
        link: &str,
        g: &Geometry,
        settings: &SpherizeSettings,
        seed: u64,
    ) -> Result<Part> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let count = |area: f64| {
            ((area * settings.samples_per_m2).ceil() as usize)
                .clamp(SURFACE_SAMPLES.0, SURFACE_SAMPLES.1)
        };
        match &g.shape {
            Shape::Mesh { uri, scale } => {
                let path = robot.resolve_mesh(link, uri)?;
                let raw = load_mesh(&path, *scale)?;
                let to_link =
                    |v: &[f32; 3]| g.origin * Point3::new(v[0] as f64, v[1] as f64, v[2] as f64);
                let vertices: Vec<P> = raw.vertices.iter().map(to_link).collect();
                let tris: Vec<[P; 3]> = raw
                    .triangles
                    .iter()
                    .map(|t| {
                        [
                            vertices[t[0] as usize],
                            vertices[t[1] as usize],
                            vertices[t[2] as usize],
                        ]
                    })
                    .collect();
                let mesh = LinkMesh::new(tris);
                if !(mesh.area.is_finite() && mesh.extent() <= MAX_SIZE) {
                    return Err(Error::Format {
                        file: path.display().to_string(),
                        message: format!(
                            "mesh of link '{link}' spans {} m (scaled), more than the {MAX_SIZE} m spherize accepts",
                            mesh.extent()
                        ),
                    });
                }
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

    /// `true` for a mesh element.
    fn is_mesh(&self) -> bool {
        matches!(self.kind, Kind::Mesh { .. })
    }

    /// How far sphere `s` (link frame) reaches outside this element (m):
    /// exact for primitives, estimated at probe points for meshes.
    fn sphere_protrusion(&self, s: &Sphere) -> f64 {
        match &self.kind {
            Kind::Primitive { shape, origin } => {
                let c = origin.inverse_transform_point(&pt(s.center));
                primitive_protrusion(shape, [c.x, c.y, c.z], s.radius)
            }
            Kind::Mesh { mesh, .. } => protrusion(s, |q| mesh.distance(q)),
        }
    }

    /// The best fit with at most `k` spheres (memoised, so monotone in `k`).
    fn best(&mut self, k: usize) -> &Fit {
        while self.memo.len() < k {
            let n = self.memo.len() + 1;
            let mut fit = self.fit_exactly(n);
            if let Some(prev) = self.memo.last() {
                // A new fit must win by more than the 1 µm rounding can undo.
                if fit
                    .as_ref()
                    .is_none_or(|f| f.protrusion >= prev.protrusion - 1e-5)
                {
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
                        .map(|s| primitive_protrusion(shape, s.center, s.radius))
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
                if let Some(b) = &best {
                    let r = refine(&b.spheres, &surface, &all, interior, mesh, *cell);
                    if r.protrusion < b.protrusion {
                        best = Some(r);
                    }
                }
                best
            }
        }
    }
}

/// One refinement pass over a mesh fit, with the real protrusion as the
/// objective: each of the (at most 4) spheres protruding at least 3/4 of the
/// worst, worst first,
/// moves to the interior sample (of the 16 nearest its centre) that protrudes
/// least while still enclosing the surface points it holds (those it contains
/// with the largest margin); then the cover step runs again. The caller keeps
/// the result only if it protrudes less.
fn refine(
    spheres: &[Sphere],
    surface: &[P],
    all: &[P],
    interior: &[P],
    mesh: &LinkMesh,
    cell: f64,
) -> Fit {
    const CANDIDATES: usize = 16;
    /// Only spheres protruding at least this share of the worst are moved,
    /// at most `MOVED` of them.
    const WORST_SHARE: f64 = 0.75;
    const MOVED: usize = 4;
    let prot = |s: &Sphere| protrusion(s, |q| mesh.distance(q));
    let mut cur: Vec<Sphere> = spheres.to_vec();
    // Each surface point's holder: the sphere containing it with the largest
    // margin. A sphere that moves keeps enclosing what it holds, and every
    // other sphere keeps its own points, so nothing is uncovered on the way.
    let holder: Vec<usize> = surface
        .iter()
        .map(|p| {
            (0..cur.len())
                .min_by(|&a, &b| {
                    ((p - pt(cur[a].center)).norm() - cur[a].radius)
                        .total_cmp(&((p - pt(cur[b].center)).norm() - cur[b].radius))
                        .then(a.cmp(&b))
                })
                .unwrap_or(0)
        })
        .collect();
    let mut order: Vec<(f64, usize)> = cur.iter().enumerate().map(|(i, s)| (prot(s), i)).collect();
    order.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    let worst = order.first().map(|o| o.0).unwrap_or(0.0);
    for &(pj, j) in order
        .iter()
        .take(MOVED)
        .take_while(|o| o.0 >= WORST_SHARE * worst)
    {
        let held: Vec<&P> = holder
            .iter()
            .zip(surface)
            .filter(|(h, _)| **h == j)
            .map(|(_, p)| p)
            .collect();
        if held.is_empty() {
            continue;
        }
        let c0 = pt(cur[j].center);
        let mut near: Vec<(f64, usize)> = interior
            .iter()
            .enumerate()
            .map(|(i, c)| ((c - c0).norm_squared(), i))
            .collect();
        let k = CANDIDATES.min(near.len());
        if k == 0 {
            continue;
        }
        near.select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut best = (pj, cur[j]);
        for &(_, i) in &near[..k] {
            let c = interior[i];
            let r = held.iter().map(|p| (*p - c).norm()).fold(0.0, f64::max);
            let cand = Sphere {
                center: [c.x, c.y, c.z],
                radius: r,
            };
            let pc = prot(&cand);
            if pc < best.0 - 1e-9 {
                best = (pc, cand);
            }
        }
        cur[j] = best.1;
    }
    cover_triangles(&mut cur, &mesh.tris, cell);
    cover_points(&mut cur, all.iter());
    let protrusion = cur.iter().map(prot).fold(0.0, f64::max);
    Fit {
        spheres: cur,
        protrusion,
    }
}

fn check_primitive(robot: &Robot, link: &str, shape: &Shape) -> Result<()> {
    let dims: Vec<f64> = match *shape {
        Shape::Box { size } => size.to_vec(),
        Shape::Sphere { radius } => vec![radius],
        Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
            vec![radius, length]
        }
        Shape::Mesh { .. } => Vec::new(),
    };
    match dims
        .iter()
        .find(|d| !(d.is_finite() && **d >= 0.0 && **d <= MAX_SIZE))
    {
        Some(d) => Err(Error::InvalidArgument {
            what: format!("collision geometry of link '{link}' in {}", robot.source()),
            value: d.to_string(),
            reason: format!("primitive sizes must be finite, ≥ 0 and ≤ {MAX_SIZE} m"),
        }),
        None => Ok(()),
    }
}
