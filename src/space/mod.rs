//! Configuration spaces: bounds, metric, sampling, interpolation, resolution.
//!
//! Following OMPL's split (`StateSpace.h`), distance and step size belong to
//! the space, not to the planner.

use rand::RngExt;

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

/// The joint space of a robot's active joints: box bounds from the joint
/// limits, continuous joints wrapping at ±π, weighted Euclidean metric
/// `d(a, b) = sqrt(Σ wᵢ (bᵢ − aᵢ)²)` (shortest angle for continuous joints).
#[derive(Debug, Clone)]
pub struct JointSpace {
    bounds: Vec<(f64, f64)>,
    weights: Vec<f64>,
    wraps: Vec<bool>,
    resolution: f64,
}

impl JointSpace {
    /// The space of `robot`'s active joints, unit weights, resolution 0.02 rad.
    pub fn of_robot(robot: &Robot) -> JointSpace {
        JointSpace {
            bounds: robot.position_limits(),
            weights: vec![1.0; robot.dof()],
            wraps: robot
                .active_joints()
                .map(|j| j.kind == JointKind::Continuous)
                .collect(),
            resolution: crate::collision::checker::DEFAULT_RESOLUTION,
        }
    }

    /// A box space (no wrapping) with unit weights.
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
            weights: vec![1.0; n],
            wraps: vec![false; n],
            resolution: crate::collision::checker::DEFAULT_RESOLUTION,
        })
    }

    /// Sets per-joint metric weights (positive, one per joint).
    pub fn with_weights(mut self, weights: Vec<f64>) -> Result<JointSpace> {
        if weights.len() != self.bounds.len()
            || weights.iter().any(|w| !(w.is_finite() && *w > 0.0))
        {
            return Err(Error::InvalidArgument {
                what: "weights".into(),
                value: format!("{weights:?}"),
                reason: format!("need {} positive numbers", self.bounds.len()),
            });
        }
        self.weights = weights;
        Ok(self)
    }

    /// Sets the edge resolution (rad or m, positive).
    pub fn with_resolution(mut self, resolution: f64) -> Result<JointSpace> {
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(Error::InvalidArgument {
                what: "resolution".into(),
                value: resolution.to_string(),
                reason: "must be positive".into(),
            });
        }
        self.resolution = resolution;
        Ok(self)
    }

    /// Which coordinates wrap (continuous joints).
    pub fn wraps(&self) -> &[bool] {
        &self.wraps
    }

    fn delta(&self, i: usize, a: f64, b: f64) -> f64 {
        let d = b - a;
        if self.wraps[i] {
            let tau = std::f64::consts::TAU;
            (d + std::f64::consts::PI).rem_euclid(tau) - std::f64::consts::PI
        } else {
            d
        }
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
        (0..self.bounds.len())
            .map(|i| self.weights[i] * self.delta(i, a[i], b[i]).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    fn interpolate(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for i in 0..self.bounds.len() {
            let mut v = a[i] + t * self.delta(i, a[i], b[i]);
            if self.wraps[i] {
                v = (v + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
            }
            out[i] = v;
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
                    v.is_finite() && (self.wraps[i] || (*v >= lo && *v <= hi))
                })
    }
}
