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
use crate::math::Real;
use crate::robot::model::{JointKind, Robot, ValueSource};
use crate::robot::pose::Frame;
pub use crate::robot::pose::{Pose32, Pose32x8};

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
    root64: Isometry3<f64>,
    root32: Pose32,
    root32x8: Pose32x8,
    /// The root sits at the world origin (no virtual-joint pose): the
    /// constant identity is stored, as before root poses existed.
    root_identity: bool,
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
        let root32 = Pose32::from_isometry(&robot.root_pose);
        FkPlan {
            steps,
            n_links: robot.links.len(),
            root: robot.root,
            root64: robot.root_pose,
            root32,
            root32x8: Pose32x8::splat(&root32),
            root_identity: robot.root_pose == Isometry3::identity(),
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

/// `frame · M(v)`: the joint frame moved by the joint value — one step for
/// the scalar ([`Pose32`]) and the 8-lane ([`Pose32x8`]) FK, so each lane of
/// the latter equals the former bit for bit.
#[inline(always)]
fn apply_motion<F: Frame>(frame: &F, motion: Motion, v: F::T) -> F {
    let splat = <F::T as Real>::splat;
    match motion {
        Motion::Fixed => *frame,
        Motion::RevolvePrincipal { axis, sign } => {
            let (s, c) = (splat(sign) * v).sin_cos();
            // R·R_k(θ) mixes the two columns orthogonal to axis k:
            // (a, b) ← (a·c + b·s, b·c − a·s).
            let (ca, cb) = match axis {
                0 => (1, 2),
                1 => (2, 0),
                _ => (0, 1),
            };
            let mut p = *frame;
            for i in 0..3 {
                let (x, y) = (frame.at(ca, i), frame.at(cb, i));
                p.set(ca, i, x * c + y * s);
                p.set(cb, i, y * c - x * s);
            }
            p
        }
        Motion::Revolve { axis: k } => {
            let (s, c) = v.sin_cos();
            let t = splat(1.0) - c;
            let kk = k.map(splat);
            // Rodrigues: R = cI + s[k]× + t k kᵀ, by columns.
            let rot = [
                [
                    c + t * kk[0] * kk[0],
                    t * kk[1] * kk[0] + s * kk[2],
                    t * kk[2] * kk[0] - s * kk[1],
                ],
                [
                    t * kk[0] * kk[1] - s * kk[2],
                    c + t * kk[1] * kk[1],
                    t * kk[2] * kk[1] + s * kk[0],
                ],
                [
                    t * kk[0] * kk[2] + s * kk[1],
                    t * kk[1] * kk[2] - s * kk[0],
                    c + t * kk[2] * kk[2],
                ],
            ];
            let mut p = *frame;
            for (j, col) in rot.iter().enumerate() {
                for i in 0..3 {
                    let mut acc = splat(0.0);
                    for (kx, &w) in col.iter().enumerate() {
                        acc = acc + frame.at(kx, i) * w;
                    }
                    p.set(j, i, acc);
                }
            }
            p
        }
        Motion::Slide { axis: k } => {
            let mut p = *frame;
            for (j, &kj) in k.iter().enumerate() {
                let w = v * splat(kj);
                for i in 0..3 {
                    p.set(3, i, p.at(3, i) + frame.at(j, i) * w);
                }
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
        frames[plan.root] = plan.root64;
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
        frames[plan.root] = if plan.root_identity {
            Pose32::IDENTITY
        } else {
            plan.root32
        };
        for s in &plan.steps {
            let v = value32(&s.source, q);
            let joint_frame = frames[s.parent].mul(&s.origin32);
            frames[s.link] = apply_motion(&joint_frame, s.motion, v);
        }
    }

    /// [`Robot::fk32`] for 8 configurations at once: `q[i]` holds joint `i`
    /// of configuration `k` in lane `k`. Each lane equals `fk32` of its
    /// configuration exactly (same operations in the same order), so the
    /// 8-lane checker agrees with the scalar one bit for bit.
    ///
    /// `q.len()` must equal [`Robot::dof`] and `frames.len()` the number of links.
    #[inline]
    pub fn fk32x8(&self, q: &[wide::f32x8], frames: &mut [Pose32x8]) {
        let plan = &self.fk;
        debug_assert_eq!(q.len(), self.dof());
        debug_assert_eq!(frames.len(), plan.n_links);
        frames[plan.root] = if plan.root_identity {
            Pose32x8::IDENTITY
        } else {
            plan.root32x8
        };
        for s in &plan.steps {
            let v = match s.source.index {
                Some(i) => {
                    wide::f32x8::splat(s.source.scale as f32) * q[i]
                        + wide::f32x8::splat(s.source.offset as f32)
                }
                None => wide::f32x8::splat(s.source.offset as f32),
            };
            let joint_frame = frames[s.parent].mul_shared(&s.origin32);
            frames[s.link] = apply_motion(&joint_frame, s.motion, v);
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
