//! Benchmark suites: which robots, scenes, queries and planners to run, how
//! often and for how long, read from a TOML file.
//!
//! ```toml
//! name = "panda"                # records carry it as `suite`
//! planners = ["rrt-connect", "prm"]
//! runs = 10                     # runs per (query, planner); --runs overrides
//! time_limit = 2.0              # seconds per run (planning; simplification has its own)
//! seed = 1                      # run r (0-based) plans with seed + r
//! iterations = 20000            # optional cap for every planner (as well as time_limit)
//! simplify = true               # shortcut + certified repair before the certified re-check
//!
//! [planner_options.rrt-star]    # extra stop rule for a planner
//! iterations = 2000             # anytime planners: stop after this many iterations
//!
//! [[scenes]]                    # a scene file with its robot and queries
//! file = "../panda_table.toml"  # relative to the suite file
//! queries = ["reach_over"]      # optional subset (default: all)
//!
//! [[arms]]                      # robots placed in an obstacle scene
//! scene = "dof_scene.toml"
//! robots = [{ urdf = "../../robots/gen/arm_7dof.urdf", spheres = "../../robots/gen/arm_7dof.spheres.toml" }]
//! [[arms.queries]]
//! name = "through_the_window"
//! start = { yaw = -1.3, bend = 1.9 }      # a pattern, or an explicit list of joint values
//! goal = { yaw = 1.3, bend = 1.9 }
//!
//! [[moveit]]                    # MoveIt scene/request pairs (MotionBenchMaker)
//! data = "../../../shared/benchmarks/mbm/panda"   # --data DIR overrides
//! robot = "panda_spherized.urdf"                 # relative to data
//! srdf = "panda.srdf"
//! group = "panda_arm"
//! sets = ["box", "cage"]        # problems/{set}_panda/sceneNNNN.yaml + requestNNNN.yaml
//! ```
//!
//! A query pattern `{ yaw, bend, twist }` gives the same arm shape whatever
//! the number of joints: the first joint takes `yaw`, the joints turning
//! about their frame's y axis share `bend` equally, and every other joint
//! takes `twist` (default 0); each value is then clamped to its joint's
//! limits (an arm with one bend joint cannot bend past that joint's limit). It is how `scenes/bench/dof.toml` poses its
//! generated arms of 2 to 30 joints alike.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Error, Result};
use crate::planners::PLANNERS;
use crate::robot::Robot;

/// A suite as written in its file (paths not yet resolved).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Suite {
    /// Name, copied into every record.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Planner names (see [`PLANNERS`]).
    pub planners: Vec<String>,
    /// Runs per (query, planner).
    #[serde(default = "default_runs")]
    pub runs: usize,
    /// Planning time limit per run (s).
    pub time_limit: f64,
    /// Iteration cap of every planner (as well as the time limit), unless
    /// `planner_options` gives one: with caps that bind before the time limit,
    /// a run's result depends only on its seed.
    #[serde(default)]
    pub iterations: Option<u64>,
    /// Seed of run 0; run r uses `seed + r`.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Shortcut and repair the path (certified edges) before the certified re-check.
    #[serde(default = "default_true")]
    pub simplify: bool,
    /// Extra stop rules per planner name.
    #[serde(default)]
    pub planner_options: BTreeMap<String, PlannerOptions>,
    /// Scene files with robot and queries.
    #[serde(default)]
    pub scenes: Vec<SceneEntry>,
    /// Robots placed in an obstacle scene with query patterns.
    #[serde(default)]
    pub arms: Vec<ArmsEntry>,
    /// MoveIt scene/request problem sets.
    #[serde(default)]
    pub moveit: Vec<MoveItEntry>,
    /// The folder of the suite file (set by [`Suite::load`]).
    #[serde(skip)]
    pub dir: PathBuf,
    /// The suite file (set by [`Suite::load`]).
    #[serde(skip)]
    pub file: PathBuf,
}

fn default_runs() -> usize {
    1
}
fn default_seed() -> u64 {
    1
}
fn default_true() -> bool {
    true
}

/// Per-planner extras.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PlannerOptions {
    /// Stop after this many iterations (as well as at the time limit): makes
    /// anytime planners such as RRT* repeatable for a seed.
    pub iterations: Option<u64>,
}

/// `[[scenes]]`: a scene file naming its robot and queries.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneEntry {
    /// Scene file (TOML/JSON), relative to the suite.
    pub file: PathBuf,
    /// Query names to run (all when empty).
    #[serde(default)]
    pub queries: Vec<String>,
}

/// `[[arms]]`: robots in an obstacle scene, with query patterns.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ArmsEntry {
    /// Scene file with the obstacles, relative to the suite.
    pub scene: PathBuf,
    /// Robots, each URDF + optional sphere file.
    pub robots: Vec<RobotEntry>,
    /// Queries, explicit or as patterns.
    pub queries: Vec<QueryEntry>,
}

/// A robot of an `[[arms]]` entry.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RobotEntry {
    /// URDF, relative to the suite.
    pub urdf: PathBuf,
    /// Sphere file, relative to the suite.
    pub spheres: Option<PathBuf>,
    /// SRDF, relative to the suite (for `group`).
    pub srdf: Option<PathBuf>,
    /// Planning group of the SRDF (e.g. both arms of a dual-arm robot).
    pub group: Option<String>,
}

/// A query of an `[[arms]]` entry.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct QueryEntry {
    /// Name.
    pub name: String,
    /// Start.
    pub start: ConfigSpec,
    /// Goal.
    pub goal: ConfigSpec,
}

/// A configuration: explicit joint values or a shape pattern.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum ConfigSpec {
    /// Joint values in chain order (the robot must have this many joints).
    Joints(Vec<f64>),
    /// The same shape for any number of joints (module docs).
    Pattern(Pattern),
    /// One pattern per arm of a multi-arm group, in the order of the
    /// group's tips (e.g. `[{ yaw = 1.3, bend = 2.6 }, { yaw = -1.3, bend = 2.6 }]`
    /// for `both_arms` = left, right).
    Arms(Vec<Pattern>),
}

/// `{ yaw, bend, twist }`: see the module docs.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Pattern {
    /// Value of the first joint.
    pub yaw: f64,
    /// Total over the joints turning about their frame's y axis, shared equally.
    #[serde(default)]
    pub bend: f64,
    /// Value of every other joint.
    #[serde(default)]
    pub twist: f64,
}

/// `[[moveit]]`: MoveIt PlanningScene / MotionPlanRequest YAML pairs.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MoveItEntry {
    /// Data folder, relative to the suite (the `--data` option replaces it).
    pub data: PathBuf,
    /// URDF, relative to `data`.
    pub robot: PathBuf,
    /// SRDF, relative to `data`.
    pub srdf: Option<PathBuf>,
    /// Sphere file, relative to `data` (default: the URDF's own spheres).
    pub spheres: Option<PathBuf>,
    /// Planning group (selects the SRDF chain).
    pub group: Option<String>,
    /// Set names: problems are `data/problems/{set}_{suffix}/sceneNNNN.yaml`
    /// with `requestNNNN.yaml` beside.
    pub sets: Vec<String>,
    /// Folder-name suffix after the set name.
    #[serde(default = "default_suffix")]
    pub suffix: String,
}

fn default_suffix() -> String {
    "panda".into()
}

impl Suite {
    /// Reads and checks a suite file.
    pub fn load(path: impl AsRef<Path>) -> Result<Suite> {
        let path = path.as_ref();
        let text = crate::fileio::read_text(path)?;
        let mut suite = Suite::from_toml(&text, &path.display().to_string())?;
        suite.dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        suite.file = path.to_path_buf();
        Ok(suite)
    }

    /// Parses suite text (`file` names it in errors); paths stay relative to
    /// the current folder until [`Suite::dir`] is set.
    pub fn from_toml(text: &str, file: &str) -> Result<Suite> {
        let suite: Suite = toml::from_str(text).map_err(|e| Error::Format {
            file: file.into(),
            message: crate::fileio::with_suggestion(e.to_string()),
        })?;
        suite.check(file)?;
        Ok(suite)
    }

    fn check(&self, file: &str) -> Result<()> {
        let bad = |message: String| {
            Err(Error::Format {
                file: file.into(),
                message,
            })
        };
        if self.name.trim().is_empty() {
            return bad("`name` is empty".into());
        }
        if self.planners.is_empty() {
            return bad("`planners` is empty".into());
        }
        for p in self.planners.iter().chain(self.planner_options.keys()) {
            check_planner(p).map_err(|_| Error::unknown_name(file, "planner", p, PLANNERS))?;
        }
        if self.runs == 0 {
            return bad("`runs` must be at least 1".into());
        }
        if !(self.time_limit.is_finite() && self.time_limit > 0.0 && self.time_limit <= 1e5) {
            return bad(format!(
                "`time_limit` is {}, expected positive seconds (at most 1e5)",
                self.time_limit
            ));
        }
        if self.iterations == Some(0)
            || self
                .planner_options
                .values()
                .any(|o| o.iterations == Some(0))
        {
            return bad("an `iterations` cap must be at least 1".into());
        }
        if self.scenes.is_empty() && self.arms.is_empty() && self.moveit.is_empty() {
            return bad("the suite has no [[scenes]], [[arms]] or [[moveit]] entries".into());
        }
        for a in &self.arms {
            if a.robots.is_empty() || a.queries.is_empty() {
                return bad(format!(
                    "[[arms]] with scene {} needs at least one robot and one query",
                    a.scene.display()
                ));
            }
        }
        for m in &self.moveit {
            if m.sets.is_empty() {
                return bad(format!(
                    "[[moveit]] with data {} names no sets",
                    m.data.display()
                ));
            }
        }
        Ok(())
    }

    /// The iteration cap of `planner`: its own, else the suite's.
    pub fn iteration_cap(&self, planner: &str) -> Option<u64> {
        self.planner_options
            .get(planner)
            .and_then(|o| o.iterations)
            .or(self.iterations)
    }

    /// `p` resolved against the suite's folder.
    pub fn resolve(&self, p: &Path) -> PathBuf {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.dir.join(p)
        }
    }
}

/// `Ok` when `name` is a planner [`crate::planners::planner_by_name`] knows.
pub fn check_planner(name: &str) -> Result<()> {
    if PLANNERS.contains(&name) {
        Ok(())
    } else {
        Err(Error::unknown_name("", "planner", name, PLANNERS))
    }
}

impl ConfigSpec {
    /// The joint values for `robot`; `Err(n)` when an explicit list has `n`
    /// values and the robot another number of joints.
    pub fn resolve(&self, robot: &Robot) -> std::result::Result<Vec<f64>, usize> {
        match self {
            ConfigSpec::Joints(q) if q.len() != robot.dof() => Err(q.len()),
            ConfigSpec::Joints(q) => Ok(q.clone()),
            ConfigSpec::Pattern(p) => Ok(p.apply(robot)),
            ConfigSpec::Arms(ps) if ps.len() != robot.tips().len() => Err(ps.len()),
            ConfigSpec::Arms(ps) => Ok(Pattern::apply_arms(ps, robot)),
        }
    }
}

impl Pattern {
    /// The pattern's joint values for `robot` (module docs), within its
    /// limits; every arm of a multi-arm group takes the same pattern.
    pub fn apply(&self, robot: &Robot) -> Vec<f64> {
        Self::apply_arms(&vec![*self; robot.tips().len().max(1)], robot)
    }

    /// One pattern per arm: arm `k` holds the active joints that lead to
    /// tip `k` of the group (the first tip whose path from the root passes
    /// the joint). In each arm the first joint takes `yaw`, the joints about
    /// their frame's y axis share `bend`, the others take `twist`.
    pub fn apply_arms(patterns: &[Pattern], robot: &Robot) -> Vec<f64> {
        let tips = robot.tips();
        let arm_of = |j: &crate::robot::Joint| {
            tips.iter()
                .position(|&t| t == j.child || robot.is_ancestor(j.child, t))
                .unwrap_or(0)
        };
        let np = patterns.len().max(1);
        let arms: Vec<usize> = robot
            .active_joints()
            .map(|j| arm_of(j).min(np - 1))
            .collect();
        let mut first = vec![true; np];
        let is_bend: Vec<bool> = robot
            .active_joints()
            .zip(&arms)
            .map(|(j, &a)| {
                let is_first = std::mem::replace(&mut first[a], false);
                !is_first && j.axis.y.abs() > 0.999
            })
            .collect();
        let mut bends = vec![0usize; np];
        for (&b, &a) in is_bend.iter().zip(&arms) {
            bends[a] += b as usize;
        }
        let mut first = vec![true; np];
        is_bend
            .iter()
            .zip(&arms)
            .zip(robot.position_limits())
            .map(|((&b, &k), (lo, hi))| {
                let p = &patterns[k.min(patterns.len().saturating_sub(1))];
                let v = if std::mem::replace(&mut first[k], false) {
                    p.yaw
                } else if b {
                    p.bend / bends[k].max(1) as f64
                } else {
                    p.twist
                };
                v.clamp(lo, hi)
            })
            .collect()
    }
}
