//! The one error type of the library.
//!
//! Every fallible function returns [`Result`]. Each variant names what is at
//! fault: the file (or `<string>` for in-memory input), the element (link,
//! joint, obstacle, cell …) and the offending value, so a message alone is
//! enough to fix the input.

use std::path::PathBuf;

/// Result alias used throughout armplan.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in armplan.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    // ---------------------------------------------------------------- I/O
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        #[source]
        source: std::io::Error,
    },

    // ---------------------------------------------------------------- URDF
    /// The URDF is not well-formed XML or does not follow the URDF schema.
    #[error("{file}: malformed URDF: {message}")]
    UrdfParse {
        /// The URDF file.
        file: String,
        /// What the parser reported.
        message: String,
    },
    /// A joint names a parent or child link the URDF does not define.
    #[error("{file}: joint '{joint}' names unknown {role} link '{link}'")]
    UnknownJointLink {
        /// The URDF file.
        file: String,
        /// The joint.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The missing link name.
        link: String,
    },
    /// The link tree has more than one root.
    #[error("{file}: the link tree has several roots: {roots:?}")]
    MultipleRoots {
        /// The URDF file.
        file: String,
        /// Every link without a parent joint.
        roots: Vec<String>,
    },
    /// The joints form a cycle (or every link has a parent).
    #[error("{file}: the joints form a cycle through link '{link}'")]
    Cycle {
        /// The URDF file.
        file: String,
        /// A link on the cycle.
        link: String,
    },
    /// A link has two parent joints.
    #[error("{file}: link '{link}' is the child of two joints ('{first}' and '{second}')")]
    TwoParents {
        /// The URDF file.
        file: String,
        /// The link.
        link: String,
        /// The first parent joint.
        first: String,
        /// The second parent joint.
        second: String,
    },
    /// Two links or two joints share a name.
    #[error("{file}: duplicate {kind} name '{name}'")]
    DuplicateName {
        /// The URDF file.
        file: String,
        /// `link` or `joint`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A joint's lower position limit exceeds its upper limit.
    #[error("{file}: joint '{joint}' has lower limit {lower} > upper limit {upper}")]
    InvalidLimits {
        /// The URDF file.
        file: String,
        /// The joint.
        joint: String,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// A number in the robot description is NaN or infinite where it must be finite.
    #[error("{file}: {element}: {field} is {value}, expected a finite number")]
    NonFinite {
        /// The URDF file.
        file: String,
        /// The element (e.g. `joint 'j1'`).
        element: String,
        /// The attribute (e.g. `origin xyz`).
        field: String,
        /// The offending value.
        value: f64,
    },
    /// A non-fixed joint has a zero-length axis.
    #[error("{file}: joint '{joint}' has a zero axis {axis:?}")]
    ZeroAxis {
        /// The URDF file.
        file: String,
        /// The joint.
        joint: String,
        /// The axis as written.
        axis: [f64; 3],
    },
    /// A joint type armplan does not model.
    #[error("{file}: joint '{joint}' has unsupported type '{kind}' (supported: revolute, continuous, prismatic, fixed)")]
    UnsupportedJoint {
        /// The URDF file.
        file: String,
        /// The joint.
        joint: String,
        /// The type as written.
        kind: String,
    },
    /// A mimic joint follows a joint the URDF does not define, or a chain of mimics loops.
    #[error("{file}: joint '{joint}' mimics '{target}', {reason}")]
    BadMimic {
        /// The URDF file.
        file: String,
        /// The mimic joint.
        joint: String,
        /// The joint it follows.
        target: String,
        /// Why that is not allowed.
        reason: &'static str,
    },
    /// A link name given for chain selection (or a query) is not in the robot.
    #[error("{file}: unknown {role} link '{link}'")]
    UnknownLink {
        /// The URDF file.
        file: String,
        /// `base`, `tip`, or what the link was asked for.
        role: &'static str,
        /// The link name.
        link: String,
    },
    /// `base_link` is not an ancestor of `tip_link`.
    #[error("{file}: link '{base}' is not an ancestor of '{tip}', so they do not bound a chain")]
    NotAChain {
        /// The URDF file.
        file: String,
        /// The base link.
        base: String,
        /// The tip link.
        tip: String,
    },
    /// A mesh file named by the URDF was not found.
    #[error("mesh '{uri}' of link '{link}' not found (searched {searched:?})")]
    MeshNotFound {
        /// The link whose geometry names the mesh.
        link: String,
        /// The URI as written in the URDF.
        uri: String,
        /// The candidate paths tried.
        searched: Vec<PathBuf>,
    },

    // ---------------------------------------------------------------- configurations
    /// A configuration has the wrong number of joint values.
    #[error("configuration has {got} values, the robot has {expected} active joints")]
    WrongJointCount {
        /// Active joints of the robot.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A configuration holds NaN or an infinity.
    #[error("joint '{joint}' value is {value}, expected a finite number")]
    NonFiniteJoint {
        /// The joint.
        joint: String,
        /// The value given.
        value: f64,
    },
    /// A frame buffer has the wrong length.
    #[error("frame buffer holds {got} poses, the robot has {expected} links")]
    WrongFrameCount {
        /// Links of the robot.
        expected: usize,
        /// Poses in the buffer.
        got: usize,
    },
    /// A command-line or API argument is out of its domain.
    #[error("invalid {what}: {value} ({reason})")]
    InvalidArgument {
        /// The argument.
        what: String,
        /// Its value, as given.
        value: String,
        /// What is required.
        reason: String,
    },

    // ---------------------------------------------------------------- collision
    /// An obstacle has a bad size, pose or shape.
    #[error("{file}: obstacle '{obstacle}': {message}")]
    InvalidObstacle {
        /// The scene file (or `<world>` when built in code).
        file: String,
        /// The obstacle's name.
        obstacle: String,
        /// What is wrong, with the value.
        message: String,
    },
    /// A request names a joint the robot lacks.
    #[error("{file}: joint '{joint}' is not a joint of robot '{robot}'")]
    UnknownJoint {
        /// The file with the name.
        file: String,
        /// The joint name.
        joint: String,
        /// The robot.
        robot: String,
    },

    // ---------------------------------------------------------------- planning
    /// The start or goal of a problem is outside the joint limits.
    #[error("{which}: joint '{joint}' = {value} is outside its limits [{lower}, {upper}]")]
    OutOfLimits {
        /// `start` or `goal`.
        which: &'static str,
        /// The joint.
        joint: String,
        /// Its value.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// The start or goal of a problem is in collision.
    #[error("{which} is in collision ({contacts})")]
    InCollision {
        /// `start` or `goal`.
        which: &'static str,
        /// The contacts, `a <-> b, …`.
        contacts: String,
    },

    // ---------------------------------------------------------------- files of our own formats
    /// A number outside the physical range armplan accepts (lengths and
    /// positions within ±1e4 m, joint limits within ±1e4 rad or m).
    #[error(
        "{file}: {element}: {field} is {value}, outside the accepted range (|value| ≤ {limit})"
    )]
    OutOfRange {
        /// File.
        file: String,
        /// Element (`joint 'j1'`, `obstacle 'box'`, …).
        element: String,
        /// Field (`origin xyz`, `limit upper`, …).
        field: String,
        /// The value.
        value: f64,
        /// The largest magnitude accepted.
        limit: f64,
    },
    /// An SRDF (or a request, scene, suite) names a group the SRDF lacks.
    #[error("{file}: no planning group '{group}' (groups: {})", known.join(", "))]
    UnknownGroup {
        /// The SRDF.
        file: String,
        /// The group asked for.
        group: String,
        /// The groups the SRDF defines.
        known: Vec<String>,
    },
    /// A goal or start names other joints than the planning group's.
    #[error(
        "{file}: {what} must name exactly the joints of group '{group}': {}",
        describe_mismatch(missing, extra)
    )]
    GroupJointMismatch {
        /// The request file.
        file: String,
        /// Which list (`goal joint_constraints`, `start_state`, …).
        what: String,
        /// The group.
        group: String,
        /// Group joints it lacks.
        missing: Vec<String>,
        /// Joints it names that are not the group's.
        extra: Vec<String>,
    },
    /// A TOML / JSON / YAML file of one of our formats is malformed.
    #[error("{file}: {message}")]
    Format {
        /// The file.
        file: String,
        /// What is wrong, naming the element.
        message: String,
    },

    /// A plot could not be drawn or encoded.
    #[error("cannot draw plot {file}: {message}")]
    Plot {
        /// The plot file.
        file: String,
        /// What the plotting or rendering library said.
        message: String,
    },

    // ---- grid and graph
    /// A grid cell given as start, goal or update lies outside the grid.
    #[error("{what} cell ({x}, {y}) is outside the {width}x{height} grid")]
    OutOfGrid {
        /// `start`, `goal`, or what the cell was given for.
        what: &'static str,
        /// Column asked for.
        x: i64,
        /// Row asked for.
        y: i64,
        /// Grid width in cells.
        width: usize,
        /// Grid height in cells.
        height: usize,
    },
    /// A start or goal cell is an obstacle (or unknown, or inside the inflation).
    #[error("{what} cell ({x}, {y}) is not free")]
    BlockedCell {
        /// `start` or `goal`.
        what: &'static str,
        /// Column.
        x: usize,
        /// Row.
        y: usize,
    },
    /// A graph query names a node the graph does not have.
    #[error("unknown graph node '{node}'")]
    UnknownNode {
        /// The node as given.
        node: String,
    },
    /// Start and goal are valid but no path connects them.
    #[error("no path from {from} to {to}")]
    NoPath {
        /// The start, as text (a cell `(x, y)` or a node name).
        from: String,
        /// The goal, as text.
        to: String,
    },
    /// A path connects start and goal, but every one costs more than the
    /// largest finite `f64` (about 1.8e308): the sum of its edge costs overflows.
    #[error("every path from {from} to {to} costs more than {max:e} (the sum of its edge costs overflows)", max = f64::MAX)]
    CostOverflow {
        /// The start, as text (a node name).
        from: String,
        /// The goal, as text.
        to: String,
    },

    // ---------------------------------------------------------------- visualization
    /// A rerun recording could not be created, written, sent or read back
    /// (or armplan was built without the `rerun` feature).
    #[error("recording {target}: {message}")]
    Recording {
        /// Where the recording goes: the `.rrd` file, `viewer` or the viewer's address.
        target: String,
        /// What went wrong.
        message: String,
    },

    // ---- local grid planners
    /// A local or sensor-based grid planner stopped short of the goal by its
    /// own rule (a potential field's local minimum, a Bug algorithm's proof
    /// that the goal is unreachable, a step limit).
    #[error("{algorithm} did not reach the goal: {outcome}")]
    NotReached {
        /// The planner's name (`potential`, `bug2`, …).
        algorithm: &'static str,
        /// How it ended, as `result:` prints it.
        outcome: String,
    },
}

impl Error {
    /// Wraps an I/O error with the path it concerns.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}

fn describe_mismatch(missing: &[String], extra: &[String]) -> String {
    let mut parts = Vec::new();
    if !missing.is_empty() {
        parts.push(format!("missing {}", missing.join(", ")));
    }
    if !extra.is_empty() {
        parts.push(format!("not in the group: {}", extra.join(", ")));
    }
    parts.join("; ")
}
