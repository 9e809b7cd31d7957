//! `armplan.plan` (planner → certified post-processing → timed
//! trajectory, as `armplan plan` does), `armplan.solve` (the planner
//! alone), `armplan.postprocess`, and their result classes.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::{Duration, Instant};

use armplan::collision::{CollisionChecker, MotionChecker, StateChecker};
use armplan::path::output::{TrajectoryFile, TrajectoryStats};
use armplan::path::{certified_checker, path_length, postprocess, time_parameterize, Trajectory};
use armplan::planners::{planner_by_name, Problem, Stop};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::checker::Checker;
use crate::convert::{config, path as path_arg, rows_to_array};
use crate::errors::{to_py, PlanningError};

/// What `plan` was asked.
#[derive(Debug, Clone)]
pub struct PlanOptions {
    pub planner: String,
    pub time_limit: f64,
    pub seed: u64,
    pub simplify: bool,
    pub shortcuts: usize,
    pub smooth: usize,
    pub max_accel: f64,
}

/// Why a plan has no result.
#[derive(Debug)]
pub enum PlanFail {
    /// A typed armplan error (bad input, start in collision …).
    Armplan(armplan::Error),
    /// No path, or no certified one: a `PlanningError` with this message.
    NoPlan(String),
}

impl From<armplan::Error> for PlanFail {
    fn from(e: armplan::Error) -> Self {
        PlanFail::Armplan(e)
    }
}

impl PlanFail {
    pub fn into_py(self) -> PyErr {
        match self {
            PlanFail::Armplan(e) => to_py(e),
            PlanFail::NoPlan(m) => PlanningError::new_err(m),
        }
    }
}

/// A finished plan.
#[derive(Debug, Clone)]
pub struct PlanOut {
    pub raw: Vec<Vec<f64>>,
    pub path: Vec<Vec<f64>>,
    pub trajectory: Trajectory,
    pub stats: TrajectoryStats,
    pub termination: &'static str,
    pub planner: &'static str,
    pub seed: u64,
    pub joint_names: Vec<String>,
}

fn check_time(what: &str, t: f64) -> armplan::Result<()> {
    if !(t.is_finite() && t > 0.0 && t <= 1e6) {
        return Err(armplan::Error::InvalidArgument {
            what: what.into(),
            value: t.to_string(),
            reason: "must be positive seconds, at most 1e6".into(),
        });
    }
    Ok(())
}

/// Checks the options that need no planning (so bad ones fail at once).
pub fn check_options(checker: &CollisionChecker, o: &PlanOptions) -> armplan::Result<()> {
    check_time("time_limit", o.time_limit)?;
    armplan::Error::positive("max_accel", o.max_accel, "rad/s²")?;
    planner_by_name(&o.planner, o.seed)?;
    let robot = checker.robot();
    if let Some(j) = robot
        .active_joints()
        .find(|j| !(j.limits.velocity.is_finite() && j.limits.velocity > 0.0))
    {
        return Err(armplan::Error::InvalidArgument {
            what: "velocity limit".into(),
            value: format!("joint '{}' = {}", j.name, j.limits.velocity),
            reason: format!(
                "{}: the URDF gives joint '{}' no positive velocity limit, which timing the trajectory needs",
                robot.source(),
                j.name
            ),
        });
    }
    Ok(())
}

/// The pipeline of `armplan plan`: plan, shortcut (`shortcuts` attempts
/// when `simplify`), repair until every edge is certified, optional
/// corner-cutting, trapezoidal timing with the URDF velocity limits.
pub fn plan_impl(
    checker: &Arc<CollisionChecker>,
    start: Vec<f64>,
    goal: Vec<f64>,
    o: &PlanOptions,
    cancel: &Arc<AtomicBool>,
) -> Result<PlanOut, PlanFail> {
    let planner = planner_by_name(&o.planner, o.seed)?;
    let problem = Problem::new(checker.clone(), start, goal);
    let limit = Duration::from_secs_f64(o.time_limit);
    let sol = planner.solve(&problem, &Stop::after(limit).with_cancel(cancel.clone()))?;
    let Some(raw) = sol.path else {
        return Err(PlanFail::NoPlan(format!(
            "no path found within {} s ({} after {:.4} s, {} iterations, {} nodes)",
            o.time_limit,
            sol.termination.as_str(),
            sol.stats.time_s,
            sol.stats.iterations,
            sol.stats.nodes
        )));
    };
    // A cancelled call ends as cancelled, whether or not a path was found
    // and whatever post-processing would make of it: the answer must not
    // depend on how far the work got when Ctrl-C came.
    let cancelled = || cancel.load(std::sync::atomic::Ordering::Relaxed);
    if cancelled() {
        return Err(PlanFail::NoPlan(format!(
            "cancelled after {:.4} s of planning ({} iterations, {} nodes; a path was found but is not certified yet)",
            sol.stats.time_s, sol.stats.iterations, sol.stats.nodes
        )));
    }
    let t = Instant::now();
    let certified = Arc::new(certified_checker(checker));
    let attempts = if o.simplify { o.shortcuts } else { 0 };
    let stop = Stop::after(limit).with_cancel(cancel.clone());
    let path = postprocess(checker, &certified, &problem.space, &raw, attempts, o.seed, &stop)
        .map_err(|seg| {
            PlanFail::NoPlan(if cancelled() {
                "cancelled during post-processing (the path found is not certified yet)".into()
            } else {
                format!(
                    "path segment {seg} is not certified collision-free (continuous check, sphere model) and could not be repaired"
                )
            })
        })?;
    if cancelled() {
        return Err(PlanFail::NoPlan(
            "cancelled during post-processing (the certified path is dropped)".into(),
        ));
    }
    let path = if o.smooth > 0 {
        armplan::path::smooth_chaikin(&certified, &problem.space, &path, o.smooth)
    } else {
        path
    };
    let simplify_s = t.elapsed().as_secs_f64();
    let robot = checker.robot();
    let vmax = robot.velocity_limits();
    let amax = vec![o.max_accel; vmax.len()];
    let trajectory = time_parameterize(&path, &vmax, &amax)?;
    let stats = TrajectoryStats {
        planning_time_s: sol.stats.time_s,
        simplify_time_s: simplify_s,
        iterations: sol.stats.iterations,
        nodes: sol.stats.nodes,
        validity_checks: sol.stats.validity_checks + certified.validity_checks(),
        motion_checks: sol.stats.motion_checks + certified.motion_checks(),
        path_length_raw: path_length(&problem.space, &raw),
        path_length: path_length(&problem.space, &path),
        certified: "spheres",
    };
    Ok(PlanOut {
        raw,
        path,
        trajectory,
        stats,
        termination: sol.termination.as_str(),
        planner: planner.name(),
        seed: o.seed,
        joint_names: robot.joint_names(),
    })
}

/// A timed trajectory: samples at the breakpoints of a trapezoidal speed
/// profile along each segment (rest to rest); linear interpolation between
/// consecutive samples stays on the path.
#[pyclass(module = "armplan", name = "Trajectory", frozen)]
pub struct PyTrajectory {
    traj: Trajectory,
    dof: usize,
}

#[pymethods]
impl PyTrajectory {
    /// Sample times, shape `(M,)` (s from the start).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.traj
            .points
            .iter()
            .map(|p| p.t)
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// Joint positions, shape `(M, dof)` (rad or m).
    #[getter]
    fn q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<Vec<f64>> = self.traj.points.iter().map(|p| p.q.clone()).collect();
        rows_to_array(py, &rows, self.dof)
    }

    /// Joint velocities, shape `(M, dof)` (rad/s or m/s).
    #[getter]
    fn qd<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<Vec<f64>> = self.traj.points.iter().map(|p| p.qd.clone()).collect();
        rows_to_array(py, &rows, self.dof)
    }

    /// Total duration (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.traj.duration()
    }

    fn __len__(&self) -> usize {
        self.traj.points.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Trajectory({} points, {:.3} s)",
            self.traj.points.len(),
            self.traj.duration()
        )
    }
}

/// The result of `armplan.plan`.
#[pyclass(module = "armplan", name = "Plan", frozen)]
pub struct Plan {
    out: PlanOut,
}

#[pymethods]
impl Plan {
    /// The final path, shape `(K, dof)`: simplified, every segment
    /// certified collision-free; first row the start, last the goal.
    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows_to_array(py, &self.out.path, self.out.joint_names.len())
    }

    /// The planner's own path, shape `(K', dof)`.
    #[getter]
    fn raw_path<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        rows_to_array(py, &self.out.raw, self.out.joint_names.len())
    }

    /// The timed trajectory (`t`, `q`, `qd` arrays).
    #[getter]
    fn trajectory(&self) -> PyTrajectory {
        PyTrajectory {
            traj: self.out.trajectory.clone(),
            dof: self.out.joint_names.len(),
        }
    }

    /// The statistics, with the keys of the trajectory JSON's `stats`:
    /// planning_time_s, simplify_time_s (s), iterations, nodes,
    /// validity_checks, motion_checks, path_length_raw, path_length (rad),
    /// certified.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.out.stats;
        let d = PyDict::new(py);
        d.set_item("planning_time_s", s.planning_time_s)?;
        d.set_item("simplify_time_s", s.simplify_time_s)?;
        d.set_item("iterations", s.iterations)?;
        d.set_item("nodes", s.nodes)?;
        d.set_item("validity_checks", s.validity_checks)?;
        d.set_item("motion_checks", s.motion_checks)?;
        d.set_item("path_length_raw", s.path_length_raw)?;
        d.set_item("path_length", s.path_length)?;
        d.set_item("certified", s.certified)?;
        Ok(d)
    }

    /// Why the planner stopped (`exact`).
    #[getter]
    fn termination(&self) -> &'static str {
        self.out.termination
    }

    /// The planner's name.
    #[getter]
    fn planner(&self) -> &'static str {
        self.out.planner
    }

    /// The seed.
    #[getter]
    fn seed(&self) -> u64 {
        self.out.seed
    }

    /// Names of the planned joints (the columns of `path`).
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.out.joint_names.clone()
    }

    /// The trajectory file `armplan plan` writes (JSON text).
    fn to_json(&self) -> String {
        TrajectoryFile::new(
            &self.out.joint_names,
            &self.out.trajectory,
            self.out.planner,
            self.out.seed,
            self.out.stats.clone(),
        )
        .to_json()
    }

    fn __repr__(&self) -> String {
        format!(
            "Plan({}, {} waypoints, length {:.4} rad, {:.3} s trajectory, planned in {:.6} s)",
            self.out.planner,
            self.out.path.len(),
            self.out.stats.path_length,
            self.out.trajectory.duration(),
            self.out.stats.planning_time_s
        )
    }
}

/// Plans a collision-free motion from `start` to `goal` (shapes `(dof,)`,
/// rad or m) with `checker`: the planner (any name of `armplan.PLANNERS`)
/// with `seed`, for at most `time_limit` s; then the path is shortcut
/// (`shortcuts` attempts, when `simplify`) and repaired until every segment
/// is certified collision-free; `smooth` corner-cutting passes; timed with
/// the URDF velocity limits and `max_accel` (rad/s²).
///
/// Raises `PlanningError` when the start or goal is in collision or out of
/// the limits, or no path is found in time; `ValueError` for bad input;
/// `KeyboardInterrupt` on Ctrl-C. Runs without the GIL.
#[pyfunction]
#[pyo3(signature = (checker, start, goal, planner="rrt-connect", time_limit=1.0, seed=1, simplify=true, shortcuts=200, smooth=0, max_accel=2.0))]
#[allow(clippy::too_many_arguments)]
pub fn plan(
    py: Python<'_>,
    checker: &Bound<'_, Checker>,
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    planner: &str,
    time_limit: f64,
    seed: u64,
    simplify: bool,
    shortcuts: usize,
    smooth: usize,
    max_accel: f64,
) -> PyResult<Plan> {
    let c = checker.get();
    let dof = c.n_joints();
    let start = config(start, dof, "start")?;
    let goal = config(goal, dof, "goal")?;
    let o = PlanOptions {
        planner: planner.to_string(),
        time_limit,
        seed,
        simplify,
        shortcuts,
        smooth,
        max_accel,
    };
    check_options(&c.checker, &o).map_err(to_py)?;
    let checker = c.checker.clone();
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    let out = crate::interrupt::run(py, &cancel, move || {
        plan_impl(&checker, start, goal, &o, &flag)
    })?;
    out.map(|out| Plan { out }).map_err(PlanFail::into_py)
}

/// The result of `armplan.solve`: the planner's path (or none) and counters.
#[pyclass(module = "armplan", name = "Solution", frozen)]
pub struct Solution {
    path: Option<Vec<Vec<f64>>>,
    termination: &'static str,
    stats: armplan::planners::Stats,
    dof: usize,
}

#[pymethods]
impl Solution {
    /// The planner's path `(K, dof)`, or None when none was found.
    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f64>>> {
        self.path.as_ref().map(|p| rows_to_array(py, p, self.dof))
    }

    /// Why the planner stopped: exact, timeout, iteration_limit, cancelled.
    #[getter]
    fn termination(&self) -> &'static str {
        self.termination
    }

    /// `True` when a path was found.
    #[getter]
    fn success(&self) -> bool {
        self.path.is_some()
    }

    /// time_s (wall time of the planner, s), iterations, nodes,
    /// validity_checks, motion_checks.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("time_s", self.stats.time_s)?;
        d.set_item("iterations", self.stats.iterations)?;
        d.set_item("nodes", self.stats.nodes)?;
        d.set_item("validity_checks", self.stats.validity_checks)?;
        d.set_item("motion_checks", self.stats.motion_checks)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "Solution({}, {} waypoints, {:.6} s)",
            self.termination,
            self.path.as_ref().map_or(0, |p| p.len()),
            self.stats.time_s
        )
    }
}

/// Runs the planner alone (no post-processing): `Solution` with the raw
/// path or None (no path before `time_limit` s). Raises `PlanningError` for
/// a start or goal in collision or out of the limits.
#[pyfunction]
#[pyo3(signature = (checker, start, goal, planner="rrt-connect", time_limit=1.0, seed=1))]
pub fn solve(
    py: Python<'_>,
    checker: &Bound<'_, Checker>,
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    planner: &str,
    time_limit: f64,
    seed: u64,
) -> PyResult<Solution> {
    let c = checker.get();
    let dof = c.n_joints();
    let start = config(start, dof, "start")?;
    let goal = config(goal, dof, "goal")?;
    check_time("time_limit", time_limit).map_err(to_py)?;
    let p = planner_by_name(planner, seed).map_err(to_py)?;
    let checker = c.checker.clone();
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    let sol = crate::interrupt::run(py, &cancel, move || {
        let problem = Problem::new(checker, start, goal);
        let stop = Stop::after(Duration::from_secs_f64(time_limit)).with_cancel(flag);
        p.solve(&problem, &stop)
    })?
    .map_err(to_py)?;
    Ok(Solution {
        path: sol.path,
        termination: sol.termination.as_str(),
        stats: sol.stats,
        dof,
    })
}

/// The output pipeline alone: shortcut `path` (`(K, dof)`; `shortcuts`
/// attempts, 0 for none) with the checker, then repair every segment that
/// is not certified collision-free by re-planning it (for at most
/// `time_limit` s). Returns the certified path; raises `PlanningError` when
/// a segment cannot be repaired.
#[pyfunction]
#[pyo3(signature = (checker, path, shortcuts=100, seed=1, time_limit=10.0))]
pub fn postprocess_path<'py>(
    py: Python<'py>,
    checker: &Bound<'py, Checker>,
    path: &Bound<'py, PyAny>,
    shortcuts: usize,
    seed: u64,
    time_limit: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let c = checker.get();
    let dof = c.n_joints();
    let p = path_arg(path, dof, "path")?;
    check_time("time_limit", time_limit).map_err(to_py)?;
    let checker = c.checker.clone();
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    let out = crate::interrupt::run(py, &cancel, move || {
        let certified = Arc::new(certified_checker(&checker));
        let space = armplan::space::JointSpace::of_robot(checker.robot());
        let stop = Stop::after(Duration::from_secs_f64(time_limit)).with_cancel(flag);
        postprocess(&checker, &certified, &space, &p, shortcuts, seed, &stop)
    })?;
    match out {
        Ok(p) => Ok(rows_to_array(py, &p, dof)),
        Err(seg) => Err(PlanningError::new_err(format!(
            "path segment {seg} is not certified collision-free (continuous check, sphere model) and could not be repaired"
        ))),
    }
}

/// Timing helper for the README figures: mean wall time (s) of `reps`
/// calls of the same pipeline as `plan`, made from Rust (no Python).
#[pyfunction]
#[pyo3(signature = (checker, start, goal, planner="rrt-connect", time_limit=1.0, seed=1, simplify=true, reps=1000))]
#[allow(clippy::too_many_arguments)]
pub fn _time_plan_rust(
    py: Python<'_>,
    checker: &Bound<'_, Checker>,
    start: &Bound<'_, PyAny>,
    goal: &Bound<'_, PyAny>,
    planner: &str,
    time_limit: f64,
    seed: u64,
    simplify: bool,
    reps: usize,
) -> PyResult<f64> {
    let c = checker.get();
    let dof = c.n_joints();
    let start = config(start, dof, "start")?;
    let goal = config(goal, dof, "goal")?;
    let o = PlanOptions {
        planner: planner.to_string(),
        time_limit,
        seed,
        simplify,
        shortcuts: 200,
        smooth: 0,
        max_accel: 2.0,
    };
    check_options(&c.checker, &o).map_err(to_py)?;
    let checker = c.checker.clone();
    py.detach(move || {
        let cancel = Arc::new(AtomicBool::new(false));
        let t = Instant::now();
        for _ in 0..reps.max(1) {
            let r = plan_impl(&checker, start.clone(), goal.clone(), &o, &cancel);
            std::hint::black_box(&r);
            if let Err(e) = r {
                return Err(e.into_py());
            }
        }
        Ok(t.elapsed().as_secs_f64() / reps.max(1) as f64)
    })
}

/// Timing helper for the README figures: mean wall time (s) of `reps`
/// single-threaded 8-lane batch checks of `Q`, made from Rust.
#[pyfunction]
#[pyo3(signature = (checker, q, reps=10))]
pub fn _time_valid_batch_rust(
    py: Python<'_>,
    checker: &Bound<'_, Checker>,
    q: &Bound<'_, PyAny>,
    reps: usize,
) -> PyResult<f64> {
    let c = checker.get();
    let (qs, n) = crate::convert::configs32(q, c.n_joints(), "Q")?;
    let checker = c.checker.clone();
    Ok(py.detach(move || {
        let mut s = checker.scratch_x8();
        let mut out = vec![false; n];
        let t = Instant::now();
        for _ in 0..reps.max(1) {
            checker.valid_batch32(&qs, &mut out, &mut s);
            std::hint::black_box(&out);
        }
        t.elapsed().as_secs_f64() / reps.max(1) as f64
    }))
}
