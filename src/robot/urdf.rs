//! URDF → [`Robot`]: parsing with `urdf-rs`, then validation and chain selection.
//!
//! Validation rejects, each with its own [`Error`] variant naming the element:
//! unknown parent/child links, several roots, cycles, duplicate names,
//! `lower > upper`, NaN/∞ in origins, axes and limits, zero axes, unsupported
//! joint types (`floating`, `planar`, `spherical`), bad mimic targets and
//! unknown `base_link` / `tip_link`.
//!
//! Chain selection: with neither link given, the chain runs from the root to
//! the leaf reached through the most active (movable, non-mimic) joints; ties
//! go to the most joints in all, then to the first leaf in URDF order.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::error::{Error, Result};
use crate::robot::kinematics::FkPlan;
use crate::robot::model::{
    Chain, Geometry, Joint, JointKind, Limits, Link, Mimic, Robot, Shape, ValueSource,
};
use crate::robot::srdf::Srdf;

/// Which chain of the link tree to plan for.
#[derive(Debug, Clone, Default)]
pub struct ChainSpec {
    /// First link of the chain (default: the root).
    pub base_link: Option<String>,
    /// Last link of the chain (default: the end of the longest chain).
    pub tip_link: Option<String>,
}

impl ChainSpec {
    /// A chain from `base` to `tip`.
    pub fn new(base: impl Into<String>, tip: impl Into<String>) -> Self {
        ChainSpec {
            base_link: Some(base.into()),
            tip_link: Some(tip.into()),
        }
    }

    /// A chain from the root to `tip`.
    pub fn to_tip(tip: impl Into<String>) -> Self {
        ChainSpec {
            base_link: None,
            tip_link: Some(tip.into()),
        }
    }
}

impl Robot {
    /// Loads a URDF file with the default chain (see the module docs).
    ///
    /// ```
    /// let panda = armplan::Robot::from_urdf_file("robots/panda/panda.urdf").unwrap();
    /// assert_eq!(panda.dof(), 7);
    /// ```
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Robot> {
        Self::from_urdf_file_with(path, &ChainSpec::default())
    }

    /// Loads a URDF file and selects the chain `spec`.
    pub fn from_urdf_file_with(path: impl AsRef<Path>, spec: &ChainSpec) -> Result<Robot> {
        let path = path.as_ref();
        let text = crate::fileio::read_text(path)?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        build(&text, &path.display().to_string(), base, spec)
    }

    /// Parses URDF text; relative mesh paths resolve against `base_dir`.
    pub fn from_urdf_str(text: &str, base_dir: impl AsRef<Path>) -> Result<Robot> {
        Self::from_urdf_str_with(text, base_dir, &ChainSpec::default())
    }

    /// Parses URDF text and selects the chain `spec`.
    pub fn from_urdf_str_with(
        text: &str,
        base_dir: impl AsRef<Path>,
        spec: &ChainSpec,
    ) -> Result<Robot> {
        build(text, "<string>", base_dir.as_ref().to_path_buf(), spec)
    }

    /// The same robot description planning for SRDF group `name` (any group:
    /// a chain, several chains, overlapping chains, joint or link lists;
    /// see [`Srdf::group_joints`]). Joints outside the group are held at their
    /// default positions (0 clamped into the limits) until set with
    /// [`Robot::with_held_positions`].
    ///
    /// ```
    /// let panda = armplan::Robot::from_urdf_file("robots/panda/panda.urdf")?;
    /// let srdf = armplan::robot::Srdf::load("robots/panda/panda.srdf")?;
    /// # if srdf.groups.is_empty() { return Ok(()); }
    /// let name = srdf.groups[0].name.clone();
    /// let arm = panda.with_group(&srdf, &name)?;
    /// assert_eq!(arm.group_name(), Some(name.as_str()));
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub fn with_group(&self, srdf: &Srdf, name: &str) -> Result<Robot> {
        let g = srdf.group_joints(self, name)?;
        if g.active.is_empty() {
            return Err(Error::Format {
                file: srdf.file.clone(),
                message: format!(
                    "group '{name}' has no movable joint of robot '{}' to plan for (its joints are fixed, mimic or passive)",
                    self.name
                ),
            });
        }
        let mut r = self.clone();
        r.chain = Chain {
            base: g.base,
            tip: g.tips.first().copied().unwrap_or(g.base),
            joints: g.joints,
            active: g.active,
            tips: g.tips,
            group: Some(g.name),
        };
        r.held = default_held(&r.joints);
        r.sources = resolve_sources(&r.joints, &r.chain, &r.held);
        r.fk = FkPlan::new(&r);
        Ok(r)
    }

    /// The same robot planning for every movable, non-mimic joint of the tree
    /// (URDF order): what collision sampling over the whole robot uses.
    pub fn with_all_joints(&self) -> Robot {
        let mut r = self.clone();
        let active: Vec<usize> = (0..r.joints.len())
            .filter(|&j| is_active(&r.joints[j]))
            .collect();
        let leaves: Vec<usize> = (0..r.links.len())
            .filter(|&l| r.links[l].child_joints.is_empty())
            .collect();
        r.chain = Chain {
            base: r.root,
            tip: leaves.first().copied().unwrap_or(r.root),
            joints: (0..r.joints.len()).collect(),
            active,
            tips: leaves,
            group: None,
        };
        r.sources = resolve_sources(&r.joints, &r.chain, &r.held);
        r.fk = FkPlan::new(&r);
        r
    }

    /// The same robot description with another chain selected.
    pub fn with_chain(&self, spec: &ChainSpec) -> Result<Robot> {
        let mut r = self.clone();
        r.chain = select_chain(&r.source, &r.links, &r.joints, r.root, spec)?;
        r.held = default_held(&r.joints);
        r.sources = resolve_sources(&r.joints, &r.chain, &r.held);
        r.fk = FkPlan::new(&r);
        Ok(r)
    }
}

fn finite3(file: &str, element: &str, field: &str, v: [f64; 3]) -> Result<()> {
    for x in v {
        crate::fileio::check_magnitude(file, element, field, x)?;
    }
    Ok(())
}

/// Most joints a URDF may have (the largest robots we know have ~100).
pub const MAX_JOINTS: usize = 1024;

/// Deepest XML nesting accepted in a URDF (URDF itself needs about 6).
pub const MAX_XML_DEPTH: usize = 64;

/// Checks done on the XML before `urdf-rs` reads it: nesting depth (its
/// recursive reader would overflow the stack on deeply nested input), the
/// joint count, and a `<limit>` on every revolute and prismatic joint (the
/// URDF spec requires one; `urdf-rs` would silently lock the joint at 0).
fn prevalidate(text: &str, file: &str) -> Result<()> {
    let bad = |message: String| Error::UrdfParse {
        file: file.into(),
        message,
    };
    let opts = roxmltree::ParsingOptions {
        allow_dtd: false,
        nodes_limit: 4_000_000,
        ..Default::default()
    };
    let doc =
        roxmltree::Document::parse_with_options(text, opts).map_err(|e| bad(e.to_string()))?;
    // Depth of every node from its parent's (document order visits parents
    // first), without recursion.
    let n = doc.descendants().count();
    let mut depth = vec![0u32; n + 1];
    for node in doc.descendants() {
        let d = node.parent().map_or(0, |p| depth[p.id().get_usize()] + 1);
        depth[node.id().get_usize()] = d;
        if node.is_element() && d as usize > MAX_XML_DEPTH {
            let row = doc.text_pos_at(node.range().start).row;
            return Err(bad(format!(
                "line {row}: XML nested more than {MAX_XML_DEPTH} elements deep"
            )));
        }
    }
    let root = doc.root_element();
    let joints: Vec<_> = root
        .children()
        .filter(|n| n.has_tag_name("joint"))
        .collect();
    if joints.len() > MAX_JOINTS {
        return Err(bad(format!(
            "{} joints, more than the {MAX_JOINTS} accepted",
            joints.len()
        )));
    }
    for j in joints {
        let kind = j.attribute("type").unwrap_or("");
        if matches!(kind, "revolute" | "prismatic")
            && !j.children().any(|c| c.has_tag_name("limit"))
        {
            let row = doc.text_pos_at(j.range().start).row;
            return Err(bad(format!(
                "line {row}: {kind} joint '{}' has no <limit> (the URDF spec requires lower, upper, effort and velocity for it)",
                j.attribute("name").unwrap_or("?")
            )));
        }
    }
    Ok(())
}

fn finite(file: &str, element: &str, field: &str, x: f64) -> Result<()> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(Error::NonFinite {
            file: file.into(),
            element: element.into(),
            field: field.into(),
            value: x,
        })
    }
}

/// Converts a URDF pose (xyz + fixed-axis rpy) to an isometry.
pub fn pose_to_isometry(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

fn pose(file: &str, element: &str, p: &urdf_rs::Pose) -> Result<Isometry3<f64>> {
    finite3(file, element, "origin xyz", p.xyz.0)?;
    finite3(file, element, "origin rpy", p.rpy.0)?;
    Ok(pose_to_isometry(p.xyz.0, p.rpy.0))
}

fn geometry(
    file: &str,
    element: &str,
    origin: &urdf_rs::Pose,
    g: &urdf_rs::Geometry,
) -> Result<Geometry> {
    let origin = pose(file, element, origin)?;
    let positive = |field: &str, v: f64| -> Result<()> {
        crate::fileio::check_magnitude(file, element, field, v)?;
        if v < 0.0 {
            return Err(Error::Format {
                file: file.into(),
                message: format!("{element}: {field} is {v}, expected ≥ 0"),
            });
        }
        Ok(())
    };
    let shape = match g {
        urdf_rs::Geometry::Box { size } => {
            for v in size.0 {
                positive("box size", v)?;
            }
            Shape::Box { size: size.0 }
        }
        urdf_rs::Geometry::Sphere { radius } => {
            positive("sphere radius", *radius)?;
            Shape::Sphere { radius: *radius }
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            positive("cylinder radius", *radius)?;
            positive("cylinder length", *length)?;
            Shape::Cylinder {
                radius: *radius,
                length: *length,
            }
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            positive("capsule radius", *radius)?;
            positive("capsule length", *length)?;
            Shape::Capsule {
                radius: *radius,
                length: *length,
            }
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.as_ref().map(|s| s.0).unwrap_or([1.0; 3]);
            finite3(file, element, "mesh scale", scale)?;
            Shape::Mesh {
                uri: filename.clone(),
                scale,
            }
        }
    };
    Ok(Geometry { origin, shape })
}

fn build(text: &str, file: &str, base_dir: PathBuf, spec: &ChainSpec) -> Result<Robot> {
    prevalidate(text, file)?;
    let urdf = urdf_rs::read_from_string(text).map_err(|e| Error::UrdfParse {
        file: file.into(),
        message: e.to_string(),
    })?;

    // Links.
    let mut link_ix: HashMap<&str, usize> = HashMap::new();
    let mut links = Vec::with_capacity(urdf.links.len());
    for (i, l) in urdf.links.iter().enumerate() {
        if link_ix.insert(l.name.as_str(), i).is_some() {
            return Err(Error::DuplicateName {
                file: file.into(),
                kind: "link",
                name: l.name.clone(),
            });
        }
        let el = format!("link '{}'", l.name);
        let collision = l
            .collision
            .iter()
            .map(|c| geometry(file, &format!("{el} collision"), &c.origin, &c.geometry))
            .collect::<Result<Vec<_>>>()?;
        let visual = l
            .visual
            .iter()
            .map(|v| geometry(file, &format!("{el} visual"), &v.origin, &v.geometry))
            .collect::<Result<Vec<_>>>()?;
        links.push(Link {
            name: l.name.clone(),
            parent_joint: None,
            child_joints: Vec::new(),
            collision,
            visual,
        });
    }
    if links.is_empty() {
        return Err(Error::UrdfParse {
            file: file.into(),
            message: "the robot has no links".into(),
        });
    }

    // Joints.
    let mut joint_names: HashMap<&str, usize> = HashMap::new();
    let mut joints = Vec::with_capacity(urdf.joints.len());
    for (i, j) in urdf.joints.iter().enumerate() {
        if joint_names.insert(j.name.as_str(), i).is_some() {
            return Err(Error::DuplicateName {
                file: file.into(),
                kind: "joint",
                name: j.name.clone(),
            });
        }
        let el = format!("joint '{}'", j.name);
        let kind = match j.joint_type {
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            ref other => {
                return Err(Error::UnsupportedJoint {
                    file: file.into(),
                    joint: j.name.clone(),
                    kind: format!("{other:?}").to_lowercase(),
                })
            }
        };
        let lookup = |name: &str, role: &'static str| {
            link_ix
                .get(name)
                .copied()
                .ok_or_else(|| Error::UnknownJointLink {
                    file: file.into(),
                    joint: j.name.clone(),
                    role,
                    link: name.into(),
                })
        };
        let parent = lookup(&j.parent.link, "parent")?;
        let child = lookup(&j.child.link, "child")?;
        let origin = pose(file, &el, &j.origin)?;
        let raw = j.axis.xyz.0;
        for x in raw {
            finite(file, &el, "axis xyz", x)?;
        }
        // Scale by the largest component first: `0 1e308 1e308` has a norm
        // that overflows, but its direction is (0, 1, 1)/√2.
        let big = raw.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let a = if big > 0.0 {
            Vector3::from(raw) / big
        } else {
            Vector3::zeros()
        };
        let axis = if kind.is_movable() {
            if big == 0.0 || a.norm() < 1e-12 {
                return Err(Error::ZeroAxis {
                    file: file.into(),
                    joint: j.name.clone(),
                    axis: j.axis.xyz.0,
                });
            }
            Unit::new_normalize(a)
        } else {
            Unit::try_new(a, 1e-12).unwrap_or_else(Vector3::x_axis)
        };
        let lim = &j.limit;
        let limits = match kind {
            JointKind::Revolute | JointKind::Prismatic => {
                crate::fileio::check_magnitude(file, &el, "limit lower", lim.lower)?;
                crate::fileio::check_magnitude(file, &el, "limit upper", lim.upper)?;
                if lim.lower > lim.upper {
                    return Err(Error::InvalidLimits {
                        file: file.into(),
                        joint: j.name.clone(),
                        lower: lim.lower,
                        upper: lim.upper,
                    });
                }
                Limits {
                    lower: lim.lower,
                    upper: lim.upper,
                    velocity: lim.velocity,
                    effort: lim.effort,
                }
            }
            JointKind::Continuous => Limits {
                lower: -std::f64::consts::PI,
                upper: std::f64::consts::PI,
                velocity: lim.velocity,
                effort: lim.effort,
            },
            JointKind::Fixed => Limits {
                lower: 0.0,
                upper: 0.0,
                velocity: 0.0,
                effort: 0.0,
            },
        };
        if kind.is_movable() {
            for (field, v) in [
                ("limit velocity", limits.velocity),
                ("limit effort", limits.effort),
            ] {
                if v.is_nan() || v < 0.0 {
                    return Err(Error::NonFinite {
                        file: file.into(),
                        element: el.clone(),
                        field: field.into(),
                        value: v,
                    });
                }
            }
        }
        let limits = Limits {
            // URDF: velocity/effort 0 on a movable joint means "not given".
            velocity: if kind.is_movable() && limits.velocity == 0.0 {
                f64::INFINITY
            } else {
                limits.velocity
            },
            effort: if kind.is_movable() && limits.effort == 0.0 {
                f64::INFINITY
            } else {
                limits.effort
            },
            ..limits
        };
        joints.push(Joint {
            name: j.name.clone(),
            kind,
            parent,
            child,
            origin,
            axis,
            limits,
            mimic: None,
        });
    }

    // Mimic joints.
    for (i, j) in urdf.joints.iter().enumerate() {
        if let Some(m) = &j.mimic {
            let bad = |reason| Error::BadMimic {
                file: file.into(),
                joint: j.name.clone(),
                target: m.joint.clone(),
                reason,
            };
            let target = *joint_names
                .get(m.joint.as_str())
                .ok_or_else(|| bad("which the URDF does not define"))?;
            if target == i {
                return Err(bad("itself"));
            }
            if !joints[i].kind.is_movable() {
                // A fixed joint never moves: its <mimic> has no effect (seen in
                // URDFs whose gripper fingers were frozen by changing the type).
                continue;
            }
            if !joints[target].kind.is_movable() {
                return Err(bad("which is a fixed joint"));
            }
            let multiplier = m.multiplier.unwrap_or(1.0);
            let offset = m.offset.unwrap_or(0.0);
            let el = format!("joint '{}'", j.name);
            crate::fileio::check_magnitude(file, &el, "mimic multiplier", multiplier)?;
            crate::fileio::check_magnitude(file, &el, "mimic offset", offset)?;
            joints[i].mimic = Some(Mimic {
                joint: target,
                multiplier,
                offset,
            });
        }
    }
    for i in 0..joints.len() {
        let mut seen = 0;
        let mut k = i;
        while let Some(m) = joints[k].mimic {
            k = m.joint;
            seen += 1;
            if seen > joints.len() {
                return Err(Error::BadMimic {
                    file: file.into(),
                    joint: joints[i].name.clone(),
                    target: joints[joints[i].mimic.map(|m| m.joint).unwrap_or(i)]
                        .name
                        .clone(),
                    reason: "and the mimic joints form a loop",
                });
            }
        }
    }

    // Tree.
    for (ji, j) in joints.iter().enumerate() {
        if let Some(prev) = links[j.child].parent_joint {
            return Err(Error::TwoParents {
                file: file.into(),
                link: links[j.child].name.clone(),
                first: joints[prev].name.clone(),
                second: j.name.clone(),
            });
        }
        links[j.child].parent_joint = Some(ji);
        links[j.parent].child_joints.push(ji);
    }
    let roots: Vec<usize> = (0..links.len())
        .filter(|&l| links[l].parent_joint.is_none())
        .collect();
    if roots.is_empty() {
        return Err(Error::Cycle {
            file: file.into(),
            link: links[0].name.clone(),
        });
    }
    if roots.len() > 1 {
        return Err(Error::MultipleRoots {
            file: file.into(),
            roots: roots.iter().map(|&r| links[r].name.clone()).collect(),
        });
    }
    let root = roots[0];
    let mut order = Vec::with_capacity(links.len());
    order.push(root);
    let mut head = 0;
    while head < order.len() {
        let l = order[head];
        head += 1;
        for &j in &links[l].child_joints {
            order.push(joints[j].child);
        }
    }
    if order.len() != links.len() {
        // Some links are unreachable from the root: they sit on a cycle.
        let on_cycle = (0..links.len()).find(|l| !order.contains(l)).unwrap_or(0);
        return Err(Error::Cycle {
            file: file.into(),
            link: links[on_cycle].name.clone(),
        });
    }

    let chain = select_chain(file, &links, &joints, root, spec)?;
    let held = default_held(&joints);
    let sources = resolve_sources(&joints, &chain, &held);
    let mut robot = Robot {
        name: urdf.name.clone(),
        source: file.into(),
        base_dir,
        mesh_search: Vec::new(),
        links,
        joints,
        root,
        order,
        chain,
        sources,
        held,
        root_pose: Isometry3::identity(),
        fk: FkPlan::default(),
    };
    robot.fk = FkPlan::new(&robot);
    Ok(robot)
}

/// Default position of every movable joint that is not active: 0 clamped into its limits.
fn default_held(joints: &[Joint]) -> Vec<f64> {
    joints
        .iter()
        .map(|j| {
            if j.kind.is_movable() {
                0.0f64.clamp(j.limits.lower, j.limits.upper)
            } else {
                0.0
            }
        })
        .collect()
}

/// Joints from the root down to `link` (root first).
fn joints_to(links: &[Link], joints: &[Joint], link: usize) -> Vec<usize> {
    let mut path = Vec::new();
    let mut l = link;
    while let Some(j) = links[l].parent_joint {
        path.push(j);
        l = joints[j].parent;
    }
    path.reverse();
    path
}

fn is_active(j: &Joint) -> bool {
    j.kind.is_movable() && j.mimic.is_none()
}

pub(crate) fn select_chain(
    file: &str,
    links: &[Link],
    joints: &[Joint],
    root: usize,
    spec: &ChainSpec,
) -> Result<Chain> {
    let find = |name: &str, role: &'static str| {
        links
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| Error::UnknownLink {
                file: file.into(),
                role,
                link: name.into(),
            })
    };
    let base = match &spec.base_link {
        Some(b) => find(b, "base")?,
        None => root,
    };
    let tip = match &spec.tip_link {
        Some(t) => find(t, "tip")?,
        None => {
            // The leaf below `base` reached through the most active joints.
            let mut best = (base, 0usize, 0usize);
            for (l, link) in links.iter().enumerate() {
                if !link.child_joints.is_empty() {
                    continue;
                }
                let path = joints_to(links, joints, l);
                let from_base = match path.iter().position(|&j| joints[j].parent == base) {
                    Some(p) => &path[p..],
                    None if l == base => &path[path.len()..],
                    None => continue,
                };
                let active = from_base.iter().filter(|&&j| is_active(&joints[j])).count();
                if (active, from_base.len()) > (best.1, best.2) {
                    best = (l, active, from_base.len());
                }
            }
            best.0
        }
    };
    let path = joints_to(links, joints, tip);
    let start = if base == root {
        0
    } else {
        match path.iter().position(|&j| joints[j].parent == base) {
            Some(p) => p,
            None if base == tip => path.len(),
            None => {
                return Err(Error::NotAChain {
                    file: file.into(),
                    base: links[base].name.clone(),
                    tip: links[tip].name.clone(),
                })
            }
        }
    };
    let chain_joints: Vec<usize> = path[start..].to_vec();
    let active = chain_joints
        .iter()
        .copied()
        .filter(|&j| is_active(&joints[j]))
        .collect();
    Ok(Chain {
        base,
        tip,
        joints: chain_joints,
        active,
        tips: vec![tip],
        group: None,
    })
}

pub(crate) fn resolve_sources(joints: &[Joint], chain: &Chain, held: &[f64]) -> Vec<ValueSource> {
    let mut q_index = vec![None; joints.len()];
    for (i, &j) in chain.active.iter().enumerate() {
        q_index[j] = Some(i);
    }
    (0..joints.len())
        .map(|j| {
            let mut scale = 1.0;
            let mut offset = 0.0;
            let mut k = j;
            while let Some(m) = joints[k].mimic {
                // value(k) = m.multiplier * value(m.joint) + m.offset
                offset += scale * m.offset;
                scale *= m.multiplier;
                k = m.joint;
            }
            if !joints[k].kind.is_movable() {
                return ValueSource {
                    index: None,
                    scale: 0.0,
                    offset: 0.0,
                };
            }
            match q_index[k] {
                Some(i) => ValueSource {
                    index: Some(i),
                    scale,
                    offset,
                },
                None => ValueSource {
                    index: None,
                    scale: 0.0,
                    offset: scale * held[k] + offset,
                },
            }
        })
        .collect()
}
