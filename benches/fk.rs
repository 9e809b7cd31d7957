//! Forward kinematics of every link frame: shipped Panda (f64 checked, f64
//! unchecked, f32 fast path, 8 configurations at once) and generated spatial arms of 2..30 DoF (f32).

use std::hint::black_box;

use armplan::Robot;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn panda(c: &mut Criterion) {
    let r = Robot::from_urdf_file(format!("{ROOT}/robots/panda/panda.urdf")).unwrap();
    let q = [0.1, -0.4, 0.2, -2.0, 0.3, 1.6, 0.7];
    let q32 = q.map(|v| v as f32);
    let mut frames = r.new_frames();
    let mut frames32 = r.new_frames32();
    let mut g = c.benchmark_group("fk/panda");
    g.bench_function("f64_checked", |b| {
        b.iter(|| r.fk(black_box(&q), &mut frames).unwrap())
    });
    g.bench_function("f64_unchecked", |b| {
        b.iter(|| r.fk_unchecked(black_box(&q), &mut frames))
    });
    g.bench_function("f32", |b| b.iter(|| r.fk32(black_box(&q32), &mut frames32)));
    // Eight configurations per call (the checker's lanes): divide by 8 for
    // the cost per configuration.
    let q8: Vec<wide::f32x8> = q32
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            wide::f32x8::from(std::array::from_fn::<f32, 8, _>(|k| {
                v + 0.01 * (k + i) as f32
            }))
        })
        .collect();
    let mut frames8 = vec![armplan::robot::Pose32x8::IDENTITY; frames32.len()];
    g.bench_function("f32x8", |b| {
        b.iter(|| r.fk32x8(black_box(&q8), &mut frames8))
    });
    g.finish();
}

fn generated(c: &mut Criterion) {
    let mut g = c.benchmark_group("fk/gen_f32");
    for dof in [2, 3, 4, 6, 7, 10, 14, 20, 30] {
        let r = Robot::from_urdf_file(format!("{ROOT}/robots/gen/arm_{dof}dof.urdf")).unwrap();
        let q = vec![0.3f32; dof];
        let mut frames = r.new_frames32();
        g.bench_with_input(BenchmarkId::from_parameter(dof), &dof, |b, _| {
            b.iter(|| r.fk32(black_box(&q), &mut frames))
        });
    }
    g.finish();
}

criterion_group!(benches, panda, generated);
criterion_main!(benches);
