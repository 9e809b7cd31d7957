//! The tests that drive the `armplan` binary, in one binary: plan, check,
//! robot, graph, grid and bench subcommands, hostile inputs.

#[allow(dead_code)]
#[path = "../common/mod.rs"]
mod common;

mod bench;
mod cli_check;
mod cli_ik;
mod cli_plan;
mod cli_robot;
mod cli_timing;
mod graph_cli;
mod grid_cli;
mod grid_local_cli;
mod hostile_cli;
mod hostile_robot;
mod polygon_cli;
