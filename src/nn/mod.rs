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
