//! RRT-Connect on all 700 MotionBenchMaker Panda problems, one thread:
//! solved counts and planning / simplification times per set, in the terms
//! of VAMP's reference table (`../shared/benchmarks/mbm/README.md`).
//!
//! Post-processing shortcuts the path with the planning checker, then
//! repairs it until every edge is certified free at every configuration
//! (the library's output pipeline); `ARMPLAN_MBM_EDGES=dense` uses the
//! discrete 0.005-rad re-check instead, for before/after figures. Either
//! way a problem counts as solved only when the final path is certified.
//!
//! `cargo run --release --example mbm [-- SEED [RANGE]]`

#[allow(dead_code)]
#[path = "../tests/common/data.rs"]
mod data;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use armplan::path::{certified_checker, path_certified, postprocess, DENSE_RESOLUTION};
use armplan::planners::{Planner, Problem, RrtConnect, RrtConnectSettings, Stop};
use armplan::scene::{moveit, Setup, SetupOptions};

const SETS: [&str; 7] = [
    "bookshelf_small",
    "bookshelf_tall",
    "bookshelf_thin",
    "box",
    "cage",
    "table_pick",
    "table_under_pick",
];

fn stats(v: &mut [f64]) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return (f64::NAN, f64::NAN, f64::NAN);
    }
    let med = v[v.len() / 2];
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let p95 = v[((v.len() as f64 * 0.95).ceil() as usize).min(v.len()) - 1];
    (med, mean, p95)
}

fn main() {
    let mbm = data::require_shared("benchmarks/mbm/panda");
    let seed: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1);
    let range: Option<f64> = std::env::args().nth(2).and_then(|s| s.parse().ok());
    let discrete = std::env::var("ARMPLAN_MBM_EDGES").is_ok_and(|v| v == "dense");
    println!(
        "post-processing: {}",
        if discrete {
            "dense re-check (0.005 rad)"
        } else {
            "certified"
        }
    );
    let opts = SetupOptions {
        robot: Some(PathBuf::from(format!("{mbm}/panda_spherized.urdf"))),
        srdf: Some(PathBuf::from(format!("{mbm}/panda.srdf"))),
        group: Some("panda_arm".into()),
        ..Default::default()
    };
    let (mut all_plan, mut all_simp) = (Vec::new(), Vec::new());
    let (mut total_valid, mut total_solved) = (0, 0);
    println!("| set | solved / valid | plan median (µs) | plan mean (µs) | plan p95 (µs) | simplify median (µs) |");
    println!("|---|---|---|---|---|---|");
    for set in SETS {
        let (mut plan_t, mut simp_t) = (Vec::new(), Vec::new());
        let (mut valid, mut solved) = (0, 0);
        for i in 1..=100 {
            let dir = format!("{mbm}/problems/{set}_panda");
            let s = Setup::load(format!("{dir}/scene{i:04}.yaml"), &opts).expect("scene");
            let req = moveit::load_motion_plan_request(
                &PathBuf::from(format!("{dir}/request{i:04}.yaml")),
                &s.robot,
            )
            .expect("request");
            let problem = Problem::new(s.checker.clone(), req.query.start, req.query.goal);
            if problem.validate().is_err() {
                continue;
            }
            valid += 1;
            let planner = RrtConnect::new(RrtConnectSettings {
                seed,
                range,
                ..Default::default()
            });
            let t = Instant::now();
            let sol = planner
                .solve(&problem, &Stop::after(Duration::from_secs(10)))
                .expect("valid problem");
            let plan_s = t.elapsed().as_secs_f64();
            let Some(raw) = sol.path else { continue };
            let dense = Arc::new(if discrete {
                s.checker
                    .as_ref()
                    .clone()
                    .with_resolution(DENSE_RESOLUTION)
                    .expect("resolution")
            } else {
                certified_checker(&s.checker)
            });
            let t = Instant::now();
            let path = postprocess(
                &s.checker,
                &dense,
                &problem.space,
                &raw,
                100,
                seed,
                &Stop::after(Duration::from_secs(10)),
            );
            let simp_s = t.elapsed().as_secs_f64();
            if let Ok(p) = path {
                // postprocess's Ok already means every segment passed `dense`.
                if path_certified(&s.checker, &p) {
                    solved += 1;
                    plan_t.push(plan_s * 1e6);
                    simp_t.push(simp_s * 1e6);
                }
            }
        }
        all_plan.extend_from_slice(&plan_t);
        all_simp.extend_from_slice(&simp_t);
        total_valid += valid;
        total_solved += solved;
        let (m, a, p) = stats(&mut plan_t);
        let (sm, _, _) = stats(&mut simp_t);
        println!("| {set} | {solved} / {valid} | {m:.0} | {a:.0} | {p:.0} | {sm:.0} |");
    }
    let (m, a, p) = stats(&mut all_plan);
    let (sm, _, _) = stats(&mut all_simp);
    println!("| **all** | {total_solved} / {total_valid} | {m:.0} | {a:.0} | {p:.0} | {sm:.0} |");
}
