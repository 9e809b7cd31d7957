//! Nearest neighbours over configurations stored flat (`Vec<f32>`, stride = dof).
//!
//! [`nearest_linear`] scans every node with a weighted squared Euclidean
//! distance; the scan is branch-free per node and autovectorizes over the
//! coordinates. It is the right structure for the trees RRT-Connect grows on
//! arm problems (hundreds to a few thousand nodes).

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
