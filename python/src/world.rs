//! `armplan.World`: obstacles built from Python (boxes, spheres, cylinders,
//! capsules, meshes, point clouds), or the world of a loaded scene.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use armplan::collision::world::{Obstacle, ObstacleShape};
use armplan::mesh::TriangleMesh;
use numpy::{PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{f64_array, shape_str, vec3};
use crate::errors::{value_error, OrPy};

/// A set of named obstacles. Sizes in metres; every `pose` is `None`
/// (identity), a `(4, 4)` homogeneous matrix, a position `(3,)`, position
/// + roll-pitch-yaw `(6,)` (rad) or position + quaternion `x y z w` `(7,)`.
/// Cylinders and capsules lie along their frame's z axis.
#[pyclass(module = "armplan", name = "World")]
pub struct World {
    obstacles: Vec<Obstacle>,
    /// The collision world of `obstacles`, built on first use.
    built: Mutex<Option<Arc<armplan::collision::World>>>,
}

impl World {
    pub fn from_arc(w: Arc<armplan::collision::World>) -> World {
        World {
            obstacles: w.obstacles().to_vec(),
            built: Mutex::new(Some(w)),
        }
    }

    /// The collision world (built once per change).
    pub fn build(&self) -> PyResult<Arc<armplan::collision::World>> {
        let mut b = self.built.lock().unwrap_or_else(|p| p.into_inner());
        if let Some(w) = b.as_ref() {
            return Ok(w.clone());
        }
        let w = Arc::new(armplan::collision::World::new(self.obstacles.clone(), "<world>").py()?);
        *b = Some(w.clone());
        Ok(w)
    }

    fn add(&mut self, o: Obstacle) -> PyResult<()> {
        if self.obstacles.iter().any(|x| x.name == o.name) {
            return Err(value_error(format!(
                "<world>: obstacle '{}': the world already has an obstacle of that name",
                o.name
            )));
        }
        // Checked now, so the error comes from the call that caused it.
        armplan::collision::World::new(vec![o.clone()], "<world>").py()?;
        self.obstacles.push(o);
        *self.built.lock().unwrap_or_else(|p| p.into_inner()) = None;
        Ok(())
    }
}

fn points3(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<[f32; 3]>> {
    let a = f64_array(obj, what, "an (N, 3) array")?;
    let shape = a.shape().to_vec();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(value_error(format!(
            "{what} must have shape (N, 3) (x, y, z in metres); got shape {}",
            shape_str(&shape)
        )));
    }
    let r = a.try_readonly().map_err(|e| value_error(e.to_string()))?;
    let v: Vec<f64> = r.as_array().iter().copied().collect();
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(value_error(format!(
            "{what}[{}, {}] is {}, expected a finite number",
            i / 3,
            i % 3,
            v[i]
        )));
    }
    Ok(v.chunks(3)
        .map(|c| [c[0] as f32, c[1] as f32, c[2] as f32])
        .collect())
}

fn faces(obj: &Bound<'_, PyAny>, n_vertices: usize) -> PyResult<Vec<[u32; 3]>> {
    let what = "faces";
    let a = f64_array(obj, what, "an (M, 3) array of vertex indices")?;
    let shape = a.shape().to_vec();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(value_error(format!(
            "faces must have shape (M, 3) (vertex indices of each triangle); got shape {}",
            shape_str(&shape)
        )));
    }
    let r = a.try_readonly().map_err(|e| value_error(e.to_string()))?;
    let mut out = Vec::with_capacity(shape[0]);
    for (t, row) in r.as_array().rows().into_iter().enumerate() {
        let mut tri = [0u32; 3];
        for (k, &v) in row.iter().enumerate() {
            if !(v >= 0.0 && v.fract() == 0.0 && (v as usize) < n_vertices) {
                return Err(value_error(format!(
                    "faces[{t}, {k}] is {v}, expected a vertex index in 0..{n_vertices}"
                )));
            }
            tri[k] = v as u32;
        }
        out.push(tri);
    }
    Ok(out)
}

#[pymethods]
impl World {
    /// An empty world.
    #[new]
    fn new() -> World {
        World {
            obstacles: Vec::new(),
            built: Mutex::new(None),
        }
    }

    /// Adds a box with full edge lengths `size` `(3,)` (m).
    #[pyo3(signature = (name, size, pose=None))]
    fn add_box(
        &mut self,
        name: String,
        size: &Bound<'_, PyAny>,
        pose: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let size = vec3(size, "size")?;
        let p = crate::convert::pose(pose, "pose")?;
        self.add(Obstacle::new(name, p, ObstacleShape::Cuboid { size }))
    }

    /// Adds a sphere of `radius` (m).
    #[pyo3(signature = (name, radius, pose=None))]
    fn add_sphere(
        &mut self,
        name: String,
        radius: f64,
        pose: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let p = crate::convert::pose(pose, "pose")?;
        self.add(Obstacle::new(name, p, ObstacleShape::Sphere { radius }))
    }

    /// Adds a solid cylinder along z: `radius`, full `length` (m).
    #[pyo3(signature = (name, radius, length, pose=None))]
    fn add_cylinder(
        &mut self,
        name: String,
        radius: f64,
        length: f64,
        pose: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let p = crate::convert::pose(pose, "pose")?;
        self.add(Obstacle::new(
            name,
            p,
            ObstacleShape::Cylinder { radius, length },
        ))
    }

    /// Adds a capsule along z: `radius`, `length` of the cylindrical part
    /// (m), hemispherical caps.
    #[pyo3(signature = (name, radius, length, pose=None))]
    fn add_capsule(
        &mut self,
        name: String,
        radius: f64,
        length: f64,
        pose: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let p = crate::convert::pose(pose, "pose")?;
        self.add(Obstacle::new(
            name,
            p,
            ObstacleShape::Capsule { radius, length },
        ))
    }

    /// Adds a triangle mesh: a file (`path`: STL, OBJ or COLLADA) or
    /// `vertices` `(N, 3)` (m) and `faces` `(M, 3)` (vertex indices);
    /// `scale` multiplies the file's coordinates (a number or `(3,)`).
    #[pyo3(signature = (name, path=None, vertices=None, faces=None, scale=None, pose=None))]
    fn add_mesh(
        &mut self,
        name: String,
        path: Option<PathBuf>,
        vertices: Option<&Bound<'_, PyAny>>,
        faces: Option<&Bound<'_, PyAny>>,
        scale: Option<&Bound<'_, PyAny>>,
        pose: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let p = crate::convert::pose(pose, "pose")?;
        let scale = match scale {
            None => [1.0; 3],
            Some(s) => match s.extract::<f64>() {
                Ok(v) => [v; 3],
                Err(_) => vec3(s, "scale")?,
            },
        };
        let (mesh, file) = match (path, vertices, faces) {
            (Some(path), None, None) => (
                armplan::mesh::load_mesh(&path, scale).py()?,
                path.display().to_string(),
            ),
            (None, Some(v), Some(f)) => {
                let vertices: Vec<[f32; 3]> = points3(v, "vertices")?
                    .into_iter()
                    .map(|q| {
                        [
                            q[0] * scale[0] as f32,
                            q[1] * scale[1] as f32,
                            q[2] * scale[2] as f32,
                        ]
                    })
                    .collect();
                let triangles = self::faces(f, vertices.len())?;
                if triangles.is_empty() {
                    return Err(value_error(format!(
                        "<world>: obstacle '{name}': a mesh needs at least one face"
                    )));
                }
                (
                    TriangleMesh {
                        vertices,
                        triangles,
                    },
                    "<arrays>".to_string(),
                )
            }
            _ => {
                return Err(value_error(format!(
                    "<world>: obstacle '{name}': give either path= or both vertices= and faces="
                )))
            }
        };
        self.add(Obstacle::new(
            name,
            p,
            ObstacleShape::Mesh {
                mesh: Arc::new(mesh),
                file,
            },
        ))
    }

    /// Adds a point cloud: `points` `(N, 3)` (m), each a ball of `radius` (m).
    #[pyo3(signature = (name, points, radius, pose=None))]
    fn add_point_cloud(
        &mut self,
        name: String,
        points: &Bound<'_, PyAny>,
        radius: f64,
        pose: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<()> {
        let p = crate::convert::pose(pose, "pose")?;
        let pts = points3(points, "points")?;
        self.add(Obstacle::new(
            name,
            p,
            ObstacleShape::Points {
                points: Arc::new(pts),
                radius,
            },
        ))
    }

    /// Obstacle names, in the order added.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.obstacles.iter().map(|o| o.name.clone()).collect()
    }

    /// The pose of obstacle `name`, a `(4, 4)` matrix.
    fn pose<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let o = self
            .obstacles
            .iter()
            .find(|o| o.name == name)
            .ok_or_else(|| value_error(format!("the world has no obstacle '{name}'")))?;
        Ok(crate::convert::iso_to_array(py, &o.pose))
    }

    fn __len__(&self) -> usize {
        self.obstacles.len()
    }

    fn __contains__(&self, name: &str) -> bool {
        self.obstacles.iter().any(|o| o.name == name)
    }

    fn __repr__(&self) -> String {
        format!(
            "World({} obstacles: {})",
            self.obstacles.len(),
            self.names().join(", ")
        )
    }
}
