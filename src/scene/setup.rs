//! From a scene to a ready checker: robot, planning group, held joints,
//! sphere model, allowed-collision matrix, world, [`CollisionChecker`].
//!
//! The steps, in order:
//! 1. **Robot and group.** The URDF (option or scene), its SRDF (option or
//!    scene) parsed as XML ([`Srdf`]). The planned joints: the group named by
//!    [`SetupOptions::group`] (`--group`), else the request's `group_name`,
//!    else the scene's `robot.group`, resolved by MoveIt's rule
//!    ([`Srdf::group_joints`]: chains, joint and link lists, subgroups). A
//!    group the SRDF lacks is an error naming the groups it has; a group with
//!    no SRDF is an error. Without a group: the chain of `base_link` /
//!    `tip_link`, or the default chain.
//! 2. **Full robot state.** With a MoveIt request, its start state's values
//!    for the robot's other joints hold them still (not at 0); names the URDF
//!    lacks are ignored and listed once in [`Setup::warnings`]. A planar or
//!    floating SRDF virtual joint takes its pose from the request's
//!    `multi_dof_joint_state` (a fixed one stays at the world origin).
//! 3. **Spheres**: [`SetupOptions::spheres`], the scene's `robot.spheres`,
//!    or the URDF itself when it is spherized.
//! 4. **Allowed pairs**: adjacent links ([`AllowedCollisionMatrix::adjacent`]),
//!    the SRDF's `disable_collisions`, the scene's allowed pairs; then the
//!    SRDF's *gaps*: link pairs whose spheres touch in at least
//!    [`ALWAYS_FRACTION`] of [`SetupOptions::acm_samples`] seeded random
//!    configurations of the whole robot (the MoveIt setup assistant's
//!    "Always" rule) that the SRDF does not disable. They are disabled, each
//!    with a warning, unless [`SetupOptions::strict_acm`] keeps the SRDF as
//!    written ([`Setup::acm_gaps`] lists them either way).
//! 5. **World and checker.** Query ends that name SRDF `group_state`s are
//!    filled in.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::collision::{AllowedCollisionMatrix, CollisionChecker, ExactChecker, World};
use crate::error::{Error, Result, ResultExt};
use crate::robot::srdf::VirtualJointKind;
use crate::robot::{ChainSpec, Robot, SphereModel, Srdf};
use crate::scene::moveit::{self, MotionPlanRequest};
use crate::scene::{Query, Scene};

pub use crate::collision::checker::ALWAYS_FRACTION;

/// Default number of configurations sampled for SRDF gaps.
pub const DEFAULT_ACM_SAMPLES: usize = 1000;

/// Seed of the SRDF-gap sampling (fixed: the same robot gives the same gaps).
pub const ACM_SEED: u64 = 0x005e_edac;

type GapCache = std::sync::Mutex<std::collections::HashMap<String, Vec<AcmGap>>>;
static GAP_CACHE: std::sync::LazyLock<GapCache> = std::sync::LazyLock::new(Default::default);

/// What the caller adds to or overrides in a scene.
#[derive(Debug, Clone)]
pub struct SetupOptions {
    /// URDF (required for MoveIt scenes, which name none).
    pub robot: Option<PathBuf>,
    /// SRDF with groups, named states and `disable_collisions`.
    pub srdf: Option<PathBuf>,
    /// Sphere file.
    pub spheres: Option<PathBuf>,
    /// Planning group (overrides the request's and the scene's).
    pub group: Option<String>,
    /// MoveIt `MotionPlanRequest`: its group, start, goal and full start state.
    pub request: Option<PathBuf>,
    /// Chain base override.
    pub base_link: Option<String>,
    /// Chain tip override.
    pub tip_link: Option<String>,
    /// Keep the SRDF's allowed pairs as written: do not disable the
    /// always-colliding pairs it misses (they are still reported).
    pub strict_acm: bool,
    /// Configurations sampled to find always-colliding pairs (0: skip).
    pub acm_samples: usize,
}

impl Default for SetupOptions {
    fn default() -> Self {
        SetupOptions {
            robot: None,
            srdf: None,
            spheres: None,
            group: None,
            request: None,
            base_link: None,
            tip_link: None,
            strict_acm: false,
            acm_samples: DEFAULT_ACM_SAMPLES,
        }
    }
}

/// A link pair that collides in (nearly) every configuration but is not
/// disabled by the SRDF.
#[derive(Debug, Clone, PartialEq)]
pub struct AcmGap {
    /// First link.
    pub link1: String,
    /// Second link.
    pub link2: String,
    /// Fraction of sampled configurations in contact.
    pub fraction: f64,
    /// Configurations sampled.
    pub samples: usize,
    /// `true` when the pair was disabled (not strict).
    pub disabled: bool,
}

/// Everything needed to check and plan in one scene.
#[derive(Debug)]
pub struct Setup {
    /// The scene as loaded (named query ends filled in).
    pub scene: Scene,
    /// The robot (group or chain selected, other joints held).
    pub robot: Arc<Robot>,
    /// The allowed-collision matrix in use.
    pub acm: AllowedCollisionMatrix,
    /// The obstacles.
    pub world: Arc<World>,
    /// The sphere checker.
    pub checker: Arc<CollisionChecker>,
    /// SRDF pairs that named links the robot lacks.
    pub skipped_srdf_pairs: Vec<(String, String)>,
    /// The SRDF, when one was given.
    pub srdf: Option<Srdf>,
    /// The MoveIt request, when one was given.
    pub request: Option<MotionPlanRequest>,
    /// Always-colliding pairs the SRDF misses.
    pub acm_gaps: Vec<AcmGap>,
    /// One line per thing the caller should tell the user (the library
    /// never prints): ignored start-state joints, disabled SRDF gaps.
    pub warnings: Vec<String>,
}

fn group_without_srdf(group: &str, scene: &Path) -> Error {
    Error::InvalidArgument {
        what: "planning group".into(),
        value: group.into(),
        reason: format!(
            "{}: a group needs an SRDF that defines it (--srdf, or robot.srdf in the scene)",
            scene.display()
        ),
    }
}

impl Setup {
    /// Builds robot, spheres, ACM, world and checker for `scene`.
    pub fn new(mut scene: Scene, opts: &SetupOptions) -> Result<Setup> {
        let spec = scene.robot.clone().unwrap_or_default();
        let urdf = opts.robot.clone().or(if spec.urdf.as_os_str().is_empty() {
            None
        } else {
            Some(spec.urdf.clone())
        });
        let urdf = urdf.ok_or_else(|| Error::InvalidArgument {
            what: "robot".into(),
            value: scene.file.display().to_string(),
            reason: "the scene names no robot URDF: pass one (--robot)".into(),
        })?;
        let srdf_path = opts.srdf.clone().or(spec.srdf.clone());
        let srdf = srdf_path.as_ref().map(Srdf::load).transpose()?;
        let request_group = match &opts.request {
            Some(r) => moveit::request_group(r)?,
            None => None,
        };
        let group = opts.group.clone().or(request_group).or(spec.group.clone());
        let chain = ChainSpec {
            base_link: opts.base_link.clone().or(spec.base_link.clone()),
            tip_link: opts.tip_link.clone().or(spec.tip_link.clone()),
        };
        let mut robot = Robot::from_urdf_file_with(&urdf, &chain)?;
        if let Some(g) = &group {
            let s = srdf
                .as_ref()
                .ok_or_else(|| group_without_srdf(g, &scene.file))?;
            if chain.base_link.is_some() || chain.tip_link.is_some() {
                return Err(Error::InvalidArgument {
                    what: "planning group".into(),
                    value: g.clone(),
                    reason: format!(
                        "{}: give either a group or base_link/tip_link, not both",
                        scene.file.display()
                    ),
                });
            }
            robot = robot.with_group(s, g)?;
        }
        let mut warnings = Vec::new();
        let request = match &opts.request {
            Some(r) => {
                let req = moveit::load_motion_plan_request(r, &robot)?;
                if !req.ignored.is_empty() {
                    warnings.push(format!(
                        "{}: start_state joints not in robot '{}' ignored: {}",
                        r.display(),
                        robot.name(),
                        req.ignored.join(", ")
                    ));
                }
                robot = robot.with_held_positions(&req.held)?;
                Some(req)
            }
            None => None,
        };
        if let Some(s) = &srdf {
            let root = robot.links()[robot.root()].name.clone();
            if let Some(vj) = s.virtual_joints.iter().find(|v| v.child_link == root) {
                if vj.kind != VirtualJointKind::Fixed {
                    let pose = request
                        .as_ref()
                        .and_then(|r| r.multi_dof.iter().find(|(n, _)| *n == vj.name))
                        .map(|(_, p)| *p);
                    if let Some(p) = pose {
                        robot = robot.with_root_pose(p)?;
                    }
                }
            }
        }
        let robot = Arc::new(robot);
        let mut spheres =
            SphereModel::load_for(&robot, opts.spheres.as_deref().or(spec.spheres.as_deref()))?;
        let uncovered = spheres.uncovered_moving_links(&robot);
        if !uncovered.is_empty() {
            let names: Vec<&str> = uncovered
                .iter()
                .map(|&l| robot.links()[l].name.as_str())
                .collect();
            return Err(Error::InvalidArgument {
                what: "sphere model".into(),
                value: opts
                    .spheres
                    .as_deref()
                    .or(spec.spheres.as_deref())
                    .map(|p| p.display().to_string())
                    .unwrap_or_else(|| robot.source().to_string()),
                reason: format!(
                    "no spheres for links that have collision geometry and move when planning: {} (`armplan spherize` covers every link)",
                    names.join(", ")
                ),
            });
        }
        if let Some(pad) = spec.sphere_padding {
            if !(pad.is_finite() && (0.0..=0.1).contains(&pad)) {
                return Err(Error::Format {
                    file: scene.file.display().to_string(),
                    message: format!("robot.sphere_padding is {pad}, expected 0 to 0.1 m"),
                });
            }
            spheres = spheres.padded(pad);
        }
        let mut acm = AllowedCollisionMatrix::adjacent(&robot, |l| !spheres.ranges[l].is_empty());
        let mut skipped = Vec::new();
        if let Some(s) = &srdf {
            skipped = acm.merge_srdf(&robot, s);
        }
        let mut acm_gaps = Vec::new();
        if let (Some(s), true) = (&srdf, opts.acm_samples > 0) {
            // The gaps are a property of URDF + spheres + SRDF (not of the
            // scene): computed once per process for each such triple.
            let key = format!(
                "{}|{}|{:?}|{:?}|{}|{}",
                urdf.display(),
                s.file,
                opts.spheres.as_deref().or(spec.spheres.as_deref()),
                spec.sphere_padding,
                robot.group_name().unwrap_or(""),
                opts.acm_samples
            );
            let cached = GAP_CACHE.lock().ok().and_then(|c| c.get(&key).cloned());
            acm_gaps = match cached {
                Some(g) => g,
                None => {
                    let g = find_acm_gaps(&robot, &spheres, &acm, opts.acm_samples)?;
                    if let Ok(mut c) = GAP_CACHE.lock() {
                        c.insert(key, g.clone());
                    }
                    g
                }
            };
            for g in &mut acm_gaps {
                if !opts.strict_acm {
                    acm.allow_named(&robot, &g.link1, &g.link2);
                    g.disabled = true;
                    warnings.push(format!(
                        "{}: links '{}' and '{}' collide in {:.1}% of {} random configurations and the SRDF does not disable them: disabled (--strict-acm keeps the SRDF as written)",
                        s.file,
                        g.link1,
                        g.link2,
                        100.0 * g.fraction,
                        g.samples
                    ));
                }
            }
        }
        // Our own scene files name robot links or obstacles in their
        // allowed pairs; any other name is a typo, and an error. (A MoveIt
        // scene's matrix may name links of a larger robot: those are skipped.)
        let own = matches!(
            scene.file.extension().and_then(|e| e.to_str()),
            Some("toml" | "json")
        );
        for (a, b) in &scene.allowed {
            if own {
                for n in [a, b] {
                    let known = robot.link_index(n).is_some()
                        || scene.obstacles.iter().any(|o| &o.name == n);
                    if !known {
                        return Err(Error::Format {
                            file: scene.file.display().to_string(),
                            message: format!(
                                "allowed_collisions names '{n}', which is neither a link of robot '{}' nor an obstacle",
                                robot.name()
                            ),
                        });
                    }
                }
            }
            // Pairs naming obstacles do not concern the robot's matrix.
            acm.allow_named(&robot, a, b);
        }
        let world = Arc::new(World::new(
            scene.obstacles.clone(),
            &scene.file.display().to_string(),
        )?);
        let checker = Arc::new(CollisionChecker::new(
            robot.clone(),
            spheres,
            world.clone(),
            acm.clone(),
        )?);
        for n in std::mem::take(&mut scene.named) {
            let s = srdf.as_ref().ok_or_else(|| Error::InvalidArgument {
                what: "named state".into(),
                value: n.state.clone(),
                reason: format!(
                    "{}: query '{}' names a state, which needs an SRDF",
                    scene.file.display(),
                    scene.queries[n.query].name
                ),
            })?;
            let q = named_state(s, &robot, &n.state)?;
            let query = &mut scene.queries[n.query];
            if n.goal {
                query.goal = q;
            } else {
                query.start = q;
            }
        }
        // Every query fits the planned joints: checked here, naming the file
        // and the query, not later by a planner that knows neither.
        for q in &scene.queries {
            for (which, v) in [("start", &q.start), ("goal", &q.goal)] {
                robot
                    .check_configuration(v)
                    .context(|| format!("{}: query '{}' {which}", scene.file.display(), q.name))?;
            }
        }
        Ok(Setup {
            scene,
            robot,
            acm,
            world,
            checker,
            skipped_srdf_pairs: skipped,
            srdf,
            request,
            acm_gaps,
            warnings,
        })
    }

    /// Loads a scene file and builds the setup.
    pub fn load(path: impl AsRef<std::path::Path>, opts: &SetupOptions) -> Result<Setup> {
        Self::new(Scene::load(path)?, opts)
    }

    /// The exact (parry3d) checker on the robot's own collision geometry.
    pub fn exact(&self) -> Result<ExactChecker> {
        ExactChecker::new(self.robot.clone(), self.world.clone(), self.acm.clone())
    }

    /// Reads a MoveIt request for this setup's robot and returns its query.
    ///
    /// The request's start state must agree with the joints this setup holds
    /// (a request loaded through [`SetupOptions::request`] does): a value for
    /// a held joint that differs from the held position is an error, since
    /// planning would otherwise start from another state than the one asked.
    pub fn request(&self, path: &std::path::Path) -> Result<Query> {
        let req = moveit::load_motion_plan_request(path, &self.robot)?;
        for (name, v) in &req.held {
            if let Some(j) = self.robot.joint_index(name) {
                let jt = &self.robot.joints()[j];
                let held = self.robot.held_position(j);
                if jt.kind.is_movable() && jt.mimic.is_none() && (held - v).abs() > 1e-9 {
                    return Err(Error::Format {
                        file: path.display().to_string(),
                        message: format!(
                            "start_state holds joint '{name}' at {v}, but this setup holds it at {held}: load the request with the setup (SetupOptions::request, --request)"
                        ),
                    });
                }
            }
        }
        Ok(req.query)
    }

    /// The configuration of SRDF `group_state` `name` over the planned joints.
    pub fn named_state(&self, name: &str) -> Result<Vec<f64>> {
        let s = self.srdf.as_ref().ok_or_else(|| Error::InvalidArgument {
            what: "named state".into(),
            value: name.into(),
            reason: "named states need an SRDF (--srdf)".into(),
        })?;
        named_state(s, &self.robot, name)
    }
}

/// `group_state` `name` over `robot`'s planned joints: every planned joint
/// must have a value in it (a state of a larger group serves a subgroup).
pub fn named_state(srdf: &Srdf, robot: &Robot, name: &str) -> Result<Vec<f64>> {
    let st = srdf.group_state(name, robot.group_name())?;
    let names = robot.joint_names();
    let missing: Vec<String> = names
        .iter()
        .filter(|n| !st.values.iter().any(|(j, _)| j == *n))
        .cloned()
        .collect();
    if !missing.is_empty() {
        return Err(Error::GroupJointMismatch {
            file: srdf.file.clone(),
            what: format!("group_state '{name}' (of group '{}')", st.group),
            group: robot
                .group_name()
                .unwrap_or("the default chain")
                .to_string(),
            missing,
            extra: Vec::new(),
        });
    }
    Ok(names
        .iter()
        .map(|n| {
            st.values
                .iter()
                .find(|(j, _)| j == n)
                .map(|(_, v)| *v)
                .unwrap_or(0.0)
        })
        .collect())
}

/// Link pairs not allowed by `acm` whose spheres touch in at least
/// [`ALWAYS_FRACTION`] of `samples` seeded random configurations of every
/// movable joint of the robot (not only the planned ones: the answer is a
/// property of the robot and its sphere model, whatever group is planned).
pub fn find_acm_gaps(
    robot: &Robot,
    spheres: &SphereModel,
    acm: &AllowedCollisionMatrix,
    samples: usize,
) -> Result<Vec<AcmGap>> {
    let whole = Arc::new(robot.with_all_joints());
    let checker = CollisionChecker::new(
        whole.clone(),
        spheres.clone(),
        Arc::new(World::empty()),
        acm.clone(),
    )?;
    let links = whole.links();
    let need = crate::collision::checker::always_count(samples);
    let mut gaps: Vec<AcmGap> = checker
        .pair_collision_counts(samples, ACM_SEED)
        .into_iter()
        .filter(|&(_, _, c)| c >= need)
        .map(|(a, b, c)| AcmGap {
            link1: links[a].name.clone(),
            link2: links[b].name.clone(),
            fraction: c as f64 / samples as f64,
            samples,
            disabled: false,
        })
        .collect();
    gaps.sort_by(|x, y| (&x.link1, &x.link2).cmp(&(&y.link1, &y.link2)));
    Ok(gaps)
}
