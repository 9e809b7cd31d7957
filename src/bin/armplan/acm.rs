//! `armplan acm ROBOT.urdf [--spheres FILE] [--samples N] [--seed S] [-o FILE]`:
//! finds adjacent, never- and always-colliding link pairs by sampling (as
//! MoveIt's setup assistant does) and writes them as SRDF `disable_collisions`.
//! Samples every movable joint of the robot (a tree: all its chains).
//!
//! With `--srdf IN`, the output is IN as written (groups, states, its own
//! pairs and their reasons) with the pairs it lacks added before `</robot>`.

use std::fmt::Write;
use std::path::PathBuf;
use std::sync::Arc;

use armplan::collision::{AllowedCollisionMatrix, CollisionChecker, World};
use armplan::robot::Srdf;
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
    /// Existing SRDF to merge with: keep it whole and add only the pairs it lacks.
    #[arg(long)]
    srdf: Option<PathBuf>,
    /// Output SRDF file (default: standard output).
    #[arg(short, long)]
    output: Option<PathBuf>,
}

pub fn run(a: Args) -> armplan::Result<()> {
    if let Some(o) = &a.output {
        armplan::util::check_output_path(o)?;
    }
    let robot = Arc::new(Robot::from_urdf_file(&a.urdf)?.with_all_joints());
    let base = match &a.srdf {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| armplan::Error::io(p, e))?;
            let parsed = Srdf::parse(&text, &p.display().to_string())?;
            Some((text, parsed))
        }
        None => None,
    };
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
    let mut pairs: Vec<(usize, usize, &str)> = Vec::new();
    for (x, y) in adjacent.pairs() {
        pairs.push((x, y, "Adjacent"));
    }
    for &(x, y) in &defaults {
        pairs.push((x, y, "Default"));
    }
    for (x, y, c) in found
        .into_iter()
        .filter(|(x, y, _)| !defaults.contains(&(*x, *y)))
    {
        pairs.push((x, y, if c == 0 { "Never" } else { "Always" }));
    }
    let line = |x: usize, y: usize, reason: &str| {
        format!(
            "  <disable_collisions link1=\"{}\" link2=\"{}\" reason=\"{reason}\"/>\n",
            links[x].name, links[y].name
        )
    };
    let mut counts = std::collections::BTreeMap::new();
    let out = match &base {
        None => {
            let mut out = String::new();
            let _ = writeln!(
                out,
                "<?xml version=\"1.0\"?>\n<!-- armplan acm {}: {} samples, seed {} -->\n<robot name=\"{}\">",
                a.urdf.display(),
                a.samples,
                a.seed,
                robot.name()
            );
            for &(x, y, reason) in &pairs {
                *counts.entry(reason).or_insert(0usize) += 1;
                out.push_str(&line(x, y, reason));
            }
            out.push_str("</robot>\n");
            out
        }
        Some((text, srdf)) => {
            let known = |x: &str, y: &str| {
                srdf.disabled
                    .iter()
                    .any(|p| (p.link1 == x && p.link2 == y) || (p.link1 == y && p.link2 == x))
            };
            let mut added = format!(
                "  <!-- added by armplan acm {}: {} samples, seed {} -->\n",
                a.urdf.display(),
                a.samples,
                a.seed
            );
            for &(x, y, reason) in &pairs {
                if !known(&links[x].name, &links[y].name) {
                    *counts.entry(reason).or_insert(0usize) += 1;
                    added.push_str(&line(x, y, reason));
                }
            }
            insert_before_close(text, &added).ok_or_else(|| armplan::Error::Format {
                file: a
                    .srdf
                    .as_ref()
                    .map(|p| p.display().to_string())
                    .unwrap_or_default(),
                message: "no closing </robot> tag to add pairs before".into(),
            })?
        }
    };
    match &a.output {
        Some(p) => armplan::util::write_file(p, &out)?,
        None => print!("{out}"),
    }
    let n = |r: &str| counts.get(r).copied().unwrap_or(0);
    eprintln!(
        "pairs {}: {} adjacent, {} default, {} never, {} always",
        if base.is_some() { "added" } else { "disabled" },
        n("Adjacent"),
        n("Default"),
        n("Never"),
        n("Always")
    );
    Ok(())
}

/// `text` with `insert` placed before its last `</robot>` (the root's end tag).
fn insert_before_close(text: &str, insert: &str) -> Option<String> {
    let i = text.rfind("</robot>")?;
    Some(format!("{}{insert}{}", &text[..i], &text[i..]))
}
