//! The trajectory file of docs/design.md: `{ joint_names, points: [{t, q, qd}],
//! planner, seed, stats: { planning_time_s, simplify_time_s, iterations,
//! nodes, validity_checks, motion_checks, path_length_raw, path_length,
//! certified } }`; `certified` is `"spheres"` (every segment proved free for
//! the sphere model), `"exact"` (for the exact geometry as well) or `"none"`.

use serde::Serialize;

use crate::path::{Trajectory, TrajectoryPoint};

/// Statistics block of the trajectory file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrajectoryStats {
    /// Planner wall time (s).
    pub planning_time_s: f64,
    /// Simplification (and dense repair) wall time (s).
    pub simplify_time_s: f64,
    /// Planner iterations.
    pub iterations: u64,
    /// Planner nodes.
    pub nodes: u64,
    /// Validity checks (planner + simplification).
    pub validity_checks: u64,
    /// Edge checks (planner + simplification).
    pub motion_checks: u64,
    /// Length of the planner's path (joint-space metric).
    pub path_length_raw: f64,
    /// Length after simplification.
    pub path_length: f64,
    /// What the path is certified against: `"spheres"`, `"exact"` or `"none"`.
    pub certified: &'static str,
}

impl Default for TrajectoryStats {
    fn default() -> Self {
        TrajectoryStats {
            planning_time_s: 0.0,
            simplify_time_s: 0.0,
            iterations: 0,
            nodes: 0,
            validity_checks: 0,
            motion_checks: 0,
            path_length_raw: 0.0,
            path_length: 0.0,
            certified: "none",
        }
    }
}

/// The whole file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrajectoryFile<'a> {
    /// Active joints, in the order of `q`.
    pub joint_names: &'a [String],
    /// Samples.
    pub points: &'a [TrajectoryPoint],
    /// Planner name.
    pub planner: &'a str,
    /// Seed.
    pub seed: u64,
    /// Statistics.
    pub stats: TrajectoryStats,
}

impl<'a> TrajectoryFile<'a> {
    /// Bundles a trajectory with its provenance.
    pub fn new(
        joint_names: &'a [String],
        traj: &'a Trajectory,
        planner: &'a str,
        seed: u64,
        stats: TrajectoryStats,
    ) -> Self {
        TrajectoryFile {
            joint_names,
            points: &traj.points,
            planner,
            seed,
            stats,
        }
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}
