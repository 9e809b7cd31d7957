//! SRDF (MoveIt's Semantic Robot Description Format), read with a real XML
//! parser (`roxmltree`): comments, CDATA and self-closing elements mean what
//! XML says they mean.
//!
//! What is read (the elements of MoveIt's `srdfdom`):
//! - `<group name>` with `<joint name>`, `<link name>`, `<chain base_link
//!   tip_link>` and `<group name>` (a subgroup: the union, in SRDF order);
//! - `<group_state name group>` with `<joint name value>`: named
//!   configurations (`ready`, `home`, …);
//! - `<virtual_joint name type parent_frame child_link>` (`fixed`, `planar`,
//!   `floating`);
//! - `<passive_joint name>`: joints no group plans for (also accepted
//!   inside a `<group>`, where some vendor SRDFs put it);
//! - `<end_effector name parent_link group parent_group>`;
//! - `<disable_collisions link1 link2 reason>`: the allowed-collision pairs.
//!
//! `<enable_collisions>`, `<disable_default_collisions>`,
//! `<link_sphere_approximation>` and `<joint_property>` are accepted and
//! ignored; any other element is an error naming it and its line.
//!
//! How a group becomes the planned joints is MoveIt's rule
//! ([`Srdf::group_joints`]): a `<joint>` adds itself, a `<link>` adds the
//! joint whose child it is, a `<chain>` adds the joints from `base_link` down
//! to `tip_link`, a subgroup adds its own joints; each joint once, in the
//! order met. Of those, the planned (active) ones are the movable joints that
//! are neither mimic nor passive.

use std::collections::HashSet;
use std::path::Path;

use crate::error::{Error, Result};
use crate::robot::model::Robot;

/// One member of a group definition.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum GroupMember {
    /// `<joint name="…"/>`.
    Joint(String),
    /// `<link name="…"/>`: the joint whose child the link is.
    Link(String),
    /// `<chain base_link="…" tip_link="…"/>`.
    Chain {
        /// First link.
        base: String,
        /// Last link.
        tip: String,
    },
    /// `<group name="…"/>` inside a group: a subgroup.
    Group(String),
}

/// A `<group>` as written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GroupDef {
    /// Group name.
    pub name: String,
    /// Members in file order.
    pub members: Vec<GroupMember>,
    /// 1-based line of the element.
    pub line: u32,
}

/// A `<group_state>`: a named configuration of a group.
#[derive(Debug, Clone, PartialEq)]
pub struct GroupState {
    /// State name (`ready`, `home`, …).
    pub name: String,
    /// The group it is for.
    pub group: String,
    /// `(joint, value)` in file order.
    pub values: Vec<(String, f64)>,
}

/// How a virtual joint attaches the robot's root to the world.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VirtualJointKind {
    /// Rigidly, at the world origin.
    Fixed,
    /// Moving in the plane (x, y, yaw): a mobile base.
    Planar,
    /// Free in space (6 DoF).
    Floating,
}

/// A `<virtual_joint>`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct VirtualJoint {
    /// Joint name (as a request's `multi_dof_joint_state` names it).
    pub name: String,
    /// Kind.
    pub kind: VirtualJointKind,
    /// World frame name.
    pub parent_frame: String,
    /// The robot link it carries (normally the URDF root).
    pub child_link: String,
}

/// An `<end_effector>`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct EndEffector {
    /// Name.
    pub name: String,
    /// The link it is attached to.
    pub parent_link: String,
    /// The group of its own links/joints.
    pub group: String,
    /// The group that moves it, when given.
    pub parent_group: Option<String>,
}

/// A `<disable_collisions>` pair.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DisabledPair {
    /// First link.
    pub link1: String,
    /// Second link.
    pub link2: String,
    /// `reason` attribute (`Adjacent`, `Never`, `Default`, `Always`, …), may be empty.
    pub reason: String,
}

/// A parsed SRDF.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Srdf {
    /// File it was read from (`<string>` for text).
    pub file: String,
    /// `<robot name>`.
    pub robot_name: String,
    /// Groups in file order.
    pub groups: Vec<GroupDef>,
    /// Named states in file order.
    pub group_states: Vec<GroupState>,
    /// Virtual joints.
    pub virtual_joints: Vec<VirtualJoint>,
    /// Passive joint names.
    pub passive_joints: Vec<String>,
    /// End effectors.
    pub end_effectors: Vec<EndEffector>,
    /// Disabled collision pairs in file order.
    pub disabled: Vec<DisabledPair>,
}

/// Largest SRDF accepted (bytes): vendor SRDFs are well under 1 MB.
pub const MAX_SRDF_BYTES: u64 = 64 << 20;

/// The joints a group plans for, resolved against a robot.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ResolvedGroup {
    /// Group name.
    pub name: String,
    /// Every joint of the group (fixed, mimic and passive ones included), in group order.
    pub joints: Vec<usize>,
    /// The active joints: movable, not mimic, not passive, in group order.
    pub active: Vec<usize>,
    /// Tip links: chain tips, and the deepest links of joint/link members.
    pub tips: Vec<usize>,
    /// Base link: the first chain's base, else the parent link of the first joint.
    pub base: usize,
}

fn fmt_err(file: &str, line: u32, message: String) -> Error {
    Error::Format {
        file: file.into(),
        message: format!("line {line}: {message}"),
    }
}

impl Srdf {
    /// Reads and parses an SRDF file (regular files only, at most [`MAX_SRDF_BYTES`]).
    pub fn load(path: impl AsRef<Path>) -> Result<Srdf> {
        let path = path.as_ref();
        let len = crate::fileio::check_input_file(path)?;
        if len > MAX_SRDF_BYTES {
            return Err(Error::Format {
                file: path.display().to_string(),
                message: format!(
                    "{len} bytes, more than the {MAX_SRDF_BYTES} accepted for an SRDF"
                ),
            });
        }
        let text = crate::fileio::read_text(path)?;
        Srdf::parse(&text, &path.display().to_string())
    }

    /// Parses SRDF text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Srdf> {
        let opts = roxmltree::ParsingOptions {
            allow_dtd: false,
            nodes_limit: 1_000_000,
            ..Default::default()
        };
        let doc =
            roxmltree::Document::parse_with_options(text, opts).map_err(|e| Error::Format {
                file: file.into(),
                message: format!("not an SRDF: malformed XML: {e}"),
            })?;
        let root = doc.root_element();
        let line = |n: &roxmltree::Node| doc.text_pos_at(n.range().start).row;
        if root.tag_name().name() != "robot" {
            return Err(fmt_err(
                file,
                line(&root),
                format!(
                    "not an SRDF: the root element is <{}>, expected <robot>",
                    root.tag_name().name()
                ),
            ));
        }
        let need = |n: &roxmltree::Node, attr: &str| -> Result<String> {
            match n.attribute(attr) {
                Some(v) if !v.trim().is_empty() => Ok(v.trim().to_string()),
                _ => Err(fmt_err(
                    file,
                    line(n),
                    format!("<{}> lacks the '{attr}' attribute", n.tag_name().name()),
                )),
            }
        };
        let mut s = Srdf {
            file: file.into(),
            robot_name: root.attribute("name").unwrap_or("").to_string(),
            ..Default::default()
        };
        for n in root.children().filter(|n| n.is_element()) {
            match n.tag_name().name() {
                "group" => {
                    let name = need(&n, "name")?;
                    let mut members = Vec::new();
                    for m in n.children().filter(|m| m.is_element()) {
                        if m.tag_name().name() == "passive_joint" {
                            // Some vendor SRDFs (MoveIt setup assistant output)
                            // declare passive joints inside a group.
                            s.passive_joints.push(need(&m, "name")?);
                            continue;
                        }
                        members.push(match m.tag_name().name() {
                            "joint" => GroupMember::Joint(need(&m, "name")?),
                            "link" => GroupMember::Link(need(&m, "name")?),
                            "chain" => GroupMember::Chain {
                                base: need(&m, "base_link")?,
                                tip: need(&m, "tip_link")?,
                            },
                            "group" => GroupMember::Group(need(&m, "name")?),
                            other => {
                                return Err(fmt_err(
                                    file,
                                    line(&m),
                                    format!(
                                        "group '{name}': unknown member <{other}> (expected joint, link, chain or group)"
                                    ),
                                ))
                            }
                        });
                    }
                    if s.groups.iter().any(|g| g.name == name) {
                        return Err(fmt_err(
                            file,
                            line(&n),
                            format!("group '{name}' is defined twice"),
                        ));
                    }
                    s.groups.push(GroupDef {
                        name,
                        members,
                        line: line(&n),
                    });
                }
                "group_state" => {
                    let name = need(&n, "name")?;
                    let group = need(&n, "group")?;
                    let mut values = Vec::new();
                    for j in n.children().filter(|m| m.is_element()) {
                        if j.tag_name().name() != "joint" {
                            return Err(fmt_err(
                                file,
                                line(&j),
                                format!(
                                    "group_state '{name}': unknown member <{}> (expected joint)",
                                    j.tag_name().name()
                                ),
                            ));
                        }
                        let jn = need(&j, "name")?;
                        let raw = need(&j, "value")?;
                        // Multi-DoF joints list several numbers; a single value is what
                        // one-variable joints carry.
                        let mut nums = raw.split_whitespace();
                        let v: f64 = nums.next().unwrap_or("").parse().map_err(|_| {
                            fmt_err(
                                file,
                                line(&j),
                                format!(
                                    "group_state '{name}': joint '{jn}' value '{raw}' is not a number"
                                ),
                            )
                        })?;
                        if !v.is_finite() {
                            return Err(fmt_err(
                                file,
                                line(&j),
                                format!(
                                    "group_state '{name}': joint '{jn}' value {v} is not finite"
                                ),
                            ));
                        }
                        if values.iter().any(|(x, _): &(String, f64)| *x == jn) {
                            return Err(fmt_err(
                                file,
                                line(&j),
                                format!("group_state '{name}': joint '{jn}' is given twice"),
                            ));
                        }
                        values.push((jn, v));
                    }
                    s.group_states.push(GroupState {
                        name,
                        group,
                        values,
                    });
                }
                "virtual_joint" => {
                    let name = need(&n, "name")?;
                    let kind = match need(&n, "type")?.as_str() {
                        "fixed" => VirtualJointKind::Fixed,
                        "planar" => VirtualJointKind::Planar,
                        "floating" => VirtualJointKind::Floating,
                        other => {
                            return Err(fmt_err(
                                file,
                                line(&n),
                                format!(
                                    "virtual_joint '{name}': type '{other}' (expected fixed, planar or floating)"
                                ),
                            ))
                        }
                    };
                    s.virtual_joints.push(VirtualJoint {
                        name,
                        kind,
                        parent_frame: need(&n, "parent_frame")?,
                        child_link: need(&n, "child_link")?,
                    });
                }
                "passive_joint" => s.passive_joints.push(need(&n, "name")?),
                "end_effector" => s.end_effectors.push(EndEffector {
                    name: need(&n, "name")?,
                    parent_link: need(&n, "parent_link")?,
                    group: need(&n, "group")?,
                    parent_group: n.attribute("parent_group").map(str::to_string),
                }),
                "disable_collisions" => s.disabled.push(DisabledPair {
                    link1: need(&n, "link1")?,
                    link2: need(&n, "link2")?,
                    reason: n.attribute("reason").unwrap_or("").to_string(),
                }),
                "enable_collisions"
                | "disable_default_collisions"
                | "link_sphere_approximation"
                | "joint_property" => {}
                other => {
                    return Err(fmt_err(
                        file,
                        line(&n),
                        format!(
                            "unknown element <{other}> (expected group, group_state, virtual_joint, passive_joint, end_effector, disable_collisions)"
                        ),
                    ))
                }
            }
        }
        Ok(s)
    }

    /// Names of the groups, in file order.
    pub fn group_names(&self) -> Vec<&str> {
        self.groups.iter().map(|g| g.name.as_str()).collect()
    }

    /// The definition of `name`, or [`Error::UnknownGroup`].
    pub fn group(&self, name: &str) -> Result<&GroupDef> {
        self.groups
            .iter()
            .find(|g| g.name == name)
            .ok_or_else(|| Error::UnknownGroup {
                file: self.file.clone(),
                group: name.into(),
                known: self.groups.iter().map(|g| g.name.clone()).collect(),
            })
    }

    /// The named state `name`: of `group` when one is given and the SRDF has
    /// such a state for it, else the first state of that name.
    pub fn group_state(&self, name: &str, group: Option<&str>) -> Result<&GroupState> {
        let of_group = group.and_then(|g| {
            self.group_states
                .iter()
                .find(|s| s.name == name && s.group == g)
        });
        of_group
            .or_else(|| self.group_states.iter().find(|s| s.name == name))
            .ok_or_else(|| {
                Error::unknown_name(
                    self.file.as_str(),
                    "named state",
                    name,
                    self.group_states.iter().map(|s| s.name.as_str()),
                )
            })
    }

    /// `true` when `joint` is listed as a `<passive_joint>`.
    pub fn is_passive(&self, joint: &str) -> bool {
        self.passive_joints.iter().any(|p| p == joint)
    }

    /// Resolves group `name` against `robot` (MoveIt's rule, see the module
    /// docs). Errors: an unknown group, a subgroup cycle, a member naming a
    /// joint or link the robot lacks, a chain whose base is not above its tip.
    /// A group may have no active joint (a gripper of passive joints): then
    /// [`Robot::with_group`] refuses it.
    pub fn group_joints(&self, robot: &Robot, name: &str) -> Result<ResolvedGroup> {
        let mut joints = Vec::new();
        let mut seen = HashSet::new();
        let mut tips = Vec::new();
        let mut base = None;
        let mut stack = Vec::new();
        self.collect(
            robot,
            name,
            &mut stack,
            &mut joints,
            &mut seen,
            &mut tips,
            &mut base,
        )?;
        let active: Vec<usize> = joints
            .iter()
            .copied()
            .filter(|&j| {
                let jt = &robot.joints()[j];
                jt.kind.is_movable() && jt.mimic.is_none() && !self.is_passive(&jt.name)
            })
            .collect();
        // Tips of joint/link members: the deepest member links (no other member
        // link below them).
        let member_links: Vec<usize> = joints.iter().map(|&j| robot.joints()[j].child).collect();
        for &l in &member_links {
            let below = member_links
                .iter()
                .any(|&o| o != l && robot.is_ancestor(l, o));
            if !below && !tips.iter().any(|&t| t == l || robot.is_ancestor(l, t)) {
                tips.push(l);
            }
        }
        let base = base.unwrap_or_else(|| {
            joints
                .first()
                .map(|&j| robot.joints()[j].parent)
                .unwrap_or(robot.root())
        });
        Ok(ResolvedGroup {
            name: name.into(),
            joints,
            active,
            tips,
            base,
        })
    }

    #[allow(clippy::too_many_arguments)]
    fn collect(
        &self,
        robot: &Robot,
        name: &str,
        stack: &mut Vec<String>,
        joints: &mut Vec<usize>,
        seen: &mut HashSet<usize>,
        tips: &mut Vec<usize>,
        base: &mut Option<usize>,
    ) -> Result<()> {
        let g = self.group(name)?;
        if stack.iter().any(|s| s == name) {
            stack.push(name.into());
            return Err(fmt_err(
                &self.file,
                g.line,
                format!("groups include each other: {}", stack.join(" -> ")),
            ));
        }
        stack.push(name.into());
        fn add(j: usize, joints: &mut Vec<usize>, seen: &mut HashSet<usize>) {
            if seen.insert(j) {
                joints.push(j);
            }
        }
        let joint_of = |n: &str| {
            robot.joint_index(n).ok_or_else(|| {
                fmt_err(
                    &self.file,
                    g.line,
                    format!(
                        "group '{}' names joint '{n}', which robot '{}' ({}) does not have",
                        g.name,
                        robot.name(),
                        robot.source()
                    ),
                )
            })
        };
        let link_of = |n: &str| {
            robot.link_index(n).ok_or_else(|| {
                fmt_err(
                    &self.file,
                    g.line,
                    format!(
                        "group '{}' names link '{n}', which robot '{}' ({}) does not have",
                        g.name,
                        robot.name(),
                        robot.source()
                    ),
                )
            })
        };
        for m in &g.members {
            match m {
                GroupMember::Joint(n) => add(joint_of(n)?, joints, seen),
                GroupMember::Link(n) => {
                    let l = link_of(n)?;
                    if let Some(j) = robot.links()[l].parent_joint {
                        add(j, joints, seen);
                    }
                }
                GroupMember::Chain { base: b, tip: t } => {
                    let bl = link_of(b)?;
                    let tl = link_of(t)?;
                    if bl != tl && !robot.is_ancestor(bl, tl) {
                        return Err(fmt_err(
                            &self.file,
                            g.line,
                            format!(
                                "group '{}': chain base '{b}' is not an ancestor of tip '{t}'",
                                g.name
                            ),
                        ));
                    }
                    for j in robot.joints_between(bl, tl) {
                        add(j, joints, seen);
                    }
                    if !tips.contains(&tl) {
                        tips.push(tl);
                    }
                    base.get_or_insert(bl);
                }
                GroupMember::Group(sub) => {
                    self.collect(robot, sub, stack, joints, seen, tips, base)?;
                }
            }
        }
        stack.pop();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_and_self_closing_groups_mean_what_xml_says() {
        let text = r#"<?xml version="1.0"?>
<robot name="r">
  <!-- <group name="arm"><chain base_link="a" tip_link="b"/></group> -->
  <!-- <disable_collisions link1="a" link2="b" reason="Never"/> -->
  <group name="empty"/>
  <group name="arm"><chain base_link="l0" tip_link="l7"/></group>
  <group name="both"><group name="arm"/><joint name="j9"/></group>
  <group_state name="ready" group="arm"><joint name="j1" value="0.5"/></group_state>
  <virtual_joint name="v" type="planar" parent_frame="odom" child_link="base"/>
  <passive_joint name="p"/>
  <disable_collisions link1="a" link2="c" reason="Adjacent"/>
</robot>"#;
        let s = Srdf::parse(text, "t.srdf").unwrap();
        assert_eq!(s.group_names(), vec!["empty", "arm", "both"]);
        assert!(s.group("empty").unwrap().members.is_empty());
        assert_eq!(
            s.group("arm").unwrap().members,
            vec![GroupMember::Chain {
                base: "l0".into(),
                tip: "l7".into()
            }]
        );
        assert_eq!(s.disabled.len(), 1);
        assert_eq!(s.disabled[0].link2, "c");
        assert_eq!(s.group_states[0].values, vec![("j1".to_string(), 0.5)]);
        assert_eq!(s.virtual_joints[0].kind, VirtualJointKind::Planar);
        assert!(s.is_passive("p"));
    }

    #[test]
    fn not_xml_and_unknown_elements_are_errors() {
        for bad in [
            "hello, this is not XML",
            "<robot name='r'><group name='a'></robot>",
            "<urdf/>",
            "<robot name='r'><grup name='a'/></robot>",
            "<robot name='r'><group/></robot>",
            "<robot name='r'><group name='a'/><group name='a'/></robot>",
            "<robot name='r'><group_state name='s' group='g'><joint name='j' value='x'/></group_state></robot>",
        ] {
            let e = Srdf::parse(bad, "bad.srdf").unwrap_err().to_string();
            assert!(e.starts_with("bad.srdf: "), "{e}");
        }
    }
}
