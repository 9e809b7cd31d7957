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
//!   two-column update instead of a full rotation product, and the joint
//!   origins are classified at load (identity, signed permutation, general;
//!   which translation terms are non-zero) so their product skips the zero
//!   terms — a small FK program specialized to the robot.

use nalgebra::{Isometry3, Matrix6xX, Translation3, UnitQuaternion, Vector3};

use crate::error::{Error, Result};
use crate::math::{fmadd, fmadd8};
use crate::robot::model::{JointKind, Robot, ValueSource};
use crate::robot::pose32::axpy4;
pub use crate::robot::pose32::{Pose32, Pose32x8};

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

/// How a joint origin's rotation acts on the parent frame's columns.
#[derive(Debug, Clone, Copy, PartialEq)]
enum OriginRotation {
    /// The identity: the columns are kept.
    Identity,
    /// Every column of the rotation is `±e_k` (the URDF `rpy` of multiples
    /// of π/2, the common case): column `j` of the product is `±` column
    /// `k[j]` of the parent, a copy with no arithmetic.
    SignedPermutation { k: [usize; 3], negate: [bool; 3] },
    /// Any other rotation: the full 3×3 product.
    General,
}

/// A joint's fixed transform in `f32`, classified at load: the FK product
/// `parent · origin` skips the terms whose factor is exactly zero and the
/// multiplications by ±1 (Thomason et al., ICRA 2024, specialize FK to the
/// robot the same way, in generated code; here a small program is read).
/// Entries within 1e-12 of 0 or ±1 (the f64 rounding of `cos(π/2)` and
/// kin) are snapped to them first, far below the f32 resolution of FK.
#[derive(Debug, Clone, Copy)]
struct Origin32 {
    pose: Pose32,
    rotation: OriginRotation,
    /// Which translation components are non-zero.
    shift: [bool; 3],
}

impl Origin32 {
    fn new(iso: &Isometry3<f64>) -> Origin32 {
        let r = iso.rotation.to_rotation_matrix();
        let r = r.matrix();
        let t = iso.translation.vector;
        let snap = |x: f64| {
            if x.abs() < 1e-12 {
                0.0
            } else if (x.abs() - 1.0).abs() < 1e-12 {
                x.signum()
            } else {
                x
            }
        };
        let mut m = Pose32::IDENTITY.m;
        for j in 0..3 {
            for i in 0..3 {
                m[j][i] = snap(r[(i, j)]) as f32;
            }
            m[3][j] = snap(t[j]) as f32;
        }
        let pose = Pose32 { m };
        // Column j is ±e_k when its one non-zero entry is ±1.
        let unit = |j: usize| {
            let col = &m[j][..3];
            let nz: Vec<usize> = (0..3).filter(|&i| col[i] != 0.0).collect();
            match nz[..] {
                [k] if col[k].abs() == 1.0 => Some((k, col[k] < 0.0)),
                _ => None,
            }
        };
        let rotation = match (unit(0), unit(1), unit(2)) {
            (Some((0, false)), Some((1, false)), Some((2, false))) => OriginRotation::Identity,
            (Some(a), Some(b), Some(c)) => OriginRotation::SignedPermutation {
                k: [a.0, b.0, c.0],
                negate: [a.1, b.1, c.1],
            },
            _ => OriginRotation::General,
        };
        Origin32 {
            pose,
            rotation,
            shift: [m[3][0] != 0.0, m[3][1] != 0.0, m[3][2] != 0.0],
        }
    }

    /// `parent · origin`: [`Pose32::mul`] without the zero terms.
    #[inline(always)]
    fn apply(&self, parent: &Pose32) -> Pose32 {
        let mut out = match self.rotation {
            OriginRotation::Identity => *parent,
            OriginRotation::SignedPermutation { k, negate } => {
                let mut out = *parent;
                for j in 0..3 {
                    let col = parent.m[k[j]];
                    out.m[j] = if negate[j] { col.map(|x| -x) } else { col };
                }
                out
            }
            OriginRotation::General => {
                let mut out = parent.mul(&self.pose);
                out.m[3] = parent.m[3];
                out
            }
        };
        for k in 0..3 {
            if self.shift[k] {
                axpy4(&mut out.m[3], &parent.m[k], self.pose.m[3][k]);
            }
        }
        out
    }

    /// [`Origin32::apply`] on 8 lanes, operation for operation.
    #[inline(always)]
    fn apply_x8(&self, parent: &Pose32x8) -> Pose32x8 {
        let mut out = match self.rotation {
            OriginRotation::Identity => *parent,
            OriginRotation::SignedPermutation { k, negate } => {
                let mut out = *parent;
                for j in 0..3 {
                    let col = parent.m[k[j]];
                    out.m[j] = if negate[j] { col.map(|x| -x) } else { col };
                }
                out
            }
            OriginRotation::General => {
                let mut out = parent.mul_shared(&self.pose);
                out.m[3] = parent.m[3];
                out
            }
        };
        for k in 0..3 {
            if self.shift[k] {
                let w = wide::f32x8::splat(self.pose.m[3][k]);
                for i in 0..3 {
                    out.m[3][i] = fmadd8(parent.m[k][i], w, out.m[3][i]);
                }
            }
        }
        out
    }
}

#[derive(Debug, Clone)]
struct Step {
    link: usize,
    parent: usize,
    joint: usize,
    origin32: Origin32,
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
                origin32: Origin32::new(&joint.origin),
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

impl FkPlan {
    /// Writes the root's pose into its slot of `frames` (8 lanes).
    pub(crate) fn set_root_x8(&self, frames: &mut [Pose32x8]) {
        frames[self.root] = if self.root_identity {
            Pose32x8::IDENTITY
        } else {
            self.root32x8
        };
    }

    /// The plan without the steps no link of `keep` (indexed like the
    /// robot's links) depends on: the kept links and their ancestors are
    /// computed as before, the other frames are left as they are. A
    /// collision checker needs only the frames of links with spheres.
    pub(crate) fn pruned(&self, keep: &[bool]) -> FkPlan {
        let mut need = vec![false; self.n_links];
        for (l, n) in need.iter_mut().enumerate() {
            *n = keep.get(l).copied().unwrap_or(false);
        }
        // Children come after their parents: a reverse sweep marks every
        // ancestor of a kept link.
        for st in self.steps.iter().rev() {
            if need[st.link] {
                need[st.parent] = true;
            }
        }
        FkPlan {
            steps: self
                .steps
                .iter()
                .filter(|st| need[st.link])
                .cloned()
                .collect(),
            ..self.clone()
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

/// Columns `(a, b) ← (a·c + b·s, b·c − a·s)`: a rotation about the third axis.
#[inline(always)]
fn mix_columns<const A: usize, const B: usize>(frame: &Pose32, s: f32, c: f32) -> Pose32 {
    let mut p = *frame;
    let (ca, cb) = (frame.m[A], frame.m[B]);
    for k in 0..4 {
        p.m[A][k] = fmadd(ca[k], c, cb[k] * s);
        p.m[B][k] = fmadd(cb[k], c, -(ca[k] * s));
    }
    p
}

/// `frame · M(v)` in f32: the joint frame moved by the joint value.
#[inline(always)]
fn apply_motion(frame: &Pose32, motion: Motion, v: f32) -> Pose32 {
    match motion {
        Motion::Fixed => *frame,
        Motion::RevolvePrincipal { axis, sign } => {
            let (s, c) = crate::math::sin_cos_f32(sign * v);
            // R·R_k(θ) mixes the two columns orthogonal to axis k.
            match axis {
                0 => mix_columns::<1, 2>(frame, s, c),
                1 => mix_columns::<2, 0>(frame, s, c),
                _ => mix_columns::<0, 1>(frame, s, c),
            }
        }
        Motion::Revolve { axis: k } => {
            let (s, c) = crate::math::sin_cos_f32(v);
            let t = 1.0 - c;
            // Rodrigues: R = cI + s[k]× + t k kᵀ, stored by columns.
            let rot = Pose32 {
                m: [
                    [
                        c + t * k[0] * k[0],
                        t * k[1] * k[0] + s * k[2],
                        t * k[2] * k[0] - s * k[1],
                        0.0,
                    ],
                    [
                        t * k[0] * k[1] - s * k[2],
                        c + t * k[1] * k[1],
                        t * k[2] * k[1] + s * k[0],
                        0.0,
                    ],
                    [
                        t * k[0] * k[2] + s * k[1],
                        t * k[1] * k[2] - s * k[0],
                        c + t * k[2] * k[2],
                        0.0,
                    ],
                    [0.0, 0.0, 0.0, 1.0],
                ],
            };
            frame.mul(&rot)
        }
        Motion::Slide { axis: k } => {
            let mut p = *frame;
            for (j, &kj) in k.iter().enumerate() {
                let col = frame.m[j];
                axpy4(&mut p.m[3], &col, v * kj);
            }
            p
        }
    }
}

/// [`apply_motion`] on 8 lanes, operation for operation.
#[inline(always)]
fn apply_motion_x8(frame: &Pose32x8, motion: Motion, v: wide::f32x8) -> Pose32x8 {
    use wide::f32x8;
    let mix = |a: usize, b: usize, s: f32x8, c: f32x8| {
        let mut p = *frame;
        for k in 0..3 {
            p.m[a][k] = fmadd8(frame.m[a][k], c, frame.m[b][k] * s);
            p.m[b][k] = fmadd8(frame.m[b][k], c, -(frame.m[a][k] * s));
        }
        p
    };
    match motion {
        Motion::Fixed => *frame,
        Motion::RevolvePrincipal { axis, sign } => {
            let (s, c) = crate::math::sin_cos_f32x8(f32x8::splat(sign) * v);
            match axis {
                0 => mix(1, 2, s, c),
                1 => mix(2, 0, s, c),
                _ => mix(0, 1, s, c),
            }
        }
        Motion::Revolve { axis: k } => {
            let (s, c) = crate::math::sin_cos_f32x8(v);
            let t = f32x8::ONE - c;
            let kk = k.map(f32x8::splat);
            // The scalar Rodrigues matrix, entry by entry (columns).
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
            let mut out = [[f32x8::ZERO; 3]; 4];
            for (j, col) in out.iter_mut().enumerate().take(3) {
                for (kx, &w) in rot[j].iter().enumerate() {
                    for (c, &m) in col.iter_mut().zip(&frame.m[kx]) {
                        *c = fmadd8(m, w, *c);
                    }
                }
            }
            out[3] = frame.m[3];
            Pose32x8 { m: out }
        }
        Motion::Slide { axis: k } => {
            let mut p = *frame;
            for (j, &kj) in k.iter().enumerate() {
                let w = v * f32x8::splat(kj);
                for i in 0..3 {
                    p.m[3][i] = fmadd8(frame.m[j][i], w, p.m[3][i]);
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
        self.fk32_by(&self.fk, q, frames)
    }

    /// [`Robot::fk32`] by `plan` (this robot's, maybe [`FkPlan::pruned`]).
    #[inline]
    pub(crate) fn fk32_by(&self, plan: &FkPlan, q: &[f32], frames: &mut [Pose32]) {
        debug_assert_eq!(q.len(), self.dof());
        debug_assert_eq!(frames.len(), plan.n_links);
        frames[plan.root] = if plan.root_identity {
            Pose32::IDENTITY
        } else {
            plan.root32
        };
        for s in &plan.steps {
            let v = value32(&s.source, q);
            let joint_frame = s.origin32.apply(&frames[s.parent]);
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
        self.fk32x8_by(&self.fk, q, frames)
    }

    /// [`Robot::fk32x8`] by `plan` (this robot's, maybe [`FkPlan::pruned`]).
    #[inline]
    pub(crate) fn fk32x8_by(&self, plan: &FkPlan, q: &[wide::f32x8], frames: &mut [Pose32x8]) {
        plan.set_root_x8(frames);
        self.fk32x8_steps(plan, q, frames);
    }

    /// [`Robot::fk32x8_by`] but for the root frame, which `frames` holds
    /// already ([`FkPlan::set_root_x8`]: it never changes, and writing its
    /// 384 bytes was a tenth of an 8-lane FK of the Panda).
    #[inline]
    pub(crate) fn fk32x8_steps(&self, plan: &FkPlan, q: &[wide::f32x8], frames: &mut [Pose32x8]) {
        debug_assert_eq!(q.len(), self.dof());
        debug_assert_eq!(frames.len(), plan.n_links);
        for s in &plan.steps {
            let v = match s.source.index {
                Some(i) => {
                    wide::f32x8::splat(s.source.scale as f32) * q[i]
                        + wide::f32x8::splat(s.source.offset as f32)
                }
                None => wide::f32x8::splat(s.source.offset as f32),
            };
            let joint_frame = s.origin32.apply_x8(&frames[s.parent]);
            frames[s.link] = apply_motion_x8(&joint_frame, s.motion, v);
        }
    }

    /// World pose of one link at `q` (allocates a frame buffer; use [`Robot::fk`] in loops).
    pub fn link_pose(&self, q: &[f64], link: usize) -> Result<Isometry3<f64>> {
        if link >= self.links.len() {
            return Err(Error::IndexOutOfRange {
                what: "link index".into(),
                index: link,
                len: self.links.len(),
                of: format!("robot '{}' (links)", self.name),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A pruned plan computes the kept links and their ancestors exactly
    /// as the full plan, in both forms, and leaves the other frames alone.
    #[test]
    fn pruned_plans_compute_the_kept_links_and_their_ancestors() {
        let r = Robot::from_urdf_file(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/robots/panda/panda.urdf"
        ))
        .unwrap();
        let n = r.links().len();
        let l4 = r.link_index("panda_link4").unwrap();
        let mut keep = vec![false; n];
        keep[l4] = true;
        let plan = r.fk.pruned(&keep);
        let q = [0.3f32, -0.5, 0.2, -1.9, 0.4, 1.3, -0.6];
        let (mut full, mut part) = (r.new_frames32(), r.new_frames32());
        r.fk32(&q, &mut full);
        r.fk32_by(&plan, &q, &mut part);
        let q8: Vec<wide::f32x8> = q.iter().map(|&v| wide::f32x8::splat(v)).collect();
        let mut part8 = vec![Pose32x8::IDENTITY; n];
        r.fk32x8_by(&plan, &q8, &mut part8);
        let mut l = l4;
        let mut kept = vec![false; n];
        loop {
            kept[l] = true;
            match r.links()[l].parent_joint {
                Some(j) => l = r.joints()[j].parent,
                None => break,
            }
        }
        for l in 0..n {
            if kept[l] {
                assert_eq!(part[l], full[l], "{}", r.links()[l].name);
                assert_eq!(part8[l].lane(3), full[l], "{}", r.links()[l].name);
            } else {
                assert_eq!(
                    part[l],
                    Pose32::IDENTITY,
                    "{} was computed",
                    r.links()[l].name
                );
            }
        }
        assert!(kept.iter().filter(|&&k| k).count() < n);
    }
    use crate::math::pose_rpy;
    use std::f64::consts::FRAC_PI_2;

    /// A parent pose with no zero entries.
    fn parent() -> Pose32 {
        Pose32::from_isometry(&pose_rpy([0.3, -0.7, 1.1], [0.4, -1.2, 2.5]))
    }

    fn assert_same(a: &Pose32, b: &Pose32) {
        for j in 0..4 {
            for i in 0..3 {
                // == so that −0 and +0 agree (a skipped zero term keeps the sign).
                assert!(
                    a.m[j][i] == b.m[j][i],
                    "({i},{j}): {} vs {}",
                    a.m[j][i],
                    b.m[j][i]
                );
            }
        }
    }

    #[test]
    fn origins_are_classified_and_their_products_are_the_full_product() {
        let cases = [
            ([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], OriginRotation::Identity),
            ([0.0, 0.0, 0.333], [0.0, 0.0, 0.0], OriginRotation::Identity),
            (
                [0.0, -0.316, 0.0],
                [FRAC_PI_2, 0.0, 0.0],
                OriginRotation::SignedPermutation {
                    k: [0, 2, 1],
                    negate: [false, false, true],
                },
            ),
            (
                [0.0825, 0.0, 0.0],
                [-FRAC_PI_2, 0.0, FRAC_PI_2],
                OriginRotation::SignedPermutation {
                    k: [1, 2, 0],
                    negate: [false, true, true],
                },
            ),
            ([0.1, 0.2, 0.3], [0.0, 0.0, -0.785], OriginRotation::General),
        ];
        let p = parent();
        let p8 = Pose32x8::splat(&p);
        for (xyz, rpy, kind) in cases {
            let o = Origin32::new(&pose_rpy(xyz, rpy));
            assert_eq!(o.rotation, kind, "rpy {rpy:?}");
            assert_eq!(o.shift, xyz.map(|v| v != 0.0));
            let full = p.mul(&o.pose);
            assert_same(&o.apply(&p), &full);
            for lane in 0..8 {
                assert_same(&o.apply_x8(&p8).lane(lane), &full);
            }
        }
    }
}
