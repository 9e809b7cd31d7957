//! From a scene to a ready checker: robot, sphere model, allowed-collision
//! matrix, world, [`CollisionChecker`].
//!
//! Sphere model, first that applies: `SetupOptions::spheres`, the scene's
//! `robot.spheres`, the URDF itself when it is spherized. Allowed pairs:
//! adjacent links (see [`AllowedCollisionMatrix::adjacent`]), the SRDF's
//! `disable_collisions`, the scene's allowed pairs. With an SRDF and a
//! request naming a group defined by a `<chain>`, the chain is that group's.

use std::path::PathBuf;
use std::sync::Arc;

use crate::collision::{AllowedCollisionMatrix, CollisionChecker, ExactChecker, World};
use crate::error::{Error, Result};
use crate::robot::{ChainSpec, Robot, SphereModel};
use crate::scene::{moveit, Query, Scene};

/// What the caller adds to or overrides in a scene.
#[derive(Debug, Clone, Default)]
pub struct SetupOptions {
    /// URDF (required for MoveIt scenes, which name none).
    pub robot: Option<PathBuf>,
    /// SRDF with `disable_collisions` (and groups).
    pub srdf: Option<PathBuf>,
    /// Sphere file.
    pub spheres: Option<PathBuf>,
    /// Planning group (from a MoveIt request) to take the chain from the SRDF.
    pub group: Option<String>,
    /// Chain base override.
    pub base_link: Option<String>,
    /// Chain tip override.
    pub tip_link: Option<String>,
}

/// Everything needed to check and plan in one scene.
#[derive(Debug)]
pub struct Setup {
    /// The scene as loaded.
    pub scene: Scene,
    /// The robot (chain selected).
    pub robot: Arc<Robot>,
    /// The allowed-collision matrix in use.
    pub acm: AllowedCollisionMatrix,
    /// The obstacles.
    pub world: Arc<World>,
    /// The sphere checker.
    pub checker: Arc<CollisionChecker>,
    /// SRDF pairs that named links the robot lacks.
    pub skipped_srdf_pairs: Vec<(String, String)>,
}

impl Setup {
    /// Builds robot, spheres, ACM, world and checker for `scene`.
    pub fn new(scene: Scene, opts: &SetupOptions) -> Result<Setup> {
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
        let srdf_text = match &srdf_path {
            Some(p) => Some(std::fs::read_to_string(p).map_err(|e| Error::io(p, e))?),
            None => None,
        };
        let mut chain = ChainSpec {
            base_link: opts.base_link.clone().or(spec.base_link.clone()),
            tip_link: opts.tip_link.clone().or(spec.tip_link.clone()),
        };
        if let (Some(text), Some(group), None) = (&srdf_text, &opts.group, &chain.tip_link) {
            if let Some((b, t)) = moveit::srdf_group_chain(text, group) {
                chain = ChainSpec::new(b, t);
            }
        }
        let robot = Arc::new(Robot::from_urdf_file_with(&urdf, &chain)?);
        let mut spheres =
            SphereModel::load_for(&robot, opts.spheres.as_deref().or(spec.spheres.as_deref()))?;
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
        if let (Some(text), Some(p)) = (&srdf_text, &srdf_path) {
            skipped = acm.merge_srdf_str(&robot, text, &p.display().to_string())?;
        }
        for (a, b) in &scene.allowed {
            // Pairs naming obstacles or unknown links do not concern the robot.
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
        Ok(Setup {
            scene,
            robot,
            acm,
            world,
            checker,
            skipped_srdf_pairs: skipped,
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

    /// Reads a MoveIt request for this setup's robot.
    pub fn request(&self, path: &std::path::Path) -> Result<Query> {
        Ok(moveit::load_motion_plan_request(path, &self.robot)?.query)
    }
}
