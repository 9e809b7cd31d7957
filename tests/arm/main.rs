//! The arm tests in one binary: robots and kinematics, collision checking,
//! the sampling planners, groups, spherization (one module per topic).

#[allow(dead_code)]
#[path = "../common/mod.rs"]
mod common;

mod certified;
mod collision;
mod conservative;
mod continuous;
mod differential;
mod goals;
mod groups;
mod ik;
mod kinematics;
mod lanes;
mod mbm_validity;
mod parallel_rrt_connect;
mod planners;
mod prm;
mod robot_shipped;
mod robot_urdf;
mod rrt_star;
mod spherize;
mod totg;
