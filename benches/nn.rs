//! Nearest-neighbour queries across DoF: linear scan, static kd-tree and
//! dynamic kd-tree, nearest and k = 10 nearest, over 10,000 uniform points
//! of the unit cube in 2 to 30 dimensions (unit weights), as an RRT's tree
//! or a PRM's roadmap would query them.

use std::hint::black_box;

use armplan::nn::{nearest_linear, DynamicKdTree, KdTree, Neighbours};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::{RngExt, SeedableRng};

const N: usize = 10_000;
const DOFS: [usize; 9] = [2, 3, 4, 6, 7, 10, 14, 20, 30];

fn points(n: usize, dof: usize, seed: u64) -> Vec<f32> {
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
    (0..n * dof)
        .map(|_| rng.random_range(0.0f32..1.0))
        .collect()
}

fn nn(c: &mut Criterion) {
    let mut g = c.benchmark_group("nn");
    for dof in DOFS {
        let pts = points(N, dof, 1);
        let queries = points(256, dof, 2);
        let w = vec![1.0f32; dof];
        let tree = KdTree::build(&pts, dof, &w);
        let mut dynamic = DynamicKdTree::new(dof, &w);
        for q in pts.chunks(dof) {
            dynamic.push(q);
        }
        let mut k = 0;
        let mut next = || {
            k = (k + 1) % 256;
            &queries[k * dof..(k + 1) * dof]
        };
        g.bench_function(BenchmarkId::new("nearest_linear", dof), |b| {
            b.iter(|| black_box(nearest_linear(&pts, dof, &w, next())))
        });
        g.bench_function(BenchmarkId::new("nearest_kdtree", dof), |b| {
            b.iter(|| black_box(tree.nearest(next())))
        });
        g.bench_function(BenchmarkId::new("nearest_dynamic_kdtree", dof), |b| {
            b.iter(|| black_box(dynamic.nearest(next())))
        });
        let mut nb = Neighbours::new(10);
        g.bench_function(BenchmarkId::new("knn10_kdtree", dof), |b| {
            b.iter(|| {
                nb.clear();
                tree.knn_into(next(), &mut nb);
                black_box(nb.items().len())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, nn);
criterion_main!(benches);
