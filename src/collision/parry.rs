//! Exact collision geometry with parry3d — the one place where armplan's
//! nalgebra poses meet parry's glam types.
//!
//! Link collision geometry (boxes, spheres, cylinders, capsules, meshes) and
//! world obstacles become parry3d shapes; queries are parry's
//! `intersection_test`. URDF and our scene files put cylinders and capsules
//! along local z, parry along y: shapes are turned by +90° about x here.

use std::sync::Arc;

use nalgebra::Isometry3;
use parry3d::math::{Pose, Rotation, Vector};
use parry3d::shape::{Ball, Capsule, Cuboid, Cylinder, Shape, TriMesh};

use crate::error::{Error, Result};
use crate::mesh::TriangleMesh;

/// A parry3d pose from a translation and a unit quaternion `[x, y, z, w]`.
pub fn parry_pose(t: [f64; 3], q_xyzw: [f64; 4]) -> Pose {
    let rot = Rotation::from_xyzw(
        q_xyzw[0] as f32,
        q_xyzw[1] as f32,
        q_xyzw[2] as f32,
        q_xyzw[3] as f32,
    )
    .normalize();
    Pose::from_parts(Vector::new(t[0] as f32, t[1] as f32, t[2] as f32), rot)
}

/// A parry3d pose from an nalgebra isometry.
pub fn to_parry(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.coords; // (i, j, k, w)
    parry_pose([t.x, t.y, t.z], [q.x, q.y, q.z, q.w])
}

/// Shape kinds armplan hands to parry, each in its armplan convention
/// (cylinders and capsules along local z; sizes are half extents / half lengths).
#[derive(Debug, Clone)]
pub enum ParryShapeKind {
    /// Ball of radius.
    Ball(f32),
    /// Box of half extents.
    Cuboid([f32; 3]),
    /// Capsule (half length of the segment, radius), along z.
    Capsule(f32, f32),
    /// Cylinder (half length, radius), along z.
    Cylinder(f32, f32),
    /// Triangle mesh (already built).
    Mesh(Arc<TriMesh>),
}

/// A size as parry wants it: sizes are checked non-negative before they get
/// here, but `-0.0` passes `>= 0` and fails parry's `is_sign_positive`
/// assertions (a panic on a file with `radius = -0`): it becomes `+0.0`.
fn size(v: f32) -> f32 {
    if v > 0.0 {
        v
    } else {
        0.0
    }
}

impl ParryShapeKind {
    /// The parry shape and its pose for an object placed at `t`, `q_xyzw`.
    pub fn build(&self, t: [f64; 3], q_xyzw: [f64; 4]) -> (Arc<dyn Shape>, Pose) {
        let pose = parry_pose(t, q_xyzw);
        // Turn parry's y axis onto our z axis: rotation +90° about x maps y to z.
        let y_to_z = Pose::from_rotation(Rotation::from_rotation_x(std::f32::consts::FRAC_PI_2));
        match self {
            ParryShapeKind::Ball(r) => (Arc::new(Ball::new(size(*r))), pose),
            ParryShapeKind::Cuboid(h) => (
                Arc::new(Cuboid::new(Vector::new(size(h[0]), size(h[1]), size(h[2])))),
                pose,
            ),
            ParryShapeKind::Capsule(hl, r) => (Arc::new(Capsule::new_z(size(*hl), size(*r))), pose),
            ParryShapeKind::Cylinder(hl, r) => {
                (Arc::new(Cylinder::new(size(*hl), size(*r))), pose * y_to_z)
            }
            ParryShapeKind::Mesh(m) => (m.clone() as Arc<dyn Shape>, pose),
        }
    }
}

/// Builds a parry triangle mesh.
pub fn parry_trimesh(mesh: &TriangleMesh, file: &str) -> Result<Arc<TriMesh>> {
    let vertices = mesh
        .vertices
        .iter()
        .map(|v| Vector::new(v[0], v[1], v[2]))
        .collect();
    TriMesh::new(vertices, mesh.triangles.clone())
        .map(Arc::new)
        .map_err(|e| Error::Format {
            file: file.into(),
            message: format!("malformed mesh: {e}"),
        })
}

/// `true` when two placed parry shapes touch or overlap.
pub fn intersects(a: &(Arc<dyn Shape>, Pose), b: &(Arc<dyn Shape>, Pose)) -> bool {
    parry3d::query::intersection_test(&a.1, a.0.as_ref(), &b.1, b.0.as_ref())
        .map(|r| r.intersecting)
        .unwrap_or(true)
}

/// Distance between two placed parry shapes (0 when they touch or overlap).
pub fn distance(a: &(Arc<dyn Shape>, Pose), b: &(Arc<dyn Shape>, Pose)) -> f32 {
    parry3d::query::distance(&a.1, a.0.as_ref(), &b.1, b.0.as_ref())
        .map(|r| r.distance)
        .unwrap_or(0.0)
}

/// Composes an nalgebra isometry in front of a parry pose.
pub fn compose(iso: &Isometry3<f64>, local: &Pose) -> Pose {
    to_parry(iso) * *local
}
