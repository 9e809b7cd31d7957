//! MoveIt message dumps in YAML: `moveit_msgs/PlanningScene` (collision
//! objects, allowed-collision matrix) and `moveit_msgs/MotionPlanRequest`
//! (start joint state, joint-constraint goal), as MotionBenchMaker writes them.
//!
//! Collision objects: one obstacle per primitive (named by the object `id`,
//! or `id/k` when an object has several), world pose = object `pose` ∘
//! primitive pose; `box` dimensions are full edges, `cylinder` is
//! `[height, radius]` along local z, `sphere` is `[radius]`. Orientations are
//! quaternions `[x, y, z, w]` (lists or `{x, y, z, w}` maps). Meshes
//! (`meshes` + `mesh_poses`) are read too; cones are rejected.

use std::path::Path;
use std::sync::Arc;

use nalgebra::Isometry3;
use serde::Deserialize;

use crate::collision::world::{Obstacle, ObstacleShape};
use crate::error::{Error, Result};
use crate::math::pose_quat;
use crate::mesh::TriangleMesh;
use crate::robot::Robot;
use crate::scene::{Query, Scene};

#[derive(Deserialize)]
#[serde(untagged)]
enum V3 {
    List([f64; 3]),
    Map { x: f64, y: f64, z: f64 },
}

impl V3 {
    fn arr(&self) -> [f64; 3] {
        match *self {
            V3::List(a) => a,
            V3::Map { x, y, z } => [x, y, z],
        }
    }
}

#[derive(Deserialize)]
#[serde(untagged)]
enum Q4 {
    List([f64; 4]),
    Map { x: f64, y: f64, z: f64, w: f64 },
}

impl Q4 {
    fn arr(&self) -> [f64; 4] {
        match *self {
            Q4::List(a) => a,
            Q4::Map { x, y, z, w } => [x, y, z, w],
        }
    }
}

#[derive(Deserialize)]
struct PoseY {
    position: V3,
    orientation: Q4,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum PrimType {
    Name(String),
    Code(u8),
}

#[derive(Deserialize)]
struct PrimitiveY {
    #[serde(rename = "type")]
    kind: PrimType,
    #[serde(default)]
    dimensions: Vec<f64>,
}

#[derive(Deserialize)]
struct TriangleY {
    vertex_indices: [u32; 3],
}

#[derive(Deserialize)]
struct MeshY {
    #[serde(default)]
    triangles: Vec<TriangleY>,
    #[serde(default)]
    vertices: Vec<V3>,
}

#[derive(Deserialize)]
struct ObjectY {
    id: String,
    pose: Option<PoseY>,
    #[serde(default)]
    primitives: Vec<PrimitiveY>,
    #[serde(default)]
    primitive_poses: Vec<PoseY>,
    #[serde(default)]
    meshes: Vec<MeshY>,
    #[serde(default)]
    mesh_poses: Vec<PoseY>,
}

#[derive(Deserialize, Default)]
struct WorldY {
    #[serde(default)]
    collision_objects: Vec<ObjectY>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum AcmRow {
    Plain(Vec<bool>),
    Msg { enabled: Vec<bool> },
}

/// Entry `k` of an ACM row (`false` past its end: the length check reports that).
fn acm_value(row: &AcmRow, k: usize) -> bool {
    let v = match row {
        AcmRow::Plain(v) => v,
        AcmRow::Msg { enabled } => enabled,
    };
    v.get(k).copied().unwrap_or(false)
}

#[derive(Deserialize)]
struct AcmY {
    #[serde(default)]
    entry_names: Vec<String>,
    #[serde(default)]
    entry_values: Vec<AcmRow>,
}

#[derive(Deserialize)]
struct SceneY {
    world: Option<WorldY>,
    allowed_collision_matrix: Option<AcmY>,
    robot_state: Option<serde_norway::Value>,
    name: Option<serde_norway::Value>,
    // Keys of a MotionPlanRequest: a request given as the scene is refused.
    start_state: Option<serde_norway::Value>,
    goal_constraints: Option<serde_norway::Value>,
}

fn fmt_err(file: &str, m: String) -> Error {
    Error::Format {
        file: file.into(),
        message: m,
    }
}

fn pose_of(file: &str, id: &str, p: &PoseY) -> Result<Isometry3<f64>> {
    let t = p.position.arr();
    let q = p.orientation.arr();
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    if !(t.iter().all(|v| v.is_finite()) && n.is_finite() && (n - 1.0).abs() <= 1e-3) {
        return Err(Error::InvalidObstacle {
            file: file.into(),
            obstacle: id.into(),
            message: format!(
                "pose position {t:?} orientation {q:?} (length {n}) is not a valid pose: expected finite numbers and a unit quaternion (within 1e-3)"
            ),
        });
    }
    Ok(pose_quat(t, q))
}

/// Reads a `moveit_msgs/PlanningScene` YAML dump (no robot, no queries).
pub fn load_planning_scene(path: &Path) -> Result<Scene> {
    let file = path.display().to_string();
    let text = crate::fileio::read_text(path)?;
    if text.trim().is_empty() {
        return Err(fmt_err(&file, "empty file: not a PlanningScene".into()));
    }
    let s: SceneY = serde_norway::from_str(&text).map_err(|e| {
        fmt_err(
            &file,
            crate::fileio::with_suggestion(format!("malformed PlanningScene: {e}")),
        )
    })?;
    if s.start_state.is_some() || s.goal_constraints.is_some() {
        return Err(fmt_err(
            &file,
            "this is a MotionPlanRequest (start_state, goal_constraints), not a PlanningScene: give it with --request".into(),
        ));
    }
    if s.world.is_none()
        && s.allowed_collision_matrix.is_none()
        && s.robot_state.is_none()
        && s.name.is_none()
    {
        return Err(fmt_err(
            &file,
            "not a PlanningScene: none of world, robot_state, allowed_collision_matrix, name"
                .into(),
        ));
    }
    let world = s.world.unwrap_or_default();
    let mut obstacles = Vec::new();
    for o in &world.collision_objects {
        let object_pose = match &o.pose {
            Some(p) => pose_of(&file, &o.id, p)?,
            None => Isometry3::identity(),
        };
        if o.primitives.len() != o.primitive_poses.len() {
            return Err(Error::InvalidObstacle {
                file: file.clone(),
                obstacle: o.id.clone(),
                message: format!(
                    "{} primitives but {} primitive_poses",
                    o.primitives.len(),
                    o.primitive_poses.len()
                ),
            });
        }
        let several = o.primitives.len() + o.meshes.len() > 1;
        for (k, (prim, pp)) in o.primitives.iter().zip(&o.primitive_poses).enumerate() {
            let name = if several {
                format!("{}/{k}", o.id)
            } else {
                o.id.clone()
            };
            let kind = match &prim.kind {
                PrimType::Name(n) => n.to_ascii_lowercase(),
                PrimType::Code(1) => "box".into(),
                PrimType::Code(2) => "sphere".into(),
                PrimType::Code(3) => "cylinder".into(),
                PrimType::Code(4) => "cone".into(),
                PrimType::Code(c) => format!("type code {c}"),
            };
            let d = &prim.dimensions;
            let dims = |n: usize| -> Result<()> {
                if d.len() == n {
                    Ok(())
                } else {
                    Err(Error::InvalidObstacle {
                        file: file.clone(),
                        obstacle: name.clone(),
                        message: format!("{kind} needs {n} dimensions, found {d:?}"),
                    })
                }
            };
            let shape = match kind.as_str() {
                "box" => {
                    dims(3)?;
                    ObstacleShape::Cuboid {
                        size: [d[0], d[1], d[2]],
                    }
                }
                "sphere" => {
                    dims(1)?;
                    ObstacleShape::Sphere { radius: d[0] }
                }
                "cylinder" => {
                    dims(2)?;
                    ObstacleShape::Cylinder {
                        radius: d[1],
                        length: d[0],
                    }
                }
                other => {
                    return Err(Error::InvalidObstacle {
                        file: file.clone(),
                        obstacle: name,
                        message: format!("unsupported primitive '{other}' (box, sphere, cylinder)"),
                    })
                }
            };
            obstacles.push(Obstacle::new(
                name.clone(),
                object_pose * pose_of(&file, &name, pp)?,
                shape,
            ));
        }
        if o.meshes.len() != o.mesh_poses.len() {
            return Err(Error::InvalidObstacle {
                file: file.clone(),
                obstacle: o.id.clone(),
                message: format!(
                    "{} meshes but {} mesh_poses",
                    o.meshes.len(),
                    o.mesh_poses.len()
                ),
            });
        }
        for (k, (m, mp)) in o.meshes.iter().zip(&o.mesh_poses).enumerate() {
            let name = if several {
                format!("{}/mesh{k}", o.id)
            } else {
                o.id.clone()
            };
            let vertices: Vec<[f32; 3]> = m
                .vertices
                .iter()
                .map(|v| v.arr().map(|x| x as f32))
                .collect();
            let triangles: Vec<[u32; 3]> = m.triangles.iter().map(|t| t.vertex_indices).collect();
            if triangles
                .iter()
                .flatten()
                .any(|&i| i as usize >= vertices.len())
                || triangles.is_empty()
            {
                return Err(Error::InvalidObstacle {
                    file: file.clone(),
                    obstacle: name,
                    message: "mesh without triangles or with an index past its vertices".into(),
                });
            }
            obstacles.push(Obstacle::new(
                name.clone(),
                object_pose * pose_of(&file, &name, mp)?,
                ObstacleShape::Mesh {
                    mesh: Arc::new(TriangleMesh {
                        vertices,
                        triangles,
                    }),
                    file: format!("{file} ({})", o.id),
                },
            ));
        }
    }
    let mut allowed = Vec::new();
    if let Some(acm) = &s.allowed_collision_matrix {
        let n = acm.entry_names.len();
        if acm.entry_values.len() != n {
            return Err(fmt_err(
                &file,
                format!(
                    "allowed_collision_matrix has {n} entry_names but {} rows of entry_values",
                    acm.entry_values.len()
                ),
            ));
        }
        for (i, row) in acm.entry_values.iter().enumerate() {
            let row = match row {
                AcmRow::Plain(v) => v,
                AcmRow::Msg { enabled } => enabled,
            };
            if row.len() != n {
                return Err(fmt_err(
                    &file,
                    format!(
                        "allowed_collision_matrix row {i} ('{}') has {} values, expected {n} (one per entry name)",
                        acm.entry_names[i],
                        row.len()
                    ),
                ));
            }
            if let Some(j) = (0..n).find(|&j| row[j] != acm_value(&acm.entry_values[j], i)) {
                return Err(fmt_err(
                    &file,
                    format!(
                        "allowed_collision_matrix is not symmetric: ('{}', '{}') differs from ('{}', '{}')",
                        acm.entry_names[i], acm.entry_names[j], acm.entry_names[j], acm.entry_names[i]
                    ),
                ));
            }
            for (j, &on) in row.iter().enumerate() {
                if on && j > i {
                    match (acm.entry_names.get(i), acm.entry_names.get(j)) {
                        (Some(a), Some(b)) => allowed.push((a.clone(), b.clone())),
                        _ => {
                            return Err(fmt_err(
                                &file,
                                format!("allowed_collision_matrix entry ({i}, {j}) has no name"),
                            ))
                        }
                    }
                }
            }
        }
    }
    Ok(Scene {
        file: path.to_path_buf(),
        robot: None,
        obstacles,
        queries: Vec::new(),
        allowed,
        named: Vec::new(),
    })
}

#[derive(Deserialize)]
struct JointStateY {
    #[serde(default)]
    name: Vec<String>,
    #[serde(default)]
    position: Vec<f64>,
}

#[derive(Deserialize)]
struct TransformY {
    translation: V3,
    rotation: Q4,
}

#[derive(Deserialize)]
struct MultiDofY {
    #[serde(default)]
    joint_names: Vec<String>,
    #[serde(default)]
    transforms: Vec<TransformY>,
}

#[derive(Deserialize)]
struct StartStateY {
    joint_state: JointStateY,
    multi_dof_joint_state: Option<MultiDofY>,
}

#[derive(Deserialize)]
struct JointConstraintY {
    joint_name: String,
    position: f64,
}

#[derive(Deserialize)]
struct HeaderY {
    #[serde(default)]
    frame_id: String,
}

#[derive(Deserialize)]
struct RegionY {
    #[serde(default)]
    primitives: Vec<PrimitiveY>,
    #[serde(default)]
    primitive_poses: Vec<PoseY>,
}

#[derive(Deserialize)]
struct PositionConstraintY {
    header: Option<HeaderY>,
    link_name: String,
    target_point_offset: Option<V3>,
    constraint_region: RegionY,
}

#[derive(Deserialize)]
struct OrientationConstraintY {
    header: Option<HeaderY>,
    link_name: String,
    orientation: Q4,
    absolute_x_axis_tolerance: f64,
    absolute_y_axis_tolerance: f64,
    absolute_z_axis_tolerance: f64,
}

#[derive(Deserialize)]
struct GoalY {
    #[serde(default)]
    joint_constraints: Vec<JointConstraintY>,
    #[serde(default)]
    position_constraints: Vec<PositionConstraintY>,
    #[serde(default)]
    orientation_constraints: Vec<OrientationConstraintY>,
}

/// The region of a `position_constraints` entry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PositionRegion {
    /// A ball of this radius (m) about the primitive pose's position.
    Sphere(f64),
    /// A box with these full edge lengths (m), oriented by the primitive pose.
    Box([f64; 3]),
}

/// A goal given as MoveIt `position_constraints` and
/// `orientation_constraints` on one link (the first goal's first of each).
#[derive(Debug, Clone, PartialEq)]
pub struct PoseGoal {
    /// The constrained link (`link_name`).
    pub link: String,
    /// Centre and orientation of the region (the primitive pose, world frame).
    pub region_pose: Isometry3<f64>,
    /// The region.
    pub region: PositionRegion,
    /// Target orientation and its absolute x, y, z axis tolerances (rad),
    /// when an orientation constraint is given.
    pub orientation: Option<(nalgebra::UnitQuaternion<f64>, [f64; 3])>,
}

impl PoseGoal {
    /// The largest distance from the region's centre that stays inside it
    /// (the radius, or the inscribed ball of the box): an IK position
    /// tolerance that keeps solutions within the region.
    pub fn position_tolerance(&self) -> f64 {
        match self.region {
            PositionRegion::Sphere(r) => r,
            PositionRegion::Box(d) => 0.5 * d[0].min(d[1]).min(d[2]),
        }
    }

    /// The smallest axis tolerance: a rotation of at most this angle has
    /// every rotation-vector component within every axis tolerance.
    pub fn orientation_tolerance(&self) -> Option<f64> {
        self.orientation.map(|(_, t)| t[0].min(t[1]).min(t[2]))
    }
}

/// The frames a request's constraints may be given in: the planning frame
/// (empty, `world`, or the robot's root link).
fn check_frame(file: &str, what: &str, h: &Option<HeaderY>, robot: &Robot) -> Result<()> {
    let Some(h) = h else { return Ok(()) };
    let root = &robot.links()[robot.root()].name;
    if h.frame_id.is_empty() || h.frame_id == "world" || &h.frame_id == root {
        Ok(())
    } else {
        Err(fmt_err(
            file,
            format!(
                "{what}: header.frame_id '{}' (only the planning frame is supported: empty, 'world' or '{root}')",
                h.frame_id
            ),
        ))
    }
}

/// Reads the pose goal of `goal`, if it has position constraints.
fn pose_goal(file: &str, goal: &GoalY, robot: &Robot) -> Result<Option<PoseGoal>> {
    let Some(pc) = goal.position_constraints.first() else {
        if !goal.orientation_constraints.is_empty() {
            return Err(fmt_err(
                file,
                "orientation_constraints without position_constraints are not supported".into(),
            ));
        }
        return Ok(None);
    };
    if goal.position_constraints.len() > 1 || goal.orientation_constraints.len() > 1 {
        return Err(fmt_err(
            file,
            "more than one position or orientation constraint per goal is not supported".into(),
        ));
    }
    check_frame(file, "position_constraints", &pc.header, robot)?;
    robot.require_link(&pc.link_name, "position constraint")?;
    if let Some(o) = &pc.target_point_offset {
        if o.arr().iter().any(|v| *v != 0.0) {
            return Err(fmt_err(
                file,
                format!(
                    "position_constraints: target_point_offset {:?} is not supported (only 0)",
                    o.arr()
                ),
            ));
        }
    }
    let r = &pc.constraint_region;
    let (Some(prim), Some(pose), 1, 1) = (
        r.primitives.first(),
        r.primitive_poses.first(),
        r.primitives.len(),
        r.primitive_poses.len(),
    ) else {
        return Err(fmt_err(
            file,
            format!(
                "position_constraints: constraint_region needs one primitive and one primitive pose (has {} and {})",
                r.primitives.len(),
                r.primitive_poses.len()
            ),
        ));
    };
    let region_pose = pose_of(file, "constraint_region", pose)?;
    let dims = &prim.dimensions;
    let positive = |d: &[f64]| d.iter().all(|v| v.is_finite() && *v > 0.0);
    let code = match &prim.kind {
        PrimType::Code(c) => *c,
        PrimType::Name(n) if n.eq_ignore_ascii_case("box") => 1,
        PrimType::Name(n) if n.eq_ignore_ascii_case("sphere") => 2,
        PrimType::Name(_) => 0,
    };
    let region = match code {
        2 => {
            if dims.len() != 1 || !positive(dims) {
                return Err(fmt_err(file, format!("position_constraints: sphere dimensions {dims:?} (expected one positive radius)")));
            }
            PositionRegion::Sphere(dims[0])
        }
        1 => {
            if dims.len() != 3 || !positive(dims) {
                return Err(fmt_err(file, format!("position_constraints: box dimensions {dims:?} (expected three positive edge lengths)")));
            }
            PositionRegion::Box([dims[0], dims[1], dims[2]])
        }
        _ => {
            return Err(fmt_err(
                file,
                "position_constraints: constraint_region primitive must be a BOX (1) or SPHERE (2)"
                    .into(),
            ))
        }
    };
    let orientation = match goal.orientation_constraints.first() {
        None => None,
        Some(oc) => {
            check_frame(file, "orientation_constraints", &oc.header, robot)?;
            if oc.link_name != pc.link_name {
                return Err(fmt_err(
                    file,
                    format!(
                        "orientation constraint on '{}' but position constraint on '{}' (one link only)",
                        oc.link_name, pc.link_name
                    ),
                ));
            }
            let t = [
                oc.absolute_x_axis_tolerance,
                oc.absolute_y_axis_tolerance,
                oc.absolute_z_axis_tolerance,
            ];
            if !positive(&t) {
                return Err(fmt_err(file, format!("orientation_constraints: axis tolerances {t:?} (expected positive numbers)")));
            }
            let q = oc.orientation.arr();
            let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !(q.iter().all(|v| v.is_finite()) && (n - 1.0).abs() < 1e-3) {
                return Err(fmt_err(
                    file,
                    format!("orientation_constraints: orientation {q:?} is not a unit quaternion"),
                ));
            }
            let uq = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
                q[3], q[0], q[1], q[2],
            ));
            Some((uq, t))
        }
    };
    Ok(Some(PoseGoal {
        link: pc.link_name.clone(),
        region_pose,
        region,
        orientation,
    }))
}

#[derive(Deserialize)]
struct RequestY {
    start_state: StartStateY,
    #[serde(default)]
    goal_constraints: Vec<GoalY>,
    group_name: Option<String>,
    max_velocity_scaling_factor: Option<f64>,
    max_acceleration_scaling_factor: Option<f64>,
}

/// A request's scaling factor: MoveIt reads 0 (and an absent field) as "the
/// default"; otherwise it must be in (0, 1].
fn request_scaling(file: &str, field: &str, v: Option<f64>) -> Result<Option<f64>> {
    match v {
        None => Ok(None),
        Some(0.0) => Ok(None),
        Some(x) if x > 0.0 && x <= 1.0 => Ok(Some(x)),
        Some(x) => Err(fmt_err(
            file,
            format!("{field}: {x} (expected a factor in (0, 1], or 0 for the default)"),
        )),
    }
}

/// A `MotionPlanRequest` read for one robot.
#[derive(Debug, Clone)]
pub struct MotionPlanRequest {
    /// Start and goal over the robot's active joints.
    pub query: Query,
    /// The planning group named by the request.
    pub group: Option<String>,
    /// Start-state values of the robot's other joints (outside the planned
    /// ones): they hold still during planning ([`Robot::with_held_positions`]).
    pub held: Vec<(String, f64)>,
    /// Start-state joint names the robot's URDF lacks (ignored; report them).
    pub ignored: Vec<String>,
    /// `multi_dof_joint_state`: the pose of each named multi-DoF joint (a
    /// virtual joint's base pose).
    pub multi_dof: Vec<(String, Isometry3<f64>)>,
    /// The goal as position (and orientation) constraints, when the first
    /// goal gives them instead of joint constraints; `query.goal` then
    /// holds the start (a placeholder).
    pub pose_goal: Option<PoseGoal>,
    /// `max_velocity_scaling_factor` in (0, 1]; `None` when absent or 0
    /// (MoveIt's "default").
    pub velocity_scaling: Option<f64>,
    /// `max_acceleration_scaling_factor`, read as the velocity one.
    pub acceleration_scaling: Option<f64>,
}

fn read_request(path: &Path) -> Result<RequestY> {
    let file = path.display().to_string();
    let text = crate::fileio::read_text(path)?;
    serde_norway::from_str(&text).map_err(|e| {
        fmt_err(
            &file,
            crate::fileio::with_suggestion(format!("malformed MotionPlanRequest: {e}")),
        )
    })
}

/// Peeks at a request's `group_name` without a robot.
pub fn request_group(path: &Path) -> Result<Option<String>> {
    Ok(read_request(path)?.group_name)
}

/// Reads a `MotionPlanRequest` YAML dump for `robot` (whose planned joints
/// are the request's group, see [`crate::scene::Setup`]).
///
/// - The start state may name every joint of the full robot, as MoveIt
///   writes it: the planned joints give the start; the robot's other joints
///   are returned in `held`; names the URDF lacks in `ignored`. A planned
///   joint missing from it is an error, and so is a name given twice.
/// - The first goal's joint constraints must name exactly the planned joints
///   ([`Error::GroupJointMismatch`] lists the missing and the extra ones).
/// - `multi_dof_joint_state` transforms are returned by joint name.
pub fn load_motion_plan_request(path: &Path, robot: &Robot) -> Result<MotionPlanRequest> {
    let file = path.display().to_string();
    let r = read_request(path)?;
    let js = &r.start_state.joint_state;
    if js.name.len() != js.position.len() {
        return Err(fmt_err(
            &file,
            format!(
                "start_state has {} joint names but {} positions",
                js.name.len(),
                js.position.len()
            ),
        ));
    }
    for (i, n) in js.name.iter().enumerate() {
        if js.name[..i].contains(n) {
            return Err(fmt_err(
                &file,
                format!("start_state names joint '{n}' twice"),
            ));
        }
        if !js.position[i].is_finite() {
            return Err(fmt_err(
                &file,
                format!("start_state: joint '{n}' position is {}", js.position[i]),
            ));
        }
        // Joints off the planned group are held at these values: a finger
        // at 1e308 m would make every link pose beyond it infinite.
        crate::fileio::check_magnitude(
            &file,
            "start_state",
            &format!("joint '{n}' position"),
            js.position[i],
        )?;
    }
    let goal = r
        .goal_constraints
        .first()
        .ok_or_else(|| fmt_err(&file, "no goal_constraints".into()))?;
    for (i, c) in goal.joint_constraints.iter().enumerate() {
        if goal.joint_constraints[..i]
            .iter()
            .any(|o| o.joint_name == c.joint_name)
        {
            return Err(fmt_err(
                &file,
                format!("goal joint_constraints name joint '{}' twice", c.joint_name),
            ));
        }
        if !c.position.is_finite() {
            return Err(fmt_err(
                &file,
                format!(
                    "goal joint_constraints: joint '{}' position is {}",
                    c.joint_name, c.position
                ),
            ));
        }
        crate::fileio::check_magnitude(
            &file,
            "goal joint_constraints",
            &format!("joint '{}' position", c.joint_name),
            c.position,
        )?;
    }
    let pose = pose_goal(&file, goal, robot)?;
    if pose.is_some() && !goal.joint_constraints.is_empty() {
        return Err(fmt_err(
            &file,
            "a goal with both joint and position constraints is not supported".into(),
        ));
    }
    let names = robot.joint_names();
    let group = robot
        .group_name()
        .map(str::to_string)
        .or_else(|| r.group_name.clone())
        .unwrap_or_else(|| format!("{} (default chain)", robot.name()));
    let missing: Vec<String> = names
        .iter()
        .filter(|n| !goal.joint_constraints.iter().any(|c| &c.joint_name == *n))
        .cloned()
        .collect();
    let extra: Vec<String> = goal
        .joint_constraints
        .iter()
        .filter(|c| !names.contains(&c.joint_name))
        .map(|c| c.joint_name.clone())
        .collect();
    if pose.is_none() && (!missing.is_empty() || !extra.is_empty()) {
        return Err(Error::GroupJointMismatch {
            file,
            what: "goal joint_constraints".into(),
            group,
            missing,
            extra,
        });
    }
    let mut start = Vec::with_capacity(names.len());
    let mut goal_q = Vec::with_capacity(names.len());
    for n in &names {
        let s = js
            .name
            .iter()
            .position(|x| x == n)
            .map(|i| js.position[i])
            .ok_or_else(|| {
                fmt_err(
                    &file,
                    format!("start_state lacks joint '{n}' of group {group}"),
                )
            })?;
        let g = goal
            .joint_constraints
            .iter()
            .find(|c| &c.joint_name == n)
            .map(|c| c.position)
            .unwrap_or(if pose.is_some() { s } else { f64::NAN });
        start.push(s);
        goal_q.push(g);
    }
    let mut held = Vec::new();
    let mut ignored = Vec::new();
    for (n, &v) in js.name.iter().zip(&js.position) {
        if names.contains(n) {
            continue;
        }
        if robot.joint_index(n).is_some() {
            held.push((n.clone(), v));
        } else {
            ignored.push(n.clone());
        }
    }
    let mut multi_dof = Vec::new();
    if let Some(m) = &r.start_state.multi_dof_joint_state {
        if m.joint_names.len() != m.transforms.len() {
            return Err(fmt_err(
                &file,
                format!(
                    "multi_dof_joint_state has {} joint names but {} transforms",
                    m.joint_names.len(),
                    m.transforms.len()
                ),
            ));
        }
        for (n, t) in m.joint_names.iter().zip(&m.transforms) {
            let (p, q) = (t.translation.arr(), t.rotation.arr());
            let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !(p.iter().chain(&q).all(|v| v.is_finite()) && (norm - 1.0).abs() < 1e-3) {
                return Err(fmt_err(
                    &file,
                    format!(
                        "multi_dof_joint_state '{n}': translation {p:?}, rotation {q:?} (expected finite numbers and a unit quaternion)"
                    ),
                ));
            }
            multi_dof.push((n.clone(), pose_quat(p, q)));
        }
    }
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("request")
        .to_string();
    let velocity_scaling = request_scaling(
        &file,
        "max_velocity_scaling_factor",
        r.max_velocity_scaling_factor,
    )?;
    let acceleration_scaling = request_scaling(
        &file,
        "max_acceleration_scaling_factor",
        r.max_acceleration_scaling_factor,
    )?;
    Ok(MotionPlanRequest {
        query: Query {
            name: stem,
            start,
            goal: goal_q,
        },
        group: r.group_name,
        held,
        ignored,
        multi_dof,
        pose_goal: pose,
        velocity_scaling,
        acceleration_scaling,
    })
}

#[derive(Deserialize)]
struct JointLimitY {
    #[serde(default)]
    has_velocity_limits: bool,
    max_velocity: Option<f64>,
    #[serde(default)]
    has_acceleration_limits: bool,
    max_acceleration: Option<f64>,
}

#[derive(Deserialize)]
struct JointLimitsY {
    default_velocity_scaling_factor: Option<f64>,
    default_acceleration_scaling_factor: Option<f64>,
    #[serde(default)]
    joint_limits: std::collections::BTreeMap<String, JointLimitY>,
}

/// A MoveIt `joint_limits.yaml` (`moveit_config/config/joint_limits.yaml`):
/// per joint, the velocity and acceleration limits it sets
/// (`has_*_limits: true`), and the default scaling factors.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct JointLimitsFile {
    /// `(joint, max_velocity)` for the joints with `has_velocity_limits: true`.
    pub velocity: Vec<(String, f64)>,
    /// `(joint, max_acceleration)` for the joints with `has_acceleration_limits: true`.
    pub acceleration: Vec<(String, f64)>,
    /// `default_velocity_scaling_factor`, when given.
    pub velocity_scaling: Option<f64>,
    /// `default_acceleration_scaling_factor`, when given.
    pub acceleration_scaling: Option<f64>,
}

impl JointLimitsFile {
    /// Reads the file; every limit must be a positive finite number and
    /// every scaling factor within (0, 1].
    pub fn load(path: &Path) -> Result<JointLimitsFile> {
        let file = path.display().to_string();
        let text = crate::fileio::read_text(path)?;
        let y: JointLimitsY = serde_norway::from_str(&text)
            .map_err(|e| fmt_err(&file, format!("malformed joint_limits.yaml: {e}")))?;
        let mut out = JointLimitsFile::default();
        for (what, v) in [
            (
                "default_velocity_scaling_factor",
                y.default_velocity_scaling_factor,
            ),
            (
                "default_acceleration_scaling_factor",
                y.default_acceleration_scaling_factor,
            ),
        ] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0 && v <= 1.0) {
                    return Err(fmt_err(
                        &file,
                        format!("{what} is {v}: expected a number in (0, 1]"),
                    ));
                }
            }
        }
        out.velocity_scaling = y.default_velocity_scaling_factor;
        out.acceleration_scaling = y.default_acceleration_scaling_factor;
        for (name, l) in &y.joint_limits {
            for (has, key, value, list) in [
                (
                    l.has_velocity_limits,
                    "max_velocity",
                    l.max_velocity,
                    &mut out.velocity,
                ),
                (
                    l.has_acceleration_limits,
                    "max_acceleration",
                    l.max_acceleration,
                    &mut out.acceleration,
                ),
            ] {
                if !has {
                    continue;
                }
                match value {
                    Some(v) if v.is_finite() && v > 0.0 => list.push((name.clone(), v)),
                    Some(v) => {
                        return Err(fmt_err(
                            &file,
                            format!(
                            "joint_limits: joint '{name}' {key} is {v}: expected a positive number"
                        ),
                        ))
                    }
                    None => {
                        return Err(fmt_err(
                            &file,
                            format!(
                                "joint_limits: joint '{name}' sets has_{}_limits but no {key}",
                                &key[4..]
                            ),
                        ))
                    }
                }
            }
        }
        Ok(out)
    }
}
