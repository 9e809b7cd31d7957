//! `armplan acm ROBOT.urdf [--spheres FILE] [--samples N] [--seed S] [-o FILE]`:
//! finds adjacent, never- and always-colliding link pairs by sampling (as
//! MoveIt's setup assistant does) and writes them as SRDF `disable_collisions`.

use std::fmt::Write;
use std::path::PathBuf;
use std::sync::Arc;

use armplan::collision::{AllowedCollisionMatrix, CollisionChecker, World};
use armplan::Robot;

/// Arguments of `armplan acm`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The URDF (spherized, or give --spheres).
    urdf: PathBuf,
    /// Sphere file (collision_spheres layout).
    #[arg(long)]
    spheres: Option<PathBuf>,
    /// Random configurations to sample.
    #[arg(long, default_value_t = 10_000)]
    samples: usize,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Default configuration: pairs colliding there are disabled ("Default");
    /// comma-separated (default: every joint at 0 clamped into its limits).
    #[arg(long, allow_hyphen_values = true)]
    default_q: Option<String>,
    /// Output SRDF file (default: standard output).
    #[arg(short, long)]
    output: Option<PathBuf>,
}

pub fn run(a: Args) -> armplan::Result<()> {
    let robot = Arc::new(Robot::from_urdf_file(&a.urdf)?);
    let spheres = armplan::robot::SphereModel::load_for(&robot, a.spheres.as_deref())?;
    let adjacent = AllowedCollisionMatrix::adjacent(&robot, |l| !spheres.ranges[l].is_empty());
    let checker = CollisionChecker::new(
        robot.clone(),
        spheres,
        Arc::new(World::empty()),
        adjacent.clone(),
    )?;
    let default_q = match &a.default_q {
        Some(s) => crate::parse_list(s, "--default-q")?,
        None => robot
            .position_limits()
            .iter()
            .map(|&(lo, hi)| 0.0f64.clamp(lo, hi))
            .collect(),
    };
    let defaults = checker.colliding_pairs(&default_q)?;
    let found = checker.sample_acm(a.samples, a.seed);
    let links = robot.links();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<?xml version=\"1.0\"?>\n<!-- armplan acm {}: {} samples, seed {} -->\n<robot name=\"{}\">",
        a.urdf.display(),
        a.samples,
        a.seed,
        robot.name()
    );
    let (mut n_adj, mut n_never, mut n_always, mut n_default) = (0, 0, 0, 0);
    for (x, y) in adjacent.pairs() {
        n_adj += 1;
        let _ = writeln!(
            out,
            "  <disable_collisions link1=\"{}\" link2=\"{}\" reason=\"Adjacent\"/>",
            links[x].name, links[y].name
        );
    }
    for &(x, y) in &defaults {
        n_default += 1;
        let _ = writeln!(
            out,
            "  <disable_collisions link1=\"{}\" link2=\"{}\" reason=\"Default\"/>",
            links[x].name, links[y].name
        );
    }
    for (x, y, c) in found
        .into_iter()
        .filter(|(x, y, _)| !defaults.contains(&(*x, *y)))
    {
        let reason = if c == 0 {
            n_never += 1;
            "Never"
        } else {
            n_always += 1;
            "Always"
        };
        let _ = writeln!(
            out,
            "  <disable_collisions link1=\"{}\" link2=\"{}\" reason=\"{reason}\"/>",
            links[x].name, links[y].name
        );
    }
    out.push_str("</robot>\n");
    match &a.output {
        Some(p) => std::fs::write(p, &out).map_err(|e| armplan::Error::io(p, e))?,
        None => print!("{out}"),
    }
    eprintln!(
        "pairs disabled: {n_adj} adjacent, {n_default} default, {n_never} never, {n_always} always"
    );
    Ok(())
}
