//! Obstacles, and the primitives that robot links and obstacles share.

use crate::collision::world::{ObstacleShape, World};
use crate::error::Result;
use crate::mesh::TriangleMesh;

use super::{entity, transform, Recorder};

/// A shape to draw, in its own frame (cylinders and capsules along z, centred).
pub(super) enum Prim<'a> {
    /// Full edge lengths (m).
    Cuboid([f64; 3]),
    /// Radius (m).
    Sphere(f64),
    /// Radius, full length (m).
    Cylinder(f64, f64),
    /// Radius, length of the cylindrical part (m).
    Capsule(f64, f64),
    /// A triangle mesh.
    Mesh(&'a TriangleMesh),
    /// Points and the radius around each (m).
    Points(&'a [[f32; 3]], f64),
}

/// Colour of obstacles.
const OBSTACLE: rerun::Rgba32 = rerun::Rgba32::from_rgb(205, 140, 90);

impl Recorder {
    /// Logs every obstacle of `world` at `world/scene/<name>` (static): its
    /// pose and shape, labelled with its name.
    pub fn log_world(&self, world: &World) -> Result<()> {
        for o in world.obstacles() {
            let path = entity(&["world", "scene", &o.name]);
            self.rec
                .log_static(path.clone(), &transform(&o.pose))
                .map_err(|e| self.error(e))?;
            let prim = match &o.shape {
                ObstacleShape::Sphere { radius } => Prim::Sphere(*radius),
                ObstacleShape::Cuboid { size } => Prim::Cuboid(*size),
                ObstacleShape::Capsule { radius, length } => Prim::Capsule(*radius, *length),
                ObstacleShape::Cylinder { radius, length } => Prim::Cylinder(*radius, *length),
                ObstacleShape::Mesh { mesh, .. } => Prim::Mesh(mesh),
                ObstacleShape::Points { points, radius } => Prim::Points(points, *radius),
            };
            self.log_prim(path, &prim, OBSTACLE, Some(&o.name))?;
        }
        Ok(())
    }

    /// Logs one shape (static) at `path`, in that entity's frame.
    pub(super) fn log_prim(
        &self,
        path: rerun::EntityPath,
        prim: &Prim<'_>,
        colour: rerun::Rgba32,
        label: Option<&str>,
    ) -> Result<()> {
        let labels: Vec<String> = label.map(str::to_string).into_iter().collect();
        let r = match *prim {
            Prim::Cuboid(size) => self.rec.log_static(
                path,
                &rerun::Boxes3D::from_half_sizes([size.map(|v| (v / 2.0) as f32)])
                    .with_fill_mode(rerun::FillMode::Solid)
                    .with_colors([colour])
                    .with_labels(labels),
            ),
            Prim::Sphere(r) => self.rec.log_static(
                path,
                &rerun::Ellipsoids3D::from_radii([r as f32])
                    .with_fill_mode(rerun::FillMode::Solid)
                    .with_colors([colour])
                    .with_labels(labels),
            ),
            Prim::Cylinder(r, len) => self.rec.log_static(
                path,
                &rerun::Cylinders3D::from_lengths_and_radii([len as f32], [r as f32])
                    .with_fill_mode(rerun::FillMode::Solid)
                    .with_colors([colour])
                    .with_labels(labels),
            ),
            // rerun's capsules start at their origin; ours are centred.
            Prim::Capsule(r, len) => self.rec.log_static(
                path,
                &rerun::Capsules3D::from_lengths_and_radii([len as f32], [r as f32])
                    .with_translations([[0.0, 0.0, -(len / 2.0) as f32]])
                    .with_fill_mode(rerun::FillMode::Solid)
                    .with_colors([colour])
                    .with_labels(labels),
            ),
            Prim::Mesh(m) => self.rec.log_static(
                path,
                &rerun::Mesh3D::new(m.vertices.iter().copied())
                    .with_triangle_indices(m.triangles.iter().copied())
                    .with_vertex_normals(vertex_normals(m))
                    .with_albedo_factor(colour),
            ),
            Prim::Points(points, r) => self.rec.log_static(
                path,
                &rerun::Points3D::new(points.iter().copied())
                    .with_radii([r as f32])
                    .with_colors([colour])
                    .with_labels(labels),
            ),
        };
        r.map_err(|e| self.error(e))
    }
}

/// Area-weighted vertex normals (unit length; zero for unused vertices).
fn vertex_normals(m: &TriangleMesh) -> Vec<[f32; 3]> {
    let mut n = vec![[0.0f32; 3]; m.vertices.len()];
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.vertices[i as usize]);
        let u = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let v = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        let f = [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ];
        for &i in t {
            for k in 0..3 {
                n[i as usize][k] += f[k];
            }
        }
    }
    for v in &mut n {
        let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if l > 0.0 {
            v.iter_mut().for_each(|x| *x /= l);
        }
    }
    n
}
