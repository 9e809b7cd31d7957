//! The RRT family: RRT and RRT-Connect over a flat node arena.

// The layout `rrt/rrt.rs` follows DESIGN.md (one planner per file in its family folder).
#[allow(clippy::module_inception)]
pub mod rrt;
pub mod rrt_connect;
pub mod tree;
