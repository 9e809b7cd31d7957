//! Graph files: a named, weighted graph in TOML or JSON.
//!
//! ```toml
//! directed = false          # default
//!
//! [[edges]]
//! from = "A"
//! to = "B"
//! cost = 4.0                # default 1.0; finite and >= 0
//!
//! [heuristic]               # optional: h(node) toward the goal of the query
//! A = 14.0
//!
//! [nodes.A]                 # optional: coordinates for a Euclidean heuristic
//! x = 0.0
//! y = 0.0
//! ```
//!
//! A `[heuristic]` table is an estimate of the remaining cost from each node
//! to **one** goal; it must be admissible (never above the true cost) for A*
//! to return optimal paths, and nodes missing from it get 0. Node coordinates
//! give the Euclidean distance to any goal, which is admissible when every
//! edge costs at least the straight-line distance between its ends.

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use serde::Deserialize;

use super::{Graph, SearchResult};
use crate::{Error, Result};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileEdge {
    from: String,
    to: String,
    #[serde(default = "one")]
    cost: f64,
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileNode {
    x: f64,
    y: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct GraphFile {
    #[serde(default)]
    directed: bool,
    #[serde(default)]
    edges: Vec<FileEdge>,
    #[serde(default)]
    heuristic: BTreeMap<String, f64>,
    #[serde(default)]
    nodes: BTreeMap<String, FileNode>,
}

/// A graph whose nodes have names, as read from a graph file.
#[derive(Debug, Clone)]
pub struct NamedGraph {
    /// The graph on node indices.
    pub graph: Graph,
    /// Name of each node index.
    pub names: Vec<String>,
    index: HashMap<String, usize>,
    heuristic: Option<Vec<f64>>,
    coords: Option<Vec<Option<[f64; 2]>>>,
}

impl NamedGraph {
    /// Reads a graph file; `.json` is JSON, anything else TOML.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = crate::fileio::read_text(path)?;
        let name = path.display().to_string();
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        {
            Self::from_json_str(&text, &name)
        } else {
            Self::from_toml_str(&text, &name)
        }
    }

    /// Parses a TOML graph; `file` names the source in errors.
    ///
    /// ```
    /// use armplan::graph::NamedGraph;
    ///
    /// let g = NamedGraph::from_toml_str(
    ///     "[[edges]]\nfrom = \"A\"\nto = \"B\"\ncost = 2.5\n",
    ///     "<string>",
    /// )?;
    /// let r = g.dijkstra("B", "A")?;
    /// assert_eq!(g.path_names(&r.path), vec!["B", "A"]);
    /// assert_eq!(r.cost, 2.5);
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self> {
        let f: GraphFile = toml::from_str(text).map_err(|e| Error::Format {
            file: file.into(),
            message: crate::fileio::with_suggestion(e.to_string()),
        })?;
        Self::build(f, file)
    }

    /// Parses a JSON graph (same fields as the TOML form).
    pub fn from_json_str(text: &str, file: &str) -> Result<Self> {
        let f: GraphFile = serde_json::from_str(text).map_err(|e| Error::Format {
            file: file.into(),
            message: crate::fileio::with_suggestion(e.to_string()),
        })?;
        Self::build(f, file)
    }

    fn build(f: GraphFile, file: &str) -> Result<Self> {
        let mut names: Vec<String> = Vec::new();
        let mut index: HashMap<String, usize> = HashMap::new();
        let mut intern = |n: &str, names: &mut Vec<String>| -> usize {
            *index.entry(n.to_string()).or_insert_with(|| {
                names.push(n.to_string());
                names.len() - 1
            })
        };
        for name in f.nodes.keys() {
            intern(name, &mut names);
        }
        let mut pairs = Vec::with_capacity(f.edges.len());
        for (k, e) in f.edges.iter().enumerate() {
            if !(e.cost.is_finite() && e.cost >= 0.0) {
                return Err(Error::Format {
                    file: file.into(),
                    message: format!(
                        "edges[{k}] ({} -> {}): cost {} must be finite and >= 0",
                        e.from, e.to, e.cost
                    ),
                });
            }
            let a = intern(&e.from, &mut names);
            let b = intern(&e.to, &mut names);
            pairs.push((a, b, e.cost));
        }
        let mut graph = Graph::with_nodes(names.len(), f.directed);
        for (a, b, c) in pairs {
            graph.add_edge(a, b, c)?;
        }
        let index: HashMap<String, usize> = names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.clone(), i))
            .collect();
        let heuristic = if f.heuristic.is_empty() {
            None
        } else {
            let mut h = vec![0.0; names.len()];
            for (n, &v) in &f.heuristic {
                let i = *index.get(n).ok_or_else(|| Error::Format {
                    file: file.into(),
                    message: format!("heuristic names node '{n}', which no edge or node uses"),
                })?;
                if !(v.is_finite() && v >= 0.0) {
                    return Err(Error::Format {
                        file: file.into(),
                        message: format!("heuristic.{n} = {v} must be finite and >= 0"),
                    });
                }
                h[i] = v;
            }
            Some(h)
        };
        let coords = if f.nodes.is_empty() {
            None
        } else {
            let mut c = vec![None; names.len()];
            for (n, p) in &f.nodes {
                if !(p.x.is_finite() && p.y.is_finite()) {
                    return Err(Error::Format {
                        file: file.into(),
                        message: format!("nodes.{n}: coordinates must be finite"),
                    });
                }
                c[index[n]] = Some([p.x, p.y]);
            }
            Some(c)
        };
        Ok(NamedGraph {
            graph,
            names,
            index,
            heuristic,
            coords,
        })
    }

    /// Index of a node by name ([`Error::UnknownNode`] if absent).
    pub fn node(&self, name: &str) -> Result<usize> {
        self.index
            .get(name)
            .copied()
            .ok_or_else(|| Error::UnknownNode {
                node: name.to_string(),
            })
    }

    /// The names along a path of node indices.
    pub fn path_names(&self, path: &[usize]) -> Vec<&str> {
        path.iter().map(|&i| self.names[i].as_str()).collect()
    }

    /// The A* heuristic toward `goal`: the file's `[heuristic]` table when it
    /// has one, else the Euclidean distance between node coordinates (0 for
    /// nodes without coordinates), else 0 everywhere (Dijkstra).
    pub fn heuristic_to(&self, goal: usize) -> Vec<f64> {
        if let Some(h) = &self.heuristic {
            return h.clone();
        }
        let n = self.names.len();
        match &self.coords {
            Some(c) => match c.get(goal).copied().flatten() {
                Some([gx, gy]) => c
                    .iter()
                    .map(|p| p.map_or(0.0, |[x, y]| ((x - gx).powi(2) + (y - gy).powi(2)).sqrt()))
                    .collect(),
                None => vec![0.0; n],
            },
            None => vec![0.0; n],
        }
    }

    /// Cheapest path between two named nodes (Dijkstra).
    pub fn dijkstra(&self, from: &str, to: &str) -> Result<SearchResult<usize>> {
        let (a, b) = (self.node(from)?, self.node(to)?);
        self.graph
            .dijkstra(a, b)
            .map_err(|e| self.rename(e, from, to))
    }

    /// Cheapest path between two named nodes by A* with [`Self::heuristic_to`].
    pub fn astar(&self, from: &str, to: &str) -> Result<SearchResult<usize>> {
        let (a, b) = (self.node(from)?, self.node(to)?);
        let h = self.heuristic_to(b);
        self.graph
            .astar(a, b, |u| h[u])
            .map_err(|e| self.rename(e, from, to))
    }

    /// Fewest-edges path between two named nodes (cost: sum of its weights).
    pub fn bfs(&self, from: &str, to: &str) -> Result<SearchResult<usize>> {
        let (a, b) = (self.node(from)?, self.node(to)?);
        self.graph.bfs(a, b).map_err(|e| self.rename(e, from, to))
    }

    /// Cheapest path between two named nodes by bidirectional Dijkstra.
    pub fn bidirectional_dijkstra(&self, from: &str, to: &str) -> Result<SearchResult<usize>> {
        let (a, b) = (self.node(from)?, self.node(to)?);
        self.graph
            .bidirectional_dijkstra(a, b)
            .map_err(|e| self.rename(e, from, to))
    }

    fn rename(&self, e: Error, from: &str, to: &str) -> Error {
        match e {
            Error::NoPath { .. } => Error::NoPath {
                from: format!("'{from}'"),
                to: format!("'{to}'"),
            },
            Error::CostOverflow { .. } => Error::CostOverflow {
                from: format!("'{from}'"),
                to: format!("'{to}'"),
            },
            e => e,
        }
    }
}
