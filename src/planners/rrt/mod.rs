//! The RRT family: RRT, RRT-Connect, RRT* and parallel RRT-Connect over
//! flat node arenas.

pub mod parallel_rrt_connect;
pub mod rrt;
pub mod rrt_connect;
pub mod rrt_star;
pub mod tree;
