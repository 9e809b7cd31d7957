//! Edge validation for any [`StateChecker`] in any [`ConfigSpace`]:
//! the far end first, then interior states at the space's resolution in a
//! coarse-to-fine (bisection) order, as OMPL's `DiscreteMotionValidator` does.

use std::sync::atomic::{AtomicU64, Ordering};

use std::collections::VecDeque;

use crate::collision::{Certification, MotionChecker, StateChecker, CERTIFY_FLOOR};
use crate::space::ConfigSpace;

/// Discrete edge checker over a state checker and a space.
#[derive(Debug)]
pub struct DiscreteMotionChecker<C, S> {
    checker: C,
    space: S,
    calls: AtomicU64,
}

impl<C: StateChecker, S: ConfigSpace> DiscreteMotionChecker<C, S> {
    /// An edge checker testing states of `space` with `checker`.
    pub fn new(checker: C, space: S) -> Self {
        DiscreteMotionChecker {
            checker,
            space,
            calls: AtomicU64::new(0),
        }
    }

    /// The state checker.
    pub fn checker(&self) -> &C {
        &self.checker
    }

    /// The space.
    pub fn space(&self) -> &S {
        &self.space
    }

    /// Interior states tested for an edge `a → b`: `n − 1` with
    /// `n = ceil(max_i |bᵢ − aᵢ| / resolution)`.
    pub fn segments(&self, a: &[f64], b: &[f64]) -> usize {
        let mut m = 0.0f64;
        let mut tmp = vec![0.0; a.len()];
        self.space.interpolate(a, b, 1.0, &mut tmp);
        for (x, y) in a.iter().zip(&tmp) {
            m = m.max((y - x).abs());
        }
        ((m / self.space.resolution()).ceil() as usize).max(1)
    }
}

impl<C: StateChecker, S: ConfigSpace> MotionChecker for DiscreteMotionChecker<C, S> {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        self.calls.fetch_add(1, Ordering::Relaxed);
        if a.len() != self.space.dim() || b.len() != self.space.dim() || !self.checker.is_valid(b) {
            return false;
        }
        let n = self.segments(a, b);
        let mut q = vec![0.0; a.len()];
        for k in BisectionOrder::new(n) {
            self.space.interpolate(a, b, k as f64 / n as f64, &mut q);
            if !self.checker.is_valid(&q) {
                return false;
            }
        }
        true
    }

    fn motion_checks(&self) -> u64 {
        self.calls.load(Ordering::Relaxed)
    }
}

/// The interior indices `1 … n−1` of an edge cut into `n` segments, coarse
/// to fine: the indices with the most factors of two first (`n/2`-ish,
/// then the quarters, …), so a collision in the middle of an edge is found
/// after few tests — a bisection order without a queue. Each index once.
///
/// ```
/// use armplan::collision::motion::BisectionOrder;
/// let order: Vec<usize> = BisectionOrder::new(8).collect();
/// assert_eq!(order, [4, 2, 6, 1, 3, 5, 7]);
/// ```
#[derive(Debug, Clone)]
pub struct BisectionOrder {
    n: usize,
    step: usize,
    k: usize,
}

impl BisectionOrder {
    /// The order for `n` segments (nothing for `n ≤ 1`).
    pub fn new(n: usize) -> BisectionOrder {
        let step = if n > 1 {
            1usize << (usize::BITS - 1 - (n - 1).leading_zeros())
        } else {
            0
        };
        BisectionOrder { n, step, k: step }
    }
}

impl Iterator for BisectionOrder {
    type Item = usize;

    fn next(&mut self) -> Option<usize> {
        while self.step >= 1 {
            if self.k < self.n {
                let k = self.k;
                self.k += 2 * self.step;
                return Some(k);
            }
            self.step /= 2;
            self.k = self.step;
        }
        None
    }
}

/// The bisection of a certified edge check, shared by the sphere and the
/// exact checker: pieces `(t₀, t₁)` of `[0, 1]` are handed to `test` up to
/// `batch` (≤ 8) at a time, coarse first (breadth-first); `test` answers
/// bit `k` set for each piece `k` proved free, and whether the midpoint of
/// a piece not proved free collides. A colliding midpoint ends the search
/// ([`Certification::Colliding`]); a piece not proved free is split in two,
/// unless its largest joint change (`(t₁ − t₀) · span`) is below
/// [`CERTIFY_FLOOR`] or more than `max_pieces` pieces were tested
/// ([`Certification::Uncertified`]). `pieces` is the caller's reusable queue.
///
/// The search starts from `initial` equal pieces (at least `batch`, a
/// multiple of it), not from the whole segment: a lane test costs the same
/// whether one lane or eight are wanted, so the first call takes a full
/// batch, and the levels of one, two and four pieces (each of which would
/// be one call) are skipped; a long motion starts finer still
/// ([`initial_pieces`]), skipping levels that would all fail. Pieces are
/// queued in order along the segment, so the lanes of one call are
/// neighbours: their spheres meet the same few obstacles, which the 8-lane
/// check tests once for all of them (spreading the first pieces over the
/// segment made the MBM repair 13 % dearer). Soundness is the
/// same (every piece is proved by its own grown midpoint), and so, up to
/// f32 rounding, is what can be proved: the grown spheres of a piece's
/// halves lie inside the piece's own (a half's midpoint moves each centre
/// at most the difference of the growths), so a piece a coarser level
/// would prove free has its finer pieces proved free too.
pub(crate) fn certify_by_bisection<E>(
    span: f64,
    batch: usize,
    initial: usize,
    max_pieces: usize,
    pieces: &mut VecDeque<(f64, f64)>,
    mut test: impl FnMut(&[(f64, f64)]) -> std::result::Result<(u32, bool), E>,
) -> std::result::Result<Certification, E> {
    let batch = batch.clamp(1, 8);
    pieces.clear();
    let total = initial.div_ceil(batch).max(1) * batch;
    let n = total as f64;
    pieces.extend((0..total).map(|k| (k as f64 / n, (k + 1) as f64 / n)));
    let mut group = [(0.0, 0.0); 8];
    let mut tested = 0usize;
    loop {
        let take = pieces.len().min(batch);
        if take == 0 {
            return Ok(Certification::Free);
        }
        tested += take;
        if tested > max_pieces {
            return Ok(Certification::Uncertified);
        }
        for g in group.iter_mut().take(take) {
            *g = pieces.pop_front().unwrap_or((0.0, 0.0));
        }
        let (free, colliding) = test(&group[..take])?;
        if colliding {
            return Ok(Certification::Colliding);
        }
        for (k, &(t0, t1)) in group[..take].iter().enumerate() {
            if free & (1 << k) != 0 {
                continue;
            }
            if (t1 - t0) * span < CERTIFY_FLOOR {
                return Ok(Certification::Uncertified);
            }
            let m = 0.5 * (t0 + t1);
            pieces.push_back((t0, m));
            pieces.push_back((m, t1));
        }
    }
}

/// Sphere growth (m) that the first pieces of a certified edge are sized
/// for ([`initial_pieces`]).
pub(crate) const INITIAL_PIECE_GROWTH: f64 = 0.03;

/// How many equal pieces a certified edge starts from (a multiple of
/// `batch`, from `batch` to 64 batches): enough that, by the static bound,
/// no piece grows its spheres by more than [`INITIAL_PIECE_GROWTH`] (half
/// a piece's travel), `travel` being the most any sphere centre moves over
/// the whole edge (m). Coarser pieces of a long motion grow their spheres by
/// decimetres and fail in any cluttered scene, one call per level;
/// starting at this size skips those levels (MBM post-processing,
/// callgrind: the certified repair −11 %; 1 cm starts too fine, +5 %).
pub(crate) fn initial_pieces(travel: f64, batch: usize) -> usize {
    let batch = batch.max(1);
    let want = if travel.is_finite() && travel > 0.0 {
        (0.5 * travel / INITIAL_PIECE_GROWTH).ceil()
    } else {
        0.0
    };
    let batches = (want / batch as f64).ceil().clamp(1.0, 64.0) as usize;
    batches * batch
}

/// Largest `|bᵢ − aᵢ|`: the joint change an edge's resolution and
/// certification floor are measured in.
pub fn largest_step(a: &[f32], b: &[f32]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (y - x).abs())
        .fold(0.0f32, f32::max)
}

#[cfg(test)]
mod tests {
    use super::{initial_pieces, BisectionOrder, INITIAL_PIECE_GROWTH};

    #[test]
    fn initial_pieces_are_whole_batches_sized_for_the_growth() {
        for batch in [1, 8] {
            // Short, still and broken motions start from one batch.
            for t in [0.0, 1e-9, 0.01, f64::NAN, f64::INFINITY, -1.0] {
                assert_eq!(initial_pieces(t, batch), batch, "travel {t}");
            }
            let mut last = 0;
            for k in 0..400 {
                let travel = 0.05 * k as f64;
                let n = initial_pieces(travel, batch);
                assert_eq!(n % batch, 0);
                assert!((batch..=64 * batch).contains(&n));
                assert!(n >= last, "more travel, fewer pieces");
                last = n;
                // Each piece's half moves the spheres at most the growth,
                // unless the cap of 64 batches is reached.
                if n < 64 * batch {
                    assert!(0.5 * travel / n as f64 <= INITIAL_PIECE_GROWTH + 1e-12);
                }
            }
        }
    }

    #[test]
    fn bisection_order_visits_each_interior_index_once_coarse_first() {
        for n in 0..200 {
            let v: Vec<usize> = BisectionOrder::new(n).collect();
            let mut sorted = v.clone();
            sorted.sort();
            assert_eq!(sorted, (1..n.max(1)).collect::<Vec<_>>(), "n = {n}");
            // Trailing zeros never increase along the order.
            for w in v.windows(2) {
                assert!(
                    w[0].trailing_zeros() >= w[1].trailing_zeros(),
                    "n = {n}: {v:?}"
                );
            }
        }
    }
}
