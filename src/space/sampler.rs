//! Samplers of the f32 joint-limit box: uniform (a seeded PRNG) or the
//! Halton sequence.
//!
//! **Halton** (Halton 1960; used by VAMP, Thomason et al., ICRA 2024): the
//! `n`-th point's coordinate `i` is the radical inverse of `n` in the `i`-th
//! prime base, `φ_p(n) = Σ_k d_k p^{−k−1}` for `n = Σ_k d_k p^k`. Its points
//! cover the box more evenly than independent uniform draws (low
//! discrepancy, `O((log N)^d / N)`). A seed shifts every coordinate by a
//! fixed offset modulo 1 (the Cranley–Patterson rotation), so that seeds
//! give different, equally even sequences; seed and index fix every sample.
//! In many dimensions neighbouring large prime bases are correlated for the
//! first few hundred points; planners draw far more than that on the
//! problems where it matters.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

use super::Space32;

/// Which sequence a [`Sampler`] draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Sampling {
    /// Independent uniform draws (Xoshiro256++ seeded with the seed).
    #[default]
    Uniform,
    /// The Halton sequence, shifted per seed (see the module docs).
    Halton,
}

/// A stream of samples of a box, fixed by its kind and seed.
///
/// ```
/// use armplan::space::{JointSpace, Sampler, Sampling, Space32};
///
/// let space = Space32::of(&JointSpace::from_bounds(vec![(0.0, 1.0), (0.0, 1.0)])?);
/// let mut a = Sampler::new(Sampling::Halton, 7, 2);
/// let mut b = Sampler::new(Sampling::Halton, 7, 2);
/// let (mut qa, mut qb) = ([0.0f32; 2], [0.0f32; 2]);
/// for _ in 0..5 {
///     a.sample(&space, &mut qa);
///     b.sample(&space, &mut qb);
///     assert_eq!(qa, qb); // same seed, same sequence
///     assert!(qa.iter().all(|v| (0.0..1.0).contains(v)));
/// }
/// # Ok::<(), armplan::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct Sampler {
    kind: Sampling,
    rng: Xoshiro256PlusPlus,
    /// Index of the next Halton point (from 1: point 0 is the origin).
    index: u64,
    /// Prime base per coordinate (Halton).
    bases: Vec<u64>,
    /// Offset per coordinate in `[0, 1)` (Halton).
    shift: Vec<f64>,
}

impl Sampler {
    /// A sampler of kind `kind` for `dim` coordinates, seeded by `seed`.
    /// `Uniform` draws exactly what [`Space32::sample`] draws from
    /// `Xoshiro256PlusPlus::seed_from_u64(seed)`.
    pub fn new(kind: Sampling, seed: u64, dim: usize) -> Sampler {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let (bases, shift) = match kind {
            Sampling::Uniform => (Vec::new(), Vec::new()),
            Sampling::Halton => (
                first_primes(dim),
                (0..dim).map(|_| rng.random::<f64>()).collect(),
            ),
        };
        Sampler {
            kind,
            rng,
            index: 1,
            bases,
            shift,
        }
    }

    /// Its kind.
    pub fn kind(&self) -> Sampling {
        self.kind
    }

    /// The next sample of `space`'s box into `out` (a coordinate whose
    /// interval is empty gets its lower bound).
    pub fn sample(&mut self, space: &Space32, out: &mut [f32]) {
        match self.kind {
            Sampling::Uniform => space.sample(&mut self.rng, out),
            Sampling::Halton => {
                let n = self.index;
                self.index += 1;
                let (lo, hi) = (space.lower(), space.upper());
                for (i, o) in out.iter_mut().enumerate() {
                    let u = (radical_inverse(n, self.bases[i]) + self.shift[i]).fract();
                    *o = if hi[i] > lo[i] {
                        let v = lo[i] as f64 + u * (hi[i] as f64 - lo[i] as f64);
                        // Rounding to f32 may land on the upper bound: stay inside.
                        (v as f32).clamp(lo[i], hi[i])
                    } else {
                        lo[i]
                    };
                }
            }
        }
    }
}

/// `φ_b(n)`: the digits of `n` in base `b` mirrored about the point.
pub fn radical_inverse(mut n: u64, b: u64) -> f64 {
    let inv = 1.0 / b as f64;
    let (mut f, mut r) = (inv, 0.0);
    while n > 0 {
        r += (n % b) as f64 * f;
        n /= b;
        f *= inv;
    }
    r
}

/// The first `k` primes.
fn first_primes(k: usize) -> Vec<u64> {
    let mut out: Vec<u64> = Vec::with_capacity(k);
    let mut c = 2u64;
    while out.len() < k {
        if out
            .iter()
            .take_while(|&&p| p * p <= c)
            .all(|&p| !c.is_multiple_of(p))
        {
            out.push(c);
        }
        c += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::JointSpace;

    #[test]
    fn radical_inverse_known_values() {
        // Base 2: 1 → 0.5, 2 → 0.25, 3 → 0.75, 6 = 110₂ → 0.011₂ = 0.375.
        assert_eq!(radical_inverse(1, 2), 0.5);
        assert_eq!(radical_inverse(2, 2), 0.25);
        assert_eq!(radical_inverse(3, 2), 0.75);
        assert_eq!(radical_inverse(6, 2), 0.375);
        // Base 3: 5 = 12₃ → 0.21₃ = 2/3 + 1/9.
        assert!((radical_inverse(5, 3) - (2.0 / 3.0 + 1.0 / 9.0)).abs() < 1e-15);
        assert_eq!(first_primes(8), vec![2, 3, 5, 7, 11, 13, 17, 19]);
    }

    #[test]
    fn uniform_matches_the_space_sampler() {
        let space = Space32::of(
            &JointSpace::from_bounds(vec![(-2.0, 2.0), (0.0, 1.0), (3.0, 3.0)]).unwrap(),
        );
        let mut s = Sampler::new(Sampling::Uniform, 42, 3);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(42);
        let (mut a, mut b) = ([0.0f32; 3], [0.0f32; 3]);
        for _ in 0..100 {
            s.sample(&space, &mut a);
            space.sample(&mut rng, &mut b);
            assert_eq!(a, b);
        }
    }

    /// Halton points fill a grid of cells more evenly than the worst case of
    /// uniform draws: in 2D, 1024 shifted points leave no cell of a 16 × 16
    /// grid empty and none with more than twice its share; they stay in the
    /// box, degenerate intervals give the lower bound, seeds differ.
    #[test]
    fn halton_is_even_in_the_box_and_seeded() {
        let space = Space32::of(
            &JointSpace::from_bounds(vec![(-1.0, 3.0), (0.0, 0.5), (2.0, 2.0)]).unwrap(),
        );
        for seed in 0..4 {
            let mut s = Sampler::new(Sampling::Halton, seed, 3);
            let mut cells = [0u32; 256];
            let mut q = [0.0f32; 3];
            for _ in 0..1024 {
                s.sample(&space, &mut q);
                assert!((-1.0..=3.0).contains(&q[0]) && (0.0..=0.5).contains(&q[1]));
                assert_eq!(q[2], 2.0);
                let i = (((q[0] + 1.0) / 4.0 * 16.0) as usize).min(15);
                let j = ((q[1] / 0.5 * 16.0) as usize).min(15);
                cells[i * 16 + j] += 1;
            }
            assert!(
                cells.iter().all(|&c| (1..=8).contains(&c)),
                "seed {seed}: {cells:?}"
            );
        }
        let mut a = Sampler::new(Sampling::Halton, 1, 3);
        let mut b = Sampler::new(Sampling::Halton, 2, 3);
        let (mut qa, mut qb) = ([0.0f32; 3], [0.0f32; 3]);
        a.sample(&space, &mut qa);
        b.sample(&space, &mut qb);
        assert_ne!(qa, qb);
    }
}
