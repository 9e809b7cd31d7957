//! `armplan` — the command-line front end of the armplan library.
//!
//! Each subcommand lives in its own module; every one reports errors on
//! stderr and exits non-zero.

use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

mod acm;
mod bench;
mod check;
mod gen_arm;
mod graph;
mod grid;
mod ik;
mod inspect;
mod plan;
mod polygon;
mod scene_args;
mod spherize;
mod view;
mod viz_args;

/// Motion planning for robot arms and mobile bases.
#[derive(Debug, Parser)]
#[command(name = "armplan", version, about)]
struct Cli {
    /// With no subcommand, armplan runs its main job on the bundled default.
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Plan a collision-free motion (default: the bundled Panda table scene).
    Plan(Box<plan::Args>),
    /// Inverse kinematics: joint values that put a link at a pose.
    Ik(ik::Args),
    /// Print a robot's joints, limits, links, chain and end-effector pose.
    Inspect(inspect::Args),
    /// Write a URDF serial arm with any number of joints.
    GenArm(gen_arm::Args),
    /// Check configurations of a scene for collisions and limits.
    Check(check::Args),
    /// Find link pairs that never or always collide; write SRDF disable_collisions.
    Acm(acm::Args),
    /// Generate a sphere model from a robot's collision geometry, or measure one.
    Spherize(spherize::Args),
    /// Plan on a 2D occupancy grid, or run a Moving AI scenario file.
    Grid(grid::Args),
    /// Plan among polygonal obstacles (visibility graph, …); grid maps are converted exactly.
    Polygon(polygon::Args),
    /// Cheapest path between two nodes of a graph file.
    Graph(graph::Args),
    /// Run a benchmark suite (records), or summarize records (`bench report DIR`).
    Bench(bench::Args),
    /// Write a rerun recording of a robot in a scene at a configuration, without planning.
    View(view::Args),
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so printing into a closed pipe (`armplan … | head`)
    // would panic; take the default action (quiet exit) as other CLIs do.
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to SIG_DFL at start-up, before
    // any other thread exists, has no preconditions.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let mut cmd = command();
    let matches = cmd.get_matches_mut();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.format(&mut cmd).exit());
    let result = match cli.command {
        Some(Command::Plan(a)) => plan::run(*a),
        Some(Command::Ik(a)) => ik::run(a),
        Some(Command::Inspect(a)) => inspect::run(a),
        Some(Command::GenArm(a)) => gen_arm::run(a),
        Some(Command::Check(a)) => check::run(a),
        Some(Command::Acm(a)) => acm::run(a),
        Some(Command::Spherize(a)) => spherize::run(a),
        Some(Command::Grid(a)) => grid::run(a),
        Some(Command::Polygon(a)) => polygon::run(a),
        Some(Command::Graph(a)) => graph::run(a),
        Some(Command::Bench(a)) => bench::run(a),
        Some(Command::View(a)) => view::run(a),
        None => plan::run(plan::Args::bundled_default()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The command line of [`Cli`], with every option that takes a value
/// accepting a negative number (`--time -1`, `--seed -1`): clap would
/// otherwise read `-1` as an unknown flag, and the command's own check,
/// which names the option, the value and the allowed range, never ran.
/// (Only values that look like numbers are affected; flags are letters.)
fn command() -> clap::Command {
    fn negatives(cmd: clap::Command) -> clap::Command {
        cmd.mut_args(|a| {
            if a.get_action().takes_values() {
                a.allow_negative_numbers(true)
            } else {
                a
            }
        })
        .mut_subcommands(negatives)
    }
    negatives(Cli::command())
}

/// Parses `a,b,c` into numbers (used by several subcommands).
pub(crate) fn parse_list(s: &str, what: &str) -> armplan::Result<Vec<f64>> {
    s.split(',')
        .map(|t| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| armplan::Error::InvalidArgument {
                    what: what.into(),
                    value: s.into(),
                    reason: format!("'{t}' is not a number"),
                })
        })
        .collect()
}
