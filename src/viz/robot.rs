//! The robot: geometry once (static), link poses per frame.

use std::collections::HashMap;
use std::path::PathBuf;
use std::rc::Rc;

use crate::error::Result;
use crate::mesh::{load_mesh, TriangleMesh};
use crate::robot::model::{Geometry, Shape};
use crate::robot::spheres::SphereModel;
use crate::Robot;

use super::scene::Prim;
use super::{entity, transform, Recorder, TIME};

/// Colour of the robot's links.
const LINK: rerun::Rgba32 = rerun::Rgba32::from_rgb(190, 190, 200);
/// Colour of the sphere model (translucent).
const SPHERES: rerun::Rgba32 = rerun::Rgba32::from_unmultiplied_rgba(60, 160, 255, 110);

/// What [`Recorder::log_robot`] drew.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RobotReport {
    /// Links drawn with their visual geometry.
    pub visual_links: usize,
    /// Links drawn with their collision geometry (no visual geometry, or a
    /// visual mesh that could not be loaded).
    pub collision_links: usize,
    /// Mesh files loaded (each file once, however many links use it).
    pub meshes: usize,
    /// Links with a sphere layer.
    pub sphere_links: usize,
    /// Why a link fell back to collision geometry or lost a shape: one
    /// message per mesh that could not be resolved or loaded.
    pub problems: Vec<String>,
}

/// A link's shapes, meshes loaded.
enum Loaded {
    Prim(Prim<'static>),
    Mesh(Rc<TriangleMesh>),
}

/// Meshes loaded so far, by file and scale.
type MeshCache = HashMap<(PathBuf, [u64; 3]), Rc<TriangleMesh>>;

impl Recorder {
    /// Logs the robot's geometry once, static, under `world/robot/<link>/geometry/<k>`
    /// (each shape in its link frame): the visual geometry of every link
    /// whose visual meshes all load, the collision geometry otherwise. With
    /// `spheres`, the sphere model goes to `world/spheres/<link>`.
    ///
    /// Poses come from [`Recorder::log_robot_pose`]. Mesh files that cannot be
    /// loaded are reported in [`RobotReport::problems`], not as errors.
    pub fn log_robot(
        &mut self,
        robot: &Robot,
        spheres: Option<&SphereModel>,
    ) -> Result<RobotReport> {
        let mut report = RobotReport::default();
        let mut cache = MeshCache::new();
        for link in robot.links() {
            let visual = load_all(robot, &link.name, &link.visual, &mut cache);
            let shapes = match visual {
                Ok(v) if !v.is_empty() => {
                    report.visual_links += 1;
                    v
                }
                other => {
                    if let Err(e) = other {
                        report.problems.push(e);
                    }
                    // Collision meshes that fail are skipped one by one.
                    let mut shapes = Vec::new();
                    for g in &link.collision {
                        match load_one(robot, &link.name, g, &mut cache) {
                            Ok(s) => shapes.push(s),
                            Err(e) => report.problems.push(e),
                        }
                    }
                    if !shapes.is_empty() {
                        report.collision_links += 1;
                    }
                    shapes
                }
            };
            for (k, (origin, shape)) in shapes.iter().enumerate() {
                let path = entity(&["world", "robot", &link.name, "geometry", &k.to_string()]);
                self.rec
                    .log_static(path.clone(), &transform(origin))
                    .map_err(|e| self.error(e))?;
                match shape {
                    Loaded::Prim(p) => self.log_prim(path, p, LINK, None)?,
                    Loaded::Mesh(m) => self.log_prim(path, &Prim::Mesh(m), LINK, None)?,
                }
            }
        }
        report.meshes = cache.len();
        self.sphere_links.clear();
        if let Some(model) = spheres {
            for (l, link) in robot.links().iter().enumerate() {
                let Some(r) = model.ranges.get(l).filter(|r| !r.is_empty()) else {
                    continue;
                };
                let centres: Vec<[f32; 3]> = r
                    .clone()
                    .map(|i| [model.x[i], model.y[i], model.z[i]])
                    .collect();
                let radii: Vec<f32> = model.r[r.clone()].to_vec();
                self.rec
                    .log_static(
                        entity(&["world", "spheres", &link.name]),
                        &rerun::Ellipsoids3D::from_centers_and_radii(centres, radii)
                            .with_colors([SPHERES])
                            .with_fill_mode(rerun::FillMode::Solid),
                    )
                    .map_err(|e| self.error(e))?;
                self.sphere_links.push(l);
            }
            report.sphere_links = self.sphere_links.len();
        }
        Ok(report)
    }

    /// Logs the link poses of `robot` at configuration `q`: static when
    /// `time` is `None` (a still view), else at `time` seconds on the
    /// [`TIME`] timeline. Only transforms are logged, never geometry.
    pub fn log_robot_pose(&self, robot: &Robot, q: &[f64], time: Option<f64>) -> Result<()> {
        let mut frames = robot.new_frames();
        robot.fk(q, &mut frames)?;
        if let Some(t) = time {
            self.rec.set_duration_secs(TIME, t);
        }
        let r = self.log_link_poses(robot, &frames, time.is_none());
        if time.is_some() {
            self.rec.reset_time();
        }
        r
    }

    fn log_link_poses(
        &self,
        robot: &Robot,
        frames: &[nalgebra::Isometry3<f64>],
        still: bool,
    ) -> Result<()> {
        let log = |path: rerun::EntityPath, pose: &nalgebra::Isometry3<f64>| {
            let tf = transform(pose);
            let r = if still {
                self.rec.log_static(path, &tf)
            } else {
                self.rec.log(path, &tf)
            };
            r.map_err(|e| self.error(e))
        };
        for (l, link) in robot.links().iter().enumerate() {
            if link.visual.is_empty() && link.collision.is_empty() {
                continue;
            }
            log(entity(&["world", "robot", &link.name]), &frames[l])?;
        }
        for &l in &self.sphere_links {
            log(
                entity(&["world", "spheres", &robot.links()[l].name]),
                &frames[l],
            )?;
        }
        Ok(())
    }
}

/// Every shape of `geometry`, or the first mesh that failed.
fn load_all(
    robot: &Robot,
    link: &str,
    geometry: &[Geometry],
    cache: &mut MeshCache,
) -> std::result::Result<Vec<(nalgebra::Isometry3<f64>, Loaded)>, String> {
    geometry
        .iter()
        .map(|g| load_one(robot, link, g, cache))
        .collect()
}

fn load_one(
    robot: &Robot,
    link: &str,
    g: &Geometry,
    cache: &mut MeshCache,
) -> std::result::Result<(nalgebra::Isometry3<f64>, Loaded), String> {
    let shape = match &g.shape {
        Shape::Box { size } => Loaded::Prim(Prim::Cuboid(*size)),
        Shape::Sphere { radius } => Loaded::Prim(Prim::Sphere(*radius)),
        Shape::Cylinder { radius, length } => Loaded::Prim(Prim::Cylinder(*radius, *length)),
        Shape::Capsule { radius, length } => Loaded::Prim(Prim::Capsule(*radius, *length)),
        Shape::Mesh { uri, scale } => {
            let file = robot.resolve_mesh(link, uri).map_err(|e| e.to_string())?;
            let key = (file, scale.map(f64::to_bits));
            if let Some(m) = cache.get(&key) {
                Loaded::Mesh(m.clone())
            } else {
                let m = Rc::new(load_mesh(&key.0, *scale).map_err(|e| e.to_string())?);
                cache.insert(key, m.clone());
                Loaded::Mesh(m)
            }
        }
    };
    Ok((g.origin, shape))
}
