//! Nearest neighbours over configurations stored flat (`Vec<f32>`, stride = dof).
//!
//! [`nearest_linear`] scans every node with a weighted squared Euclidean
//! distance; the scan is branch-free per node and autovectorizes over the
//! coordinates. It is the right structure for the trees RRT-Connect grows on
//! arm problems (hundreds to a few thousand nodes).
//!
//! [`KdTree`] (static) and [`DynamicKdTree`] (with insertion) answer nearest,
//! k-nearest and radius queries for any dimension chosen at run time; the PRM
//! family and RRT* use them. [`knn_linear`] is their brute-force reference.

pub mod kdtree;

pub use kdtree::{DynamicKdTree, KdTree};

/// Index of the node of `nodes` (flat, stride `dof`) nearest to `q` under
/// `d² = Σ wᵢ (aᵢ − bᵢ)²`; `None` when there are no nodes.
#[inline]
pub fn nearest_linear(nodes: &[f32], dof: usize, weights: &[f32], q: &[f32]) -> Option<usize> {
    let mut best = f32::INFINITY;
    let mut best_i = None;
    for (i, node) in nodes.chunks_exact(dof).enumerate() {
        let mut d = 0.0f32;
        for k in 0..dof {
            let e = node[k] - q[k];
            d += weights[k] * e * e;
        }
        if d < best {
            best = d;
            best_i = Some(i);
        }
    }
    best_i
}

/// Nodes stored in blocks of eight, one block per coordinate: block
/// `b * dof + k` holds coordinate `k` of nodes `8b … 8b + 7` (lanes past the
/// last node hold `+∞`). [`nearest_lanes`] scans it eight nodes per
/// instruction.
pub type LaneBlock = [f32; 8];

/// Appends node `q` (index `n`, the number of nodes before it) to the lane
/// blocks `blocks` (layout of [`LaneBlock`]).
#[inline]
pub fn push_lanes(blocks: &mut Vec<LaneBlock>, n: usize, q: &[f32]) {
    let dof = q.len();
    let (b, lane) = (n / 8, n % 8);
    if lane == 0 {
        blocks.resize((b + 1) * dof, [f32::INFINITY; 8]);
    }
    for (k, &v) in q.iter().enumerate() {
        blocks[b * dof + k][lane] = v;
    }
}

/// [`nearest_linear`] over lane blocks ([`LaneBlock`]): the same answer (the
/// first node of least `d²`, each `d²` summed in the same order, so equal
/// bit for bit), eight nodes at a time (after VAMP's vectorized nearest
/// neighbour scan, Thomason, Kingston & Kavraki, ICRA 2024).
#[inline]
pub fn nearest_lanes(
    blocks: &[LaneBlock],
    dof: usize,
    weights: &[f32],
    q: &[f32],
) -> Option<usize> {
    use wide::f32x8;
    if dof == 0 || blocks.is_empty() {
        return None;
    }
    let mut best = f32x8::splat(f32::INFINITY);
    let mut best_block = f32x8::splat(-1.0);
    for (b, node) in blocks.chunks_exact(dof).enumerate() {
        let mut d = f32x8::ZERO;
        for k in 0..dof {
            let e = f32x8::from(node[k]) - f32x8::splat(q[k]);
            d += f32x8::splat(weights[k]) * e * e;
        }
        let lt = d.simd_lt(best);
        best = lt.bitselect(d, best);
        best_block = lt.bitselect(f32x8::splat(b as f32), best_block);
    }
    let (best, best_block) = (best.to_array(), best_block.to_array());
    let mut out: Option<(f32, usize)> = None;
    for lane in 0..8 {
        if best_block[lane] < 0.0 {
            continue;
        }
        let i = best_block[lane] as usize * 8 + lane;
        let better = match out {
            None => true,
            Some((d, j)) => best[lane] < d || (best[lane] == d && i < j),
        };
        if better {
            out = Some((best[lane], i));
        }
    }
    out.map(|(_, i)| i)
}

/// Weighted squared distance.
#[inline]
pub fn distance2(a: &[f32], b: &[f32], weights: &[f32]) -> f32 {
    let mut d = 0.0;
    for k in 0..a.len() {
        let e = a[k] - b[k];
        d += weights[k] * e * e;
    }
    d
}

/// A bounded, sorted set of `(d², index)` candidates: the `k` nearest, or
/// all within a squared radius. Ordered by distance, then index, so every
/// structure returns the same answer for the same points.
#[derive(Debug, Clone)]
pub struct Neighbours {
    k: usize,
    r2: f32,
    items: Vec<(f32, u32)>,
}

impl Neighbours {
    /// Keeps the `k` nearest.
    pub fn new(k: usize) -> Neighbours {
        Neighbours {
            k,
            r2: f32::INFINITY,
            items: Vec::with_capacity(k.min(1024)),
        }
    }

    /// Keeps every candidate with `d² <= r2`.
    pub fn within(r2: f32) -> Neighbours {
        Neighbours {
            k: usize::MAX,
            r2,
            items: Vec::new(),
        }
    }

    /// Keeps the `k` nearest among those with `d² <= r2`.
    pub fn knn_within(k: usize, r2: f32) -> Neighbours {
        Neighbours {
            k,
            r2,
            items: Vec::with_capacity(k.min(1024)),
        }
    }

    /// Most candidates kept.
    pub fn capacity(&self) -> usize {
        self.k
    }

    /// Squared distance a candidate must not exceed to enter.
    #[inline]
    pub fn bound(&self) -> f32 {
        if self.items.len() < self.k {
            self.r2
        } else {
            self.items.last().map_or(self.r2, |x| x.0)
        }
    }

    /// Offers candidate `i` at squared distance `d2`.
    #[inline]
    pub fn offer(&mut self, d2: f32, i: u32) {
        // NaN never enters.
        if d2.is_nan() || d2 > self.r2 || self.k == 0 {
            return;
        }
        let key = (d2, i);
        let less = |a: &(f32, u32), b: &(f32, u32)| a.0 < b.0 || (a.0 == b.0 && a.1 < b.1);
        if self.items.len() >= self.k {
            match self.items.last() {
                Some(last) if less(&key, last) => {}
                _ => return,
            }
        }
        let pos = self.items.partition_point(|x| less(x, &key));
        self.items.insert(pos, key);
        if self.items.len() > self.k {
            self.items.pop();
        }
    }

    /// The candidates, nearest first.
    pub fn items(&self) -> &[(f32, u32)] {
        &self.items
    }

    /// The candidates, nearest first.
    pub fn into_items(self) -> Vec<(f32, u32)> {
        self.items
    }

    /// Empties the set, keeping its bounds.
    pub fn clear(&mut self) {
        self.items.clear();
    }
}

/// The `k` nodes of `nodes` (flat, stride `dof`) nearest to `q`, nearest
/// first, as `(d², index)`; ties by smaller index. The reference the tree
/// structures are tested against.
pub fn knn_linear(
    nodes: &[f32],
    dof: usize,
    weights: &[f32],
    q: &[f32],
    k: usize,
) -> Vec<(f32, u32)> {
    let mut nb = Neighbours::new(k);
    if dof > 0 {
        for (i, node) in nodes.chunks_exact(dof).enumerate() {
            nb.offer(distance2(node, q, weights), i as u32);
        }
    }
    nb.into_items()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lanes_agree_with_the_linear_scan() {
        let mut rng = crate::util::mix64(7);
        let mut next = || {
            rng = crate::util::mix64(rng);
            (rng >> 40) as f32 / (1u64 << 24) as f32 - 0.5
        };
        for dof in [1, 2, 7, 9] {
            let weights: Vec<f32> = (0..dof).map(|k| 1.0 + k as f32 * 0.25).collect();
            let (mut flat, mut blocks) = (Vec::new(), Vec::new());
            assert_eq!(nearest_lanes(&blocks, dof, &weights, &vec![0.0; dof]), None);
            for n in 0..70 {
                // Duplicates too: the first of equal distances wins in both.
                let q: Vec<f32> = if n % 10 == 9 {
                    flat[..dof].to_vec()
                } else {
                    (0..dof).map(|_| next()).collect()
                };
                push_lanes(&mut blocks, n, &q);
                flat.extend_from_slice(&q);
                for _ in 0..5 {
                    let t: Vec<f32> = (0..dof).map(|_| next()).collect();
                    assert_eq!(
                        nearest_lanes(&blocks, dof, &weights, &t),
                        nearest_linear(&flat, dof, &weights, &t)
                    );
                }
                let first = flat[..dof].to_vec();
                assert_eq!(nearest_lanes(&blocks, dof, &weights, &first), Some(0));
            }
        }
    }

    #[test]
    fn finds_the_nearest() {
        let nodes = [0.0, 0.0, 1.0, 1.0, 0.2, -0.1, 5.0, 5.0];
        assert_eq!(nearest_linear(&nodes, 2, &[1.0, 1.0], &[0.3, 0.0]), Some(2));
        assert_eq!(nearest_linear(&nodes, 2, &[1.0, 1.0], &[4.0, 4.0]), Some(3));
        assert_eq!(nearest_linear(&[], 2, &[1.0, 1.0], &[4.0, 4.0]), None);
        // Weights change the answer: x counts 100×.
        let nodes = [1.0, 0.0, 0.0, 2.0];
        assert_eq!(
            nearest_linear(&nodes, 2, &[100.0, 1.0], &[0.0, 0.0]),
            Some(1)
        );
    }
}
