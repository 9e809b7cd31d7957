//! Triangle-mesh files (STL, OBJ, COLLADA) for link geometry and obstacles.
//!
//! Loading goes through the `mesh-loader` crate; all sub-meshes of a file are
//! merged into one vertex/triangle list and scaled per axis.

use std::path::Path;

use crate::error::{Error, Result};

/// An indexed triangle mesh (vertices in metres, in the file's frame × scale).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub vertices: Vec<[f32; 3]>,
    /// Triangles as vertex indices.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// Axis-aligned bounds `(min, max)`; `None` for an empty mesh.
    pub fn bounds(&self) -> Option<([f32; 3], [f32; 3])> {
        let first = *self.vertices.first()?;
        let mut lo = first;
        let mut hi = first;
        for v in &self.vertices {
            for k in 0..3 {
                lo[k] = lo[k].min(v[k]);
                hi[k] = hi[k].max(v[k]);
            }
        }
        Some((lo, hi))
    }
}

/// Loads a mesh file (by extension: `.stl`, `.obj`, `.dae`) and scales it.
///
/// Errors: [`Error::Io`] when the file cannot be read, [`Error::Format`] when
/// it is malformed, empty, has an unknown extension or indexes a missing vertex.
pub fn load_mesh(path: &Path, scale: [f64; 3]) -> Result<TriangleMesh> {
    let file = path.display().to_string();
    let ext = crate::fileio::extension(path);
    if !matches!(ext.as_str(), "stl" | "obj" | "dae") {
        return Err(Error::Format {
            file,
            message: format!("unknown mesh extension '{ext}' (expected stl, obj or dae)"),
        });
    }
    let bytes = crate::fileio::read_bytes(path)?;
    let loader = mesh_loader::Loader::default();
    let scene = loader
        .load_from_slice(&bytes, path)
        .map_err(|e| Error::Format {
            file: file.clone(),
            message: format!("malformed mesh: {e}"),
        })?;
    let mut mesh = TriangleMesh::default();
    for m in &scene.meshes {
        let base = mesh.vertices.len() as u32;
        let n = m.vertices.len() as u32;
        for v in &m.vertices {
            let p = [
                (v[0] as f64 * scale[0]) as f32,
                (v[1] as f64 * scale[1]) as f32,
                (v[2] as f64 * scale[2]) as f32,
            ];
            if !p.iter().all(|x| x.is_finite()) {
                return Err(Error::Format {
                    file,
                    message: format!("malformed mesh: vertex {p:?} is not finite"),
                });
            }
            mesh.vertices.push(p);
        }
        for f in &m.faces {
            if f.iter().any(|&i| i >= n) {
                return Err(Error::Format {
                    file,
                    message: format!("malformed mesh: face {f:?} indexes past {n} vertices"),
                });
            }
            mesh.triangles.push([f[0] + base, f[1] + base, f[2] + base]);
        }
    }
    if mesh.triangles.is_empty() {
        return Err(Error::Format {
            file,
            message: "malformed mesh: no triangles".into(),
        });
    }
    Ok(mesh)
}
