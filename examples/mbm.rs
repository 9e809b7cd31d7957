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
//! Output: the per-set table, then VAMP's summary table over all solved
//! problems (planning, simplification and total time; planning iterations
//! and time per iteration, output path length: mean, std, min, 25/50/75/95th
//! percentile, max),
//! then one line other tools parse, in exactly this form:
//!
//! `mbm: solved 699/699 planning_median_us 173.0 planning_p95_us 4200.0 simplify_median_us 990.0`
//!
//! `cargo run --release --example mbm [-- [--records FILE] [--limit N] [--halton] [--dynamic-domain] [--balance R | --turns] SEED [RANGE]]`
//!
//! `--halton`, `--dynamic-domain` (VAMP's radii) and `--balance R` set
//! RRT-Connect's `sampling`, `dynamic_domain` and `balance` (defaults:
//! uniform, none, `DEFAULT_BALANCE`); `--turns`: no balance (the trees take
//! strict turns, the default before 2026-12-22).
//!
//! `--records FILE` writes one JSON line per problem (all 700, invalid ones
//! included) for other tools, e.g. `benches/peers/mbm_mplib.py`:
//! `{"set":"box","index":1,"valid":true,"solved":true,"planning_us":212.5,"planning_cpu_us":210.1}`
//! (`solved` as counted in the table: certified after post-processing;
//! `planning_us` is the planner's wall time, also for unsolved problems,
//! `null` for invalid ones; `planning_cpu_us` the planning thread's CPU time
//! over the same call, `null` also where the platform has no thread clock). `--limit N` runs only problems 1..=N of each set.
//! Neither changes what is printed.

#[allow(dead_code)]
#[path = "../tests/common/data.rs"]
mod data;

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use armplan::bench::report::{mbm_line, median, percentile};
use armplan::path::{
    certified_checker, path_certified, path_length, postprocess, DENSE_RESOLUTION,
};
use armplan::planners::{
    DynamicDomain, Planner, Problem, RrtConnect, RrtConnectSettings, Stop, DEFAULT_BALANCE,
};
use armplan::scene::{moveit, Setup, SetupOptions};
use armplan::space::Sampling;

const SETS: [&str; 7] = [
    "bookshelf_small",
    "bookshelf_tall",
    "bookshelf_thin",
    "box",
    "cage",
    "table_pick",
    "table_under_pick",
];

/// Median, mean and 95th percentile (nearest rank) of `v` (sorted here).
fn stats(v: &mut [f64]) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let p95 = percentile(v, 95.0).unwrap_or(f64::NAN);
    (median(v).unwrap_or(f64::NAN), mean, p95)
}

/// One row of VAMP's summary table: mean, std, min, 25 %, 50 %, 75 %, 95 %, max.
fn summary_row(name: &str, v: &mut [f64], dp: usize) {
    v.sort_by(f64::total_cmp);
    let n = v.len().max(1) as f64;
    let mean = v.iter().sum::<f64>() / n;
    let std = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
    let min = v.first().copied().unwrap_or(f64::NAN);
    let max = v.last().copied().unwrap_or(f64::NAN);
    let [p25, p75, p95] = [25.0, 75.0, 95.0].map(|p| percentile(v, p).unwrap_or(f64::NAN));
    let p50 = median(v).unwrap_or(f64::NAN);
    println!(
        "| {name} | {mean:.dp$} | {std:.dp$} | {min:.dp$} | {p25:.dp$} | {p50:.dp$} | {p75:.dp$} | {p95:.dp$} | {max:.dp$} |"
    );
}

/// This thread's CPU time in seconds (Linux: `CLOCK_THREAD_CPUTIME_ID`).
#[cfg(target_os = "linux")]
fn thread_cpu_s() -> Option<f64> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec for the call's duration.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    (rc == 0).then_some(ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9)
}

#[cfg(not(target_os = "linux"))]
fn thread_cpu_s() -> Option<f64> {
    None
}

/// One `--records` line (see the module docs); times in µs.
fn record_line(
    set: &str,
    i: usize,
    valid: bool,
    solved: bool,
    plan: Option<(f64, Option<f64>)>,
) -> String {
    let num = |t: Option<f64>| t.map_or("null".to_string(), |t| format!("{t:.1}"));
    let (wall, cpu) = (num(plan.map(|p| p.0)), num(plan.and_then(|p| p.1)));
    format!(
        "{{\"set\":\"{set}\",\"index\":{i},\"valid\":{valid},\"solved\":{solved},\"planning_us\":{wall},\"planning_cpu_us\":{cpu}}}"
    )
}

/// The options taken out of the arguments.
struct Options {
    records: Option<PathBuf>,
    limit: usize,
    sampling: Sampling,
    domain: Option<DynamicDomain>,
    balance: Option<f64>,
}

/// `--records FILE`, `--limit N`, `--halton`, `--dynamic-domain` and
/// `--balance R`, `--turns` taken out of the arguments; the rest (SEED, RANGE) stay
/// positional.
fn parse_args() -> (Options, Vec<String>) {
    let (mut records, mut limit, mut rest) = (None, 100, Vec::new());
    let (mut sampling, mut domain, mut balance) = (Sampling::Uniform, None, DEFAULT_BALANCE);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--records" => records = args.next().map(PathBuf::from),
            "--halton" => sampling = Sampling::Halton,
            "--dynamic-domain" => domain = Some(DynamicDomain::default()),
            "--turns" => balance = None,
            "--balance" => {
                balance = Some(
                    args.next()
                        .and_then(|s| s.parse().ok())
                        .expect("--balance takes a ratio"),
                )
            }
            "--limit" => {
                limit = args
                    .next()
                    .and_then(|s| s.parse().ok())
                    .expect("--limit takes a number of problems per set")
            }
            _ => rest.push(a),
        }
    }
    let options = Options {
        records,
        limit: limit.min(100),
        sampling,
        domain,
        balance,
    };
    (options, rest)
}

fn main() {
    let mbm = data::require_shared("benchmarks/mbm/panda");
    let (options, args) = parse_args();
    let limit = options.limit;
    let mut records = options.records.clone().map(|p| {
        BufWriter::new(File::create(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
    });
    let seed: u64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(1);
    let range: Option<f64> = args.get(1).and_then(|s| s.parse().ok());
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
    let (mut all_iters, mut all_per_iter) = (Vec::new(), Vec::new());
    let mut all_len = Vec::new();
    let (mut total_valid, mut total_solved) = (0, 0);
    println!("| set | solved / valid | plan median (µs) | plan mean (µs) | plan p95 (µs) | simplify median (µs) |");
    println!("|---|---|---|---|---|---|");
    for set in SETS {
        let (mut plan_t, mut simp_t) = (Vec::new(), Vec::new());
        let (mut valid, mut solved) = (0, 0);
        for i in 1..=limit {
            let dir = format!("{mbm}/problems/{set}_panda");
            let s = Setup::load(format!("{dir}/scene{i:04}.yaml"), &opts).expect("scene");
            let req = moveit::load_motion_plan_request(
                &PathBuf::from(format!("{dir}/request{i:04}.yaml")),
                &s.robot,
            )
            .expect("request");
            let problem = Problem::new(s.checker.clone(), req.query.start, req.query.goal);
            if problem.validate().is_err() {
                if let Some(w) = records.as_mut() {
                    writeln!(w, "{}", record_line(set, i, false, false, None)).expect("records");
                }
                continue;
            }
            valid += 1;
            let planner = RrtConnect::new(RrtConnectSettings {
                seed,
                range,
                sampling: options.sampling,
                dynamic_domain: options.domain,
                balance: options.balance,
                ..Default::default()
            });
            let cpu0 = thread_cpu_s();
            let t = Instant::now();
            let sol = planner
                .solve(&problem, &Stop::after(Duration::from_secs(10)))
                .expect("valid problem");
            let plan_s = t.elapsed().as_secs_f64();
            let cpu_us = thread_cpu_s().zip(cpu0).map(|(b, a)| (b - a) * 1e6);
            let mut certified = false;
            let Some(raw) = sol.path else {
                if let Some(w) = records.as_mut() {
                    let line = record_line(set, i, true, false, Some((plan_s * 1e6, cpu_us)));
                    writeln!(w, "{line}").expect("records");
                }
                continue;
            };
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
                    certified = true;
                    solved += 1;
                    plan_t.push(plan_s * 1e6);
                    simp_t.push(simp_s * 1e6);
                    let iters = sol.stats.iterations.max(1) as f64;
                    all_iters.push(iters);
                    all_per_iter.push(plan_s * 1e6 / iters);
                    all_len.push(path_length(&problem.space, &p));
                }
            }
            if let Some(w) = records.as_mut() {
                let line = record_line(set, i, true, certified, Some((plan_s * 1e6, cpu_us)));
                writeln!(w, "{line}").expect("records");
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
    let mut all_total: Vec<f64> = all_plan.iter().zip(&all_simp).map(|(p, s)| p + s).collect();
    let (m, a, p) = stats(&mut all_plan);
    let (sm, _, _) = stats(&mut all_simp);
    println!("| **all** | {total_solved} / {total_valid} | {m:.0} | {a:.0} | {p:.0} | {sm:.0} |");
    println!();
    println!("| all {total_solved} solved | mean | std | min | 25% | 50% | 75% | 95% | max |");
    println!("|---|---|---|---|---|---|---|---|---|");
    summary_row("planning (µs)", &mut all_plan, 1);
    summary_row("simplification (µs)", &mut all_simp, 1);
    summary_row("total (µs)", &mut all_total, 1);
    summary_row("planning iterations", &mut all_iters, 1);
    summary_row("µs per iteration", &mut all_per_iter, 1);
    summary_row("output path length (rad)", &mut all_len, 3);
    println!(
        "solved / valid / total: {total_solved} / {total_valid} / {}",
        SETS.len() * limit
    );
    if let Some(mut w) = records {
        w.flush().expect("records");
    }
    println!(
        "{}",
        mbm_line(total_solved, total_valid, &mut all_plan, &mut all_simp)
    );
}
