//! The exact checker: the robot's link collision geometry (primitives and
//! triangle meshes) against the world and itself with parry3d.
//!
//! For validating paths and for users who need exactness; about 100× slower
//! than the sphere checker. Triangle meshes are surfaces here (parry's
//! `TriMesh`): a shape wholly inside a closed mesh without touching its
//! surface is not reported.

use std::sync::Arc;

use crate::collision::acm::AllowedCollisionMatrix;
use crate::collision::bound::DisplacementBound;
use crate::collision::checker::Contact;
use crate::collision::motion::certify_by_bisection;
use crate::collision::parry::{compose, distance, intersects, parry_trimesh, ParryShapeKind};
use crate::collision::world::{PlacedShape, World};
use crate::collision::Certification;
use crate::error::Result;
use crate::mesh::load_mesh;
use crate::robot::{Robot, Shape};

/// Link geometry as parry3d shapes with their poses in the link frame.
type LinkShapes = Vec<Vec<PlacedShape>>;

/// Exact robot-vs-world and robot-vs-self checks with parry3d.
pub struct ExactChecker {
    robot: Arc<Robot>,
    world: Arc<World>,
    acm: AllowedCollisionMatrix,
    shapes: LinkShapes,
    pairs: Vec<(usize, usize)>,
    /// Displacement bounds of the links' collision geometry.
    bound: DisplacementBound,
    /// Slack added to every clearance test: parry's f32 rounding (m).
    eps: f64,
}

/// Most pieces an exact certified check of one edge tests before it
/// answers [`Certification::Uncertified`].
pub const EXACT_CERTIFY_MAX_PIECES: usize = 1 << 16;

impl std::fmt::Debug for ExactChecker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExactChecker")
            .field("robot", &self.robot.name())
            .field("pairs", &self.pairs.len())
            .finish()
    }
}

impl ExactChecker {
    /// Loads every link's collision geometry (meshes resolved and read now:
    /// a missing or malformed mesh is an error here).
    pub fn new(
        robot: Arc<Robot>,
        world: Arc<World>,
        acm: AllowedCollisionMatrix,
    ) -> Result<ExactChecker> {
        let mut shapes: LinkShapes = Vec::with_capacity(robot.links().len());
        for link in robot.links() {
            let mut v = Vec::new();
            for g in &link.collision {
                let kind = match &g.shape {
                    Shape::Box { size } => ParryShapeKind::Cuboid(size.map(|s| (s / 2.0) as f32)),
                    Shape::Sphere { radius } => ParryShapeKind::Ball(*radius as f32),
                    Shape::Cylinder { radius, length } => {
                        ParryShapeKind::Cylinder((*length / 2.0) as f32, *radius as f32)
                    }
                    Shape::Capsule { radius, length } => {
                        ParryShapeKind::Capsule((*length / 2.0) as f32, *radius as f32)
                    }
                    Shape::Mesh { uri, scale } => {
                        let path = robot.resolve_mesh(&link.name, uri)?;
                        let mesh = load_mesh(&path, *scale)?;
                        ParryShapeKind::Mesh(parry_trimesh(&mesh, &path.display().to_string())?)
                    }
                };
                let t = g.origin.translation.vector;
                let q = g.origin.rotation.coords;
                v.push(kind.build([t.x, t.y, t.z], [q.x, q.y, q.z, q.w]));
            }
            shapes.push(v);
        }
        let with_geometry: Vec<usize> = (0..shapes.len())
            .filter(|&l| !shapes[l].is_empty())
            .collect();
        let mut pairs = Vec::new();
        for (i, &a) in with_geometry.iter().enumerate() {
            for &b in &with_geometry[i + 1..] {
                if !acm.is_allowed(a, b) {
                    pairs.push((a, b));
                }
            }
        }
        // Reach of each link's geometry from its frame origin: the far side
        // of each shape's bounding sphere.
        let reach: Vec<f64> = shapes
            .iter()
            .map(|v| {
                v.iter()
                    .map(|(shape, local)| {
                        let bs = shape.compute_bounding_sphere(local);
                        (bs.center.length() + bs.radius) as f64
                    })
                    .fold(0.0, f64::max)
            })
            .collect();
        let bound = DisplacementBound::new(&robot, &reach);
        let eps = 4e-6 * (1.0 + robot.root_pose().translation.vector.norm() + bound.extent());
        Ok(ExactChecker {
            robot,
            world,
            acm,
            shapes,
            pairs,
            bound,
            eps,
        })
    }

    /// The allowed-collision matrix in use.
    pub fn acm(&self) -> &AllowedCollisionMatrix {
        &self.acm
    }

    fn placed(&self, q: &[f64]) -> Result<Vec<Vec<PlacedShape>>> {
        let mut frames = self.robot.new_frames();
        self.robot.fk(q, &mut frames)?;
        Ok(self
            .shapes
            .iter()
            .enumerate()
            .map(|(l, v)| {
                v.iter()
                    .map(|(s, local)| (s.clone(), compose(&frames[l], local)))
                    .collect()
            })
            .collect())
    }

    fn hits_world(&self, shape: &PlacedShape) -> Vec<usize> {
        let mut out = Vec::new();
        for i in 0..self.world.len() {
            if let Some(o) = self.world.exact_shape(i) {
                if intersects(shape, o) {
                    out.push(i);
                }
            }
        }
        for (id, pc) in self.world.point_clouds() {
            let bs = shape.0.compute_bounding_sphere(&shape.1);
            let c = [bs.center.x, bs.center.y, bs.center.z];
            let mut hit = false;
            pc.for_each_within(c, bs.radius + pc.radius, &mut |p| {
                if !hit {
                    let pt = parry3d::math::Vector::new(p[0], p[1], p[2]);
                    hit = shape.0.distance_to_point(&shape.1, pt, true) <= pc.radius;
                }
            });
            if hit {
                out.push(*id);
            }
        }
        out
    }

    /// `true` when no link touches an obstacle or another (non-allowed) link.
    /// Joint limits are not checked here.
    pub fn is_collision_free(&self, q: &[f64]) -> Result<bool> {
        Ok(self.placed_free(&self.placed(q)?))
    }

    /// [`Self::is_collision_free`] of shapes already placed.
    fn placed_free(&self, placed: &[Vec<PlacedShape>]) -> bool {
        placed
            .iter()
            .all(|shapes| shapes.iter().all(|s| self.hits_world(s).is_empty()))
            && self.pairs.iter().all(|&(a, b)| {
                !placed[a]
                    .iter()
                    .any(|sa| placed[b].iter().any(|sb| intersects(sa, sb)))
            })
    }

    /// The displacement bound of the links' collision geometry.
    pub fn displacement_bound(&self) -> &DisplacementBound {
        &self.bound
    }

    /// `true` when every shape of link `l` (placed) is farther than `gap`
    /// from every obstacle.
    fn clear_of_world(&self, shapes: &[PlacedShape], gap: f32) -> bool {
        for shape in shapes {
            let bs = shape.0.compute_bounding_sphere(&shape.1);
            for i in 0..self.world.len() {
                let Some(o) = self.world.exact_shape(i) else {
                    continue;
                };
                let obs = o.0.compute_bounding_sphere(&o.1);
                if (bs.center - obs.center).length() > bs.radius + obs.radius + gap {
                    continue;
                }
                if distance(shape, o) <= gap {
                    return false;
                }
            }
            for (_, pc) in self.world.point_clouds() {
                let c = [bs.center.x, bs.center.y, bs.center.z];
                let reach = pc.radius + gap;
                let mut clear = true;
                pc.for_each_within(c, bs.radius + reach, &mut |p| {
                    if clear {
                        let pt = parry3d::math::Vector::new(p[0], p[1], p[2]);
                        clear = shape.0.distance_to_point(&shape.1, pt, true) > reach;
                    }
                });
                if !clear {
                    return false;
                }
            }
        }
        true
    }

    /// Certifies the straight segment `a → b` against the exact geometry:
    /// pieces of the segment are free when, at their midpoint, every link is
    /// farther from each obstacle than the distance it can travel over half
    /// the piece (and two checked links farther apart than the sum of theirs)
    /// — conservative advancement with the bound of
    /// [`DisplacementBound`]; failing pieces are bisected by the bisection
    /// the sphere checker's certified edges use (same verdicts).
    /// Joint limits are not checked here.
    pub fn certify_motion(&self, a: &[f64], b: &[f64]) -> Result<Certification> {
        self.robot.check_configuration(a)?;
        self.robot.check_configuration(b)?;
        if !self.is_collision_free(a)? || !self.is_collision_free(b)? {
            return Ok(Certification::Colliding);
        }
        let span = a
            .iter()
            .zip(b)
            .map(|(x, y)| (y - x).abs())
            .fold(0.0f64, f64::max);
        if span == 0.0 {
            return Ok(Certification::Free);
        }
        let travel: Vec<f64> = (0..self.shapes.len())
            .map(|l| self.bound.link_travel(l, a, b))
            .collect();
        let mut pieces = std::collections::VecDeque::new();
        let mut q = vec![0.0; a.len()];
        certify_by_bisection(span, 1, 1, EXACT_CERTIFY_MAX_PIECES, &mut pieces, |group| {
            let (t0, t1) = group[0];
            let (mid, half) = (0.5 * (t0 + t1), 0.5 * (t1 - t0));
            for (j, v) in q.iter_mut().enumerate() {
                *v = a[j] + mid * (b[j] - a[j]);
            }
            let placed = self.placed(&q)?;
            let gap = |l: usize| half * travel[l] + self.eps;
            let free = placed
                .iter()
                .enumerate()
                .all(|(l, v)| v.is_empty() || self.clear_of_world(v, gap(l) as f32))
                && self.pairs.iter().all(|&(la, lb)| {
                    let g = (gap(la) + gap(lb)) as f32;
                    placed[la]
                        .iter()
                        .all(|sa| placed[lb].iter().all(|sb| distance(sa, sb) > g))
                });
            Ok((u32::from(free), !free && !self.placed_free(&placed)))
        })
    }

    /// Every contact at `q`, sorted.
    pub fn contacts(&self, q: &[f64]) -> Result<Vec<Contact>> {
        let placed = self.placed(q)?;
        let links = self.robot.links();
        let mut out = std::collections::BTreeSet::new();
        for (l, shapes) in placed.iter().enumerate() {
            for s in shapes {
                for o in self.hits_world(s) {
                    out.insert(Contact::World {
                        link: links[l].name.clone(),
                        obstacle: self.world.obstacles()[o].name.clone(),
                    });
                }
            }
        }
        for &(a, b) in &self.pairs {
            if placed[a]
                .iter()
                .any(|sa| placed[b].iter().any(|sb| intersects(sa, sb)))
            {
                out.insert(Contact::SelfCollision {
                    a: links[a].name.clone(),
                    b: links[b].name.clone(),
                });
            }
        }
        Ok(out.into_iter().collect())
    }
}
