//! The RRT family: RRT and RRT-Connect over a flat node arena.

pub mod rrt;
pub mod rrt_connect;
pub mod tree;
