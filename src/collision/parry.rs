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
use parry3d::shape::{Ball, Capsule, Cuboid, Cylinder, Shape, SupportMap, TriMesh};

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
///
/// parry's answer, except that an "intersecting" between two convex
/// (support-mapped) shapes is refuted when [`best_separation`] finds
/// a separating plane: parry 0.31's f32 GJK reports some pairs a few
/// millimetres apart as intersecting (cylinder–cuboid, seen at 6.5 mm), and
/// a plane that separates them by more than 1 µm is a proof that they do
/// not.
pub fn intersects(a: &(Arc<dyn Shape>, Pose), b: &(Arc<dyn Shape>, Pose)) -> bool {
    let parry = parry3d::query::intersection_test(&a.1, a.0.as_ref(), &b.1, b.0.as_ref())
        .map(|r| r.intersecting)
        .unwrap_or(true);
    parry && !separated(a, b)
}

/// Whether a plane separates two placed convex shapes by more than 1 µm
/// ([`best_separation`] climbing until it finds one). Run only where parry
/// says "intersecting".
fn separated(a: &(Arc<dyn Shape>, Pose), b: &(Arc<dyn Shape>, Pose)) -> bool {
    const MIN_GAP: f32 = 1e-6;
    best_separation(a, b, closest_direction(a, b), MIN_GAP * 2.0).is_some_and(|g| g > MIN_GAP)
}

/// The largest support-plane gap found for two placed convex shapes: the
/// best of [`best_candidate`], then, until the gap
/// reaches `enough`, a pattern search over the normal (steps from 0.5 down
/// to 1e-4 along ± each axis, kept where the gap grows). The gap is concave
/// in the normal, so the search climbs towards the largest gap, which is
/// the distance of separated shapes; every gap it returns is a lower bound
/// on the distance. `None` when either shape is not support-mapped.
fn best_separation(
    a: &(Arc<dyn Shape>, Pose),
    b: &(Arc<dyn Shape>, Pose),
    hint: Option<Vector>,
    enough: f32,
) -> Option<f32> {
    let (sa, sb) = (a.0.as_support_map()?, b.0.as_support_map()?);
    let (mut gap, mut n) = best_candidate(a, b, hint)?;
    let mut step = 0.5f32;
    while gap < enough && step > 1e-4 {
        let mut improved = false;
        for axis in [
            Vector::X,
            Vector::Y,
            Vector::Z,
            -Vector::X,
            -Vector::Y,
            -Vector::Z,
        ] {
            let m = (n + step * axis).normalize_or_zero();
            if m == Vector::ZERO {
                continue;
            }
            let g = support_gap(sa, &a.1, sb, &b.1, m);
            if g > gap {
                (gap, n, improved) = (g, m, true);
            }
        }
        if !improved {
            step *= 0.5;
        }
    }
    Some(gap)
}

/// The direction from `a`'s closest point to `b`'s as parry's GJK finds
/// them, when it finds them apart.
fn closest_direction(a: &(Arc<dyn Shape>, Pose), b: &(Arc<dyn Shape>, Pose)) -> Option<Vector> {
    match parry3d::query::closest_points(&a.1, a.0.as_ref(), &b.1, b.0.as_ref(), f32::MAX) {
        Ok(parry3d::query::ClosestPoints::WithinMargin(pa, pb)) => Some(pb - pa),
        _ => None,
    }
}

/// Distance between two placed parry shapes (0 when they touch or overlap),
/// never more than the true distance for convex shapes.
///
/// parry's GJK distance is the length between two points of the shapes, so
/// it can only err upwards, and in f32 it does: by up to 10 mm at 3 cm
/// (cylinder–cuboid, 200,000 random poses, against a brute-force bound).
/// A certifier must not overestimate clearance, so for two convex
/// (support-mapped) shapes the answer is a support-plane gap
/// ([`best_candidate`] seeded with parry's closest points, refined
/// by a search over the plane's normal where it is looser than 1 %), which
/// is at most the distance whatever the normal. Other shapes (meshes)
/// keep parry's distance.
pub fn distance(a: &(Arc<dyn Shape>, Pose), b: &(Arc<dyn Shape>, Pose)) -> f32 {
    if a.0.as_support_map().is_some() && b.0.as_support_map().is_some() {
        // Climb until the bound is within 1 % (or 0.1 mm) of parry's upper
        // bound, the length between its closest points.
        let hint = closest_direction(a, b);
        let upper = hint.map_or(0.0, |d| d.length());
        let enough = upper - (0.01 * upper).max(1e-4);
        return best_separation(a, b, hint, enough).map_or(0.0, |g| g.max(0.0));
    }
    parry3d::query::distance(&a.1, a.0.as_ref(), &b.1, b.0.as_ref())
        .map(|r| r.distance)
        .unwrap_or(0.0)
}

/// The gap between the support planes of `a` and `b` with unit normal `n`
/// (pointing from `a` to `b`): `min over b of n·x − max over a of n·x`.
/// Positive only when the plane separates them, and then at most their
/// distance (the separating-axis bound).
fn support_gap(sa: &dyn SupportMap, pa: &Pose, sb: &dyn SupportMap, pb: &Pose, n: Vector) -> f32 {
    let far_a = sa.support_point(pa, n);
    let near_b = sb.support_point(pb, -n);
    n.dot(near_b) - n.dot(far_a)
}

/// The best support-plane gap ([`support_gap`]) of two placed convex shapes
/// over candidate normals: `hint` (parry's closest-point direction), the
/// centre-to-centre direction, each shape's local axes and their cross
/// products (the separating axes of boxes, cylinder and capsule axes), each
/// refined by a few steps that point the normal along the vector between
/// the two support points. `None` when either shape is not support-mapped.
/// A lower bound on the distance: every candidate's gap is one. Returns
/// the gap and the normal that gives it.
fn best_candidate(
    a: &(Arc<dyn Shape>, Pose),
    b: &(Arc<dyn Shape>, Pose),
    hint: Option<Vector>,
) -> Option<(f32, Vector)> {
    let (sa, sb) = (a.0.as_support_map()?, b.0.as_support_map()?);
    let (pa, pb) = (&a.1, &b.1);
    let axes = |p: &Pose| {
        [
            p.rotation * Vector::X,
            p.rotation * Vector::Y,
            p.rotation * Vector::Z,
        ]
    };
    let (ua, ub) = (axes(pa), axes(pb));
    let centre = pb.translation - pa.translation;
    let mut candidates: Vec<Vector> = Vec::with_capacity(20);
    candidates.extend(hint);
    candidates.push(centre);
    candidates.extend(ua);
    candidates.extend(ub);
    for x in ua {
        for y in ub {
            candidates.push(x.cross(y));
        }
    }
    let mut best = (f32::NEG_INFINITY, Vector::X);
    for c in candidates {
        let len = c.length();
        if len.is_nan() || len <= 1e-6 {
            continue;
        }
        // Orient the normal from a towards b.
        let mut n = if c.dot(centre) < 0.0 {
            -c / len
        } else {
            c / len
        };
        for _ in 0..8 {
            let gap = support_gap(sa, pa, sb, pb, n);
            if gap > best.0 {
                best = (gap, n);
            }
            // Refine: the normal along the vector between the support points.
            let d = sb.support_point(pb, -n) - sa.support_point(pa, n);
            let l = d.length();
            if l.is_nan() || l <= 1e-9 || gap <= 0.0 {
                break;
            }
            n = d / l;
        }
    }
    Some(best)
}

/// Composes an nalgebra isometry in front of a parry pose.
pub fn compose(iso: &Isometry3<f64>, local: &Pose) -> Pose {
    to_parry(iso) * *local
}
