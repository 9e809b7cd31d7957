//! `armplan.Checker`: the sphere-model collision checker (robot vs world
//! and itself), one configuration, a batch on the 8-lane path, an edge.

use std::path::PathBuf;
use std::sync::Arc;

use armplan::collision::checker::CheckScratchX8;
use armplan::collision::{AllowedCollisionMatrix, CollisionChecker, MotionChecker, StateChecker};
use armplan::robot::{SphereModel, Srdf};
use numpy::{IntoPyArray, PyArray1, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{config, configs, f64_array, path, shape_str};
use crate::errors::{value_error, OrPy};
use crate::robot::Robot;
use crate::world::World;

/// Batches of at least this many configurations are split over the rayon
/// pool (below it one thread is faster than waking the pool).
pub const PARALLEL_MIN: usize = 4096;

/// Configurations per rayon task of a parallel batch.
const CHUNK: usize = 1024;

/// Configurations converted to f32 at a time: the block and its lanes stay
/// in the L1/L2 cache, so the conversion costs no extra pass over memory.
const BLOCK: usize = 512;

/// [`CollisionChecker::valid_batch32`] over `qs` (f64, `n × dof`, C order),
/// converted to f32 block by block; `true` in the second place when a value
/// is not finite (its configuration reads invalid).
fn check_blocks(
    c: &CollisionChecker,
    s: &mut CheckScratchX8,
    buf: &mut Vec<f32>,
    qs: &[f64],
    out: &mut [bool],
    dof: usize,
) -> bool {
    let mut bad = false;
    for (q, o) in qs.chunks(BLOCK * dof).zip(out.chunks_mut(BLOCK)) {
        buf.clear();
        buf.extend(q.iter().map(|&x| {
            bad |= !x.is_finite();
            x as f32
        }));
        c.valid_batch32(buf, o, s);
    }
    bad
}

/// Validity of `n` configurations (`qs`: `n × dof` f64 values) on the
/// 8-lane path; with `parallel` and `n ≥ PARALLEL_MIN`, chunks of 1024 on
/// the rayon pool, each task with its own checker copy and scratch. The
/// flag is `true` when some value is not finite.
pub fn valid_many(
    checker: &CollisionChecker,
    qs: &[f64],
    n: usize,
    parallel: bool,
) -> (Vec<bool>, bool) {
    let dof = checker.robot().dof().max(1);
    let mut out = vec![false; n];
    let bad = if parallel && n >= PARALLEL_MIN {
        use rayon::prelude::*;
        out.par_chunks_mut(CHUNK)
            .zip(qs.par_chunks(CHUNK * dof))
            .map_init(
                || (checker.clone(), checker.scratch_x8(), Vec::new()),
                |(c, s, buf), (o, q)| check_blocks(c, s, buf, q, o, dof),
            )
            .reduce(|| false, |a, b| a || b)
    } else {
        let mut s = checker.scratch_x8();
        check_blocks(checker, &mut s, &mut Vec::new(), qs, &mut out, dof)
    };
    (out, bad)
}

/// The sphere-model collision checker of a robot in a world: joint limits,
/// robot vs obstacles, robot vs itself (link pairs of the allowed-collision
/// matrix skipped), edges at `resolution` (rad). Thread-safe; every check
/// runs without the GIL.
#[pyclass(module = "armplan", name = "Checker", frozen)]
pub struct Checker {
    pub checker: Arc<CollisionChecker>,
    pub robot: Py<Robot>,
}

impl Checker {
    pub fn n_joints(&self) -> usize {
        self.checker.robot().dof()
    }
}

#[pymethods]
impl Checker {
    /// A checker for `robot` in `world` (None: no obstacles).
    ///
    /// * `srdf`: its `disable_collisions` pairs are never checked (default:
    ///   the robot's SRDF). Link pairs that touch in ≥ 95 % of random
    ///   configurations and the SRDF misses are disabled too, unless
    ///   `strict_acm`.
    /// * `spheres`: a sphere file (default: the URDF's own spheres if it is
    ///   spherized, else `NAME.spheres.toml` beside the URDF).
    /// * `padding`: grows every sphere (m, 0 to 0.1).
    /// * `resolution`: largest joint step between checked states of an
    ///   edge (rad; default 0.02).
    #[new]
    #[pyo3(signature = (robot, world=None, srdf=None, spheres=None, padding=0.0, strict_acm=false, resolution=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        robot: Py<Robot>,
        world: Option<&Bound<'_, World>>,
        srdf: Option<PathBuf>,
        spheres: Option<PathBuf>,
        padding: f64,
        strict_acm: bool,
        resolution: Option<f64>,
    ) -> PyResult<Checker> {
        let world = match world {
            Some(w) => w.borrow().build()?,
            None => Arc::new(armplan::collision::World::empty()),
        };
        let r = robot.get();
        let rob = r.robot.clone();
        let robot_srdf = r.srdf.clone();
        let checker = py.detach(move || -> PyResult<CollisionChecker> {
            let srdf: Option<Arc<Srdf>> = match srdf {
                Some(p) => Some(Arc::new(Srdf::load(&p).py()?)),
                None => robot_srdf,
            };
            let sphere_file = spheres.or_else(|| {
                if SphereModel::is_spherized(&rob) {
                    return None;
                }
                let urdf = PathBuf::from(rob.source());
                let stem = urdf.file_stem()?.to_str()?.to_string();
                let beside = urdf.with_file_name(format!("{stem}.spheres.toml"));
                beside.exists().then_some(beside)
            });
            let mut model = SphereModel::load_for(&rob, sphere_file.as_deref()).py()?;
            let uncovered = model.uncovered_moving_links(&rob);
            if !uncovered.is_empty() {
                let names: Vec<&str> = uncovered.iter().map(|&l| rob.links()[l].name.as_str()).collect();
                return Err(value_error(format!(
                    "invalid sphere model: {} (no spheres for links that have collision geometry and move when planning: {})",
                    sphere_file.map(|p| p.display().to_string()).unwrap_or_else(|| rob.source().to_string()),
                    names.join(", ")
                )));
            }
            if padding != 0.0 {
                if !(padding.is_finite() && (0.0..=0.1).contains(&padding)) {
                    return Err(value_error(format!(
                        "invalid padding: {padding} (must be 0 to 0.1 m)"
                    )));
                }
                model = model.padded(padding);
            }
            let mut acm = AllowedCollisionMatrix::adjacent(&rob, |l| !model.ranges[l].is_empty());
            if let Some(s) = &srdf {
                acm.merge_srdf(&rob, s);
                if !strict_acm {
                    let gaps = armplan::scene::setup::find_acm_gaps(
                        &rob,
                        &model,
                        &acm,
                        armplan::scene::setup::DEFAULT_ACM_SAMPLES,
                    )
                    .py()?;
                    for g in gaps {
                        acm.allow_named(&rob, &g.link1, &g.link2);
                    }
                }
            }
            let mut c = CollisionChecker::new(rob, model, world, acm).py()?;
            if let Some(res) = resolution {
                c = c.with_resolution(res).py()?;
            }
            Ok(c)
        })?;
        Ok(Checker {
            checker: Arc::new(checker),
            robot,
        })
    }

    /// The robot checked.
    #[getter]
    fn robot(&self, py: Python<'_>) -> Py<Robot> {
        self.robot.clone_ref(py)
    }

    /// The obstacles (a copy: changing it does not change this checker).
    #[getter]
    fn world(&self) -> World {
        World::from_arc(self.checker.world().clone())
    }

    /// Number of planned joints.
    #[getter]
    fn dof(&self) -> usize {
        self.checker.robot().dof()
    }

    /// Largest joint step between the checked states of an edge (rad).
    #[getter]
    fn resolution(&self) -> f64 {
        self.checker.resolution()
    }

    /// Number of spheres of the robot's model.
    #[getter]
    fn sphere_count(&self) -> usize {
        self.checker.spheres().len()
    }

    /// `True` when `q` (shape `(dof,)`, rad or m) is within the joint limits
    /// and collision-free.
    fn is_valid(&self, py: Python<'_>, q: &Bound<'_, PyAny>) -> PyResult<bool> {
        let q = config(q, self.n_joints(), "q")?;
        let c = &self.checker;
        Ok(py.detach(|| c.is_valid(&q)))
    }

    /// Validity of every row of `Q` (shape `(N, dof)`), a bool array `(N,)`:
    /// the 8-configurations-at-once checker, without the GIL, on the rayon
    /// pool (chunks of 1024) when `parallel` and N ≥ 4096.
    #[pyo3(signature = (q, parallel=true))]
    fn is_valid_many<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        parallel: bool,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let dof = self.n_joints();
        let a = f64_array(q, "Q", &format!("an (N, {dof}) array"))?;
        let shape = a.shape().to_vec();
        if shape.len() != 2 || shape[1] != dof {
            return Err(value_error(format!(
                "Q must have shape (N, {dof}), one configuration per row; got shape {}",
                shape_str(&shape)
            )));
        }
        let r = a
            .try_readonly()
            .map_err(|e| value_error(format!("Q: {e}")))?;
        let copy: Vec<f64>;
        let qs: &[f64] = match r.as_slice() {
            Ok(s) => s,
            Err(_) => {
                copy = r.as_array().iter().copied().collect();
                &copy
            }
        };
        let c = &self.checker;
        // The array is read in place, without the GIL (the read-only borrow
        // is held meanwhile).
        let (out, bad) = py.detach(|| valid_many(c, qs, shape[0], parallel));
        if bad {
            configs(q, dof, "Q")?; // names the first value that is not finite
        }
        Ok(out.into_pyarray(py))
    }

    /// Every contact at `q` (joint limits ignored), sorted: `(link,
    /// obstacle)` for the robot touching an obstacle, `(link, link)` for
    /// the robot touching itself.
    fn contacts(&self, py: Python<'_>, q: &Bound<'_, PyAny>) -> PyResult<Vec<(String, String)>> {
        let q = config(q, self.n_joints(), "q")?;
        let c = &self.checker;
        let list = py.detach(|| c.contacts(&q)).py()?;
        Ok(list
            .into_iter()
            .map(|c| match c {
                armplan::collision::Contact::World { link, obstacle } => (link, obstacle),
                armplan::collision::Contact::SelfCollision { a, b } => (a, b),
            })
            .collect())
    }

    /// `True` when the straight joint-space edge `a` → `b` is free: with
    /// `certified`, proved free at every configuration along it (continuous
    /// check); otherwise its states at the checker's resolution are valid.
    #[pyo3(signature = (a, b, certified=false))]
    fn motion_valid(
        &self,
        py: Python<'_>,
        a: &Bound<'_, PyAny>,
        b: &Bound<'_, PyAny>,
        certified: bool,
    ) -> PyResult<bool> {
        let a = config(a, self.n_joints(), "a")?;
        let b = config(b, self.n_joints(), "b")?;
        let c = &self.checker;
        if certified {
            let v = py.detach(|| c.certify_motion(&a, &b)).py()?;
            Ok(v.is_free())
        } else {
            Ok(py.detach(|| c.is_motion_valid(&a, &b)))
        }
    }

    /// `True` when every waypoint of `path` `(K, dof)` is valid and every
    /// segment is certified free (continuous check).
    fn path_certified(&self, py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<bool> {
        let p = self::path(path, self.n_joints(), "path")?;
        let c = &self.checker;
        Ok(py.detach(|| armplan::path::path_certified(c, &p)))
    }

    /// Single-configuration validity checks made so far (this checker's counter).
    #[getter]
    fn validity_checks(&self) -> u64 {
        self.checker.validity_checks()
    }

    fn __repr__(&self) -> String {
        format!(
            "Checker(robot='{}', dof={}, spheres={}, obstacles={}, resolution={})",
            self.checker.robot().name(),
            self.n_joints(),
            self.checker.spheres().len(),
            self.checker.world().len(),
            self.checker.resolution()
        )
    }
}
