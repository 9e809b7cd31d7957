//! splitmix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number
//! generators", OOPSLA 2014): the crate's one 64-bit mixer, used to derive
//! independent seeds from a seed and an index (PRM sample attempts,
//! parallel RRT-Connect searches, sphere-fitting restarts) and as the step
//! of the small generators in the tests.

/// The golden-ratio increment of splitmix64's state, `⌊2⁶⁴ / φ⌋` (odd).
pub const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// splitmix64's output function (its finaliser): a bijection of `u64` in
/// which every input bit affects every output bit.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// splitmix64 of `x`: [`mix64`]`(x + GOLDEN_GAMMA)`, the generator's output
/// for state `x`. A bijection; `splitmix64(seed ^ splitmix64(i))` gives
/// seeds for `i = 0, 1, …` that are unrelated to each other.
///
/// ```
/// use armplan::util::splitmix64;
///
/// // The first output of the reference generator seeded with 0.
/// assert_eq!(splitmix64(0), 0xE220_A839_7B1D_CDAF);
/// ```
#[inline]
pub fn splitmix64(x: u64) -> u64 {
    mix64(x.wrapping_add(GOLDEN_GAMMA))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_sequence() {
        // The reference generator (state += gamma, output mix64(state)) from 1234567.
        let mut state = 1_234_567u64;
        let want = [
            6_457_827_717_110_365_317u64,
            3_203_168_211_198_807_973,
            9_817_491_932_198_370_423,
        ];
        for w in want {
            assert_eq!(splitmix64(state), w);
            state = state.wrapping_add(GOLDEN_GAMMA);
        }
    }
}
