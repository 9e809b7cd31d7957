//! The roadmap file: [`Roadmap::save`] / [`Roadmap::load`] (JSON, format
//! in the module docs of [`super`]).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::graph::UnionFind;
use crate::nn::{distance2, KdTree};

use super::{Connection, EdgeState, Roadmap, RoadmapWork, NONE};
use crate::space::Space32;

impl Roadmap {
    /// Writes the roadmap as JSON (format in the module docs), by the
    /// crate's one rule for output files ([`crate::util::write_file`]): a
    /// temporary file beside `path`, renamed over it when complete — a
    /// directory target is refused and nothing is left behind on error.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<()> {
        crate::util::write_file(path, self.to_json())
    }

    /// The JSON text [`Roadmap::save`] writes.
    pub fn to_json(&self) -> String {
        let file = RoadmapFile {
            format: FORMAT.into(),
            version: 1,
            dof: self.dof,
            seed: self.seed,
            attempts: self.attempts,
            lazy: self.lazy,
            connection: self.connection,
            lower: self.space.lower().to_vec(),
            upper: self.space.upper().to_vec(),
            nodes: self
                .nodes
                .chunks_exact(self.dof.max(1))
                .map(|c| c.to_vec())
                .collect(),
            edges: self
                .edges
                .iter()
                .filter(|e| !e.removed)
                .map(|e| (e.a, e.b, e.state == EdgeState::Valid))
                .collect(),
        };
        serde_json::to_string(&file).unwrap_or_default()
    }

    /// Reads a roadmap written by [`Roadmap::save`].
    pub fn load(path: impl AsRef<Path>) -> Result<Roadmap> {
        let path = path.as_ref();
        let text = crate::fileio::read_text(path)?;
        Roadmap::from_json_str(&text, &path.display().to_string())
    }

    /// Parses the JSON of [`Roadmap::to_json`]; `file` names the source in errors.
    pub fn from_json_str(text: &str, file: &str) -> Result<Roadmap> {
        let bad = |message: String| Error::Format {
            file: file.to_string(),
            message,
        };
        let f: RoadmapFile = serde_json::from_str(text)
            .map_err(|e| bad(crate::fileio::with_suggestion(format!("roadmap: {e}"))))?;
        if f.format != FORMAT || f.version != 1 {
            return Err(bad(format!(
                "format '{}' version {}: expected '{FORMAT}' version 1",
                f.format, f.version
            )));
        }
        let dof = f.dof;
        if dof == 0 || f.lower.len() != dof || f.upper.len() != dof {
            return Err(bad(format!(
                "dof {dof} with {} lower and {} upper bounds",
                f.lower.len(),
                f.upper.len()
            )));
        }
        let mut nodes = Vec::with_capacity(f.nodes.len() * dof);
        for (i, q) in f.nodes.iter().enumerate() {
            if q.len() != dof || q.iter().any(|v| !v.is_finite()) {
                return Err(bad(format!(
                    "nodes[{i}]: expected {dof} finite numbers, got {q:?}"
                )));
            }
            nodes.extend_from_slice(q);
        }
        let n = f.nodes.len();
        let space = Space32::from_box(f.lower, f.upper);
        let mut r = Roadmap {
            dof,
            seed: f.seed,
            lazy: f.lazy,
            connection: f.connection,
            attempts: f.attempts,
            work: RoadmapWork::default(),
            tree: KdTree::build(&nodes, dof, space.weights()),
            space,
            nodes,
            edges: Vec::new(),
            head: vec![NONE; n],
            next: Vec::new(),
            uf: UnionFind::new(n),
        };
        for (i, &(a, b, checked)) in f.edges.iter().enumerate() {
            if a as usize >= n || b as usize >= n || a >= b {
                return Err(bad(format!(
                    "edges[{i}]: ({a}, {b}) needs two node indices a < b < {n}"
                )));
            }
            let len = distance2(r.node(a as usize), r.node(b as usize), r.space.weights()).sqrt();
            let state = if checked {
                EdgeState::Valid
            } else {
                EdgeState::Unchecked
            };
            r.push_edge(a, b, len, state);
        }
        Ok(r)
    }
}

const FORMAT: &str = "armplan-roadmap";

#[derive(Serialize, Deserialize)]
struct RoadmapFile {
    format: String,
    version: u32,
    dof: usize,
    seed: u64,
    attempts: u64,
    lazy: bool,
    connection: Connection,
    lower: Vec<f32>,
    upper: Vec<f32>,
    nodes: Vec<Vec<f32>>,
    edges: Vec<(u32, u32, bool)>,
}
