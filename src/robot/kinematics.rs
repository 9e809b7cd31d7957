//! Forward kinematics and the geometric Jacobian.
//!
//! Every link pose is written into a buffer the caller owns: one allocation
//! up front ([`Robot::new_frames`]), none per call. Link `l`'s world pose is
//!
//! `T_l = T_parent(l) · origin(j) · M_j(q_j)`
//!
//! where `j` is the joint whose child is `l`, `M_j` the rotation about
//! (revolute, continuous) or translation along (prismatic) the joint axis by
//! the joint value. The root link is the world frame (identity).
//!
//! Two paths share one precomputed plan:
//! - [`Robot::fk`] in `f64` with `nalgebra::Isometry3`, checked (length, NaN);
//! - [`Robot::fk32`] in `f32` with row-major 3×4 matrices ([`Pose32`]), unchecked,
//!   for planners' inner loops: axis-aligned joints (the common case) take a
//!   two-column update instead of a full rotation product.

use nalgebra::{Isometry3, Matrix6xX, Translation3, UnitQuaternion, Vector3};

use crate::error::{Error, Result};
use crate::robot::model::{JointKind, Robot, ValueSource};

/// A rigid transform in `f32`: rotation `r` (row-major 3×3) and translation `t`.
///
/// Applies as `p' = r·p + t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose32 {
    /// Rotation matrix, row-major.
    pub r: [f32; 9],
    /// Translation (m).
    pub t: [f32; 3],
}

impl Default for Pose32 {
    fn default() -> Self {
        Pose32::IDENTITY
    }
}

impl Pose32 {
    /// The identity transform.
    pub const IDENTITY: Pose32 = Pose32 {
        r: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        t: [0.0; 3],
    };

    /// Converts from an `f64` isometry.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        let m = iso.rotation.to_rotation_matrix();
        let m = m.matrix();
        let mut r = [0.0f32; 9];
        for i in 0..3 {
            for j in 0..3 {
                r[3 * i + j] = m[(i, j)] as f32;
            }
        }
        let t = iso.translation.vector;
        Pose32 {
            r,
            t: [t.x as f32, t.y as f32, t.z as f32],
        }
    }

    /// Converts to an `f64` isometry.
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let r = &self.r;
        let m = nalgebra::Matrix3::new(
            r[0] as f64,
            r[1] as f64,
            r[2] as f64,
            r[3] as f64,
            r[4] as f64,
            r[5] as f64,
            r[6] as f64,
            r[7] as f64,
            r[8] as f64,
        );
        let rot = nalgebra::Rotation3::from_matrix(&m);
        Isometry3::from_parts(
            Translation3::new(self.t[0] as f64, self.t[1] as f64, self.t[2] as f64),
            UnitQuaternion::from_rotation_matrix(&rot),
        )
    }

    /// `self · other`.
    #[inline(always)]
    pub fn mul(&self, o: &Pose32) -> Pose32 {
        let a = &self.r;
        let b = &o.r;
        let mut r = [0.0f32; 9];
        for i in 0..3 {
            for j in 0..3 {
                r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
            }
        }
        Pose32 {
            r,
            t: self.transform_point(o.t),
        }
    }

    /// `r·p + t`.
    #[inline(always)]
    pub fn transform_point(&self, p: [f32; 3]) -> [f32; 3] {
        let r = &self.r;
        [
            r[0] * p[0] + r[1] * p[1] + r[2] * p[2] + self.t[0],
            r[3] * p[0] + r[4] * p[1] + r[5] * p[2] + self.t[1],
            r[6] * p[0] + r[7] * p[1] + r[8] * p[2] + self.t[2],
        ]
    }
}

/// How a step moves its child frame.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Motion {
    Fixed,
    /// Rotation about a principal axis (0 = x, 1 = y, 2 = z), sign folded into `sign`.
    RevolvePrincipal {
        axis: usize,
        sign: f32,
    },
    /// Rotation about an arbitrary unit axis.
    Revolve {
        axis: [f32; 3],
    },
    /// Translation along a unit axis (in the joint frame).
    Slide {
        axis: [f32; 3],
    },
}

#[derive(Debug, Clone)]
struct Step {
    link: usize,
    parent: usize,
    joint: usize,
    origin32: Pose32,
    motion: Motion,
    source: ValueSource,
}

/// The precomputed order and constants of forward kinematics.
#[derive(Debug, Clone, Default)]
pub(crate) struct FkPlan {
    steps: Vec<Step>,
    n_links: usize,
    root: usize,
}

impl FkPlan {
    pub(crate) fn new(robot: &Robot) -> FkPlan {
        let mut steps = Vec::with_capacity(robot.links.len());
        for &l in robot.order.iter().skip(1) {
            let Some(j) = robot.links[l].parent_joint else {
                continue;
            };
            let joint = &robot.joints[j];
            let a = joint.axis.into_inner();
            let a32 = [a.x as f32, a.y as f32, a.z as f32];
            let motion = match joint.kind {
                JointKind::Fixed => Motion::Fixed,
                JointKind::Prismatic => Motion::Slide { axis: a32 },
                JointKind::Revolute | JointKind::Continuous => {
                    let principal = (0..3).find(|&k| {
                        (a[k].abs() - 1.0).abs() < 1e-12 && (0..3).all(|o| o == k || a[o] == 0.0)
                    });
                    match principal {
                        Some(k) => Motion::RevolvePrincipal {
                            axis: k,
                            sign: a[k].signum() as f32,
                        },
                        None => Motion::Revolve { axis: a32 },
                    }
                }
            };
            let source = if joint.kind.is_movable() {
                robot.sources[j]
            } else {
                ValueSource {
                    index: None,
                    scale: 0.0,
                    offset: 0.0,
                }
            };
            steps.push(Step {
                link: l,
                parent: joint.parent,
                joint: j,
                origin32: Pose32::from_isometry(&joint.origin),
                motion,
                source,
            });
        }
        FkPlan {
            steps,
            n_links: robot.links.len(),
            root: robot.root,
        }
    }
}

#[inline(always)]
fn value64(s: &ValueSource, q: &[f64]) -> f64 {
    match s.index {
        Some(i) => s.scale * q[i] + s.offset,
        None => s.offset,
    }
}

#[inline(always)]
fn value32(s: &ValueSource, q: &[f32]) -> f32 {
    match s.index {
        Some(i) => s.scale as f32 * q[i] + s.offset as f32,
        None => s.offset as f32,
    }
}

/// `origin · M(v)` in f32.
#[inline(always)]
fn local32(origin: &Pose32, motion: Motion, v: f32) -> Pose32 {
    match motion {
        Motion::Fixed => *origin,
        Motion::RevolvePrincipal { axis, sign } => {
            let (s, c) = (sign * v).sin_cos();
            let mut p = *origin;
            let r = &mut p.r;
            // Columns (a, b) rotate: R·R_k(θ) mixes the two columns orthogonal to k.
            let (a, b) = match axis {
                0 => (1, 2),
                1 => (2, 0),
                _ => (0, 1),
            };
            for row in 0..3 {
                let ca = r[3 * row + a];
                let cb = r[3 * row + b];
                r[3 * row + a] = ca * c + cb * s;
                r[3 * row + b] = cb * c - ca * s;
            }
            p
        }
        Motion::Revolve { axis: k } => {
            let (s, c) = v.sin_cos();
            let t = 1.0 - c;
            // Rodrigues: R = cI + s[k]× + t k kᵀ
            let rot = Pose32 {
                r: [
                    c + t * k[0] * k[0],
                    t * k[0] * k[1] - s * k[2],
                    t * k[0] * k[2] + s * k[1],
                    t * k[1] * k[0] + s * k[2],
                    c + t * k[1] * k[1],
                    t * k[1] * k[2] - s * k[0],
                    t * k[2] * k[0] - s * k[1],
                    t * k[2] * k[1] + s * k[0],
                    c + t * k[2] * k[2],
                ],
                t: [0.0; 3],
            };
            origin.mul(&rot)
        }
        Motion::Slide { axis: k } => {
            let mut p = *origin;
            let r = &origin.r;
            for row in 0..3 {
                p.t[row] += v * (r[3 * row] * k[0] + r[3 * row + 1] * k[1] + r[3 * row + 2] * k[2]);
            }
            p
        }
    }
}

impl Robot {
    /// A frame buffer for [`Robot::fk`]: one pose per link, indexed like [`Robot::links`].
    pub fn new_frames(&self) -> Vec<Isometry3<f64>> {
        vec![Isometry3::identity(); self.links.len()]
    }

    /// A frame buffer for [`Robot::fk32`].
    pub fn new_frames32(&self) -> Vec<Pose32> {
        vec![Pose32::IDENTITY; self.links.len()]
    }

    /// Checks that `q` has one finite value per active joint.
    pub fn check_configuration(&self, q: &[f64]) -> Result<()> {
        if q.len() != self.dof() {
            return Err(Error::WrongJointCount {
                expected: self.dof(),
                got: q.len(),
            });
        }
        for (i, &v) in q.iter().enumerate() {
            if !v.is_finite() {
                return Err(Error::NonFiniteJoint {
                    joint: self.joints[self.chain.active[i]].name.clone(),
                    value: v,
                });
            }
        }
        Ok(())
    }

    /// Forward kinematics: writes the world pose of every link into `frames`
    /// (indexed like [`Robot::links`]). Checks `q` and the buffer length.
    ///
    /// ```
    /// let panda = armplan::Robot::from_urdf_file("robots/panda/panda.urdf").unwrap();
    /// let mut frames = panda.new_frames();
    /// panda.fk(&[0.0; 7], &mut frames).unwrap();
    /// let flange = frames[panda.link_index("panda_link8").unwrap()].translation.vector;
    /// assert!((flange - nalgebra::Vector3::new(0.088, 0.0, 0.926)).norm() < 1e-9);
    /// ```
    pub fn fk(&self, q: &[f64], frames: &mut [Isometry3<f64>]) -> Result<()> {
        self.check_configuration(q)?;
        if frames.len() != self.links.len() {
            return Err(Error::WrongFrameCount {
                expected: self.links.len(),
                got: frames.len(),
            });
        }
        self.fk_unchecked(q, frames);
        Ok(())
    }

    /// [`Robot::fk`] without checks. `q.len()` must equal [`Robot::dof`] and
    /// `frames.len()` the number of links (a panic otherwise).
    pub fn fk_unchecked(&self, q: &[f64], frames: &mut [Isometry3<f64>]) {
        let plan = &self.fk;
        frames[plan.root] = Isometry3::identity();
        for s in &plan.steps {
            let joint = &self.joints[s.joint];
            let v = value64(&s.source, q);
            let local = match joint.kind {
                JointKind::Fixed => joint.origin,
                JointKind::Prismatic => {
                    joint.origin * Translation3::from(joint.axis.into_inner() * v)
                }
                JointKind::Revolute | JointKind::Continuous => {
                    joint.origin * UnitQuaternion::from_axis_angle(&joint.axis, v)
                }
            };
            frames[s.link] = frames[s.parent] * local;
        }
    }

    /// Forward kinematics in `f32` for planners' inner loops; no checks, no allocation.
    ///
    /// `q.len()` must equal [`Robot::dof`] and `frames.len()` the number of links.
    #[inline]
    pub fn fk32(&self, q: &[f32], frames: &mut [Pose32]) {
        let plan = &self.fk;
        debug_assert_eq!(q.len(), self.dof());
        debug_assert_eq!(frames.len(), plan.n_links);
        frames[plan.root] = Pose32::IDENTITY;
        for s in &plan.steps {
            let v = value32(&s.source, q);
            let local = local32(&s.origin32, s.motion, v);
            frames[s.link] = frames[s.parent].mul(&local);
        }
    }

    /// World pose of one link at `q` (allocates a frame buffer; use [`Robot::fk`] in loops).
    pub fn link_pose(&self, q: &[f64], link: usize) -> Result<Isometry3<f64>> {
        if link >= self.links.len() {
            return Err(Error::InvalidArgument {
                what: "link index".into(),
                value: link.to_string(),
                reason: format!("robot '{}' has {} links", self.name, self.links.len()),
            });
        }
        let mut frames = self.new_frames();
        self.fk(q, &mut frames)?;
        Ok(frames[link])
    }

    /// World pose of the chain's tip link at `q`.
    pub fn end_effector_pose(&self, q: &[f64]) -> Result<Isometry3<f64>> {
        self.link_pose(q, self.chain.tip)
    }

    /// Geometric Jacobian (6 × dof) of the origin of `link` at `q`, in the world
    /// frame: rows 0–2 linear velocity (m/s), rows 3–5 angular velocity (rad/s)
    /// per unit joint speed.
    ///
    /// Column i sums, over the joints between the root and `link` driven by
    /// `q[i]` (with their mimic scale): `ẑ × (p_link − p_joint)` and `ẑ` for
    /// revolute joints, `ẑ` and 0 for prismatic ones, `ẑ` being the joint axis in
    /// the world frame (Siciliano et al., *Robotics*, 2009, §3.1).
    pub fn jacobian(&self, q: &[f64], link: usize) -> Result<Matrix6xX<f64>> {
        let mut frames = self.new_frames();
        let p = self.link_pose(q, link)?; // checks q and link
        self.fk_unchecked(q, &mut frames);
        let p = p.translation.vector;
        let mut jac = Matrix6xX::zeros(self.dof());
        let mut l = link;
        while let Some(j) = self.links[l].parent_joint {
            let joint = &self.joints[j];
            let s = self.sources[j];
            if let (true, Some(i)) = (joint.kind.is_movable(), s.index) {
                let child = &frames[joint.child];
                let z: Vector3<f64> = child.rotation * joint.axis.into_inner();
                let o = child.translation.vector;
                let (lin, ang) = match joint.kind {
                    JointKind::Prismatic => (z, Vector3::zeros()),
                    _ => (z.cross(&(p - o)), z),
                };
                for r in 0..3 {
                    jac[(r, i)] += s.scale * lin[r];
                    jac[(r + 3, i)] += s.scale * ang[r];
                }
            }
            l = joint.parent;
        }
        Ok(jac)
    }
}
