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
    /// A number that must be positive and finite (a resolution, a limit, a
    /// length) is not.
    #[error(
        "invalid {what}: {value} (must be a positive, finite number{})",
        of_unit(unit)
    )]
    NotPositive {
        /// The argument or field.
        what: String,
        /// Its value.
        value: f64,
        /// Its unit (`rad`, `m`, …; empty when it has none).
        unit: &'static str,
    },
    /// A name (planner, grid algorithm, named state, query …) that is none
    /// of the known ones.
    #[error("{}", describe_unknown(file, what, name, known))]
    UnknownName {
        /// The file the names come from (empty when none).
        file: String,
        /// What kind of name (`planner`, `named state`, …).
        what: String,
        /// The name given.
        name: String,
        /// The names known.
        known: Vec<String>,
    },
    /// An index (of a link, a node, a joint …) past the end.
    #[error("invalid {what}: {index} ({of} has {len}, numbered from 0)")]
    IndexOutOfRange {
        /// What the index is of.
        what: String,
        /// The index given.
        index: usize,
        /// How many there are.
        len: usize,
        /// Whose they are (`robot 'panda'`, `the graph`).
        of: String,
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

    // ---------------------------------------------------------------- context
    /// An error met while doing `what` (reading a query of a scene, a row of
    /// a scenario file, an obstacle of a world …): the message is
    /// `{what}: {source}`, and [`Error::root`] (or `source()`) gives the
    /// typed error underneath.
    #[error("{what}: {source}")]
    Context {
        /// What was being done, naming the file and element.
        what: String,
        /// The error it met.
        #[source]
        source: Box<Error>,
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

    // ---------------------------------------------------------------- inverse kinematics
    /// No joint values put the link at the target within the time budget
    /// (reported by callers that need one: the library's IK returns an
    /// empty list).
    #[error("no solution for link '{link}' at {target} within {time_s} s ({attempts} descents, {rejected} solutions in collision)")]
    NoIkSolution {
        /// The target link.
        link: String,
        /// The target, as given (`x,y,z[,qx,qy,qz,qw]`).
        target: String,
        /// The budget (s).
        time_s: f64,
        /// Descents run.
        attempts: u32,
        /// Converged descents rejected by the collision checker.
        rejected: u32,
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

impl Error {
    /// This error as met while doing `what` ([`Error::Context`]).
    pub fn context(self, what: impl Into<String>) -> Self {
        Error::Context {
            what: what.into(),
            source: Box::new(self),
        }
    }

    /// The typed error under every [`Error::Context`] layer.
    ///
    /// ```
    /// use armplan::Error;
    /// let e = Error::NoPath { from: "a".into(), to: "b".into() }
    ///     .context("scenarios.scen: line 3");
    /// assert_eq!(e.to_string(), "scenarios.scen: line 3: no path from a to b");
    /// assert!(matches!(e.root(), Error::NoPath { .. }));
    /// ```
    pub fn root(&self) -> &Error {
        match self {
            Error::Context { source, .. } => source.root(),
            e => e,
        }
    }
}

/// [`Error::context`] on results: `load(f).context(|| format!("{f}: query"))`.
pub trait ResultExt<T> {
    /// The error, if any, as met while doing `what()`.
    fn context<S: Into<String>>(self, what: impl FnOnce() -> S) -> Result<T>;
}

impl<T> ResultExt<T> for Result<T> {
    fn context<S: Into<String>>(self, what: impl FnOnce() -> S) -> Result<T> {
        self.map_err(|e| e.context(what()))
    }
}

impl Error {
    /// `Ok(value)` when `value` is positive and finite, else
    /// [`Error::NotPositive`] naming `what` and `unit`.
    ///
    /// ```
    /// use armplan::Error;
    /// assert_eq!(Error::positive("resolution", 0.01, "rad").unwrap(), 0.01);
    /// let e = Error::positive("resolution", -1.0, "rad").unwrap_err();
    /// assert_eq!(e.to_string(), "invalid resolution: -1 (must be a positive, finite number of rad)");
    /// ```
    pub fn positive(what: impl Into<String>, value: f64, unit: &'static str) -> Result<f64> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(Error::NotPositive {
                what: what.into(),
                value,
                unit,
            })
        }
    }

    /// [`Error::UnknownName`]: `name` is none of `known` (of `file`, when
    /// not empty); the message lists them and suggests the closest.
    pub fn unknown_name<S: AsRef<str>>(
        file: impl Into<String>,
        what: impl Into<String>,
        name: impl Into<String>,
        known: impl IntoIterator<Item = S>,
    ) -> Self {
        Error::UnknownName {
            file: file.into(),
            what: what.into(),
            name: name.into(),
            known: known.into_iter().map(|k| k.as_ref().to_string()).collect(),
        }
    }
}

fn of_unit(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" of {unit}")
    }
}

fn describe_unknown(file: &str, what: &str, name: &str, known: &[String]) -> String {
    let at = if file.is_empty() {
        String::new()
    } else {
        format!("{file}: ")
    };
    let list = if known.is_empty() {
        "none are defined".to_string()
    } else {
        format!("known: {}", known.join(", "))
    };
    let hint = crate::fileio::closest(name, known.iter().map(String::as_str))
        .map(|k| format!(" (did you mean '{k}'?)"))
        .unwrap_or_default();
    format!("{at}unknown {what} '{name}' ({list}){hint}")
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
