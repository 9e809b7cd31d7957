//! The exact checker: the robot's link collision geometry (primitives and
//! triangle meshes) against the world and itself with parry3d.
//!
//! For validating paths and for users who need exactness; about 100× slower
//! than the sphere checker. Triangle meshes are surfaces here (parry's
//! `TriMesh`): a shape wholly inside a closed mesh without touching its
//! surface is not reported.

use std::sync::Arc;

use crate::collision::acm::AllowedCollisionMatrix;
use crate::collision::checker::Contact;
use crate::collision::mesh::{compose, intersects, parry_trimesh, ParryShapeKind};
use crate::collision::world::{PlacedShape, World};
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
}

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
        Ok(ExactChecker {
            robot,
            world,
            acm,
            shapes,
            pairs,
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
        let placed = self.placed(q)?;
        for shapes in &placed {
            for s in shapes {
                if !self.hits_world(s).is_empty() {
                    return Ok(false);
                }
            }
        }
        for &(a, b) in &self.pairs {
            if placed[a]
                .iter()
                .any(|sa| placed[b].iter().any(|sb| intersects(sa, sb)))
            {
                return Ok(false);
            }
        }
        Ok(true)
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
