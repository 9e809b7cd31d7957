//! `armplan.Robot`: a URDF robot (planned joints: a chain or an SRDF group),
//! forward kinematics and Jacobians with numpy in and out.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{config, configs, iso_to_array, iso_to_rows};
use crate::errors::{value_error, OrPy};

/// A robot from a URDF: its planned joints (the default chain, a
/// `base_link` → `tip_link` chain, or an SRDF planning group), limits,
/// forward kinematics and Jacobians. Units: metres and radians.
#[pyclass(module = "armplan", name = "Robot", frozen)]
pub struct Robot {
    pub robot: Arc<armplan::Robot>,
    pub srdf: Option<Arc<armplan::robot::Srdf>>,
    pub srdf_path: Option<PathBuf>,
}

impl Robot {
    pub fn wrap(robot: Arc<armplan::Robot>, srdf: Option<armplan::robot::Srdf>) -> Robot {
        let srdf_path = srdf.as_ref().map(|s| PathBuf::from(&s.file));
        Robot {
            robot,
            srdf: srdf.map(Arc::new),
            srdf_path,
        }
    }

    fn link(&self, name: Option<&str>) -> PyResult<usize> {
        match name {
            None => Ok(self.robot.chain().tip),
            Some(n) => self.robot.link_index(n).ok_or_else(|| {
                let mut known: Vec<&str> =
                    self.robot.links().iter().map(|l| l.name.as_str()).collect();
                known.sort_unstable();
                value_error(format!(
                    "robot '{}' has no link '{n}' (links: {})",
                    self.robot.name(),
                    known.join(", ")
                ))
            }),
        }
    }
}

#[pymethods]
impl Robot {
    /// Loads a URDF (`path`); with `group`, plans the joints of that SRDF
    /// planning group (needs `srdf`); with `base_link` / `tip_link`, the
    /// chain between them. Mesh paths resolve relative to the URDF.
    #[staticmethod]
    #[pyo3(signature = (path, srdf=None, group=None, base_link=None, tip_link=None))]
    fn from_urdf(
        py: Python<'_>,
        path: PathBuf,
        srdf: Option<PathBuf>,
        group: Option<String>,
        base_link: Option<String>,
        tip_link: Option<String>,
    ) -> PyResult<Robot> {
        py.detach(|| {
            let chain = armplan::ChainSpec {
                base_link,
                tip_link,
            };
            let srdf = srdf.as_ref().map(armplan::robot::Srdf::load).transpose().py()?;
            let mut robot = armplan::Robot::from_urdf_file_with(&path, &chain).py()?;
            if let Some(g) = &group {
                let s = srdf.as_ref().ok_or_else(|| {
                    value_error(format!(
                        "invalid planning group: {g} (a group needs an SRDF that defines it: pass srdf=)"
                    ))
                })?;
                if chain.base_link.is_some() || chain.tip_link.is_some() {
                    return Err(value_error(format!(
                        "invalid planning group: {g} (give either a group or base_link/tip_link, not both)"
                    )));
                }
                robot = robot.with_group(s, g).py()?;
            }
            Ok(Robot::wrap(Arc::new(robot), srdf))
        })
    }

    /// The robot's name (URDF `<robot name>`).
    #[getter]
    fn name(&self) -> &str {
        self.robot.name()
    }

    /// Number of planned joints.
    #[getter]
    fn dof(&self) -> usize {
        self.robot.dof()
    }

    /// Names of the planned joints, in the order of a configuration.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.robot.joint_names()
    }

    /// Names of every link, in URDF order.
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.robot.links().iter().map(|l| l.name.clone()).collect()
    }

    /// Position limits, shape `(dof, 2)`: lower and upper (rad or m;
    /// continuous joints ±inf).
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let lim = self.robot.position_limits();
        let flat: Vec<f64> = lim.iter().flat_map(|&(a, b)| [a, b]).collect();
        Array2::from_shape_vec((lim.len(), 2), flat)
            .unwrap_or_else(|_| Array2::zeros((0, 2)))
            .into_pyarray(py)
    }

    /// Velocity limits of the planned joints, shape `(dof,)` (rad/s or m/s).
    #[getter]
    fn velocity_limits<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        self.robot.velocity_limits().into_pyarray(py)
    }

    /// The SRDF planning group, or None for a chain.
    #[getter]
    fn group(&self) -> Option<String> {
        self.robot.group_name().map(str::to_string)
    }

    /// The tip link of the planned chain (the end effector).
    #[getter]
    fn tip_link(&self) -> String {
        self.robot.links()[self.robot.chain().tip].name.clone()
    }

    /// The base link of the planned chain.
    #[getter]
    fn base_link(&self) -> String {
        self.robot.links()[self.robot.chain().base].name.clone()
    }

    /// The SRDF file given, or None.
    #[getter]
    fn srdf(&self) -> Option<PathBuf> {
        self.srdf_path.clone()
    }

    /// The configuration of SRDF `group_state` `name` over the planned joints.
    fn named_state<'py>(
        &self,
        py: Python<'py>,
        name: &str,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let s = self.srdf.as_ref().ok_or_else(|| {
            value_error(format!(
                "invalid named state: {name} (named states need an SRDF: Robot.from_urdf(..., srdf=))"
            ))
        })?;
        let q = armplan::scene::setup::named_state(s, &self.robot, name).py()?;
        Ok(q.into_pyarray(py))
    }

    /// Forward kinematics: the world pose of every link at `q` (shape
    /// `(dof,)`, rad or m), as `{link name: (4, 4) homogeneous matrix}`
    /// (metres).
    fn fk<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let q = config(q, self.robot.dof(), "q")?;
        let mut frames = self.robot.new_frames();
        self.robot.fk(&q, &mut frames).py()?;
        let d = PyDict::new(py);
        for (l, f) in self.robot.links().iter().zip(&frames) {
            d.set_item(&l.name, iso_to_array(py, f))?;
        }
        Ok(d)
    }

    /// Forward kinematics of a batch `Q` (shape `(N, dof)`): `{link name:
    /// (N, 4, 4) array}` (metres). Runs without the GIL.
    fn fk_many<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let dof = self.robot.dof();
        let (flat, n) = configs(q, dof, "Q")?;
        let robot = self.robot.clone();
        let nl = robot.links().len();
        // Per link, N row-major 4 × 4 matrices.
        let per_link: Vec<Vec<f64>> = py.detach(move || {
            let mut out = vec![vec![0.0; n * 16]; nl];
            let mut frames = robot.new_frames();
            for i in 0..n {
                robot.fk_unchecked(&flat[i * dof..(i + 1) * dof], &mut frames);
                for (l, f) in frames.iter().enumerate() {
                    out[l][i * 16..(i + 1) * 16].copy_from_slice(&iso_to_rows(f));
                }
            }
            out
        });
        let d = PyDict::new(py);
        for (l, v) in self.robot.links().iter().zip(per_link) {
            let a: Bound<'py, PyArray3<f64>> = Array3::from_shape_vec((n, 4, 4), v)
                .unwrap_or_else(|_| Array3::zeros((0, 4, 4)))
                .into_pyarray(py);
            d.set_item(&l.name, a)?;
        }
        Ok(d)
    }

    /// The world pose of one link at `q`, a `(4, 4)` matrix (metres);
    /// `link` None: the chain's tip.
    #[pyo3(signature = (q, link=None))]
    fn link_pose<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        link: Option<&str>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let l = self.link(link)?;
        let q = config(q, self.robot.dof(), "q")?;
        let p = self.robot.link_pose(&q, l).py()?;
        Ok(iso_to_array(py, &p))
    }

    /// Geometric Jacobian of `link`'s origin at `q` in the world frame,
    /// shape `(6, dof)`: rows 0–2 linear velocity (m/s), rows 3–5 angular
    /// velocity (rad/s) per unit joint speed. `link` None: the chain's tip.
    #[pyo3(signature = (q, link=None))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        link: Option<&str>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let l = self.link(link)?;
        let dof = self.robot.dof();
        let q = config(q, dof, "q")?;
        let j = self.robot.jacobian(&q, l).py()?;
        let mut flat = Vec::with_capacity(6 * dof);
        for r in 0..6 {
            for c in 0..dof {
                flat.push(j[(r, c)]);
            }
        }
        Ok(Array2::from_shape_vec((6, dof), flat)
            .unwrap_or_else(|_| Array2::zeros((6, dof)))
            .into_pyarray(py))
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot('{}', dof={}, group={}, tip_link='{}')",
            self.robot.name(),
            self.robot.dof(),
            self.robot
                .group_name()
                .map(|g| format!("'{g}'"))
                .unwrap_or_else(|| "None".into()),
            self.tip_link()
        )
    }
}
