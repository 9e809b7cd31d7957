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

/// `builtin_interfaces/Duration`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct RosDuration {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds, `0 ≤ nanosec < 1e9`.
    pub nanosec: u32,
}

impl RosDuration {
    /// From seconds (rounded to the nanosecond).
    pub fn from_secs(t: f64) -> RosDuration {
        let ns = (t * 1e9).round() as i64;
        RosDuration {
            sec: ns.div_euclid(1_000_000_000) as i32,
            nanosec: ns.rem_euclid(1_000_000_000) as u32,
        }
    }

    /// In seconds.
    pub fn as_secs(self) -> f64 {
        self.sec as f64 + self.nanosec as f64 * 1e-9
    }
}

/// `trajectory_msgs/JointTrajectoryPoint`.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct JointTrajectoryPoint {
    /// Joint positions.
    pub positions: Vec<f64>,
    /// Joint velocities.
    pub velocities: Vec<f64>,
    /// Joint accelerations.
    pub accelerations: Vec<f64>,
    /// Efforts (empty).
    #[serde(default)]
    pub effort: Vec<f64>,
    /// Time from the start of the trajectory.
    pub time_from_start: RosDuration,
}

/// `trajectory_msgs/JointTrajectory` (without the header).
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct JointTrajectory {
    /// Joint names, in the order of every point's values.
    pub joint_names: Vec<String>,
    /// The points.
    pub points: Vec<JointTrajectoryPoint>,
}

/// `moveit_msgs/RobotTrajectory` with its `joint_trajectory` (ROS 2 field
/// names: `time_from_start {sec, nanosec}`), as YAML for ROS tools.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct RobotTrajectory {
    /// The joint trajectory.
    pub joint_trajectory: JointTrajectory,
}

impl RobotTrajectory {
    /// The message for `traj` over `joint_names`.
    pub fn new(joint_names: &[String], traj: &Trajectory) -> RobotTrajectory {
        RobotTrajectory {
            joint_trajectory: JointTrajectory {
                joint_names: joint_names.to_vec(),
                points: traj
                    .points
                    .iter()
                    .map(|p| JointTrajectoryPoint {
                        positions: p.q.clone(),
                        velocities: p.qd.clone(),
                        accelerations: p.qdd.clone(),
                        effort: Vec::new(),
                        time_from_start: RosDuration::from_secs(p.t),
                    })
                    .collect(),
            },
        }
    }

    /// YAML text.
    pub fn to_yaml(&self) -> String {
        serde_norway::to_string(self).unwrap_or_else(|e| format!("error: {e}\n"))
    }

    /// Reads the YAML of [`RobotTrajectory::to_yaml`] (or a ROS dump with
    /// these fields); `file` names the source in errors. Every point must
    /// carry one value per joint.
    pub fn from_yaml(text: &str, file: &str) -> crate::Result<RobotTrajectory> {
        let r: RobotTrajectory =
            serde_norway::from_str(text).map_err(|e| crate::Error::Format {
                file: file.into(),
                message: format!("malformed moveit_msgs/RobotTrajectory: {e}"),
            })?;
        let n = r.joint_trajectory.joint_names.len();
        for (i, p) in r.joint_trajectory.points.iter().enumerate() {
            for (what, v) in [
                ("positions", &p.positions),
                ("velocities", &p.velocities),
                ("accelerations", &p.accelerations),
            ] {
                if v.len() != n {
                    return Err(crate::Error::Format {
                        file: file.into(),
                        message: format!(
                            "joint_trajectory point {i}: {} {what} for {n} joints",
                            v.len()
                        ),
                    });
                }
            }
        }
        Ok(r)
    }
}
