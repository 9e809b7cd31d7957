//! `armplan view [SCENE] [--q a,b,…] [--query NAME] [--rrd FILE | --spawn]`:
//! a rerun recording of a robot in a scene at one configuration, without
//! planning (needs the `rerun` feature).
//!
//! The configuration is `--q`, else the query's start (`--query`, default
//! the first query), else the robot at rest (0 clamped into each joint's
//! limits). Without `--rrd` or `--spawn` the recording goes to `out/view.rrd`.

use std::path::PathBuf;

/// Arguments of `armplan view`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scene file (default: the bundled Panda table scene).
    scene: Option<PathBuf>,
    #[command(flatten)]
    with: crate::scene_args::SceneArgs,
    /// Query whose start to show (default: the first).
    #[arg(long)]
    query: Option<String>,
    /// The configuration to show, comma-separated.
    #[arg(long, allow_hyphen_values = true)]
    q: Option<String>,
    #[command(flatten)]
    viz: crate::viz_args::VizArgs,
}

pub fn run(mut a: Args) -> armplan::Result<()> {
    if !a.viz.wanted() {
        a.viz.rrd = Some(PathBuf::from("out/view.rrd"));
    }
    a.viz.check_available()?;
    let scene = a
        .scene
        .clone()
        .unwrap_or_else(|| PathBuf::from(crate::plan::DEFAULT_SCENE));
    let setup = a.with.setup(&scene)?;
    let q = match &a.q {
        Some(s) => crate::parse_list(s, "--q")?,
        None if !setup.scene.queries.is_empty() => {
            setup.scene.query(a.query.as_deref())?.start.clone()
        }
        None => setup
            .robot
            .position_limits()
            .iter()
            .map(|&(lo, hi)| 0f64.clamp(lo, hi))
            .collect(),
    };
    setup.robot.check_configuration(&q)?;
    record(&a, &setup, &q)
}

#[cfg(feature = "rerun")]
fn record(a: &Args, setup: &armplan::scene::Setup, q: &[f64]) -> armplan::Result<()> {
    let Some(mut rec) = a.viz.open()? else {
        return Ok(());
    };
    rec.log_world(&setup.world)?;
    let report = rec.log_robot(&setup.robot, Some(setup.checker.spheres()))?;
    rec.log_robot_pose(&setup.robot, q, None)?;
    rec.finish()?;
    println!(
        "robot: {} ({} links with visual geometry, {} with collision geometry, {} meshes, {} sphere links)",
        setup.robot.name(),
        report.visual_links,
        report.collision_links,
        report.meshes,
        report.sphere_links
    );
    for p in &report.problems {
        println!("warning: {p}");
    }
    println!("obstacles: {}", setup.world.len());
    println!("recording: {}", a.viz.describe());
    Ok(())
}

#[cfg(not(feature = "rerun"))]
fn record(_: &Args, _: &armplan::scene::Setup, _: &[f64]) -> armplan::Result<()> {
    // check_available() has already refused.
    Ok(())
}
