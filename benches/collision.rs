//! Collision checking: Panda (59-sphere MBM model) against MotionBenchMaker
//! scenes — `is_valid` per configuration (FK included), a batch of 1024 one
//! at a time and 8 at a time (`valid_batch32`), a 1-rad edge at the default
//! resolution — a 100k-point cloud, and the generated
//! arms of 2 to 30 joints in the DoF benchmark scene (`scenes/bench/`).

#[allow(dead_code)]
#[path = "../tests/common/data.rs"]
mod data;

use std::hint::black_box;
use std::path::PathBuf;
use std::sync::Arc;

use armplan::collision::world::{Obstacle, ObstacleShape};
use armplan::collision::{CollisionChecker, World};
use armplan::math::pose_rpy;
use armplan::scene::{moveit, Setup, SetupOptions};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{RngExt, SeedableRng};

/// The MotionBenchMaker Panda (`ARMPLAN_DATA`, default ../shared).
fn mbm_dir() -> String {
    data::require_shared("benchmarks/mbm/panda")
}

fn setup(set: &str, i: usize) -> (Setup, Vec<f64>, Vec<f64>) {
    let mbm = mbm_dir();
    let opts = SetupOptions {
        robot: Some(PathBuf::from(format!("{mbm}/panda_spherized.urdf"))),
        srdf: Some(PathBuf::from(format!("{mbm}/panda.srdf"))),
        group: Some("panda_arm".into()),
        ..Default::default()
    };
    let dir = format!("{mbm}/problems/{set}_panda");
    let s = Setup::load(format!("{dir}/scene{i:04}.yaml"), &opts).unwrap();
    let r = moveit::load_motion_plan_request(
        &PathBuf::from(format!("{dir}/request{i:04}.yaml")),
        &s.robot,
    )
    .unwrap();
    (s, r.query.start, r.query.goal)
}

/// Uniform samples of the joint box, in f32, flat.
fn samples(c: &CollisionChecker, n: usize) -> Vec<f32> {
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
    let lim = c.robot().position_limits();
    (0..n)
        .flat_map(|_| {
            lim.iter()
                .map(|&(a, b)| rng.random_range(a..b) as f32)
                .collect::<Vec<_>>()
        })
        .collect()
}

fn mbm(c: &mut Criterion) {
    let mut g = c.benchmark_group("collision/mbm_panda");
    for set in ["table_pick", "bookshelf_small", "cage", "box"] {
        let (s, start, goal) = setup(set, 1);
        let ch = s.checker.clone();
        let mut scratch = ch.scratch();
        let dof = s.robot.dof();
        let qs = samples(&ch, 1024);
        let mut k = 0;
        g.throughput(Throughput::Elements(1));
        g.bench_function(format!("{set}/is_valid_uniform"), |b| {
            b.iter(|| {
                k = (k + 1) % 1024;
                black_box(ch.is_valid32(&qs[k * dof..(k + 1) * dof], &mut scratch))
            })
        });
        let start32: Vec<f32> = start.iter().map(|&v| v as f32).collect();
        g.bench_function(format!("{set}/is_valid_start"), |b| {
            b.iter(|| black_box(ch.is_valid32(black_box(&start32), &mut scratch)))
        });
        g.throughput(Throughput::Elements(1024));
        g.bench_function(format!("{set}/batch_1024_uniform"), |b| {
            b.iter(|| {
                qs.chunks(dof)
                    .filter(|q| ch.is_valid32(q, &mut scratch))
                    .count()
            })
        });
        // The same 1024 configurations through the 8-lane checker.
        let mut sx = ch.scratch_x8();
        let mut out = vec![false; 1024];
        g.bench_function(format!("{set}/batch_1024_uniform_x8"), |b| {
            b.iter(|| {
                ch.valid_batch32(&qs, &mut out, &mut sx);
                out.iter().filter(|&&v| v).count()
            })
        });
        // A 1-rad edge from the start towards the goal, at the default resolution.
        let d: f64 = start
            .iter()
            .zip(&goal)
            .map(|(a, b)| (b - a).abs())
            .fold(0.0, f64::max);
        let end32: Vec<f32> = start
            .iter()
            .zip(&goal)
            .map(|(a, b)| (a + (b - a) / d) as f32)
            .collect();
        let mut q = start32.clone();
        g.throughput(Throughput::Elements(1));
        g.bench_function(format!("{set}/edge_1rad"), |b| {
            b.iter(|| black_box(ch.is_motion_valid32(&start32, &end32, &mut scratch, &mut q)))
        });
    }
    g.finish();
}

fn points(c: &mut Criterion) {
    let (s, start, _) = setup("table_pick", 1);
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(2);
    // 100k points on a 1 m × 1 m tabletop patch in front of the robot, below the arm.
    let pts: Vec<[f32; 3]> = (0..100_000)
        .map(|_| {
            [
                rng.random_range(0.3f32..1.3),
                rng.random_range(-0.5f32..0.5),
                rng.random_range(0.0f32..0.02),
            ]
        })
        .collect();
    let cloud = Obstacle::new(
        "cloud",
        pose_rpy([0.0; 3], [0.0; 3]),
        ObstacleShape::Points {
            points: Arc::new(pts),
            radius: 0.005,
        },
    );
    let world = Arc::new(World::new(vec![cloud], "<bench>").unwrap());
    let ch = CollisionChecker::new(
        s.robot.clone(),
        s.checker.spheres().clone(),
        world,
        s.acm.clone(),
    )
    .unwrap();
    let mut scratch = ch.scratch();
    let dof = s.robot.dof();
    let qs = samples(&ch, 1024);
    let mut k = 0;
    let mut g = c.benchmark_group("collision/points_100k");
    g.bench_function("is_valid_uniform", |b| {
        b.iter(|| {
            k = (k + 1) % 1024;
            black_box(ch.is_valid32(&qs[k * dof..(k + 1) * dof], &mut scratch))
        })
    });
    let start32: Vec<f32> = start.iter().map(|&v| v as f32).collect();
    g.bench_function("is_valid_start", |b| {
        b.iter(|| black_box(ch.is_valid32(&start32, &mut scratch)))
    });
    g.finish();
}

/// `is_valid` (FK included) and a 1-rad edge for the generated arms of the
/// DoF suite (`scenes/bench/dof.toml`) in its window scene.
fn dof(c: &mut Criterion) {
    use armplan::bench::runner::{prepare, RunOptions};
    use armplan::bench::suite::Suite;
    let suite = Suite::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/bench/dof.toml"
    ))
    .unwrap();
    let prepared = prepare(suite, &RunOptions::default()).unwrap();
    let mut g = c.benchmark_group("collision/dof");
    for case in &prepared.cases {
        let ch = case.checker.as_ref();
        // Dual-arm rows are labelled 2xN (N joints per arm).
        let dof = case.start.len();
        let label = match ch.robot().tips().len() {
            1 => dof.to_string(),
            n => format!("{n}x{}", dof / n),
        };
        let mut scratch = ch.scratch();
        let qs = samples(ch, 1024);
        let mut k = 0;
        g.bench_function(format!("is_valid_uniform/{label}"), |b| {
            b.iter(|| {
                k = (k + 1) % 1024;
                black_box(ch.is_valid32(&qs[k * dof..(k + 1) * dof], &mut scratch))
            })
        });
        // 1 rad from the start towards the goal (the straight edge hits the wall).
        let d: f64 = case
            .start
            .iter()
            .zip(&case.goal)
            .map(|(a, b)| (b - a) * (b - a))
            .sum::<f64>()
            .sqrt();
        let end: Vec<f64> = case
            .start
            .iter()
            .zip(&case.goal)
            .map(|(a, b)| a + (b - a) / d)
            .collect();
        g.bench_function(format!("edge_1rad/{label}"), |b| {
            b.iter(|| {
                black_box(armplan::collision::MotionChecker::is_motion_valid(
                    ch,
                    &case.start,
                    &end,
                ))
            })
        });
    }
    g.finish();
}

/// The SRDF-gap search that runs on every load with an SRDF: 1,000 seeded
/// configurations of every movable joint, all checked link pairs each
/// (`armplan::scene::setup::find_acm_gaps`): YuMi (18 movable joints, 129
/// spheres), the Shadow Hand (31 joints, 154 spheres), the MBM Panda.
fn srdf_gaps(c: &mut Criterion) {
    use armplan::collision::AllowedCollisionMatrix;
    use armplan::robot::{Robot, SphereModel, Srdf};
    let root = env!("CARGO_MANIFEST_DIR");
    let rw = data::require_shared("robots/robowflex_resources");
    let mbm = mbm_dir();
    let robots = [
        (
            "yumi",
            format!("{rw}/yumi/urdf/yumi.urdf"),
            format!("{rw}/yumi/config/yumi.srdf"),
            Some(format!("{root}/robots/yumi/yumi.spheres.toml")),
        ),
        (
            "shadowhand",
            format!("{rw}/shadowhand/urdf/shadowhand.urdf"),
            format!("{rw}/shadowhand/config/shadowhand.srdf"),
            Some(format!("{root}/robots/shadowhand/shadowhand.spheres.toml")),
        ),
        (
            "panda_mbm",
            format!("{mbm}/panda_spherized.urdf"),
            format!("{mbm}/panda.srdf"),
            None,
        ),
    ];
    let mut g = c.benchmark_group("collision/srdf_gaps_1000");
    g.sample_size(10);
    for (name, urdf, srdf, spheres) in robots {
        let robot = Robot::from_urdf_file(&urdf).unwrap();
        let spheres =
            SphereModel::load_for(&robot, spheres.as_deref().map(std::path::Path::new)).unwrap();
        let mut acm = AllowedCollisionMatrix::adjacent(&robot, |l| !spheres.ranges[l].is_empty());
        acm.merge_srdf(&robot, &Srdf::load(&srdf).unwrap());
        g.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    armplan::scene::setup::find_acm_gaps(&robot, &spheres, &acm, 1000).unwrap(),
                )
            })
        });
    }
    g.finish();
}

/// Free edges of output paths: the certified check against the dense
/// (0.005 rad) discrete one it replaced, per edge, on 64 edges of 0.3 rad
/// from valid MBM Panda configurations that the dense check passes.
fn certified_edges(c: &mut Criterion) {
    let mut g = c.benchmark_group("collision/edge_free_0.3rad");
    for set in ["table_pick", "bookshelf_small", "cage"] {
        let (s, _, _) = setup(set, 1);
        let ch = s.checker.clone();
        let dense = ch
            .as_ref()
            .clone()
            .with_resolution(armplan::path::DENSE_RESOLUTION)
            .unwrap();
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(9);
        let lim = ch.robot().position_limits();
        let mut scratch = ch.scratch();
        let mut edges = Vec::new();
        while edges.len() < 64 {
            let a: Vec<f32> = lim
                .iter()
                .map(|&(lo, hi)| rng.random_range(lo..hi) as f32)
                .collect();
            let u: Vec<f32> = a.iter().map(|_| rng.random_range(-1.0f32..1.0)).collect();
            let n = u.iter().map(|x| x * x).sum::<f32>().sqrt();
            let b: Vec<f32> = a
                .iter()
                .zip(&u)
                .zip(&lim)
                .map(|((x, d), &(lo, hi))| (x + 0.3 * d / n).clamp(lo as f32, hi as f32))
                .collect();
            let mut q = a.clone();
            if ch.is_valid32(&a, &mut scratch)
                && dense.is_motion_valid32(&a, &b, &mut scratch, &mut q)
            {
                edges.push((a, b));
            }
        }
        let mut q = edges[0].0.clone();
        let mut k = 0;
        g.throughput(Throughput::Elements(1));
        g.bench_function(format!("{set}/dense_0.005rad"), |bch| {
            bch.iter(|| {
                k = (k + 1) % edges.len();
                let (a, b) = &edges[k];
                black_box(dense.is_motion_valid32(a, b, &mut scratch, &mut q))
            })
        });
        g.bench_function(format!("{set}/certified"), |bch| {
            bch.iter(|| {
                k = (k + 1) % edges.len();
                let (a, b) = &edges[k];
                black_box(ch.certify_motion32(a, b, &mut scratch))
            })
        });
    }
    g.finish();
}

criterion_group!(benches, mbm, points, dof, srdf_gaps, certified_edges);
criterion_main!(benches);
