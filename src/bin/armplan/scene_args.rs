//! Options shared by the subcommands that load a scene (`check`, `plan`, `view`).

use std::path::{Path, PathBuf};

use armplan::scene::{Query, Setup, SetupOptions};

/// Robot, SRDF, group, spheres and MoveIt request given beside a scene file.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct SceneArgs {
    /// Robot URDF (for scenes that name none, e.g. MoveIt YAML).
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// SRDF: planning groups, named states and disable_collisions pairs.
    #[arg(long)]
    pub srdf: Option<PathBuf>,
    /// Planning group of the SRDF (overrides the request's and the scene's).
    #[arg(long)]
    pub group: Option<String>,
    /// Sphere file (collision_spheres layout).
    #[arg(long)]
    pub spheres: Option<PathBuf>,
    /// MoveIt MotionPlanRequest YAML: its start and goal, planning group and
    /// full start state (joints outside the group hold its values).
    #[arg(long)]
    pub request: Option<PathBuf>,
    /// Keep the SRDF's disable_collisions as written: do not disable the
    /// always-colliding link pairs it misses.
    #[arg(long)]
    pub strict_acm: bool,
}

impl SceneArgs {
    /// Loads `scene` with these options and prints the setup's warnings on stderr.
    pub fn setup(&self, scene: &Path) -> armplan::Result<Setup> {
        let opts = SetupOptions {
            robot: self.robot.clone(),
            srdf: self.srdf.clone(),
            spheres: self.spheres.clone(),
            group: self.group.clone(),
            request: self.request.clone(),
            strict_acm: self.strict_acm,
            ..Default::default()
        };
        let setup = Setup::load(scene, &opts)?;
        for w in &setup.warnings {
            eprintln!("warning: {w}");
        }
        Ok(setup)
    }

    /// The request's query, if a request was given.
    pub fn request_query(&self, setup: &Setup) -> armplan::Result<Option<Query>> {
        Ok(setup.request.as_ref().map(|r| r.query.clone()))
    }
}

/// With `--strict-acm`, a configuration in self-collision through a pair the
/// SRDF misses gets a hint: `armplan acm --srdf FILE` adds such pairs.
pub fn acm_hint(setup: &Setup, contacts: &str) -> Option<String> {
    let g = setup.acm_gaps.iter().find(|g| {
        !g.disabled
            && (contacts.contains(&format!("{} <-> {}", g.link1, g.link2))
                || contacts.contains(&format!("{} <-> {}", g.link2, g.link1)))
    })?;
    let srdf = setup
        .srdf
        .as_ref()
        .map(|s| s.file.as_str())
        .unwrap_or("FILE");
    Some(format!(
        "links '{}' and '{}' collide in {:.1}% of random configurations and {srdf} does not disable them: `armplan acm ROBOT.urdf --srdf {srdf} -o NEW.srdf` would add the pair",
        g.link1,
        g.link2,
        100.0 * g.fraction
    ))
}
