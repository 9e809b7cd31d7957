//! The planners' one sampler of the joint-limit box (f32, the precision of
//! their trees and roadmaps).

use rand::RngExt;
use rand_xoshiro::Xoshiro256PlusPlus;

/// A uniform sample of the box `lower..upper` into `out`, one
/// `random_range` per coordinate in order (a coordinate whose interval is
/// empty gets `lower`): the sampler of the RRT family and of the roadmap.
pub(crate) fn sample_box(
    rng: &mut Xoshiro256PlusPlus,
    lower: &[f32],
    upper: &[f32],
    out: &mut [f32],
) {
    for (i, o) in out.iter_mut().enumerate() {
        *o = if upper[i] > lower[i] {
            rng.random_range(lower[i]..upper[i])
        } else {
            lower[i]
        };
    }
}
