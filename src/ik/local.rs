//! One local inverse-kinematics descent: damped least squares with an
//! adaptive (Levenberg–Marquardt) damping, joint limits and a nullspace bias.
//!
//! With the task error `e` (position `p* − p`, orientation the rotation
//! vector of `R*·Rᵀ`, both in the world frame), the geometric Jacobian `J`
//! (6 × n) of the target link and task weights `W = S²` (orientation rows 0
//! for position-only targets), each step solves the damped problem
//!
//! `min_Δq |S(e − JΔq)|² + λ|Δq|²`  ⇒  `Δq = Ĵᵀ(ĴĴᵀ + λI)⁻¹ê`, `Ĵ = SJ`, `ê = Se`
//!
//! (Buss, "Introduction to inverse kinematics with Jacobian transpose,
//! pseudoinverse and damped least squares methods", 2004, §5): a 6 × 6
//! Cholesky solve whatever the number of joints. The damping follows
//! Sugihara ("Solvability-unconcerned inverse kinematics by the
//! Levenberg–Marquardt method", IEEE T-RO 2011): `λ = μ·½êᵀê + λ₀`, large far
//! from the target (gradient-like steps), vanishing near it (Gauss–Newton,
//! quadratic convergence). A step that does not lower the error is rejected
//! and `μ` grows; an accepted one shrinks it.
//!
//! Joint limits: a step is clamped into the limits; a joint already at a
//! limit whose step points outwards is frozen (its column removed) and the
//! step recomputed, so the other joints take up its share instead of the
//! clamp cutting the whole step short. Continuous joints are not clamped.
//!
//! Nullspace bias: with a preferred configuration `q₀`, the step adds
//! `(I − Ĵ⁺Ĵ)·k(q₀ − q)` (with the damped pseudo-inverse `Ĵ⁺`), which moves
//! towards `q₀` without disturbing the task to first order.

use nalgebra::{Isometry3, Matrix6, Vector3, Vector6};

use crate::robot::model::{JointKind, Robot};

/// A joint between the root and the target link that a planning joint drives.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ChainJoint {
    /// The child link of the joint (its frame carries the joint's world axis and origin).
    child: usize,
    /// Index of the driving value in `q`.
    index: usize,
    /// Mimic multiplier (1 for the joint itself).
    scale: f64,
    prismatic: bool,
    /// Unit axis in the joint (and child) frame.
    axis: Vector3<f64>,
}

/// How a descent ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Descent {
    /// Within tolerance.
    Converged,
    /// No progress, iteration cap, or the deadline.
    Stuck,
}

/// Scratch buffers and the fixed data of one target link: no allocation per iteration.
#[derive(Debug, Clone)]
pub(crate) struct Local {
    chain: Vec<ChainJoint>,
    frames: Vec<Isometry3<f64>>,
    /// Frames at the trial step.
    frames_try: Vec<Isometry3<f64>>,
    /// Jacobian columns (6 per joint of `q`, weighted rows).
    jac: Vec<Vector6<f64>>,
    frozen: Vec<bool>,
    pub(crate) bounds: Vec<(f64, f64)>,
    pub(crate) unbounded: Vec<bool>,
    dq: Vec<f64>,
    q_try: Vec<f64>,
    z: Vec<f64>,
}

/// Sets of weights and tolerances a descent runs with.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Task {
    pub target: Isometry3<f64>,
    pub link: usize,
    /// `false`: position only (orientation rows weigh 0).
    pub orientation: bool,
    pub position_tolerance: f64,
    pub orientation_tolerance: f64,
    /// Weight of the orientation rows (m per rad).
    pub orientation_weight: f64,
    pub max_iterations: u32,
    pub nullspace_gain: f64,
}

/// The error of `pose` against `target`: (position vector, rotation vector).
pub(crate) fn pose_error(
    target: &Isometry3<f64>,
    pose: &Isometry3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let dp = target.translation.vector - pose.translation.vector;
    let dr = (target.rotation * pose.rotation.inverse()).scaled_axis();
    (dp, dr)
}

impl Local {
    pub(crate) fn new(robot: &Robot, link: usize) -> Local {
        let mut chain = Vec::new();
        let mut l = link;
        while let Some(j) = robot.links[l].parent_joint {
            let joint = &robot.joints[j];
            let s = robot.sources[j];
            if let (true, Some(index)) = (joint.kind.is_movable(), s.index) {
                chain.push(ChainJoint {
                    child: joint.child,
                    index,
                    scale: s.scale,
                    prismatic: joint.kind == JointKind::Prismatic,
                    axis: joint.axis.into_inner(),
                });
            }
            l = joint.parent;
        }
        let n = robot.dof();
        Local {
            chain,
            frames: robot.new_frames(),
            frames_try: robot.new_frames(),
            jac: vec![Vector6::zeros(); n],
            frozen: vec![false; n],
            bounds: robot.position_limits(),
            unbounded: robot
                .active_joints()
                .map(|j| j.kind == JointKind::Continuous)
                .collect(),
            dq: vec![0.0; n],
            q_try: vec![0.0; n],
            z: vec![0.0; n],
        }
    }

    /// `true` when some planning joint moves the target link.
    pub(crate) fn moves_link(&self) -> bool {
        !self.chain.is_empty()
    }

    /// Weighted error `ê` at `q` (FK into `frames`).
    fn error(
        robot: &Robot,
        task: &Task,
        q: &[f64],
        frames: &mut [Isometry3<f64>],
    ) -> (Vector6<f64>, f64, f64) {
        robot.fk_unchecked(q, frames);
        let (dp, dr) = pose_error(&task.target, &frames[task.link]);
        let w = if task.orientation {
            task.orientation_weight
        } else {
            0.0
        };
        let e = Vector6::new(dp.x, dp.y, dp.z, w * dr.x, w * dr.y, w * dr.z);
        (e, dp.norm(), if task.orientation { dr.norm() } else { 0.0 })
    }

    /// Weighted Jacobian columns at the frames of the last [`Local::error`].
    fn jacobian(&mut self, task: &Task) {
        let w = if task.orientation {
            task.orientation_weight
        } else {
            0.0
        };
        let p = self.frames[task.link].translation.vector;
        for c in self.jac.iter_mut() {
            *c = Vector6::zeros();
        }
        for cj in &self.chain {
            let f = &self.frames[cj.child];
            let z = f.rotation * cj.axis;
            let (lin, ang) = if cj.prismatic {
                (z, Vector3::zeros())
            } else {
                (z.cross(&(p - f.translation.vector)), z)
            };
            let c = &mut self.jac[cj.index];
            for r in 0..3 {
                c[r] += cj.scale * lin[r];
                c[r + 3] += cj.scale * w * ang[r];
            }
        }
    }

    /// `ĴĴᵀ + λI` over the joints that are not frozen.
    fn normal_matrix(&self, lambda: f64) -> Matrix6<f64> {
        let mut a = Matrix6::identity() * lambda;
        for (c, &fz) in self.jac.iter().zip(&self.frozen) {
            if !fz {
                a += c * c.transpose();
            }
        }
        a
    }

    /// The step into `self.dq` (frozen joints 0), with the nullspace term.
    fn step(
        &mut self,
        e: &Vector6<f64>,
        lambda: f64,
        q: &[f64],
        preferred: Option<&[f64]>,
        k: f64,
    ) -> bool {
        let a = self.normal_matrix(lambda);
        let Some(chol) = a.cholesky() else {
            return false;
        };
        let y = chol.solve(e);
        for ((d, c), &fz) in self.dq.iter_mut().zip(&self.jac).zip(&self.frozen) {
            *d = if fz { 0.0 } else { c.dot(&y) };
        }
        if let (Some(q0), true) = (preferred, k > 0.0) {
            // z = k(q₀ − q); Δq += z − Ĵᵀ(ĴĴᵀ + λI)⁻¹Ĵz.
            let mut jz = Vector6::zeros();
            for i in 0..q.len() {
                self.z[i] = if self.frozen[i] {
                    0.0
                } else {
                    k * (q0[i] - q[i])
                };
                jz += self.jac[i] * self.z[i];
            }
            let y2 = chol.solve(&jz);
            for i in 0..q.len() {
                if !self.frozen[i] {
                    self.dq[i] += self.z[i] - self.jac[i].dot(&y2);
                }
            }
        }
        true
    }

    /// Freezes joints at a limit whose step points outwards; `true` if any new.
    fn freeze_outward(&mut self, q: &[f64]) -> bool {
        let mut any = false;
        for (i, &v) in q.iter().enumerate() {
            if self.frozen[i] || self.unbounded[i] {
                continue;
            }
            let (lo, hi) = self.bounds[i];
            if (v <= lo && self.dq[i] < 0.0) || (v >= hi && self.dq[i] > 0.0) {
                self.frozen[i] = true;
                any = true;
            }
        }
        any
    }

    /// Descends from `q` (modified in place) towards `task`. Returns how it
    /// ended, the iterations used and the final (position, orientation) errors.
    pub(crate) fn descend(
        &mut self,
        robot: &Robot,
        task: &Task,
        q: &mut [f64],
        preferred: Option<&[f64]>,
        deadline: Option<std::time::Instant>,
    ) -> (Descent, u32, f64, f64) {
        /// Damping floor, largest joint change of a step (rad or m), and
        /// the factors of μ after an accepted / a rejected step (tuned on
        /// random Panda poses: the figures barely move within 2× of them).
        const LAMBDA0: f64 = 1e-9;
        const MAX_STEP: f64 = 0.5;
        const DOWN: f64 = 0.3;
        const UP: f64 = 8.0;
        let (mut e, mut ep, mut eo) = Self::error(robot, task, q, &mut self.frames);
        let mut cost = e.norm_squared();
        let mut mu = 1.0f64;
        let mut it = 0u32;
        while it < task.max_iterations {
            if ep <= task.position_tolerance && eo <= task.orientation_tolerance {
                return (Descent::Converged, it, ep, eo);
            }
            if it % 8 == 7 {
                if let Some(d) = deadline {
                    if std::time::Instant::now() >= d {
                        break;
                    }
                }
            }
            it += 1;
            self.jacobian(task);
            let lambda = mu * 0.5 * cost + LAMBDA0;
            self.frozen.iter_mut().for_each(|f| *f = false);
            if !self.step(&e, lambda, q, preferred, task.nullspace_gain) {
                break;
            }
            if self.freeze_outward(q) && !self.step(&e, lambda, q, preferred, task.nullspace_gain) {
                break;
            }
            let big = self.dq.iter().fold(0.0f64, |m, d| m.max(d.abs()));
            let scale = if big > MAX_STEP { MAX_STEP / big } else { 1.0 };
            for (i, &qi) in q.iter().enumerate() {
                let mut v = qi + scale * self.dq[i];
                if !self.unbounded[i] {
                    let (lo, hi) = self.bounds[i];
                    v = v.clamp(lo, hi);
                }
                self.q_try[i] = v;
            }
            let (e2, ep2, eo2) = Self::error(robot, task, &self.q_try, &mut self.frames_try);
            let cost2 = e2.norm_squared();
            if cost2 < cost {
                q.copy_from_slice(&self.q_try);
                std::mem::swap(&mut self.frames, &mut self.frames_try);
                (e, ep, eo, cost) = (e2, ep2, eo2, cost2);
                mu = (mu * DOWN).max(1e-4);
            } else {
                mu *= UP;
                if mu > 1e8 {
                    break; // a local minimum or a limit: restart elsewhere
                }
            }
        }
        if ep <= task.position_tolerance && eo <= task.orientation_tolerance {
            return (Descent::Converged, it, ep, eo);
        }
        (Descent::Stuck, it, ep, eo)
    }
}
