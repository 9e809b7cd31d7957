//! Trajectories, paths, search trees and roadmaps, planner statistics.

use crate::error::Result;
use crate::path::trajectory::Trajectory;
use crate::planners::{SearchTrace, Solution};
use crate::Robot;

use super::{entity, palette, Recorder, PLAN_TIME};

/// End-effector positions sampled per path segment for a trace.
const TRACE_SAMPLES: usize = 16;

/// Colour of a trajectory layer's trace.
fn layer_colour(layer: &str) -> rerun::Rgba32 {
    match layer {
        "raw" => rerun::Rgba32::from_rgb(230, 80, 60),
        "simplified" => rerun::Rgba32::from_rgb(40, 200, 90),
        _ => rerun::Rgba32::from_rgb(240, 200, 40),
    }
}

impl Recorder {
    /// Animates the robot along `traj`: one frame of link poses per
    /// trajectory point, at the point's time on the [`super::TIME`]
    /// timeline; plus the end-effector trace of the layer (see
    /// [`Recorder::log_path`]). Geometry is not logged again: call
    /// [`Recorder::log_robot`] once before.
    pub fn log_trajectory(&self, robot: &Robot, traj: &Trajectory, layer: &str) -> Result<()> {
        for p in &traj.points {
            self.log_robot_pose(robot, &p.q, Some(p.t))?;
        }
        let path: Vec<Vec<f64>> = traj.points.iter().map(|p| p.q.clone()).collect();
        self.log_path(robot, &path, layer)
    }

    /// Logs a joint-space path as the end effector's trace, a line strip at
    /// `world/trajectory/<layer>/ee_path` (each straight joint-space segment
    /// sampled 16 times, so the trace follows the real Cartesian curve), and
    /// the waypoints at `world/trajectory/<layer>/waypoints` (static).
    /// Layers `simplified` and `raw` get their own colours.
    pub fn log_path(&self, robot: &Robot, path: &[Vec<f64>], layer: &str) -> Result<()> {
        let tip = robot.chain().tip;
        let mut frames = robot.new_frames();
        let mut ee = |q: &[f64]| -> Result<[f32; 3]> {
            robot.fk(q, &mut frames)?;
            let t = frames[tip].translation.vector;
            Ok([t.x as f32, t.y as f32, t.z as f32])
        };
        let mut trace = Vec::new();
        let mut q = Vec::new();
        for (i, w) in path.windows(2).enumerate() {
            let from = if i == 0 { 0 } else { 1 };
            for k in from..=TRACE_SAMPLES {
                let s = k as f64 / TRACE_SAMPLES as f64;
                q.clear();
                q.extend(w[0].iter().zip(&w[1]).map(|(a, b)| a + s * (b - a)));
                trace.push(ee(&q)?);
            }
        }
        let waypoints: Vec<[f32; 3]> = path.iter().map(|q| ee(q)).collect::<Result<_>>()?;
        if path.len() == 1 {
            trace.push(waypoints[0]);
        }
        let colour = layer_colour(layer);
        self.rec
            .log_static(
                entity(&["world", "trajectory", layer, "ee_path"]),
                &rerun::LineStrips3D::new([rerun::LineStrip3D::from_iter(trace)])
                    .with_colors([colour])
                    .with_radii([0.004]),
            )
            .map_err(|e| self.error(e))?;
        self.rec
            .log_static(
                entity(&["world", "trajectory", layer, "waypoints"]),
                &rerun::Points3D::new(waypoints)
                    .with_colors([colour])
                    .with_radii([0.012]),
            )
            .map_err(|e| self.error(e))
    }

    /// Logs what a planner searched (static): every edge as a segment
    /// between its nodes' end-effector positions at `world/search/edges`,
    /// coloured by tree or roadmap component, the nodes at
    /// `world/search/nodes`, and `path` (usually the planner's raw path)
    /// highlighted at `world/search/path`.
    pub fn log_search(
        &self,
        robot: &Robot,
        trace: &SearchTrace,
        path: Option<&[Vec<f64>]>,
    ) -> Result<()> {
        let tip = robot.chain().tip;
        let mut frames = robot.new_frames();
        let mut q = vec![0.0; trace.dof];
        let mut pos = Vec::with_capacity(trace.len());
        for i in 0..trace.len() {
            for (d, &v) in q.iter_mut().zip(trace.node(i)) {
                *d = v as f64;
            }
            robot.fk(&q, &mut frames)?;
            let t = frames[tip].translation.vector;
            pos.push([t.x as f32, t.y as f32, t.z as f32]);
        }
        let strips = trace
            .edges
            .iter()
            .map(|&[a, b]| rerun::LineStrip3D::from_iter([pos[a as usize], pos[b as usize]]));
        let edge_colours = trace
            .edges
            .iter()
            .map(|&[_, b]| palette(trace.groups[b as usize] as usize));
        self.rec
            .log_static(
                entity(&["world", "search", "edges"]),
                &rerun::LineStrips3D::new(strips)
                    .with_colors(edge_colours)
                    .with_radii([0.0015]),
            )
            .map_err(|e| self.error(e))?;
        let node_colours = trace.groups.iter().map(|&g| palette(g as usize));
        self.rec
            .log_static(
                entity(&["world", "search", "nodes"]),
                &rerun::Points3D::new(pos)
                    .with_colors(node_colours)
                    .with_radii([0.004]),
            )
            .map_err(|e| self.error(e))?;
        if let Some(path) = path {
            let mut pts = Vec::with_capacity(path.len());
            for q in path {
                robot.fk(q, &mut frames)?;
                let t = frames[tip].translation.vector;
                pts.push([t.x as f32, t.y as f32, t.z as f32]);
            }
            self.rec
                .log_static(
                    entity(&["world", "search", "path"]),
                    &rerun::LineStrips3D::new([rerun::LineStrip3D::from_iter(pts)])
                        .with_colors([rerun::Rgba32::from_rgb(255, 40, 40)])
                        .with_radii([0.006]),
                )
                .map_err(|e| self.error(e))?;
        }
        Ok(())
    }

    /// Logs a planner's time series on the [`PLAN_TIME`] timeline: the best
    /// cost after every improvement (`plan/cost`, RRT*), and the validity
    /// checks done so far (`plan/validity_checks`, from the search record).
    pub fn log_planner_stats(&self, solution: &Solution) -> Result<()> {
        let series = |path: &str, name: &str| {
            self.rec
                .log_static(path, &rerun::SeriesLines::new().with_names([name]))
                .map_err(|e| self.error(e))
        };
        if !solution.cost_history.is_empty() {
            series("plan/cost", "best path cost (rad)")?;
        }
        let checks = solution
            .search
            .as_ref()
            .map_or(&[][..], |s| &s.checks_over_time[..]);
        if !checks.is_empty() {
            series("plan/validity_checks", "validity checks")?;
        }
        let mut result = Ok(());
        for &(t, c) in &solution.cost_history {
            self.rec.set_duration_secs(PLAN_TIME, t);
            result = result.and(self.rec.log("plan/cost", &rerun::Scalars::single(c)));
        }
        for &(t, n) in checks {
            self.rec.set_duration_secs(PLAN_TIME, t);
            result = result.and(
                self.rec
                    .log("plan/validity_checks", &rerun::Scalars::single(n as f64)),
            );
        }
        self.rec.reset_time();
        result.map_err(|e| self.error(e))
    }
}
