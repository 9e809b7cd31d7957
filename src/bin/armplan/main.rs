//! `armplan` — the command-line front end of the armplan library.
//!
//! Each subcommand lives in its own module; every one reports errors on
//! stderr and exits non-zero.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod gen_arm;
mod graph;
mod grid;
mod inspect;

/// Motion planning for robot arms and mobile bases.
#[derive(Debug, Parser)]
#[command(name = "armplan", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print a robot's joints, limits, links, chain and end-effector pose.
    Inspect(inspect::Args),
    /// Write a URDF serial arm with any number of joints.
    GenArm(gen_arm::Args),
    /// Plan on a 2D occupancy grid, or run a Moving AI scenario file.
    Grid(grid::Args),
    /// Cheapest path between two nodes of a graph file.
    Graph(graph::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Inspect(a) => inspect::run(a),
        Command::GenArm(a) => gen_arm::run(a),
        Command::Grid(a) => grid::run(a),
        Command::Graph(a) => graph::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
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
