//! Planners across DoF: RRT-Connect, parallel RRT-Connect, PRM and lazy PRM
//! (single query, seed varied per iteration) on the bundled Panda scenes and
//! on generated 7- and 14-DoF arms in a cluttered cell
//! (`scenes/gen_arm_{7,14}.toml`), and roadmap construction on 1 and 2
//! threads; RRT-Connect and lazy PRM on the DoF suite's generated arms of 2
//! to 30 joints (`scenes/bench/dof.toml`). Every solve is asserted to return
//! a path valid under the planning checker, so the bench doubles as a
//! correctness check.
//!
//! `cargo bench --bench planners -- --warm-up-time 1 --measurement-time 2`

use std::time::Duration;

use armplan::path::first_invalid_segment;
use armplan::planners::prm::Roadmap;
use armplan::planners::{planner_by_name, Problem, Stop};
use armplan::scene::{Setup, SetupOptions};
use armplan::space::JointSpace;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const SCENES: [&str; 4] = ["panda_shelf", "panda_narrow", "gen_arm_7", "gen_arm_14"];

fn setup(name: &str) -> Setup {
    Setup::load(
        format!("{ROOT}/scenes/{name}.toml"),
        &SetupOptions::default(),
    )
    .unwrap()
}

/// Times `planner` on `problem`, a new seed per iteration, asserting each
/// path passes the planning checker.
fn bench_solve(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: BenchmarkId,
    planner: &str,
    problem: &Problem,
) {
    let mut seed = 0u64;
    g.bench_with_input(id, problem, |b, p| {
        b.iter(|| {
            seed += 1;
            let sol = planner_by_name(planner, seed)
                .unwrap()
                .solve(p, &Stop::after(Duration::from_secs(10)))
                .unwrap();
            let path = sol.path.expect("solved");
            assert_eq!(first_invalid_segment(&p.checker, &path), None);
            path.len()
        })
    });
}

fn solve(c: &mut Criterion) {
    let mut g = c.benchmark_group("planners/solve");
    g.sample_size(20);
    for scene in SCENES {
        let s = setup(scene);
        let q = &s.scene.queries[0];
        let problem = Problem::new(s.checker.clone(), q.start.clone(), q.goal.clone());
        for planner in ["rrt-connect", "parallel-rrt-connect", "prm", "lazy-prm"] {
            bench_solve(&mut g, BenchmarkId::new(planner, scene), planner, &problem);
        }
    }
    g.finish();
}

#[cfg(feature = "parallel")]
fn roadmap(c: &mut Criterion) {
    let mut g = c.benchmark_group("planners/roadmap_build_1000");
    g.sample_size(10);
    for scene in ["panda_shelf", "gen_arm_14"] {
        let s = setup(scene);
        let space = JointSpace::of_robot(&s.robot);
        let reference = Roadmap::build(&space, &s.checker, 1000, 1).unwrap();
        for threads in [1usize, 2] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            g.bench_function(BenchmarkId::new(format!("{threads}_threads"), scene), |b| {
                b.iter(|| {
                    let r = pool.install(|| Roadmap::build(&space, &s.checker, 1000, 1).unwrap());
                    assert_eq!(r.edges(), reference.edges());
                    r.edge_count()
                })
            });
        }
    }
    g.finish();
}

#[cfg(not(feature = "parallel"))]
fn roadmap(c: &mut Criterion) {
    let mut g = c.benchmark_group("planners/roadmap_build_1000");
    g.sample_size(10);
    for scene in ["panda_shelf", "gen_arm_14"] {
        let s = setup(scene);
        let space = JointSpace::of_robot(&s.robot);
        g.bench_function(BenchmarkId::new("serial", scene), |b| {
            b.iter(|| {
                Roadmap::build(&space, &s.checker, 1000, 1)
                    .unwrap()
                    .edge_count()
            })
        });
    }
    g.finish();
}

/// The DoF suite's window query for every arm it lists (2 to 30 joints).
fn dof(c: &mut Criterion) {
    use armplan::bench::runner::{prepare, RunOptions};
    use armplan::bench::suite::Suite;
    let suite = Suite::load(format!("{ROOT}/scenes/bench/dof.toml")).unwrap();
    let prepared = prepare(suite, &RunOptions::default()).unwrap();
    let mut g = c.benchmark_group("planners/dof");
    g.sample_size(20);
    for case in &prepared.cases {
        // Dual-arm rows are labelled 2xN (N joints per arm).
        let arms = case.checker.robot().tips().len();
        let dof = match arms {
            1 => case.start.len().to_string(),
            n => format!("{n}x{}", case.start.len() / n),
        };
        let problem = Problem::new(case.checker.clone(), case.start.clone(), case.goal.clone());
        for planner in ["rrt-connect", "lazy-prm"] {
            bench_solve(&mut g, BenchmarkId::new(planner, &dof), planner, &problem);
        }
    }
    g.finish();
}

criterion_group!(benches, solve, roadmap, dof);
criterion_main!(benches);
