//! Visualization in the [rerun](https://rerun.io) viewer (feature `rerun`):
//! robots, scenes, trajectories, search trees and roadmaps, 2D grids and
//! planner statistics, written to an `.rrd` file, streamed to a spawned
//! viewer or sent to a running one.
//!
//! Only rerun's SDK is compiled in, no viewer. Look at a recording with the
//! viewer of the same version (`pip install rerun-sdk==0.36.3`, then
//! `rerun FILE.rrd`).
//!
//! ```no_run
//! use armplan::scene::{Setup, SetupOptions};
//! use armplan::viz::Recorder;
//!
//! let setup = Setup::load("scenes/panda_table.toml", &SetupOptions::default())?;
//! let query = setup.scene.query(None)?;
//! let mut rec = Recorder::save("out/view.rrd")?;
//! rec.log_world(&setup.world)?;
//! rec.log_robot(&setup.robot, Some(setup.checker.spheres()))?;
//! rec.log_robot_pose(&setup.robot, &query.start, None)?;
//! rec.finish()?;
//! # Ok::<(), armplan::Error>(())
//! ```
//!
//! # Entity paths
//!
//! | path | what | when |
//! |---|---|---|
//! | `world` | view coordinates (right-handed, z up) | static |
//! | `world/robot/<link>` | link pose (`Transform3D`) | static in a still view, on `time` for a trajectory |
//! | `world/robot/<link>/geometry/<k>` | visual mesh or primitive (collision geometry when the link has no loadable visual) | static, logged once |
//! | `world/spheres/<link>` | the sphere model of a link, with its own copy of the link pose: a layer to toggle | static spheres, poses like `world/robot` |
//! | `world/scene/<obstacle>` | obstacle pose and shape (box, sphere, capsule, cylinder, mesh, point cloud), labelled | static |
//! | `world/trajectory/<layer>/ee_path` | end-effector trace, a line strip (layers `simplified`, `raw`) | static |
//! | `world/trajectory/<layer>/waypoints` | end effector at the layer's waypoints | static |
//! | `world/search/edges` | tree / roadmap edges between end-effector positions, coloured by tree or component | static |
//! | `world/search/nodes` | the nodes' end-effector positions | static |
//! | `world/search/path` | the planner's path, highlighted | static |
//! | `plan/cost` | RRT* best cost | on `plan_time` |
//! | `plan/validity_checks` | validity checks so far | on `plan_time` |
//! | `bench/<planner>/success_rate`, `bench/<planner>/median_time_s` | benchmark summary | on `dof` |
//! | `grid/map` | occupancy map (`GridMap`: resolution and origin of the map, ROS colours) | static |
//! | `grid/explored` | explored cells (centres) | static |
//! | `grid/path`, `grid/start`, `grid/goal` | the grid path and its ends | static |
//! | `grid/dstar/{robot,path,changed}` | D* Lite replanning: base cell, current plan, cells sensed changed | on `replan_step` |
//! | `grid/field/{potential,navigation,wave}` | a scalar field over the cells ([`GridField`]): potential, cost-to-goal, the reaction–diffusion front's arrival times | static |
//! | `grid/walk`, `grid/hits`, `grid/leaves`, `grid/stop` | a local planner's walk, the Bug family's hit and leave points, where a run that failed stopped | static |
//! | `grid/trial/path`, `grid/trial/length` | LRTA* / RTAA*: each trial's walk and length | on `trial` |
//! | `polygon/bounds`, `polygon/obstacles`, `polygon/grown`, `polygon/grown_bounds` | a polygon map: box and obstacles as read, and grown by the robot's radius (line strips) | static |
//! | `polygon/roadmap/edges`, `polygon/roadmap/nodes`, `polygon/cells` | what a polygon planner searched: visibility / Voronoi / portal edges, nodes, trapezoidal cells | static |
//! | `polygon/path`, `polygon/start`, `polygon/goal` | the polygon path and its ends | static |
//!
//! Timelines: `time` (trajectory time, s), `plan_time` (planner clock, s),
//! `replan_step` (sequence), `trial` (sequence), `dof` (sequence, for
//! benchmark summaries).

mod grid;
mod motion;
mod polygon;
mod read;
mod robot;
mod scene;

use std::path::Path;

use crate::error::{Error, Result};

pub use grid::{DStarStep, GridField};
pub use read::{read_recording, EntitySummary, RecordingSummary};
pub use robot::RobotReport;

/// The trajectory timeline (seconds of trajectory time).
pub const TIME: &str = "time";
/// The planner's clock (seconds since `solve` started).
pub const PLAN_TIME: &str = "plan_time";
/// D* Lite replanning steps (sequence).
pub const REPLAN_STEP: &str = "replan_step";
/// Real-time search trials (sequence, from 1).
pub const TRIAL: &str = "trial";
/// Degrees of freedom, the x axis of benchmark summaries (sequence).
pub const DOF: &str = "dof";

/// The application id recordings carry.
const APP_ID: &str = "armplan";

/// A recording being written: to a file, a spawned viewer or a viewer over gRPC.
///
/// Every `log_*` method returns [`Error::Recording`] when rerun refuses the
/// data. Call [`Recorder::finish`] at the end so everything is flushed (a
/// recorder dropped without it flushes too, but cannot report errors).
pub struct Recorder {
    rec: rerun::RecordingStream,
    target: String,
    /// Links given a sphere layer by [`Recorder::log_robot`] (their poses
    /// are logged beside the links').
    sphere_links: Vec<usize>,
}

impl std::fmt::Debug for Recorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder")
            .field("target", &self.target)
            .finish()
    }
}

impl Recorder {
    /// A recording written to the `.rrd` file `path` (its folder is created).
    pub fn save(path: impl AsRef<Path>) -> Result<Recorder> {
        let path = path.as_ref();
        let target = path.display().to_string();
        if let Some(dir) = path.parent() {
            if !dir.as_os_str().is_empty() {
                std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
            }
        }
        let rec = rerun::RecordingStreamBuilder::new(APP_ID)
            .save(path)
            .map_err(|e| recording_error(&target, e))?;
        Recorder::start(rec, target)
    }

    /// Starts the `rerun` viewer found on `PATH` (or reuses one listening on
    /// the default port) and streams to it.
    pub fn spawn() -> Result<Recorder> {
        let rec = rerun::RecordingStreamBuilder::new(APP_ID)
            .spawn()
            .map_err(|e| recording_error("viewer", e))?;
        Recorder::start(rec, "viewer".into())
    }

    /// Streams to a running viewer at a gRPC proxy address, e.g.
    /// `rerun+http://127.0.0.1:9876/proxy`.
    pub fn connect(url: &str) -> Result<Recorder> {
        let rec = rerun::RecordingStreamBuilder::new(APP_ID)
            .connect_grpc_opts(url)
            .map_err(|e| recording_error(url, e))?;
        Recorder::start(rec, url.into())
    }

    fn start(rec: rerun::RecordingStream, target: String) -> Result<Recorder> {
        let r = Recorder {
            rec,
            target,
            sphere_links: Vec::new(),
        };
        r.rec
            .log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())
            .map_err(|e| r.error(e))?;
        Ok(r)
    }

    /// Where the recording goes (file name, `viewer`, or the address).
    pub fn target(&self) -> &str {
        &self.target
    }

    /// The underlying rerun stream, to log anything else.
    pub fn stream(&self) -> &rerun::RecordingStream {
        &self.rec
    }

    /// Flushes everything and closes the recording.
    pub fn finish(self) -> Result<()> {
        self.rec.flush_blocking().map_err(|e| self.error(e))
    }

    /// Logs one value of a scalar time series at `path`, at `step` on the
    /// sequence timeline `timeline` (e.g. `bench/rrt-connect/median_time_s`
    /// over `dof`).
    pub fn log_scalar(
        &self,
        path: &str,
        timeline: &'static str,
        step: i64,
        value: f64,
    ) -> Result<()> {
        self.rec.set_time_sequence(timeline, step);
        let r = self.rec.log(path, &rerun::Scalars::single(value));
        self.rec.reset_time();
        r.map_err(|e| self.error(e))
    }

    /// Logs a benchmark summary: per planner, its success rate (0..=1) and
    /// median solve time (s) as two series over the `dof` timeline, at
    /// `bench/<planner>/success_rate` and `bench/<planner>/median_time_s`.
    pub fn log_bench_summary(&self, rows: &[BenchSummary<'_>]) -> Result<()> {
        for r in rows {
            let base = format!("bench/{}", r.planner);
            self.log_scalar(
                &format!("{base}/success_rate"),
                DOF,
                r.dof as i64,
                r.success_rate,
            )?;
            self.log_scalar(
                &format!("{base}/median_time_s"),
                DOF,
                r.dof as i64,
                r.median_time_s,
            )?;
        }
        Ok(())
    }

    fn error(&self, e: impl std::fmt::Display) -> Error {
        recording_error(&self.target, e)
    }
}

/// One row of a benchmark summary for [`Recorder::log_bench_summary`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BenchSummary<'a> {
    /// Planner name (`rrt-connect`, …).
    pub planner: &'a str,
    /// Degrees of freedom of the robot.
    pub dof: usize,
    /// Fraction of runs that found a path (0..=1).
    pub success_rate: f64,
    /// Median solve time (s).
    pub median_time_s: f64,
}

fn recording_error(target: &str, e: impl std::fmt::Display) -> Error {
    Error::Recording {
        target: target.to_string(),
        message: e.to_string(),
    }
}

/// An entity path from parts, each escaped as needed (link and obstacle
/// names may hold any character).
fn entity(parts: &[&str]) -> rerun::EntityPath {
    rerun::EntityPath::new(
        parts
            .iter()
            .map(|p| rerun::EntityPathPart::new(*p))
            .collect(),
    )
}

/// A distinct colour per group index (trees, components).
fn palette(i: usize) -> rerun::Rgba32 {
    const COLOURS: [[u8; 3]; 8] = [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [188, 189, 34],
        [23, 190, 207],
    ];
    let [r, g, b] = COLOURS[i % COLOURS.len()];
    rerun::Rgba32::from_rgb(r, g, b)
}

/// A pose as a rerun transform (f32).
fn transform(pose: &nalgebra::Isometry3<f64>) -> rerun::Transform3D {
    let t = pose.translation.vector;
    let q = pose.rotation.coords; // x, y, z, w
    rerun::Transform3D::from_translation_rotation(
        [t.x as f32, t.y as f32, t.z as f32],
        rerun::Quaternion::from_xyzw([q.x as f32, q.y as f32, q.z as f32, q.w as f32]),
    )
}
