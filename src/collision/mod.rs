//! Collision checking: the world, sphere kernels, the sphere-model checker
//! with self-collision and an allowed-collision matrix, exact parry3d checks,
//! and edge (motion) validation.

pub mod acm;
pub mod bound;
pub mod checker;
pub mod exact;
pub(crate) mod kernels;
pub mod motion;
pub mod parry;
pub mod world;

pub use acm::AllowedCollisionMatrix;
pub use bound::{DisplacementBound, LinkChain};
pub use checker::{CheckScratch, CollisionChecker, Contact, EdgeCheck};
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

/// The verdict of a continuous (certified) edge check.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Certification {
    /// Every configuration on the segment is collision-free (and within the
    /// limits): proved, not sampled.
    Free,
    /// A configuration on the segment (an end, or a tested interior state)
    /// is in collision or outside the limits.
    Colliding,
    /// Neither could be shown: the pieces shrank below the floor
    /// ([`CERTIFY_FLOOR`]) or their number passed the budget — a touching
    /// or grazing contact. Treated as not free.
    Uncertified,
}

impl Certification {
    /// `true` for [`Certification::Free`].
    pub fn is_free(self) -> bool {
        self == Certification::Free
    }
}

/// Smallest piece of an edge (largest joint change, rad or m) a certified
/// check bisects to before it answers [`Certification::Uncertified`].
pub const CERTIFY_FLOOR: f64 = 1e-6;

/// Most pieces a certified check of one edge tests before it answers
/// [`Certification::Uncertified`].
pub const CERTIFY_MAX_PIECES: usize = 1 << 20;
