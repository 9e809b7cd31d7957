//! Collision checking: the world, sphere kernels, the sphere-model checker
//! with self-collision and an allowed-collision matrix, exact parry3d checks,
//! and edge (motion) validation.

pub mod acm;
pub mod checker;
pub mod exact;
pub mod kernels;
pub mod mesh;
pub mod motion;
pub mod world;

pub use acm::AllowedCollisionMatrix;
pub use checker::{CheckScratch, CollisionChecker, Contact};
pub use exact::ExactChecker;
pub use motion::DiscreteMotionChecker;
pub use world::{Obstacle, ObstacleShape, World};

/// Validity of single configurations — thread-safe, counts its calls.
pub trait StateChecker: Send + Sync {
    /// `true` when `q` is within limits and free of collision.
    fn is_valid(&self, q: &[f64]) -> bool;
    /// Number of [`StateChecker::is_valid`] calls so far.
    fn validity_checks(&self) -> u64;
}

/// Validity of straight-line motions between configurations.
pub trait MotionChecker: Send + Sync {
    /// `true` when every configuration on the segment `a → b` (at the
    /// space's resolution) is valid; `b` is tested first.
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool;
    /// Number of [`MotionChecker::is_motion_valid`] calls so far.
    fn motion_checks(&self) -> u64;
}
