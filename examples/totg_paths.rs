//! Exports 50 planned MotionBenchMaker Panda paths with our TOTG and
//! trapezoid durations, for `benches/peers/toppra_compare.py` (which times
//! the same blended paths with the `toppra` Python package).
//!
//! `cargo run --release --example totg_paths -- OUT.jsonl [DEVIATION]`
//! One JSON object per line: `waypoints`, `vmax`, `amax`, `deviation`,
//! `totg_s` (this crate, the blended path, no collision shrinking),
//! `totg_best_s` (`Totg::best`), `trapezoid_s`, `totg_ms` (compute time).

#[allow(dead_code)]
#[path = "../tests/common/data.rs"]
mod data;

use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use armplan::path::{
    certified_checker, postprocess, time_parameterize, BlendedPath, Totg, TotgSettings,
};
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

fn main() {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "out/totg_paths.jsonl".into());
    let dev: f64 = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.1);
    let mbm = data::require_shared("benchmarks/mbm/panda");
    let opts = SetupOptions {
        robot: Some(PathBuf::from(format!("{mbm}/panda_spherized.urdf"))),
        srdf: Some(PathBuf::from(format!("{mbm}/panda.srdf"))),
        group: Some("panda_arm".into()),
        ..Default::default()
    };
    if let Some(d) = std::path::Path::new(&out).parent() {
        std::fs::create_dir_all(d).ok();
    }
    let mut file = std::fs::File::create(&out).expect("output file");
    let mut n = 0;
    'sets: for i in 1..=100 {
        for set in SETS {
            if n >= 50 {
                break 'sets;
            }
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
            let planner = RrtConnect::new(RrtConnectSettings {
                seed: 1,
                ..Default::default()
            });
            let sol = planner
                .solve(&problem, &Stop::after(Duration::from_secs(10)))
                .expect("valid problem");
            let Some(raw) = sol.path else { continue };
            let certified = Arc::new(certified_checker(&s.checker));
            let stop = Stop::after(Duration::from_secs(10));
            let Ok(path) = postprocess(&s.checker, &certified, &problem.space, &raw, 200, 1, &stop)
            else {
                continue;
            };
            let vmax = s.robot.velocity_limits();
            let amax = vec![2.0; vmax.len()];
            let settings = TotgSettings {
                max_deviation: dev,
                ..Default::default()
            };
            let t = Instant::now();
            let totg = Totg::new(
                BlendedPath::new(&path, |_| dev).unwrap(),
                &vmax,
                &amax,
                &settings,
            )
            .unwrap();
            let totg_ms = t.elapsed().as_secs_f64() * 1e3;
            let best = Totg::best(&path, |_| dev, &vmax, &amax, &settings).unwrap();
            let trap = time_parameterize(&path, &vmax, &amax).unwrap();
            let rec = serde_json::json!({
                "problem": format!("{set}/{i:04}"),
                "waypoints": path,
                "vmax": vmax,
                "amax": amax,
                "deviation": dev,
                "totg_s": totg.duration(),
                "totg_best_s": best.duration(),
                "trapezoid_s": trap.duration(),
                "totg_ms": totg_ms,
            });
            writeln!(file, "{rec}").expect("write");
            n += 1;
        }
    }
    println!("{n} paths -> {out}");
}
