//! Every registered planner on every bundled query: solved runs and mean /
//! max planning time over a few seeds (one `solve` each, 2 s limit).
//!
//! `cargo run --release --example planner_survey [-- SEEDS [PLANNER...]]`

use std::time::Duration;

use armplan::planners::{planner_by_name, Problem, Stop, PLANNERS};
use armplan::scene::{Setup, SetupOptions};

const SCENES: [&str; 6] = [
    "panda_table",
    "panda_shelf",
    "panda_narrow",
    "ur5_table",
    "ur5_shelf",
    "ur5_narrow",
];

fn main() -> armplan::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seeds: u64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(10);
    let planners: Vec<String> = if args.len() > 1 {
        args[1..].to_vec()
    } else {
        PLANNERS.iter().map(|s| s.to_string()).collect()
    };
    let root = env!("CARGO_MANIFEST_DIR");
    println!(
        "{:<22} {:<28} {:>7} {:>10} {:>10}",
        "planner", "query", "solved", "mean_s", "max_s"
    );
    for planner in &planners {
        for scene in SCENES {
            let s = Setup::load(
                format!("{root}/scenes/{scene}.toml"),
                &SetupOptions::default(),
            )?;
            for q in &s.scene.queries {
                let (mut ok, mut sum, mut max) = (0, 0.0f64, 0.0f64);
                for seed in 0..seeds {
                    let p = planner_by_name(planner, seed)?;
                    let problem = Problem::new(s.checker.clone(), q.start.clone(), q.goal.clone());
                    let sol = p.solve(&problem, &Stop::after(Duration::from_secs(2)))?;
                    ok += sol.path.is_some() as u64;
                    sum += sol.stats.time_s;
                    max = max.max(sol.stats.time_s);
                }
                println!(
                    "{:<22} {:<28} {:>4}/{:<2} {:>10.4} {:>10.4}",
                    planner,
                    format!("{scene}/{}", q.name),
                    ok,
                    seeds,
                    sum / seeds as f64,
                    max
                );
            }
        }
    }
    Ok(())
}
