//! The robot model: links, joints, limits, the link tree and the active chain.
//!
//! A [`Robot`] is built once (usually from URDF, see [`Robot::from_urdf_file`])
//! and is read-only afterwards, so one instance can be shared by every planner
//! thread (`Robot: Send + Sync`). Forward kinematics writes into buffers the
//! caller owns (see [`crate::robot::kinematics`]).
//!
//! Conventions (URDF): a joint's `origin` places the joint frame in the parent
//! link frame; the child link frame equals the joint frame moved by the joint
//! value about (revolute/continuous) or along (prismatic) the joint `axis`,
//! which is expressed in the joint frame. Units: metres, radians.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Unit, Vector3};

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis within `[lower, upper]`.
    Revolute,
    /// Rotation about the axis without position limits (wraps at ±π).
    Continuous,
    /// Translation along the axis within `[lower, upper]`.
    Prismatic,
    /// No motion; the joint only places the child frame.
    Fixed,
}

impl JointKind {
    /// `true` for the kinds that carry a joint value.
    pub fn is_movable(self) -> bool {
        !matches!(self, JointKind::Fixed)
    }

    /// The URDF spelling of the kind.
    pub fn as_str(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
            JointKind::Fixed => "fixed",
        }
    }
}

/// Joint limits from the URDF `<limit>` element (radians or metres, per second).
///
/// A continuous joint has `lower = -π`, `upper = π` here (its values wrap).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lowest position (rad or m).
    pub lower: f64,
    /// Highest position (rad or m).
    pub upper: f64,
    /// Largest speed (rad/s or m/s); `f64::INFINITY` when the URDF gives none.
    pub velocity: f64,
    /// Largest effort (N·m or N); `f64::INFINITY` when the URDF gives none.
    pub effort: f64,
}

/// A joint that copies another: `value = multiplier · value(joint) + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// Index (into [`Robot::joints`]) of the joint followed.
    pub joint: usize,
    /// Scale applied to the followed joint's value.
    pub multiplier: f64,
    /// Offset added afterwards.
    pub offset: f64,
}

/// One joint of the robot.
#[derive(Debug, Clone)]
pub struct Joint {
    /// Name as in the URDF.
    pub name: String,
    /// How it moves.
    pub kind: JointKind,
    /// Index of the parent link.
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// Pose of the joint frame in the parent link frame.
    pub origin: Isometry3<f64>,
    /// Unit axis in the joint frame (meaningless for fixed joints).
    pub axis: Unit<Vector3<f64>>,
    /// Position, velocity and effort limits.
    pub limits: Limits,
    /// Set when this joint mimics another.
    pub mimic: Option<Mimic>,
}

/// A geometric primitive or mesh attached to a link.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A box with full edge lengths `size` (m), centred on its origin.
    Box {
        /// Full edge lengths along x, y, z (m).
        size: [f64; 3],
    },
    /// A sphere centred on its origin.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A cylinder along the local z axis, centred on its origin.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Full length (m).
        length: f64,
    },
    /// A capsule along the local z axis: a cylinder of `length` capped by two hemispheres.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length of the cylindrical part (m).
        length: f64,
    },
    /// A triangle mesh file (STL/OBJ/DAE), scaled per axis.
    Mesh {
        /// The file name as written in the URDF (`package://…`, relative or absolute).
        uri: String,
        /// Scale per axis.
        scale: [f64; 3],
    },
}

/// A shape placed in a link frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Geometry {
    /// Pose of the shape in the link frame.
    pub origin: Isometry3<f64>,
    /// The shape.
    pub shape: Shape,
}

/// One link of the robot.
#[derive(Debug, Clone)]
pub struct Link {
    /// Name as in the URDF.
    pub name: String,
    /// The joint whose child this link is (`None` for the root).
    pub parent_joint: Option<usize>,
    /// Joints whose parent this link is.
    pub child_joints: Vec<usize>,
    /// Collision geometry in the link frame.
    pub collision: Vec<Geometry>,
    /// Visual geometry in the link frame.
    pub visual: Vec<Geometry>,
}

/// Where a joint's value comes from during forward kinematics:
/// `value = scale · q[index] + offset`, or just `offset` without an index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ValueSource {
    pub index: Option<usize>,
    pub scale: f64,
    pub offset: f64,
}

/// The joints planned for: a serial chain from `base` to `tip`, or a planning
/// group of the link tree (several chains, overlapping chains, joint lists).
///
/// For a chain, `tips == [tip]`. For a group (see
/// [`crate::robot::srdf::Srdf::group_joints`]) `joints` and `active` are in
/// group order, `tips` lists every tip link and `tip` is the first of them.
#[derive(Debug, Clone)]
pub struct Chain {
    /// Index of the base link.
    pub base: usize,
    /// Index of the tip (end-effector) link: the first of `tips`.
    pub tip: usize,
    /// All joints from base to tip, in order (fixed ones included).
    pub joints: Vec<usize>,
    /// The active joints (movable, not mimic) in chain order: one configuration value each.
    pub active: Vec<usize>,
    /// Every tip link (one for a chain).
    pub tips: Vec<usize>,
    /// The SRDF group name, when the joints come from one.
    pub group: Option<String>,
}

/// A robot: its link tree, joints and selected chain. Read-only and `Sync`.
#[derive(Debug, Clone)]
pub struct Robot {
    pub(crate) name: String,
    pub(crate) source: String,
    pub(crate) base_dir: PathBuf,
    pub(crate) mesh_search: Vec<PathBuf>,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) root: usize,
    /// Links in topological order (root first); every link after its parent.
    pub(crate) order: Vec<usize>,
    pub(crate) chain: Chain,
    /// Joint value sources, indexed like `joints`.
    pub(crate) sources: Vec<ValueSource>,
    /// Positions of movable joints that are not active (index = joint), used
    /// for off-chain joints; 0 clamped into the limits unless set.
    pub(crate) held: Vec<f64>,
    /// World pose of the root link (a virtual joint's pose; identity by default).
    pub(crate) root_pose: Isometry3<f64>,
    pub(crate) fk: crate::robot::kinematics::FkPlan,
}

impl Robot {
    /// The robot's name (URDF `<robot name>`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The file it was loaded from, or `<string>`.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Folder that relative mesh paths are resolved against.
    pub fn base_dir(&self) -> &Path {
        &self.base_dir
    }

    /// All links, in URDF order.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// All joints, in URDF order.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Index of the root link (the world frame of FK).
    pub fn root(&self) -> usize {
        self.root
    }

    /// Links in topological order (each after its parent).
    pub fn link_order(&self) -> &[usize] {
        &self.order
    }

    /// The selected chain.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// Number of active joints = length of a configuration `q`.
    pub fn dof(&self) -> usize {
        self.chain.active.len()
    }

    /// Active joints, in chain order.
    pub fn active_joints(&self) -> impl ExactSizeIterator<Item = &Joint> + '_ {
        self.chain.active.iter().map(move |&j| &self.joints[j])
    }

    /// Names of the active joints, in chain order.
    pub fn joint_names(&self) -> Vec<String> {
        self.active_joints().map(|j| j.name.clone()).collect()
    }

    /// Position limits `(lower, upper)` of the active joints.
    pub fn position_limits(&self) -> Vec<(f64, f64)> {
        self.active_joints()
            .map(|j| (j.limits.lower, j.limits.upper))
            .collect()
    }

    /// Velocity limits of the active joints (rad/s or m/s).
    pub fn velocity_limits(&self) -> Vec<f64> {
        self.active_joints().map(|j| j.limits.velocity).collect()
    }

    /// Index of a link by name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Index of a joint by name.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Index of a link by name, or [`crate::Error::UnknownLink`].
    pub fn require_link(&self, name: &str, role: &'static str) -> crate::Result<usize> {
        self.link_index(name)
            .ok_or_else(|| crate::Error::UnknownLink {
                file: self.source.clone(),
                role,
                link: name.to_string(),
            })
    }

    /// Position of a joint during FK given the configuration `q` (active joints).
    ///
    /// Active joints read `q`; mimic joints follow their leader; other movable
    /// joints sit at their held position (see [`Robot::with_held_position`]).
    pub fn joint_value(&self, joint: usize, q: &[f64]) -> f64 {
        let s = self.sources[joint];
        match s.index {
            Some(i) => s.scale * q[i] + s.offset,
            None => s.offset,
        }
    }

    /// A copy of this robot in which the movable, non-active joint `name`
    /// (e.g. a gripper finger off the arm chain) is held at `value`.
    pub fn with_held_position(self, name: &str, value: f64) -> crate::Result<Robot> {
        self.with_held_positions(&[(name.to_string(), value)])
    }

    /// A copy of this robot with several non-active joints held at once
    /// (`(name, value)` pairs; see [`Robot::with_held_position`]). Values
    /// must be finite and within ±[`crate::fileio::MAX_MAGNITUDE`]; they need
    /// not lie within the joint's limits (MoveIt start states often hold
    /// grippers outside them).
    pub fn with_held_positions(mut self, values: &[(String, f64)]) -> crate::Result<Robot> {
        for (name, value) in values {
            let j = self.joint_index(name).ok_or_else(|| {
                crate::Error::unknown_name(
                    format!("robot '{}'", self.name),
                    "held joint",
                    name,
                    self.joints.iter().map(|j| j.name.as_str()),
                )
            })?;
            if !value.is_finite() {
                return Err(crate::Error::NonFiniteJoint {
                    joint: name.clone(),
                    value: *value,
                });
            }
            if value.abs() > crate::fileio::MAX_MAGNITUDE {
                return Err(crate::Error::InvalidArgument {
                    what: format!("held position of joint '{name}'"),
                    value: value.to_string(),
                    reason: format!(
                        "outside the accepted range (|value| <= {} rad or m): the link poses beyond it would overflow",
                        crate::fileio::MAX_MAGNITUDE
                    ),
                });
            }
            if self.chain.active.contains(&j) {
                return Err(crate::Error::InvalidArgument {
                    what: "held joint".into(),
                    value: name.clone(),
                    reason: "it is an active joint; its value comes from q".into(),
                });
            }
            self.held[j] = *value;
        }
        self.sources = crate::robot::urdf::resolve_sources(&self.joints, &self.chain, &self.held);
        self.fk = crate::robot::kinematics::FkPlan::new(&self);
        Ok(self)
    }

    /// Held position of joint `j` (index into [`Robot::joints`]) when it is not active.
    pub fn held_position(&self, j: usize) -> f64 {
        self.held[j]
    }

    /// A copy of this robot whose root link sits at `pose` in the world
    /// (an SRDF virtual joint's pose: a mobile base, a floating base).
    pub fn with_root_pose(mut self, pose: Isometry3<f64>) -> crate::Result<Robot> {
        let t = pose.translation.vector;
        let r = pose.rotation.coords;
        if !(t.iter().all(|v| v.is_finite()) && r.iter().all(|v| v.is_finite())) {
            return Err(crate::Error::InvalidArgument {
                what: "root pose".into(),
                value: format!("{pose:?}"),
                reason: "expected finite numbers".into(),
            });
        }
        self.root_pose = pose;
        self.fk = crate::robot::kinematics::FkPlan::new(&self);
        Ok(self)
    }

    /// World pose of the root link.
    pub fn root_pose(&self) -> &Isometry3<f64> {
        &self.root_pose
    }

    /// `true` when link `a` is a proper ancestor of link `b`.
    pub fn is_ancestor(&self, a: usize, b: usize) -> bool {
        let mut l = b;
        while let Some(j) = self.links[l].parent_joint {
            l = self.joints[j].parent;
            if l == a {
                return true;
            }
        }
        false
    }

    /// The joints from link `base` down to link `tip`, in order (empty when
    /// `base` is not an ancestor of `tip`).
    pub fn joints_between(&self, base: usize, tip: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut l = tip;
        while l != base {
            match self.links[l].parent_joint {
                Some(j) => {
                    path.push(j);
                    l = self.joints[j].parent;
                }
                None => return Vec::new(),
            }
        }
        path.reverse();
        path
    }

    /// `true` when link `l` moves with some active joint (an active joint,
    /// or a mimic of one, lies between the root and `l`).
    pub fn link_moves(&self, l: usize) -> bool {
        let mut l = l;
        while let Some(j) = self.links[l].parent_joint {
            if self.joints[j].kind.is_movable() && self.sources[j].index.is_some() {
                return true;
            }
            l = self.joints[j].parent;
        }
        false
    }

    /// The tip links of the planned joints (one for a chain).
    pub fn tips(&self) -> &[usize] {
        &self.chain.tips
    }

    /// The SRDF group planned for, when the joints come from one.
    pub fn group_name(&self) -> Option<&str> {
        self.chain.group.as_deref()
    }

    /// Adds folders searched for `package://` and relative mesh paths.
    pub fn with_mesh_search_path(mut self, dirs: impl IntoIterator<Item = PathBuf>) -> Robot {
        self.mesh_search.extend(dirs);
        self
    }

    /// Resolves a mesh URI of `link` to an existing file.
    ///
    /// `package://pkg/rest` is looked up as `DIR/pkg/rest` and `DIR/rest` for
    /// the URDF's folder, its ancestors and the search path; `file://` and
    /// absolute paths are taken as they are; relative paths are resolved
    /// against the URDF's folder, then the search path.
    pub fn resolve_mesh(&self, link: &str, uri: &str) -> crate::Result<PathBuf> {
        let mut candidates: Vec<PathBuf> = Vec::new();
        let mut roots: Vec<PathBuf> = Vec::new();
        roots.push(self.base_dir.clone());
        roots.extend(self.mesh_search.iter().cloned());
        if let Some(rest) = uri.strip_prefix("package://") {
            let (pkg, tail) = rest.split_once('/').unwrap_or((rest, ""));
            let mut dirs: Vec<PathBuf> = self.base_dir.ancestors().map(Path::to_path_buf).collect();
            dirs.extend(self.mesh_search.iter().cloned());
            for d in dirs {
                candidates.push(d.join(pkg).join(tail));
                if d.file_name().map(|n| n == pkg).unwrap_or(false) {
                    candidates.push(d.join(tail));
                }
            }
            candidates.push(self.base_dir.join(tail));
        } else if let Some(p) = uri.strip_prefix("file://") {
            candidates.push(PathBuf::from(p));
        } else if Path::new(uri).is_absolute() {
            candidates.push(PathBuf::from(uri));
        } else {
            for r in &roots {
                candidates.push(r.join(uri));
            }
        }
        for c in &candidates {
            if c.is_file() {
                return Ok(c.clone());
            }
            if c.exists() {
                // A directory or a device by that name: say so, not "not found".
                crate::fileio::check_input_file(c).map_err(|e| match e {
                    crate::Error::Format { file, message } => crate::Error::Format {
                        file,
                        message: format!("mesh '{uri}' of link '{link}' {message}"),
                    },
                    other => other,
                })?;
            }
        }
        Err(crate::Error::MeshNotFound {
            link: link.to_string(),
            uri: uri.to_string(),
            searched: candidates,
        })
    }
}

impl Shape {
    /// `true` when point `p` (in the shape's own frame) lies inside the
    /// primitive, grown by `tol` metres. Meshes have no interior here: `false`.
    pub fn contains_local(&self, p: [f64; 3], tol: f64) -> bool {
        match *self {
            Shape::Box { size } => (0..3).all(|k| p[k].abs() <= size[k] / 2.0 + tol),
            Shape::Sphere { radius } => {
                (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() <= radius + tol
            }
            Shape::Cylinder { radius, length } => {
                p[2].abs() <= length / 2.0 + tol && p[0].hypot(p[1]) <= radius + tol
            }
            Shape::Capsule { radius, length } => {
                let z = p[2].clamp(-length / 2.0, length / 2.0);
                (p[0] * p[0] + p[1] * p[1] + (p[2] - z) * (p[2] - z)).sqrt() <= radius + tol
            }
            Shape::Mesh { .. } => false,
        }
    }
}

impl Geometry {
    /// `true` when point `p` (in the link frame) lies inside this primitive grown by `tol`.
    pub fn contains(&self, p: &nalgebra::Point3<f64>, tol: f64) -> bool {
        let l = self.origin.inverse_transform_point(p);
        self.shape.contains_local([l.x, l.y, l.z], tol)
    }
}
