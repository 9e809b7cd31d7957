//! Options shared by the subcommands that load a scene (`check`, `plan`).

use std::path::{Path, PathBuf};

use armplan::scene::{moveit, Query, Setup, SetupOptions};

/// Robot, SRDF, spheres and MoveIt request given beside a scene file.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SceneArgs {
    /// Robot URDF (for scenes that name none, e.g. MoveIt YAML).
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// SRDF whose disable_collisions pairs (and groups) are honoured.
    #[arg(long)]
    pub srdf: Option<PathBuf>,
    /// Sphere file (collision_spheres layout).
    #[arg(long)]
    pub spheres: Option<PathBuf>,
    /// MoveIt MotionPlanRequest YAML: its start and goal (and planning group).
    #[arg(long)]
    pub request: Option<PathBuf>,
}

impl SceneArgs {
    /// Loads `scene` with these options (the request's group selects the SRDF chain).
    pub fn setup(&self, scene: &Path) -> armplan::Result<Setup> {
        let group = match &self.request {
            Some(r) => moveit::request_group(r)?,
            None => None,
        };
        let opts = SetupOptions {
            robot: self.robot.clone(),
            srdf: self.srdf.clone(),
            spheres: self.spheres.clone(),
            group,
            ..Default::default()
        };
        Setup::load(scene, &opts)
    }

    /// The request's query, if a request was given.
    pub fn request_query(&self, setup: &Setup) -> armplan::Result<Option<Query>> {
        self.request
            .as_deref()
            .map(|r| setup.request(r))
            .transpose()
    }
}
