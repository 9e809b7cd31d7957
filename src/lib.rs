//! # armplan
//!
//! Collision-free motion planning for robot arms with many joints, and the 2D
//! grid and graph planners a mobile base needs.
//!
//! ```
//! use armplan::Robot;
//!
//! // Load the bundled 7-DoF Panda and put its flange where its published
//! // kinematics say it is at the zero configuration.
//! let panda = Robot::from_urdf_file("robots/panda/panda.urdf")?;
//! let tip = panda.end_effector_pose(&[0.0; 7])?;
//! assert!((tip.translation.vector.z - 0.926).abs() < 1e-6);
//! # Ok::<(), armplan::Error>(())
//! ```
#![warn(missing_docs)]

pub mod bench;
pub mod collision;
pub mod error;
pub mod fileio;
pub mod graph;
pub mod grid;
pub mod ik;
pub mod math;
pub mod mesh;
pub mod nn;
pub mod path;
pub mod planners;
pub mod polygon;
pub mod robot;
pub mod scene;
pub mod space;
pub mod util;
#[cfg(feature = "rerun")]
pub mod viz;

pub use error::{Error, Result, ResultExt};
pub use robot::{ChainSpec, Robot};

/// The README's Rust examples, compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

/// The Rust examples of the pages in `docs/`, compiled and run as doc tests
/// (one item per page, so a failure names the page).
#[cfg(doctest)]
pub mod docs {
    #[doc = include_str!("../docs/architecture.md")]
    pub struct Architecture;
    #[doc = include_str!("../docs/benchmarks.md")]
    pub struct Benchmarks;
    #[doc = include_str!("../docs/cli.md")]
    pub struct Cli;
    #[doc = include_str!("../docs/collision.md")]
    pub struct Collision;
    #[doc = include_str!("../docs/design.md")]
    pub struct Design;
    #[doc = include_str!("../docs/formats.md")]
    pub struct Formats;
    #[doc = include_str!("../docs/fuzzing.md")]
    pub struct Fuzzing;
    #[doc = include_str!("../docs/grid.md")]
    pub struct Grid;
    #[doc = include_str!("../docs/ik.md")]
    pub struct Ik;
    #[doc = include_str!("../docs/planners.md")]
    pub struct Planners;
    #[doc = include_str!("../docs/polygon.md")]
    pub struct Polygon;
    #[doc = include_str!("../docs/python.md")]
    pub struct Python;
    #[doc = include_str!("../docs/robots.md")]
    pub struct Robots;
    #[doc = include_str!("../docs/spherize.md")]
    pub struct Spherize;
    #[doc = include_str!("../docs/viz.md")]
    pub struct Viz;
}
