//! Configuration spaces: bounds, metric, sampling, interpolation, resolution.
//!
//! Following OMPL's split (`StateSpace.h`), distance and step size belong to
//! the space, not to the planner.
//!
//! **One rule for every joint, continuous ones included:** a motion between
//! two configurations is the straight line in joint values,
//! `q(t) = a + t (b − a)`. The space's distance and interpolation, the
//! checkers' edges (sampled and certified) and the trajectory all follow it,
//! so what is checked is what a controller executes. A continuous joint is
//! an unbounded revolute joint: its values are not wrapped, samples are
//! drawn in `[−π, π]`, and a goal of `−3.0` from a start of `3.0` turns the
//! long way (6 rad) — give it as `3.283` (= −3.0 + 2π) to turn the short way.

use rand::RngExt;

mod lanes;
mod sampler;
pub use lanes::Space32;
pub use sampler::{radical_inverse, Sampler, Sampling};

use crate::error::{Error, Result};
use crate::robot::{JointKind, Robot};

/// A configuration space the planners can search.
pub trait ConfigSpace: Send + Sync {
    /// Number of coordinates.
    fn dim(&self) -> usize;
    /// `(lower, upper)` per coordinate.
    fn bounds(&self) -> &[(f64, f64)];
    /// Distance between two configurations.
    fn distance(&self, a: &[f64], b: &[f64]) -> f64;
    /// Writes the configuration a fraction `t ∈ [0, 1]` of the way from `a` to `b`.
    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]);
    /// Draws a uniform sample into `out` from the caller's RNG.
    fn sample<R: rand::Rng + ?Sized>(&self, rng: &mut R, out: &mut [f64])
    where
        Self: Sized;
    /// Largest change of any coordinate between two states an edge check tests.
    fn resolution(&self) -> f64;
    /// `true` when `q` has the right length, is finite and within bounds.
    fn contains(&self, q: &[f64]) -> bool;
}

/// Default edge resolution: largest joint change between checked states (rad).
pub const DEFAULT_RESOLUTION: f64 = 0.02;

/// The joint space of a robot's active joints: box bounds from the joint
/// limits (continuous joints unbounded, sampled in `[−π, π]`), the
/// Euclidean metric `d(a, b) = |b − a|` and straight-line interpolation
/// for every joint (see the module docs).
#[derive(Debug, Clone)]
pub struct JointSpace {
    bounds: Vec<(f64, f64)>,
    /// Continuous joints: no position limits.
    unbounded: Vec<bool>,
    resolution: f64,
}

impl JointSpace {
    /// The space of `robot`'s active joints, resolution 0.02 rad.
    pub fn of_robot(robot: &Robot) -> JointSpace {
        JointSpace {
            bounds: robot.position_limits(),
            unbounded: robot
                .active_joints()
                .map(|j| j.kind == JointKind::Continuous)
                .collect(),
            resolution: DEFAULT_RESOLUTION,
        }
    }

    /// A box space (every coordinate bounded).
    pub fn from_bounds(bounds: Vec<(f64, f64)>) -> Result<JointSpace> {
        for (i, &(lo, hi)) in bounds.iter().enumerate() {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(Error::InvalidArgument {
                    what: format!("bounds[{i}]"),
                    value: format!("({lo}, {hi})"),
                    reason: "need finite lower ≤ upper".into(),
                });
            }
        }
        let n = bounds.len();
        Ok(JointSpace {
            bounds,
            unbounded: vec![false; n],
            resolution: DEFAULT_RESOLUTION,
        })
    }

    /// Sets the edge resolution (rad or m, positive).
    pub fn with_resolution(mut self, resolution: f64) -> Result<JointSpace> {
        self.resolution = Error::positive("resolution", resolution, "rad or m")?;
        Ok(self)
    }

    /// Which coordinates are unbounded (continuous joints).
    pub fn unbounded(&self) -> &[bool] {
        &self.unbounded
    }
}

impl ConfigSpace for JointSpace {
    fn dim(&self) -> usize {
        self.bounds.len()
    }

    fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }

    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (y - x) * (y - x))
            .sum::<f64>()
            .sqrt()
    }

    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
            *o = x + t * (y - x);
        }
    }

    fn sample<R: rand::Rng + ?Sized>(&self, rng: &mut R, out: &mut [f64]) {
        for (o, &(lo, hi)) in out.iter_mut().zip(&self.bounds) {
            *o = if hi > lo {
                rng.random_range(lo..hi)
            } else {
                lo
            };
        }
    }

    fn resolution(&self) -> f64 {
        self.resolution
    }

    fn contains(&self, q: &[f64]) -> bool {
        q.len() == self.bounds.len()
            && q.iter()
                .zip(&self.bounds)
                .enumerate()
                .all(|(i, (v, &(lo, hi)))| {
                    v.is_finite() && (self.unbounded[i] || (*v >= lo && *v <= hi))
                })
    }
}
