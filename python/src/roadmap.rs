//! `armplan.Roadmap`: a PRM roadmap built once for a checker, queried many
//! times, saved and loaded.

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

use armplan::collision::CollisionChecker;
use armplan::planners::prm::roadmap::Connection;
use armplan::planners::{Roadmap as RustRoadmap, Stop};
use armplan::space::JointSpace;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;

use crate::checker::Checker;
use crate::convert::{config, rows_to_array};
use crate::errors::{value_error, OrPy};

/// A probabilistic roadmap (Kavraki et al. 1996) of one checker's free
/// space: `build` samples `nodes` valid configurations and joins each to
/// its nearest neighbours by collision-free edges (PRM), or to its
/// e(1 + 1/d) ln n nearest (`connection="star"`, PRM*); a lazy roadmap
/// checks edges only when a query uses them. Thread-safe (queries
/// serialize on the roadmap).
#[pyclass(module = "armplan", name = "Roadmap", frozen)]
pub struct Roadmap {
    roadmap: Arc<Mutex<RustRoadmap>>,
    checker: Arc<CollisionChecker>,
}

impl Roadmap {
    fn lock(&self) -> std::sync::MutexGuard<'_, RustRoadmap> {
        self.roadmap.lock().unwrap_or_else(|p| p.into_inner())
    }
}

#[pymethods]
impl Roadmap {
    /// Builds a roadmap of `nodes` valid configurations for `checker`
    /// (rayon-parallel; the same roadmap for a seed whatever the thread
    /// count). `connection`: "nearest" (`k` neighbours, default max(10,
    /// dof)) or "star". Ctrl-C stops it (KeyboardInterrupt).
    #[staticmethod]
    #[pyo3(signature = (checker, nodes=1000, seed=1, lazy=false, connection="nearest", k=None))]
    fn build(
        py: Python<'_>,
        checker: &Bound<'_, Checker>,
        nodes: usize,
        seed: u64,
        lazy: bool,
        connection: &str,
        k: Option<usize>,
    ) -> PyResult<Roadmap> {
        let c = checker.get().checker.clone();
        let dof = c.robot().dof();
        let connection = match (connection, k) {
            ("nearest", k) => Connection::Nearest(k.unwrap_or_else(|| Connection::default_k(dof))),
            ("star", None) => Connection::Star,
            ("star", Some(_)) => {
                return Err(value_error(
                    "invalid k: a \"star\" roadmap chooses its own neighbour count (give k only with connection=\"nearest\")",
                ))
            }
            (other, _) => {
                return Err(value_error(format!(
                    "invalid connection: {other} (expected \"nearest\" or \"star\")"
                )))
            }
        };
        if matches!(connection, Connection::Nearest(0)) {
            return Err(value_error("invalid k: 0 (must be at least 1)"));
        }
        let cancel = Arc::new(AtomicBool::new(false));
        let flag = cancel.clone();
        let checker = c.clone();
        let r = crate::interrupt::run(py, &cancel, move || {
            let space = JointSpace::of_robot(checker.robot());
            let mut r = RustRoadmap::empty(&space, connection, lazy, seed);
            r.grow(&checker, nodes, &Stop::never().with_cancel(flag));
            r
        })?;
        Ok(Roadmap {
            roadmap: Arc::new(Mutex::new(r)),
            checker: c,
        })
    }

    /// Reads a roadmap written by `save`, for `checker` (its robot must
    /// have the roadmap's joint count).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf, checker: &Bound<'_, Checker>) -> PyResult<Roadmap> {
        let c = checker.get().checker.clone();
        let r = py.detach(|| RustRoadmap::load(&path)).py()?;
        if r.dof() != c.robot().dof() {
            return Err(value_error(format!(
                "{}: the roadmap has {} joints, the checker's robot {}",
                path.display(),
                r.dof(),
                c.robot().dof()
            )));
        }
        Ok(Roadmap {
            roadmap: Arc::new(Mutex::new(r)),
            checker: c,
        })
    }

    /// Writes the roadmap (JSON; see the Rust docs of `Roadmap` for the format).
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let r = &self.roadmap;
        py.detach(|| r.lock().unwrap_or_else(|p| p.into_inner()).save(&path))
            .py()
    }

    /// The shortest roadmap path from `start` to `goal` (shapes `(dof,)`),
    /// a `(K, dof)` array with the exact start and goal as first and last
    /// rows, or None when they do not connect. Start and goal must be
    /// valid (ValueError otherwise).
    fn query<'py>(
        &self,
        py: Python<'py>,
        start: &Bound<'py, PyAny>,
        goal: &Bound<'py, PyAny>,
    ) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        let dof = self.checker.robot().dof();
        let start = config(start, dof, "start")?;
        let goal = config(goal, dof, "goal")?;
        let (r, c) = (&self.roadmap, &self.checker);
        let p = py
            .detach(|| {
                r.lock()
                    .unwrap_or_else(|p| p.into_inner())
                    .query(c, &start, &goal)
            })
            .py()?;
        Ok(p.map(|p| rows_to_array(py, &p, dof)))
    }

    /// The nodes, shape `(N, dof)` (f32 values as float64).
    #[getter]
    fn nodes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let r = self.lock();
        let v: Vec<f64> = r.nodes().iter().map(|&x| x as f64).collect();
        Array2::from_shape_vec((r.len(), r.dof()), v)
            .unwrap_or_else(|_| Array2::zeros((0, r.dof())))
            .into_pyarray(py)
    }

    /// Number of edges.
    #[getter]
    fn edge_count(&self) -> usize {
        self.lock().edge_count()
    }

    /// Joints per node.
    #[getter]
    fn dof(&self) -> usize {
        self.lock().dof()
    }

    /// `True` for a lazy roadmap.
    #[getter]
    fn lazy(&self) -> bool {
        self.lock().is_lazy()
    }

    fn __len__(&self) -> usize {
        self.lock().len()
    }

    fn __repr__(&self) -> String {
        let r = self.lock();
        format!(
            "Roadmap({} nodes, {} edges, dof={}{})",
            r.len(),
            r.edge_count(),
            r.dof(),
            if r.is_lazy() { ", lazy" } else { "" }
        )
    }
}
