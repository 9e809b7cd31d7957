//! Nearest neighbours: the kd-trees against brute force in many dimensions.

use crate::common;

use armplan::nn::{knn_linear, nearest_linear, DynamicKdTree, KdTree};
use rand::RngExt;
use rand_xoshiro::Xoshiro256PlusPlus;

fn points(rng: &mut Xoshiro256PlusPlus, n: usize, dof: usize) -> Vec<f32> {
    (0..n * dof)
        .map(|_| rng.random_range(-3.0f32..3.0))
        .collect()
}

#[test]
fn kd_tree_equals_brute_force() {
    let mut rng = common::rng(1);
    for dof in [1usize, 2, 3, 7, 14, 30] {
        for n in [0usize, 1, 5, 9, 100, 2000] {
            let pts = points(&mut rng, n, dof);
            let w: Vec<f32> = (0..dof).map(|k| 0.5 + k as f32 * 0.25).collect();
            let tree = KdTree::build(&pts, dof, &w);
            assert_eq!(tree.len(), n);
            for _ in 0..20 {
                let q = points(&mut rng, 1, dof);
                for k in [1usize, 4, 25] {
                    assert_eq!(
                        tree.knn(&q, k),
                        knn_linear(&pts, dof, &w, &q, k),
                        "dof {dof} n {n} k {k}"
                    );
                }
                assert_eq!(tree.nearest(&q), nearest_linear(&pts, dof, &w, &q));
                let r2 = 2.0 * dof as f32;
                let all = knn_linear(&pts, dof, &w, &q, n);
                let within: Vec<_> = all.into_iter().filter(|x| x.0 <= r2).collect();
                assert_eq!(tree.within(&q, r2), within);
            }
        }
    }
}

#[test]
fn duplicates_and_ties_are_broken_by_index() {
    // 50 copies of two points: the nearest are the lowest indices.
    let mut pts = Vec::new();
    for _ in 0..50 {
        pts.extend_from_slice(&[0.0f32, 0.0, 1.0, 1.0]);
    }
    let w = [1.0, 1.0];
    let tree = KdTree::build(&pts, 2, &w);
    let got: Vec<u32> = tree.knn(&[0.1, 0.1], 5).iter().map(|x| x.1).collect();
    assert_eq!(got, vec![0, 2, 4, 6, 8]);
    assert_eq!(
        tree.knn(&[0.1, 0.1], 5),
        knn_linear(&pts, 2, &w, &[0.1, 0.1], 5)
    );
}

#[test]
fn dynamic_tree_equals_brute_force_while_growing() {
    let mut rng = common::rng(2);
    for dof in [2usize, 7, 14] {
        let w = vec![1.0f32; dof];
        let mut t = DynamicKdTree::new(dof, &w);
        let mut all = Vec::new();
        for i in 0..1500 {
            let p = points(&mut rng, 1, dof);
            t.push(&p);
            all.extend_from_slice(&p);
            if i % 37 == 0 {
                let q = points(&mut rng, 1, dof);
                assert_eq!(t.knn(&q, 8), knn_linear(&all, dof, &w, &q, 8), "{dof} {i}");
                assert_eq!(t.nearest(&q), nearest_linear(&all, dof, &w, &q));
                let within: Vec<_> = knn_linear(&all, dof, &w, &q, all.len())
                    .into_iter()
                    .filter(|x| x.0 <= 4.0)
                    .collect();
                assert_eq!(t.within(&q, 4.0), within);
            }
        }
        assert_eq!(t.len(), 1500);
        // Wrong lengths are ignored, not a panic.
        t.push(&[0.0]);
        assert_eq!(t.len(), 1500);
    }
}
