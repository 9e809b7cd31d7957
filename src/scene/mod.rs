//! Scene and problem files: our TOML/JSON format and MoveIt's YAML dumps.
//!
//! Our format (TOML or JSON by extension; paths relative to the file):
//! ```toml
//! [robot]
//! urdf = "../robots/panda/panda.urdf"
//! spheres = "../robots/panda/panda.spheres.toml"   # optional
//! srdf = "…"                                       # optional
//! base_link = "panda_link0"                        # optional chain selection
//! tip_link = "panda_hand"
//! group = "panda_arm"                              # optional SRDF planning group
//! sphere_padding = 0.002                           # optional margin on every sphere (m)
//!
//! [[obstacles]]
//! name = "table"
//! shape = "cuboid"   # sphere | cuboid | capsule | cylinder | mesh | points
//! size = [1.0, 1.6, 0.04]
//! position = [0.6, 0.0, 0.2]
//! rpy = [0.0, 0.0, 0.0]          # or quat_xyzw = [x, y, z, w]
//!
//! [[queries]]
//! name = "reach"
//! start = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
//! goal  = [ … ]          # or a named state of the SRDF: goal = "ready"
//!
//! allowed_collisions = [["panda_link0", "table"]]  # optional extra ACM pairs (robot links)
//! ```
//! Sizes: sphere `radius`; cuboid `size` (full edges); capsule and cylinder
//! `radius`, `length` (along local z); mesh `file`, `scale` (number or
//! `[x, y, z]`); points `file` (text, `x y z` per line, `#` comments) or
//! `points = [[x, y, z], …]`, and `radius`. Units: metres, radians.
//!
//! MoveIt: [`moveit::load_planning_scene`] reads a `moveit_msgs/PlanningScene`
//! dump and [`moveit::load_motion_plan_request`] a `MotionPlanRequest`.

pub mod moveit;
pub mod setup;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Deserialize;

use crate::collision::world::{Obstacle, ObstacleShape};
use crate::error::{Error, Result};
use crate::math::{pose_quat, pose_rpy};

pub use setup::{Setup, SetupOptions};

/// A planning query: start and goal configurations (active joints, in chain order).
#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    /// Name (for `--query` and reports).
    pub name: String,
    /// Start configuration.
    pub start: Vec<f64>,
    /// Goal configuration.
    pub goal: Vec<f64>,
}

/// The robot a scene names.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RobotSpec {
    /// URDF path (resolved against the scene file's folder).
    pub urdf: PathBuf,
    /// Sphere file, when given.
    pub spheres: Option<PathBuf>,
    /// SRDF file, when given.
    pub srdf: Option<PathBuf>,
    /// Chain base.
    pub base_link: Option<String>,
    /// Chain tip.
    pub tip_link: Option<String>,
    /// SRDF planning group.
    pub group: Option<String>,
    /// Safety margin added to every sphere radius (m).
    pub sphere_padding: Option<f64>,
}

/// A query end given as the name of an SRDF `group_state` instead of numbers:
/// [`Setup`] fills the query in from the SRDF.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NamedEnd {
    /// Index into [`Scene::queries`].
    pub query: usize,
    /// `true` for the goal, `false` for the start.
    pub goal: bool,
    /// The state name.
    pub state: String,
}

/// A loaded scene: robot reference, obstacles, queries, extra allowed pairs.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The file it was read from.
    pub file: PathBuf,
    /// The robot, when the file names one (MoveIt scenes do not).
    pub robot: Option<RobotSpec>,
    /// Obstacles, in file order.
    pub obstacles: Vec<Obstacle>,
    /// Queries, in file order.
    pub queries: Vec<Query>,
    /// Robot link pairs never checked against each other.
    pub allowed: Vec<(String, String)>,
    /// Query ends that name SRDF states (their values are empty until a
    /// [`Setup`] resolves them).
    pub named: Vec<NamedEnd>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    robot: Option<RobotEntry>,
    #[serde(default)]
    obstacles: Vec<ObstacleEntry>,
    #[serde(default)]
    queries: Vec<QueryEntry>,
    #[serde(default)]
    allowed_collisions: Vec<(String, String)>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RobotEntry {
    urdf: PathBuf,
    spheres: Option<PathBuf>,
    srdf: Option<PathBuf>,
    base_link: Option<String>,
    tip_link: Option<String>,
    group: Option<String>,
    sphere_padding: Option<f64>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum QueryEnd {
    Values(Vec<f64>),
    Named(String),
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Scale {
    Uniform(f64),
    PerAxis([f64; 3]),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ObstacleEntry {
    name: String,
    shape: String,
    #[serde(default)]
    position: [f64; 3],
    rpy: Option<[f64; 3]>,
    quat_xyzw: Option<[f64; 4]>,
    radius: Option<f64>,
    size: Option<[f64; 3]>,
    length: Option<f64>,
    file: Option<PathBuf>,
    scale: Option<Scale>,
    points: Option<Vec<[f64; 3]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct QueryEntry {
    name: String,
    start: QueryEnd,
    goal: QueryEnd,
}

impl Scene {
    /// Loads a scene: `.toml` / `.json` (our format) or `.yaml` / `.yml`
    /// (a MoveIt PlanningScene dump).
    pub fn load(path: impl AsRef<Path>) -> Result<Scene> {
        let path = path.as_ref();
        let ext = crate::fileio::extension(path);
        match ext.as_str() {
            "yaml" | "yml" => moveit::load_planning_scene(path),
            "toml" | "json" => load_own(path, &ext),
            other => Err(Error::Format {
                file: path.display().to_string(),
                message: format!("unknown scene extension '{other}' (toml, json, yaml)"),
            }),
        }
    }

    /// The query named `name`, or the first when `None`.
    pub fn query(&self, name: Option<&str>) -> Result<&Query> {
        match name {
            Some(n) => self.queries.iter().find(|q| q.name == n).ok_or_else(|| {
                Error::unknown_name(
                    self.file.display().to_string(),
                    "query",
                    n,
                    self.queries.iter().map(|q| q.name.as_str()),
                )
            }),
            None => self.queries.first().ok_or_else(|| Error::InvalidArgument {
                what: "query".into(),
                value: "(first)".into(),
                reason: format!("{} has no queries", self.file.display()),
            }),
        }
    }
}

fn load_own(path: &Path, ext: &str) -> Result<Scene> {
    let file = path.display().to_string();
    let text = crate::fileio::read_text(path)?;
    if text.trim().is_empty() {
        return Err(Error::Format {
            file,
            message: "empty file: a scene needs a [robot], obstacles or queries".into(),
        });
    }
    let parsed: SceneFile = if ext == "toml" {
        toml::from_str(&text).map_err(|e| Error::Format {
            file: file.clone(),
            message: crate::fileio::with_suggestion(format!("malformed scene: {e}")),
        })?
    } else {
        serde_json::from_str(&text).map_err(|e| Error::Format {
            file: file.clone(),
            message: crate::fileio::with_suggestion(format!("malformed scene: {e}")),
        })?
    };
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let rel = |p: &Path| {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            dir.join(p)
        }
    };
    let robot = parsed.robot.map(|r| RobotSpec {
        urdf: rel(&r.urdf),
        spheres: r.spheres.as_deref().map(rel),
        srdf: r.srdf.as_deref().map(rel),
        base_link: r.base_link,
        tip_link: r.tip_link,
        group: r.group,
        sphere_padding: r.sphere_padding,
    });
    let mut obstacles = Vec::with_capacity(parsed.obstacles.len());
    for o in parsed.obstacles {
        obstacles.push(obstacle(&file, &dir, o)?);
    }
    let mut queries = Vec::new();
    let mut named = Vec::new();
    for q in parsed.queries {
        let mut ends = [Vec::new(), Vec::new()];
        for (k, (what, v)) in [("start", q.start), ("goal", q.goal)]
            .into_iter()
            .enumerate()
        {
            match v {
                QueryEnd::Values(v) => {
                    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                        return Err(Error::Format {
                            file: file.clone(),
                            message: format!("query '{}': {what} holds {x}", q.name),
                        });
                    }
                    ends[k] = v;
                }
                QueryEnd::Named(state) => named.push(NamedEnd {
                    query: queries.len(),
                    goal: k == 1,
                    state,
                }),
            }
        }
        let [start, goal] = ends;
        queries.push(Query {
            name: q.name,
            start,
            goal,
        });
    }
    Ok(Scene {
        file: path.to_path_buf(),
        robot,
        obstacles,
        queries,
        allowed: parsed.allowed_collisions,
        named,
    })
}

fn need(file: &str, name: &str, shape: &str, field: &str, v: Option<f64>) -> Result<f64> {
    v.ok_or_else(|| Error::InvalidObstacle {
        file: file.into(),
        obstacle: name.into(),
        message: format!("a {shape} needs '{field}'"),
    })
}

fn obstacle(file: &str, dir: &Path, o: ObstacleEntry) -> Result<Obstacle> {
    let pose = match (o.rpy, o.quat_xyzw) {
        (Some(_), Some(_)) => {
            return Err(Error::InvalidObstacle {
                file: file.into(),
                obstacle: o.name,
                message: "give rpy or quat_xyzw, not both".into(),
            })
        }
        (_, Some(q)) => {
            // Normalised when within 1e-3 of unit length (rounding in files);
            // refused when farther: it is not a rotation, whatever was meant.
            let big = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let n = if big.is_finite() && big > 0.0 {
                big * q.iter().map(|v| (v / big) * (v / big)).sum::<f64>().sqrt()
            } else {
                f64::NAN
            };
            if !(n.is_finite() && (n - 1.0).abs() <= 1e-3) {
                return Err(Error::InvalidObstacle {
                    file: file.into(),
                    obstacle: o.name,
                    message: format!(
                        "quat_xyzw {q:?} has length {n}, expected a unit quaternion (within 1e-3)"
                    ),
                });
            }
            pose_quat(o.position, q)
        }
        (rpy, None) => pose_rpy(o.position, rpy.unwrap_or([0.0; 3])),
    };
    let n = o.name.as_str();
    let shape = match o.shape.as_str() {
        "sphere" => ObstacleShape::Sphere {
            radius: need(file, n, "sphere", "radius", o.radius)?,
        },
        "cuboid" | "box" => ObstacleShape::Cuboid {
            size: o.size.ok_or_else(|| Error::InvalidObstacle {
                file: file.into(),
                obstacle: o.name.clone(),
                message: "a cuboid needs 'size' = [x, y, z]".into(),
            })?,
        },
        "capsule" => ObstacleShape::Capsule {
            radius: need(file, n, "capsule", "radius", o.radius)?,
            length: need(file, n, "capsule", "length", o.length)?,
        },
        "cylinder" => ObstacleShape::Cylinder {
            radius: need(file, n, "cylinder", "radius", o.radius)?,
            length: need(file, n, "cylinder", "length", o.length)?,
        },
        "mesh" => {
            let f = o.file.as_ref().ok_or_else(|| Error::InvalidObstacle {
                file: file.into(),
                obstacle: o.name.clone(),
                message: "a mesh needs 'file'".into(),
            })?;
            let p = if f.is_absolute() {
                f.clone()
            } else {
                dir.join(f)
            };
            let scale = match o.scale {
                None => [1.0; 3],
                Some(Scale::Uniform(s)) => [s; 3],
                Some(Scale::PerAxis(s)) => s,
            };
            let mesh = crate::mesh::load_mesh(&p, scale)?;
            ObstacleShape::Mesh {
                mesh: Arc::new(mesh),
                file: p.display().to_string(),
            }
        }
        "points" => {
            let pts: Vec<[f32; 3]> = match (&o.points, &o.file) {
                (Some(v), None) => v.iter().map(|p| p.map(|x| x as f32)).collect(),
                (None, Some(f)) => {
                    let p = if f.is_absolute() {
                        f.clone()
                    } else {
                        dir.join(f)
                    };
                    read_points(&p)?
                }
                _ => {
                    return Err(Error::InvalidObstacle {
                        file: file.into(),
                        obstacle: o.name,
                        message: "a point cloud needs exactly one of 'points' and 'file'".into(),
                    })
                }
            };
            ObstacleShape::Points {
                points: Arc::new(pts),
                radius: o.radius.unwrap_or(0.0),
            }
        }
        other => {
            return Err(Error::InvalidObstacle {
                file: file.into(),
                obstacle: o.name.clone(),
                message: format!(
                    "unknown shape '{other}' (sphere, cuboid, capsule, cylinder, mesh, points)"
                ),
            })
        }
    };
    Ok(Obstacle::new(o.name, pose, shape))
}

/// Reads a point file: one point per line, `x y z` separated by spaces or
/// commas; blank lines and `#` comments skipped.
pub fn read_points(path: &Path) -> Result<Vec<[f32; 3]>> {
    let text = crate::fileio::read_text(path)?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let v: Vec<f32> = line
            .split(|c: char| c == ',' || c.is_whitespace())
            .filter(|t| !t.is_empty())
            .map(|t| t.parse::<f32>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|e| Error::Format {
                file: path.display().to_string(),
                message: format!("line {}: {e}", i + 1),
            })?;
        if v.len() < 3 {
            return Err(Error::Format {
                file: path.display().to_string(),
                message: format!("line {}: expected x y z, found {} numbers", i + 1, v.len()),
            });
        }
        out.push([v[0], v[1], v[2]]);
    }
    Ok(out)
}
