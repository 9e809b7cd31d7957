//! `armplan.Scene`: a scene file (ours, TOML/JSON, or a MoveIt
//! PlanningScene YAML with a MotionPlanRequest) as robot, world, checker
//! and queries.

use std::path::PathBuf;
use std::sync::Arc;

use armplan::scene::{Setup, SetupOptions};
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;

use crate::checker::Checker;
use crate::errors::{value_error, OrPy};
use crate::robot::Robot;
use crate::world::World;

/// A start → goal pair of a scene (configurations over the planned joints,
/// rad or m).
#[pyclass(module = "armplan", name = "Query", frozen)]
pub struct Query {
    /// The query's name.
    #[pyo3(get)]
    name: String,
    start: Vec<f64>,
    goal: Vec<f64>,
}

#[pymethods]
impl Query {
    /// The start configuration, shape `(dof,)`.
    #[getter]
    fn start<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.start.clone().into_pyarray(py)
    }

    /// The goal configuration, shape `(dof,)`.
    #[getter]
    fn goal<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.goal.clone().into_pyarray(py)
    }

    fn __repr__(&self) -> String {
        format!(
            "Query('{}', start={:?}, goal={:?})",
            self.name, self.start, self.goal
        )
    }
}

impl Query {
    fn of(q: &armplan::scene::Query) -> Query {
        Query {
            name: q.name.clone(),
            start: q.start.clone(),
            goal: q.goal.clone(),
        }
    }
}

/// A loaded scene: robot (planned joints), obstacles, the ready checker and
/// the queries.
#[pyclass(module = "armplan", name = "Scene", frozen)]
pub struct Scene {
    setup: Arc<Setup>,
    robot: Py<Robot>,
    checker: Py<Checker>,
    queries: Vec<Py<Query>>,
    request: Option<Py<Query>>,
}

#[pymethods]
impl Scene {
    /// Loads a scene: our `.toml` / `.json`, or a MoveIt PlanningScene
    /// `.yaml` (then `robot=` names the URDF and `request=` a
    /// MotionPlanRequest YAML whose group, start, goal and full start state
    /// are used). `srdf`, `group`, `spheres` override the scene's;
    /// `strict_acm` keeps the SRDF's disabled pairs as written.
    #[staticmethod]
    #[pyo3(signature = (path, request=None, robot=None, srdf=None, group=None, spheres=None, strict_acm=false))]
    #[allow(clippy::too_many_arguments)]
    fn load(
        py: Python<'_>,
        path: PathBuf,
        request: Option<PathBuf>,
        robot: Option<PathBuf>,
        srdf: Option<PathBuf>,
        group: Option<String>,
        spheres: Option<PathBuf>,
        strict_acm: bool,
    ) -> PyResult<Scene> {
        let opts = SetupOptions {
            robot,
            srdf,
            spheres,
            group,
            request,
            strict_acm,
            ..Default::default()
        };
        let setup = py.detach(|| Setup::load(&path, &opts)).py()?;
        let robot = Py::new(py, Robot::wrap(setup.robot.clone(), setup.srdf.clone()))?;
        let checker = Py::new(
            py,
            Checker {
                checker: setup.checker.clone(),
                robot: robot.clone_ref(py),
            },
        )?;
        let queries = setup
            .scene
            .queries
            .iter()
            .map(|q| Py::new(py, Query::of(q)))
            .collect::<PyResult<Vec<_>>>()?;
        let request = setup
            .request
            .as_ref()
            .map(|r| Py::new(py, Query::of(&r.query)))
            .transpose()?;
        Ok(Scene {
            setup: Arc::new(setup),
            robot,
            checker,
            queries,
            request,
        })
    }

    /// The scene file.
    #[getter]
    fn path(&self) -> PathBuf {
        self.setup.scene.file.clone()
    }

    /// The robot (its planned joints).
    #[getter]
    fn robot(&self, py: Python<'_>) -> Py<Robot> {
        self.robot.clone_ref(py)
    }

    /// The obstacles (a copy).
    #[getter]
    fn world(&self) -> World {
        World::from_arc(self.setup.world.clone())
    }

    /// The sphere checker, ready to plan with.
    #[getter]
    fn checker(&self, py: Python<'_>) -> Py<Checker> {
        self.checker.clone_ref(py)
    }

    /// The scene's queries, then the request's (if one was given).
    #[getter]
    fn queries(&self, py: Python<'_>) -> Vec<Py<Query>> {
        self.queries
            .iter()
            .chain(&self.request)
            .map(|q| q.clone_ref(py))
            .collect()
    }

    /// The MoveIt request's query, or None.
    #[getter]
    fn request(&self, py: Python<'_>) -> Option<Py<Query>> {
        self.request.as_ref().map(|q| q.clone_ref(py))
    }

    /// The query named `name` (None: the request's, else the first).
    #[pyo3(signature = (name=None))]
    fn query(&self, py: Python<'_>, name: Option<&str>) -> PyResult<Py<Query>> {
        if name.is_none() {
            if let Some(r) = &self.request {
                return Ok(r.clone_ref(py));
            }
        }
        let q = self.setup.scene.query(name).py()?;
        let i = self
            .setup
            .scene
            .queries
            .iter()
            .position(|x| std::ptr::eq(x, q))
            .ok_or_else(|| value_error("query not found"))?;
        Ok(self.queries[i].clone_ref(py))
    }

    /// The start and goal of a MoveIt MotionPlanRequest YAML over this
    /// scene's planned joints. Unlike `Scene.load(request=)`, its start
    /// state's values for the other joints are not applied (the robot keeps
    /// holding them where the scene does), as `examples/mbm.rs` reads the
    /// MotionBenchMaker problems.
    fn read_request(&self, py: Python<'_>, path: PathBuf) -> PyResult<Query> {
        let robot = &self.setup.robot;
        let req = py
            .detach(|| armplan::scene::moveit::load_motion_plan_request(&path, robot))
            .py()?;
        Ok(Query::of(&req.query))
    }

    /// What loading had to tell (ignored start-state joints, SRDF gaps disabled).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.setup.warnings.clone()
    }

    /// The configuration of SRDF `group_state` `name`, shape `(dof,)`.
    fn named_state<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(self.setup.named_state(name).py()?.into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene('{}', robot='{}', obstacles={}, queries={})",
            self.setup.scene.file.display(),
            self.setup.robot.name(),
            self.setup.world.len(),
            self.queries.len() + usize::from(self.request.is_some())
        )
    }
}
