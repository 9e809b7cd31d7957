//! Benchmark records: one JSON object per run, one run per line (JSON Lines).
//!
//! The fields are docs/design.md's (suite, robot, dof, scene, query, planner,
//! seed, success, time_s, path_length, path_waypoints, validity_checks,
//! motion_checks, nodes, termination) plus what a reader needs to trust and
//! regroup them: the problem set, run index, time limit, thread counts, the
//! reason a run failed, and the machine and build that made it. Summaries
//! ([`crate::bench::report`]) are computed from these lines alone, so the
//! files of separate shards merge by concatenation.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// One run of one planner on one query.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// Suite name.
    pub suite: String,
    /// Robot name (from the URDF).
    pub robot: String,
    /// Active joints.
    pub dof: usize,
    /// Arms (tips) of the planned group: 1 for a serial arm, 2 for a dual
    /// arm (its `dof` is the sum over both). Older records lack it: 1.
    #[serde(default = "one")]
    pub arms: usize,
    /// Scene label (file stem; `set/sceneNNNN` for MoveIt problems).
    pub scene: String,
    /// Query name.
    pub query: String,
    /// Problem set the query belongs to (the scene's stem, or the MoveIt set).
    pub set: String,
    /// Planner name.
    pub planner: String,
    /// Planner seed.
    pub seed: u64,
    /// Run index within (query, planner).
    pub run: usize,
    /// A path was found, within the joint limits, every segment certified free.
    pub success: bool,
    /// Planning wall time (s).
    pub time_s: f64,
    /// Simplification + dense repair wall time (s).
    pub simplify_s: f64,
    /// The run's planning time limit (s).
    pub time_limit_s: f64,
    /// Length of the final path (weighted joint-space metric), when successful.
    pub path_length: Option<f64>,
    /// Length of the planner's raw path, when it returned one.
    pub path_length_raw: Option<f64>,
    /// Waypoints of the final path, when successful.
    pub path_waypoints: Option<usize>,
    /// Validity checks made by the planner.
    pub validity_checks: u64,
    /// Edge checks made by the planner.
    pub motion_checks: u64,
    /// Tree or roadmap nodes.
    pub nodes: u64,
    /// Planner iterations.
    pub iterations: u64,
    /// Why the planner stopped (`exact`, `timeout`, …), or `invalid_problem`
    /// / `error` when it could not start.
    pub termination: String,
    /// Why a run is not a success, when it is not.
    pub failure: Option<String>,
    /// What a successful path is certified against (`"spheres"`: every
    /// segment proved free for the sphere model); `"none"` otherwise and in
    /// records written before certification.
    #[serde(default = "not_certified")]
    pub certified: String,
    /// Threads the planner itself used (1 unless the planner is parallel).
    pub planner_threads: usize,
    /// Runs executing at once.
    pub concurrent_runs: usize,
    /// Machine and build.
    pub machine: Machine,
}

fn not_certified() -> String {
    "none".into()
}

/// Where and with what a record was made.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Machine {
    /// CPU model (from `/proc/cpuinfo` where there is one).
    pub cpu: String,
    /// Hardware threads available to the process.
    pub cores: usize,
    /// Operating system and architecture.
    pub os: String,
    /// `release` or `debug`.
    pub profile: String,
    /// Vector extensions the binary was compiled for (`avx2`, `fma`, …).
    pub simd: Vec<String>,
    /// armplan version.
    pub armplan: String,
    /// Git commit the binary was built from (`unknown` outside a checkout).
    pub commit: String,
}

impl Machine {
    /// Describes this machine and build.
    pub fn current() -> Machine {
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|t| {
                t.lines()
                    .find(|l| l.starts_with("model name"))
                    .and_then(|l| l.split_once(':'))
                    .map(|(_, v)| v.trim().to_string())
            })
            .unwrap_or_else(|| "unknown".into());
        let mut simd = Vec::new();
        if cfg!(target_feature = "sse4.2") {
            simd.push("sse4.2".to_string());
        }
        if cfg!(target_feature = "avx2") {
            simd.push("avx2".to_string());
        }
        if cfg!(target_feature = "fma") {
            simd.push("fma".to_string());
        }
        if cfg!(target_feature = "avx512f") {
            simd.push("avx512f".to_string());
        }
        if cfg!(target_feature = "neon") {
            simd.push("neon".to_string());
        }
        Machine {
            cpu,
            cores: std::thread::available_parallelism()
                .map(|n| n.get())
                .unwrap_or(1),
            os: format!("{}-{}", std::env::consts::OS, std::env::consts::ARCH),
            profile: if cfg!(debug_assertions) {
                "debug"
            } else {
                "release"
            }
            .into(),
            simd,
            armplan: env!("CARGO_PKG_VERSION").into(),
            commit: option_env!("ARMPLAN_COMMIT").unwrap_or("unknown").into(),
        }
    }
}

fn one() -> usize {
    1
}

impl Record {
    /// The record as one JSON line (no trailing newline).
    pub fn to_json_line(&self) -> String {
        // A struct of strings, numbers and options always serializes.
        serde_json::to_string(self).unwrap_or_default()
    }

    /// The identity of the run: (suite, set, scene, query, robot, planner, seed).
    pub fn key(&self) -> (String, String, String, String, String, String, u64) {
        (
            self.suite.clone(),
            self.set.clone(),
            self.scene.clone(),
            self.query.clone(),
            self.robot.clone(),
            self.planner.clone(),
            self.seed,
        )
    }
}

/// Parses JSON Lines text (`file` names it in errors; blank lines skipped).
pub fn parse_records(text: &str, file: &str) -> Result<Vec<Record>> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            serde_json::from_str(l).map_err(|e| Error::Format {
                file: file.into(),
                message: crate::fileio::with_suggestion(format!(
                    "line {}: not a benchmark record: {e}",
                    i + 1
                )),
            })
        })
        .collect()
}

/// Reads every `*.jsonl` file in `dir` (sorted by name), concatenated.
pub fn read_records_dir(dir: &Path) -> Result<Vec<Record>> {
    let entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    let mut files: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "jsonl") && p.is_file())
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(Error::InvalidArgument {
            what: "records folder".into(),
            value: dir.display().to_string(),
            reason: "holds no *.jsonl record files".into(),
        });
    }
    let mut all = Vec::new();
    for f in files {
        let text = crate::fileio::read_text(&f)?;
        all.extend(parse_records(&text, &f.display().to_string())?);
    }
    Ok(all)
}
