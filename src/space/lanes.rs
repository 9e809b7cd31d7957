//! The f32 fast path of a joint space: what the planners' trees and
//! roadmaps (f32 arenas) sample, measure and steer with.
//!
//! The same rules as [`super::JointSpace`] in f32: the box of the bounds
//! (continuous joints in `[−π, π]`), the Euclidean metric with unit weights
//! and the straight line `a + t (b − a)` for every joint.

use rand::RngExt;
use rand_xoshiro::Xoshiro256PlusPlus;

use super::ConfigSpace;

/// A configuration space's box, metric and steering in f32.
///
/// ```
/// use armplan::space::{JointSpace, Space32};
///
/// let space = Space32::of(&JointSpace::from_bounds(vec![(-1.0, 1.0), (0.0, 2.0)])?);
/// let mut q = [0.0f32; 2];
/// // A step of at most 0.5 from (0, 0) toward (3, 4) (distance 5).
/// assert!(!space.steer(&[0.0, 0.0], &[3.0, 4.0], 0.5, &mut q));
/// assert!((q[0] - 0.3).abs() < 1e-6 && (q[1] - 0.4).abs() < 1e-6);
/// assert_eq!(space.distance(&[0.0, 0.0], &[3.0, 4.0]), 5.0);
/// # Ok::<(), armplan::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Space32 {
    lower: Vec<f32>,
    upper: Vec<f32>,
    /// The metric's weights: all 1 (the nearest-neighbour structures take them).
    unit: Vec<f32>,
}

impl Space32 {
    /// The f32 form of `space`.
    pub fn of(space: &impl ConfigSpace) -> Space32 {
        let (lower, upper) = space
            .bounds()
            .iter()
            .map(|&(a, b)| (a as f32, b as f32))
            .unzip();
        Space32::from_box(lower, upper)
    }

    /// The space of the box `lower..upper` (as stored in a roadmap file).
    pub fn from_box(lower: Vec<f32>, upper: Vec<f32>) -> Space32 {
        let unit = vec![1.0; lower.len()];
        Space32 { lower, upper, unit }
    }

    /// Number of coordinates.
    pub fn dim(&self) -> usize {
        self.lower.len()
    }

    /// Lower corner of the box.
    pub fn lower(&self) -> &[f32] {
        &self.lower
    }

    /// Upper corner of the box.
    pub fn upper(&self) -> &[f32] {
        &self.upper
    }

    /// The metric's per-coordinate weights (all 1), for [`crate::nn`].
    pub fn weights(&self) -> &[f32] {
        &self.unit
    }

    /// A uniform sample of the box into `out`: one `random_range` per
    /// coordinate in order (a coordinate whose interval is empty gets its
    /// lower bound). The one sampler of the RRT family and the roadmaps.
    pub fn sample(&self, rng: &mut Xoshiro256PlusPlus, out: &mut [f32]) {
        for (i, o) in out.iter_mut().enumerate() {
            *o = if self.upper[i] > self.lower[i] {
                rng.random_range(self.lower[i]..self.upper[i])
            } else {
                self.lower[i]
            };
        }
    }

    /// Distance `|b − a|`.
    #[inline]
    pub fn distance(&self, a: &[f32], b: &[f32]) -> f32 {
        crate::nn::distance2(a, b, &self.unit).sqrt()
    }

    /// `out = from + (to − from)·min(1, range / |to − from|)`: `to` when it
    /// is within `range` (then `true`), else the point `range` along the
    /// straight line toward it.
    #[inline]
    pub fn steer(&self, from: &[f32], to: &[f32], range: f32, out: &mut [f32]) -> bool {
        let d = self.distance(from, to);
        if d <= range {
            out.copy_from_slice(to);
            true
        } else {
            let t = range / d;
            for k in 0..from.len() {
                out[k] = from[k] + t * (to[k] - from[k]);
            }
            false
        }
    }
}
