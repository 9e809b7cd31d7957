//! The world: named obstacles, kept per primitive type in struct-of-arrays
//! blocks for the sphere kernels, and as parry3d shapes for exact checks.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3};

use crate::collision::kernels::sphere_capsule::{
    capsule_mask_vs_batch, sphere_capsule_one, Capsule,
};
use crate::collision::kernels::sphere_cuboid::{cuboid_mask_vs_batch, sphere_cuboid_one, Cuboid};
use crate::collision::kernels::sphere_cylinder::{
    cylinder_mask_vs_batch, sphere_cylinder_one, Cylinder,
};
use crate::collision::kernels::sphere_points::PointCloud;
use crate::collision::kernels::sphere_sphere::{
    sphere_mask_vs_batch, sphere_mask_vs_full_batch, sphere_sphere_one,
};
use crate::collision::kernels::{SphereBatch, LANES};
use crate::collision::parry::{parry_trimesh, to_parry, ParryShapeKind};
use crate::error::{Error, Result, ResultExt};
use crate::mesh::TriangleMesh;

/// An obstacle's geometry, in its own frame (cylinders and capsules along z).
#[derive(Debug, Clone)]
pub enum ObstacleShape {
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A box with full edge lengths.
    Cuboid {
        /// Full edge lengths (m).
        size: [f64; 3],
    },
    /// A capsule along z: cylinder part of `length`, hemispherical caps.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length of the cylindrical part (m).
        length: f64,
    },
    /// A solid cylinder along z.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Full length (m).
        length: f64,
    },
    /// A triangle mesh.
    Mesh {
        /// The mesh (vertices in the obstacle frame).
        mesh: Arc<TriangleMesh>,
        /// Where it came from (for messages).
        file: String,
    },
    /// Points, each a ball of `radius`.
    Points {
        /// The points in the obstacle frame (m).
        points: Arc<Vec<[f32; 3]>>,
        /// Radius around each point (m).
        radius: f64,
    },
}

/// A named obstacle placed in the world.
#[derive(Debug, Clone)]
pub struct Obstacle {
    /// Name, as used in messages (`panda_hand <-> table`).
    pub name: String,
    /// Pose of the obstacle frame in the world.
    pub pose: Isometry3<f64>,
    /// Geometry.
    pub shape: ObstacleShape,
}

impl Obstacle {
    /// An obstacle at `pose`.
    pub fn new(name: impl Into<String>, pose: Isometry3<f64>, shape: ObstacleShape) -> Obstacle {
        Obstacle {
            name: name.into(),
            pose,
            shape,
        }
    }

    /// The parry3d shape kind of this obstacle (`None` for point clouds).
    pub fn parry_kind(&self) -> Result<Option<ParryShapeKind>> {
        Ok(Some(match &self.shape {
            ObstacleShape::Sphere { radius } => ParryShapeKind::Ball(*radius as f32),
            ObstacleShape::Cuboid { size } => {
                ParryShapeKind::Cuboid(size.map(|v| (v / 2.0) as f32))
            }
            ObstacleShape::Capsule { radius, length } => {
                ParryShapeKind::Capsule((*length / 2.0) as f32, *radius as f32)
            }
            ObstacleShape::Cylinder { radius, length } => {
                ParryShapeKind::Cylinder((*length / 2.0) as f32, *radius as f32)
            }
            ObstacleShape::Mesh { mesh, file } => ParryShapeKind::Mesh(parry_trimesh(mesh, file)?),
            ObstacleShape::Points { .. } => return Ok(None),
        }))
    }
}

/// A placed parry3d shape.
pub type PlacedShape = (Arc<dyn parry3d::shape::Shape>, parry3d::math::Pose);

/// The obstacles of a scene: each primitive in its f32 kernel form, with
/// bounding spheres for the coarse pass; point clouds; exact (parry3d)
/// shapes for meshes and reports.
#[derive(Clone, Default)]
pub struct World {
    obstacles: Vec<Obstacle>,
    clouds: Vec<(usize, PointCloud)>,
    /// Exact shapes per obstacle (`None` for point clouds).
    exact: Vec<Option<PlacedShape>>,
    mesh_ids: Vec<usize>,
    /// The kernel form of every obstacle, indexed like `obstacles`.
    prims: Vec<Primitive>,
    /// The sphere-kernel primitives' bounding spheres with their obstacle
    /// index (into `prims`): `(centre, radius, index)`, the coarse pass's
    /// one array to walk.
    prim_coarse: Vec<([f32; 3], f32, u32)>,
    /// Every primitive within reach (gap −∞): what
    /// [`World::link_hits_batches`] tests, for links of unknown reach.
    everything: Reachable,
}

impl std::fmt::Debug for World {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("World")
            .field("obstacles", &self.obstacles)
            .finish()
    }
}

/// Largest robot sphere radius a point-cloud distance grid is built for (m).
pub const POINT_GRID_PAD: f32 = 0.3;

fn check_len(file: &str, o: &Obstacle, what: &str, v: f64) -> Result<()> {
    use crate::fileio::MAX_MAGNITUDE;
    if v.is_finite() && (0.0..=MAX_MAGNITUDE).contains(&v) {
        Ok(())
    } else {
        Err(Error::InvalidObstacle {
            file: file.into(),
            obstacle: o.name.clone(),
            message: format!("{what} is {v}, expected a finite number from 0 to {MAX_MAGNITUDE} m"),
        })
    }
}

/// Every coordinate finite and within ±[`crate::fileio::MAX_MAGNITUDE`] m.
fn check_point(file: &str, o: &Obstacle, what: &str, p: [f64; 3]) -> Result<()> {
    use crate::fileio::MAX_MAGNITUDE;
    if p.iter().all(|v| v.is_finite() && v.abs() <= MAX_MAGNITUDE) {
        Ok(())
    } else {
        Err(Error::InvalidObstacle {
            file: file.into(),
            obstacle: o.name.clone(),
            message: format!("{what} {p:?}: expected finite coordinates within ±{MAX_MAGNITUDE} m"),
        })
    }
}

impl World {
    /// An empty world.
    pub fn empty() -> World {
        World::default()
    }

    /// Builds a world; `file` names the source in errors (`<world>` in code).
    ///
    /// Errors: negative or non-finite sizes, non-finite poses, empty or
    /// non-finite point clouds, malformed meshes ([`Error::InvalidObstacle`]).
    pub fn new(obstacles: Vec<Obstacle>, file: &str) -> Result<World> {
        let mut w = World::default();
        for (id, o) in obstacles.iter().enumerate() {
            let t = o.pose.translation.vector;
            let q = o.pose.rotation.coords;
            if !(t.iter().all(|v| v.is_finite()) && q.iter().all(|v| v.is_finite())) {
                return Err(Error::InvalidObstacle {
                    file: file.into(),
                    obstacle: o.name.clone(),
                    message: format!("pose {:?} is not finite", o.pose),
                });
            }
            check_point(file, o, "position", [t.x, t.y, t.z])?;
            let c = [t.x as f32, t.y as f32, t.z as f32];
            let rot = o.pose.rotation.to_rotation_matrix();
            let axes: [[f32; 3]; 3] =
                std::array::from_fn(|j| std::array::from_fn(|i| rot[(i, j)] as f32));
            match &o.shape {
                ObstacleShape::Sphere { radius } => {
                    check_len(file, o, "radius", *radius)?;
                    w.prims.push(Primitive::Sphere(c, *radius as f32));
                }
                ObstacleShape::Cuboid { size } => {
                    for (k, v) in size.iter().enumerate() {
                        check_len(file, o, &format!("size[{k}]"), *v)?;
                    }
                    let cub = Cuboid {
                        center: c,
                        axes,
                        half: size.map(|v| (v / 2.0) as f32),
                    };
                    w.prims.push(Primitive::Cuboid(cub));
                }
                ObstacleShape::Capsule { radius, length } => {
                    check_len(file, o, "radius", *radius)?;
                    check_len(file, o, "length", *length)?;
                    let hl = (*length / 2.0) as f32;
                    let z = axes[2];
                    let cap = Capsule {
                        p0: std::array::from_fn(|k| c[k] - z[k] * hl),
                        d: z.map(|v| v * 2.0 * hl),
                        radius: *radius as f32,
                    };
                    w.prims.push(Primitive::Capsule(cap));
                }
                ObstacleShape::Cylinder { radius, length } => {
                    check_len(file, o, "radius", *radius)?;
                    check_len(file, o, "length", *length)?;
                    let cyl = Cylinder {
                        center: c,
                        axis: axes[2],
                        half_length: (*length / 2.0) as f32,
                        radius: *radius as f32,
                    };
                    w.prims.push(Primitive::Cylinder(cyl));
                }
                ObstacleShape::Mesh { mesh, .. } => {
                    if mesh.triangles.is_empty() {
                        return Err(Error::InvalidObstacle {
                            file: file.into(),
                            obstacle: o.name.clone(),
                            message: "mesh has no triangles".into(),
                        });
                    }
                    for (k, v) in mesh.vertices.iter().enumerate() {
                        let p = v.map(|x| x as f64);
                        check_point(file, o, &format!("mesh vertex {k}"), p)?;
                        let wp = o.pose * Point3::from(p);
                        check_point(
                            file,
                            o,
                            &format!("mesh vertex {k} in the world"),
                            [wp.x, wp.y, wp.z],
                        )?;
                    }
                    let n = mesh.vertices.len();
                    if let Some(t) = mesh
                        .triangles
                        .iter()
                        .find(|t| t.iter().any(|&i| i as usize >= n))
                    {
                        return Err(Error::InvalidObstacle {
                            file: file.into(),
                            obstacle: o.name.clone(),
                            message: format!("triangle {t:?} indexes past the {n} vertices"),
                        });
                    }
                    w.mesh_ids.push(id);
                    w.prims.push(Primitive::Mesh);
                }
                ObstacleShape::Points { points, radius } => {
                    check_len(file, o, "radius", *radius)?;
                    if points.is_empty() {
                        return Err(Error::InvalidObstacle {
                            file: file.into(),
                            obstacle: o.name.clone(),
                            message: "point cloud has no points".into(),
                        });
                    }
                    let mut world_pts = Vec::with_capacity(points.len());
                    for p in points.iter() {
                        if !p.iter().all(|v| v.is_finite()) {
                            return Err(Error::InvalidObstacle {
                                file: file.into(),
                                obstacle: o.name.clone(),
                                message: format!("point {p:?} is not finite"),
                            });
                        }
                        let pp = [p[0] as f64, p[1] as f64, p[2] as f64];
                        check_point(file, o, "point", pp)?;
                        let wp = o.pose * Point3::from(pp);
                        check_point(file, o, "point in the world", [wp.x, wp.y, wp.z])?;
                        world_pts.push([wp.x as f32, wp.y as f32, wp.z as f32]);
                    }
                    w.prims.push(Primitive::Cloud(w.clouds.len()));
                    w.clouds.push((
                        id,
                        PointCloud::new(world_pts, *radius as f32, POINT_GRID_PAD),
                    ));
                }
            }
            let exact = o
                .parry_kind()
                .context(|| format!("{file}: obstacle '{}'", o.name))?;
            w.exact.push(exact.map(|k| {
                let (s, local) = k.build([0.0; 3], [0.0, 0.0, 0.0, 1.0]);
                (s, to_parry(&o.pose) * local)
            }));
        }
        for (id, p) in w.prims.iter().enumerate() {
            let b = match p {
                Primitive::Sphere(c, r) => Some((*c, *r)),
                Primitive::Cuboid(b) => Some((
                    b.center,
                    (b.half[0] * b.half[0] + b.half[1] * b.half[1] + b.half[2] * b.half[2]).sqrt(),
                )),
                Primitive::Capsule(k) => {
                    let hl = 0.5 * (k.d[0] * k.d[0] + k.d[1] * k.d[1] + k.d[2] * k.d[2]).sqrt();
                    Some((
                        std::array::from_fn(|m| k.p0[m] + 0.5 * k.d[m]),
                        hl + k.radius,
                    ))
                }
                Primitive::Cylinder(k) => Some((
                    k.center,
                    (k.half_length * k.half_length + k.radius * k.radius).sqrt(),
                )),
                Primitive::Cloud(_) | Primitive::Mesh => None,
            };
            if let Some((c, r)) = b {
                w.prim_coarse.push((c, r, id as u32));
            }
        }
        w.everything = w.reachable([0.0; 3], f32::INFINITY);
        w.obstacles = obstacles;
        Ok(w)
    }

    /// The obstacles, in the order given.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.obstacles.len()
    }

    /// `true` without obstacles.
    pub fn is_empty(&self) -> bool {
        self.obstacles.is_empty()
    }

    /// The exact parry3d shape of obstacle `i` in world coordinates (`None` for point clouds).
    pub fn exact_shape(&self, i: usize) -> Option<&PlacedShape> {
        self.exact.get(i).and_then(|s| s.as_ref())
    }

    /// Point-cloud obstacles: `(obstacle index, cloud in world coordinates)`.
    pub fn point_clouds(&self) -> &[(usize, PointCloud)] {
        &self.clouds
    }

    fn mesh_hit(&self, c: [f32; 3], r: f32) -> Option<usize> {
        self.mesh_ids
            .iter()
            .copied()
            .find(|&i| self.mesh_hit_one(i, c, r))
    }

    /// The primitive obstacles a ball of radius `reach` about `anchor` can
    /// come near, for a link whose every sphere stays in that ball whatever
    /// the configuration ([`Reachable`]): each primitive's gap, its distance
    /// from `anchor` less `reach` and [`REACH_MARGIN`] (found by bisection
    /// on the primitive's own overlap test, from below, so it never exceeds
    /// the true gap), in ascending order. A non-finite `reach` gives every
    /// primitive gap −∞.
    pub(crate) fn reachable(&self, anchor: [f32; 3], reach: f32) -> Reachable {
        let mut near: Vec<(u32, f32)> = self
            .prim_coarse
            .iter()
            .enumerate()
            .map(|(k, &(c, r, id))| {
                let gap = if reach.is_finite() && anchor.iter().all(|v| v.is_finite()) {
                    let prim = &self.prims[id as usize];
                    // The primitive's centre lies in it: touching at `hi`.
                    let d = ((0..3).map(|m| (anchor[m] - c[m]).powi(2)).sum::<f32>()).sqrt();
                    let (mut lo, mut hi) = (0.0f32, d + r + 1.0);
                    if prim.touches(anchor, 0.0) {
                        hi = 0.0;
                    }
                    // lo: a radius that does not touch (0 unless it does at once).
                    // To a millimetre: a smaller gap only tests more.
                    for _ in 0..40 {
                        if hi - lo <= 1e-3 {
                            break;
                        }
                        let mid = 0.5 * (lo + hi);
                        if prim.touches(anchor, mid) {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    // f32 rounding grows with the coordinates' magnitude.
                    let far = (anchor.iter().map(|v| v * v).sum::<f32>()).sqrt() + reach;
                    lo - reach - REACH_MARGIN * (1.0 + 0.1 * far)
                } else {
                    f32::NEG_INFINITY
                };
                (k as u32, gap)
            })
            .collect();
        near.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        self.reachable_from(near)
    }

    /// The [`Reachable`] of gaps `near` (ascending).
    fn reachable_from(&self, near: Vec<(u32, f32)>) -> Reachable {
        let coarse: Vec<([f32; 3], f32, u32)> = near
            .iter()
            .map(|e| self.prim_coarse[e.0 as usize])
            .collect();
        let spheres: Vec<([f32; 3], f32)> = coarse.iter().map(|&(c, r, _)| (c, r)).collect();
        Reachable {
            batches: spheres
                .chunks(LANES)
                .map(SphereBatch::from_spheres)
                .collect(),
            coarse,
            near,
        }
    }

    /// Every primitive within reach: the [`Reachable`] of a link whose reach
    /// is not bounded.
    pub(crate) fn everything(&self) -> &Reachable {
        &self.everything
    }

    /// [`World::link_hits_batches`] for a link whose reachable primitives
    /// are `reach`: only the first `within` (in gap order: those whose gap
    /// is at most the link's growth beyond the model `reach` was made for,
    /// [`Reachable::within`]) are tested; the others cannot touch the
    /// link's spheres.
    #[inline]
    pub(crate) fn link_hits_batches_near(
        &self,
        bound: [f32; 4],
        batches: &[crate::collision::kernels::SphereBatch],
        reach: &Reachable,
        within: usize,
    ) -> bool {
        let c = [bound[0], bound[1], bound[2]];
        let within = within.min(reach.coarse.len());
        for (blk, bb) in reach.batches[..within.div_ceil(LANES)].iter().enumerate() {
            // Lanes past `within` (in the last batch) are out of reach.
            let rest = within - blk * LANES;
            let lanes = if rest >= LANES {
                u32::MAX
            } else {
                (1u32 << rest) - 1
            };
            let mut m = sphere_mask_vs_batch(c, bound[3], bb) & lanes;
            while m != 0 {
                let lane = m.trailing_zeros() as usize;
                m &= m - 1;
                let prim = &self.prims[reach.coarse[blk * LANES + lane].2 as usize];
                // The link's bounding sphere against the primitive itself
                // (bounding spheres of long boxes and cylinders are loose),
                // then the link's spheres.
                if prim.touches(c, bound[3]) && batches.iter().any(|b| prim.mask(b) != 0) {
                    return true;
                }
            }
        }
        // Most worlds have neither: no call.
        self.has_clouds_or_meshes() && self.link_hits_clouds_meshes(c, bound[3], batches)
    }

    /// `true` when any of a link's spheres touches an obstacle; the spheres
    /// come in 8-lane batches (world frame, padding lanes have radius −1).
    /// Coarse to fine: the link's bounding sphere `bound` (`[x, y, z, r]`)
    /// against every primitive's bounding sphere, 8 lanes at a time; then only
    /// the obstacles it overlaps against the batches. Point clouds and meshes:
    /// the bound first, then each sphere. No allocation.
    #[inline]
    pub fn link_hits_batches(
        &self,
        bound: [f32; 4],
        batches: &[crate::collision::kernels::SphereBatch],
    ) -> bool {
        let every = &self.everything;
        self.link_hits_batches_near(bound, batches, every, every.coarse.len())
    }

    /// The point-cloud and mesh part of [`World::link_hits_batches`]: the
    /// link's bound `(c, r)` first, then each sphere (called only for
    /// worlds that have either).
    fn link_hits_clouds_meshes(
        &self,
        c: [f32; 3],
        r: f32,
        batches: &[crate::collision::kernels::SphereBatch],
    ) -> bool {
        let lanes = |f: &dyn Fn([f32; 3], f32) -> bool| {
            batches.iter().any(|b| {
                let (x, y, z, r) = (
                    b.x.to_array(),
                    b.y.to_array(),
                    b.z.to_array(),
                    b.r.to_array(),
                );
                (0..8).any(|i| r[i] >= 0.0 && f([x[i], y[i], z[i]], r[i]))
            })
        };
        for (_, pc) in &self.clouds {
            if pc.may_touch(c, r) && lanes(&|p, r| pc.any(p, r)) {
                return true;
            }
        }
        if !self.mesh_ids.is_empty() && self.mesh_hit(c, r).is_some() {
            return lanes(&|p, r| self.mesh_hit(p, r).is_some());
        }
        false
    }

    /// `true` when the world holds point clouds or meshes, which the
    /// 8-configuration pass does not handle (the checker then tests lane by lane).
    pub fn has_clouds_or_meshes(&self) -> bool {
        !self.clouds.is_empty() || !self.mesh_ids.is_empty()
    }

    /// The 8-configuration coarse pass: for a link's bounding sphere in 8
    /// configurations (`bound`, one lane each), pushes `(primitive, lanes)`
    /// for every primitive obstacle it touches in a lane of `alive` (the
    /// primitive's bounding sphere first, then the primitive itself).
    ///
    /// Only the first `within` primitives of `reach` are visited (those
    /// whose gap is at most the most any lane's bound radius grew beyond
    /// the model's, [`Reachable::within`]): the others are out of the
    /// link's reach.
    #[inline]
    pub(crate) fn prim_candidates_x8(
        &self,
        bound: &crate::collision::kernels::SphereBatch,
        alive: u32,
        reach: &Reachable,
        within: usize,
        out: &mut Vec<(u32, u32)>,
    ) {
        for &(c, r, id) in &reach.coarse[..within.min(reach.coarse.len())] {
            // Link bounds have no padding lanes.
            let mut m = sphere_mask_vs_full_batch(c, r, bound) & alive;
            if m != 0 {
                // The link's bounding sphere against the primitive itself:
                // long thin boxes and cylinders have loose bounding spheres.
                m &= self.prims[id as usize].mask(bound);
                if m != 0 {
                    out.push((id, m));
                }
            }
        }
    }

    /// Lanes of `need` in which any of a link's spheres `spheres` (each
    /// in 8 configurations) overlaps primitive `id` (from
    /// [`World::prim_candidates_x8`]): the spheres in order, each tested
    /// only on the lanes none before it hit, until none is left; with
    /// `FIRST`, the lanes of the first sphere that hits. The primitive's
    /// kind is matched once, not per sphere.
    #[inline(always)]
    pub(crate) fn prim_mask_spheres_x8<const FIRST: bool>(
        &self,
        id: u32,
        spheres: &[crate::collision::kernels::SphereBatch],
        need: u32,
    ) -> u32 {
        self.prims[id as usize].spheres_mask::<FIRST>(spheres, need)
    }

    /// Every obstacle the sphere `(c, r)` touches (by index, ascending), for reports.
    pub fn all_hits(&self, c: [f32; 3], r: f32) -> Vec<usize> {
        (0..self.prims.len())
            .filter(|&i| match &self.prims[i] {
                Primitive::Cloud(k) => self.clouds[*k].1.any(c, r),
                Primitive::Mesh => self.mesh_hit_one(i, c, r),
                p => p.touches(c, r),
            })
            .collect()
    }

    fn mesh_hit_one(&self, i: usize, c: [f32; 3], r: f32) -> bool {
        let ball: PlacedShape = (
            Arc::new(parry3d::shape::Ball::new(r)),
            crate::collision::parry::parry_pose(
                [c[0] as f64, c[1] as f64, c[2] as f64],
                [0.0, 0.0, 0.0, 1.0],
            ),
        );
        self.exact[i]
            .as_ref()
            .map(|s| crate::collision::parry::intersects(&ball, s))
            .unwrap_or(false)
    }
}

/// Slack (m) between a primitive's distance from a link's reach ball and
/// the gap [`World::reachable`] reports, at coordinates of a metre or so;
/// it grows by a tenth of it per metre of the anchor's distance from the
/// world origin plus the reach (f32 steps grow with the coordinates), far
/// above the rounding of FK and of the overlap tests: a primitive within
/// it is always tested.
pub(crate) const REACH_MARGIN: f32 = 1e-4;

/// The primitive obstacles of a world as one link can meet them: its
/// spheres stay within a ball about a point fixed in the world (the origin
/// of the first joint that moves it, [`World::reachable`]), so a primitive
/// farther from that point than the ball's radius can never touch them.
/// Links near the base of an arm reach little of a scene; the coarse pass
/// skips the rest (same verdicts, fewer tests).
#[derive(Debug, Clone, Default)]
pub(crate) struct Reachable {
    /// `(index into the coarse array, gap)`, by gap ascending: the
    /// primitive is out of reach unless the link's bound grows by more than
    /// the gap (m; ≤ 0: within reach).
    pub(crate) near: Vec<(u32, f32)>,
    /// The coarse array's entries of `near`, in its order (no indirection
    /// in the 8-lane pass).
    coarse: Vec<([f32; 3], f32, u32)>,
    /// The bounding spheres of `coarse`, in its order, 8 per batch: those
    /// within reach of a link grown by any amount are a prefix
    /// ([`Reachable::within`]), tested a batch at a time by the single check.
    batches: Vec<SphereBatch>,
}

impl Reachable {
    /// How many primitives (a prefix of the gap order) a link whose bound
    /// grew by `by` metres beyond the model's can reach: those whose gap is
    /// at most `by` (0: the model itself).
    pub(crate) fn within(&self, by: f32) -> usize {
        self.near.partition_point(|e| e.1 <= by)
    }
}

/// The f32 kernel form of one obstacle. Sphere-kernel shapes answer
/// [`Primitive::touches`] (one sphere) and [`Primitive::mask`] (a batch of
/// 8) from one generic formula each (`collision::kernels`); point clouds and
/// meshes are tested by the world itself (their arms answer "no" here).
#[derive(Debug, Clone)]
pub(crate) enum Primitive {
    Sphere([f32; 3], f32),
    Cuboid(Cuboid),
    Capsule(Capsule),
    Cylinder(Cylinder),
    /// Index into the world's point clouds.
    Cloud(usize),
    Mesh,
}

impl Primitive {
    /// `true` when the sphere `(c, r)` touches this primitive.
    #[inline(always)]
    fn touches(&self, c: [f32; 3], r: f32) -> bool {
        match self {
            Primitive::Sphere(pc, pr) => sphere_sphere_one(c, r, *pc, *pr),
            Primitive::Cuboid(k) => sphere_cuboid_one(c, r, k),
            Primitive::Capsule(k) => sphere_capsule_one(c, r, k),
            Primitive::Cylinder(k) => sphere_cylinder_one(c, r, k),
            Primitive::Cloud(_) | Primitive::Mesh => false,
        }
    }

    /// [`World::prim_mask_spheres_x8`] for this primitive.
    #[inline(always)]
    fn spheres_mask<const FIRST: bool>(&self, spheres: &[SphereBatch], need: u32) -> u32 {
        #[inline(always)]
        fn each<const FIRST: bool>(
            spheres: &[SphereBatch],
            mut need: u32,
            mask: impl Fn(&SphereBatch) -> u32,
        ) -> u32 {
            let mut hit = 0;
            for b in spheres {
                if need == 0 {
                    break;
                }
                let h = mask(b) & need;
                if FIRST && h != 0 {
                    return h;
                }
                hit |= h;
                need &= !h;
            }
            hit
        }
        match self {
            Primitive::Sphere(pc, pr) => {
                each::<FIRST>(spheres, need, |b| sphere_mask_vs_batch(*pc, *pr, b))
            }
            Primitive::Cuboid(k) => each::<FIRST>(spheres, need, |b| cuboid_mask_vs_batch(k, b)),
            Primitive::Capsule(k) => each::<FIRST>(spheres, need, |b| capsule_mask_vs_batch(k, b)),
            Primitive::Cylinder(k) => {
                each::<FIRST>(spheres, need, |b| cylinder_mask_vs_batch(k, b))
            }
            Primitive::Cloud(_) | Primitive::Mesh => 0,
        }
    }

    /// Lanes of `batch` whose sphere touches this primitive.
    #[inline(always)]
    fn mask(&self, batch: &SphereBatch) -> u32 {
        match self {
            Primitive::Sphere(pc, pr) => sphere_mask_vs_batch(*pc, *pr, batch),
            Primitive::Cuboid(k) => cuboid_mask_vs_batch(k, batch),
            Primitive::Capsule(k) => capsule_mask_vs_batch(k, batch),
            Primitive::Cylinder(k) => cylinder_mask_vs_batch(k, batch),
            Primitive::Cloud(_) | Primitive::Mesh => 0,
        }
    }
}
