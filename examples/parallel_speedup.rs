//! Speedups of the parallel planners on this machine's rayon pool:
//! roadmap construction on 1 thread vs N (same roadmap, asserted), and
//! parallel RRT-Connect vs RRT-Connect (mean and median planning time over
//! many seeds, every bundled and generated scene, and the MotionBenchMaker
//! Panda problems when `../shared/benchmarks/mbm` is present).
//!
//! `cargo run --release --example parallel_speedup [-- NODES SEEDS]`

#[allow(dead_code)]
#[path = "../tests/common/data.rs"]
mod data;

use std::time::{Duration, Instant};

use armplan::planners::prm::Roadmap;
use armplan::planners::{planner_by_name, Problem, Stop};
use armplan::scene::{Setup, SetupOptions};
use armplan::space::JointSpace;

const SCENES: [&str; 8] = [
    "panda_table",
    "panda_shelf",
    "panda_narrow",
    "ur5_table",
    "ur5_shelf",
    "ur5_narrow",
    "gen_arm_7",
    "gen_arm_14",
];

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() -> armplan::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let nodes: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(2000);
    let seeds: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(100);
    let root = env!("CARGO_MANIFEST_DIR");
    let threads = rayon::current_num_threads();
    println!("rayon threads: {threads}");
    // The machine's own ceilings, each job once per thread, first on 1
    // thread then on all: a latency-bound FP chain (reaches N on N
    // hyperthreads of one core) and independent sphere checks of uniform
    // configurations, each job with its own checker (the roadmap's workload
    // without any sharing: its speedup bounds the roadmap's).
    let shelf = Setup::load(
        format!("{root}/scenes/panda_shelf.toml"),
        &SetupOptions::default(),
    )?;
    let spin = || {
        let mut x = 1.0f64;
        for i in 0..std::hint::black_box(200_000_000u64) {
            x = std::hint::black_box(x * 1.000_000_1 + i as f64 * 1e-12);
        }
        x
    };
    let checks = || {
        use rand::{RngExt, SeedableRng};
        let c = shelf.checker.as_ref().clone();
        let mut s = c.scratch();
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
        let b: Vec<(f32, f32)> = c
            .robot()
            .position_limits()
            .iter()
            .map(|&(l, u)| (l as f32, u as f32))
            .collect();
        let mut q = vec![0.0f32; b.len()];
        let mut free = 0u32;
        for _ in 0..300_000 {
            for (v, &(l, u)) in q.iter_mut().zip(&b) {
                *v = rng.random_range(l..u);
            }
            free += c.is_valid32(&q, &mut s) as u32;
        }
        free as f64
    };
    let jobs: [(&str, &(dyn Fn() -> f64 + Sync)); 2] =
        [("fp chain", &spin), ("sphere checks", &checks)];
    for (name, job) in jobs {
        let t = Instant::now();
        for _ in 0..threads {
            std::hint::black_box(job());
        }
        let serial = t.elapsed().as_secs_f64();
        let t = Instant::now();
        rayon::broadcast(|_| std::hint::black_box(job()));
        let parallel = t.elapsed().as_secs_f64();
        println!(
            "ceiling ({name}): {threads} jobs take {serial:.2} s on 1 thread, {parallel:.2} s on {threads}: {:.2}x",
            serial / parallel
        );
    }
    println!("\nRoadmap::build({nodes} nodes), median of 5 runs");
    println!(
        "{:<14} {:>8} {:>10} {:>10} {:>8}",
        "scene", "edges", "1 thr s", "N thr s", "speedup"
    );
    for scene in ["panda_shelf", "panda_narrow", "gen_arm_7", "gen_arm_14"] {
        let s = Setup::load(
            format!("{root}/scenes/{scene}.toml"),
            &SetupOptions::default(),
        )?;
        let space = JointSpace::of_robot(&s.robot);
        let mut times = [Vec::new(), Vec::new()];
        let mut built = Vec::new();
        for _ in 0..5 {
            for (k, n) in [1, threads].into_iter().enumerate() {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .map_err(|e| armplan::Error::InvalidArgument {
                        what: "thread pool".into(),
                        value: n.to_string(),
                        reason: e.to_string(),
                    })?;
                let t = Instant::now();
                let r = pool.install(|| Roadmap::build(&space, &s.checker, nodes, 1))?;
                times[k].push(t.elapsed().as_secs_f64());
                built.push(r);
            }
        }
        assert!(built.windows(2).all(|w| w[0].edges() == w[1].edges()));
        let (t1, tn) = (median(&mut times[0]), median(&mut times[1]));
        println!(
            "{:<14} {:>8} {:>10.3} {:>10.3} {:>7.2}x",
            scene,
            built[0].edge_count(),
            t1,
            tn,
            t1 / tn
        );
    }
    println!("\nparallel-rrt-connect vs rrt-connect, {seeds} seeds, 10 s limit");
    println!(
        "{:<28} {:>10} {:>10} {:>8} {:>10} {:>10} {:>8}",
        "query", "rc mean", "prc mean", "x", "rc med", "prc med", "x"
    );
    let (mut all_rc, mut all_prc) = (0.0, 0.0);
    for scene in SCENES {
        let s = Setup::load(
            format!("{root}/scenes/{scene}.toml"),
            &SetupOptions::default(),
        )?;
        for q in &s.scene.queries {
            let problem = Problem::new(s.checker.clone(), q.start.clone(), q.goal.clone());
            let mut t = [Vec::new(), Vec::new()];
            for seed in 0..seeds {
                for (k, name) in ["rrt-connect", "parallel-rrt-connect"]
                    .into_iter()
                    .enumerate()
                {
                    let sol = planner_by_name(name, seed)?
                        .solve(&problem, &Stop::after(Duration::from_secs(10)))?;
                    assert!(sol.path.is_some(), "{scene} {name} {seed}");
                    t[k].push(sol.stats.time_s);
                }
            }
            let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
            let (m0, m1) = (mean(&t[0]), mean(&t[1]));
            all_rc += m0;
            all_prc += m1;
            let (d0, d1) = (median(&mut t[0]), median(&mut t[1]));
            println!(
                "{:<28} {:>10.5} {:>10.5} {:>7.2}x {:>10.5} {:>10.5} {:>7.2}x",
                format!("{scene}/{}", q.name),
                m0,
                m1,
                m0 / m1,
                d0,
                d1,
                d0 / d1
            );
        }
    }
    println!(
        "sum of means: rrt-connect {all_rc:.4} s, parallel {all_prc:.4} s ({:.2}x)",
        all_rc / all_prc
    );
    mbm(seeds.min(3))
}

/// The MotionBenchMaker Panda problems (`benchmarks/mbm` of `ARMPLAN_DATA`,
/// default ../shared, when present): the first 30 valid problems of each set, `seeds` seeds each.
fn mbm(seeds: u64) -> armplan::Result<()> {
    use armplan::scene::moveit;
    use std::path::PathBuf;
    let base = data::shared_path("benchmarks/mbm/panda");
    if !std::path::Path::new(&base).exists() {
        println!("\n(no {base}: MBM comparison skipped)");
        return Ok(());
    }
    let opts = SetupOptions {
        robot: Some(PathBuf::from(format!("{base}/panda_spherized.urdf"))),
        srdf: Some(PathBuf::from(format!("{base}/panda.srdf"))),
        group: Some("panda_arm".into()),
        ..Default::default()
    };
    println!("\nMBM Panda, first 30 valid problems per set x {seeds} seeds, 10 s limit");
    println!(
        "{:<20} {:>10} {:>10} {:>8} {:>10} {:>10} {:>8}",
        "set", "rc mean", "prc mean", "x", "rc med", "prc med", "x"
    );
    for set in [
        "bookshelf_small",
        "bookshelf_tall",
        "bookshelf_thin",
        "box",
        "cage",
        "table_pick",
        "table_under_pick",
    ] {
        let mut t = [Vec::new(), Vec::new()];
        let mut valid = 0;
        for i in 1..=100 {
            if valid == 30 {
                break;
            }
            let dir = format!("{base}/problems/{set}_panda");
            let s = Setup::load(format!("{dir}/scene{i:04}.yaml"), &opts)?;
            let req = moveit::load_motion_plan_request(
                &PathBuf::from(format!("{dir}/request{i:04}.yaml")),
                &s.robot,
            )?;
            let problem = Problem::new(s.checker.clone(), req.query.start, req.query.goal);
            if problem.validate().is_err() {
                continue;
            }
            valid += 1;
            for seed in 0..seeds {
                for (k, name) in ["rrt-connect", "parallel-rrt-connect"]
                    .into_iter()
                    .enumerate()
                {
                    let sol = planner_by_name(name, seed)?
                        .solve(&problem, &Stop::after(Duration::from_secs(10)))?;
                    if sol.path.is_some() {
                        t[k].push(sol.stats.time_s);
                    } else {
                        t[k].push(10.0);
                    }
                }
            }
        }
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        let (m0, m1) = (mean(&t[0]), mean(&t[1]));
        let (d0, d1) = (median(&mut t[0]), median(&mut t[1]));
        println!(
            "{:<20} {:>10.5} {:>10.5} {:>7.2}x {:>10.5} {:>10.5} {:>7.2}x",
            set,
            m0,
            m1,
            m0 / m1,
            d0,
            d1,
            d0 / d1
        );
    }
    Ok(())
}
