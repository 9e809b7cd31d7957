//! Robot models: URDF loading and validation, the link tree and chain, forward
//! kinematics and the Jacobian.

pub mod generate;
pub mod kinematics;
pub mod model;
mod pose32;
pub mod spheres;
pub mod spherize;
pub mod srdf;
pub mod urdf;

pub use model::{Chain, Geometry, Joint, JointKind, Limits, Link, Mimic, Robot, Shape};
pub use pose32::{Pose32, Pose32x8};
pub use spheres::{Sphere, SphereModel};
pub use srdf::Srdf;
pub use urdf::ChainSpec;
