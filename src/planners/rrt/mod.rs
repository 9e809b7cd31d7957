//! The RRT family: RRT, RRT-Connect, RRT* and parallel RRT-Connect over
//! flat node arenas.

mod ctx;
pub mod parallel_rrt_connect;
// The layout `rrt/rrt.rs` follows docs/design.md (one planner per file in its family folder).
#[allow(clippy::module_inception)]
pub mod rrt;
pub mod rrt_connect;
pub mod rrt_star;
pub mod tree;
