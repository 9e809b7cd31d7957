//! `armplan bench`: suites, records, shards, repeatability, report, plots,
//! bad input.

use crate::common;

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::common::armplan;
use armplan::bench::record::{read_records_dir, Record};
use armplan::bench::report::{markdown, median, percentile, summarize};
use armplan::bench::runner::{parse_shard, prepare, revalidate, RunOptions};
use armplan::bench::suite::Suite;
use armplan::planners::Problem;
use armplan::scene::{Setup, SetupOptions};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("armplan-bench-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Planners of the small suite.
const PLANNERS: [&str; 3] = ["rrt-connect", "lazy-prm", "rrt-star"];

/// A small suite in the DoF scene: arms of 2 and 4 joints with the window
/// pattern query, the 2-joint arm also with an explicit query; three
/// planners, two runs each: (3 cases) x 3 planners x 2 runs = 18 jobs.
fn small_suite_text() -> String {
    format!(
        r#"
name = "small"
planners = ["rrt-connect", "lazy-prm", "rrt-star"]
runs = 2
time_limit = 10.0
iterations = 20000
[planner_options.rrt-star]
iterations = 400
[[arms]]
scene = "{ROOT}/scenes/bench/dof_scene.toml"
robots = [
  {{ urdf = "{ROOT}/robots/gen/arm_2dof.urdf", spheres = "{ROOT}/robots/gen/arm_2dof.spheres.toml" }},
  {{ urdf = "{ROOT}/robots/gen/arm_4dof.urdf", spheres = "{ROOT}/robots/gen/arm_4dof.spheres.toml" }},
]
[[arms.queries]]
name = "through_the_window"
start = {{ yaw = -1.3, bend = 2.6 }}
goal = {{ yaw = 1.3, bend = 2.6 }}
[[arms]]
scene = "{ROOT}/scenes/bench/dof_scene.toml"
robots = [{{ urdf = "{ROOT}/robots/gen/arm_2dof.urdf", spheres = "{ROOT}/robots/gen/arm_2dof.spheres.toml" }}]
[[arms.queries]]
name = "explicit"
start = [-1.3, 2.0]
goal = [-0.4, 1.2]
"#
    )
}

fn write_suite(dir: &Path, text: &str) -> PathBuf {
    let p = dir.join("suite.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn bench(suite: &Path, out: &Path, extra: &[&str]) -> (bool, String, String) {
    let mut args = vec![
        "bench",
        suite.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    armplan(&args)
}

type Outcome = (bool, Option<f64>, Option<usize>, String);
type RunKey = (String, String, String, u64);

fn outcomes(rs: &[Record]) -> BTreeMap<RunKey, Outcome> {
    rs.iter()
        .map(|r| {
            (
                (r.robot.clone(), r.query.clone(), r.planner.clone(), r.seed),
                (
                    r.success,
                    r.path_length,
                    r.path_waypoints,
                    r.termination.clone(),
                ),
            )
        })
        .collect()
}

#[test]
fn every_job_gives_one_record_and_reruns_repeat_them() {
    let dir = scratch("rerun");
    let suite = write_suite(&dir, &small_suite_text());
    let (a, b) = (dir.join("a"), dir.join("b"));
    let (ok, stdout, stderr) = bench(&suite, &a, &["--threads", "2"]);
    assert!(ok, "{stdout}\n{stderr}");
    assert!(stdout.contains("jobs: 18 of 18"), "{stdout}");
    let first = read_records_dir(&a).unwrap();
    assert_eq!(first.len(), 18, "one record per job, none dropped");
    // Every (case, planner, seed) exactly once.
    let keys: BTreeSet<_> = first.iter().map(|r| r.key()).collect();
    assert_eq!(keys.len(), 18);
    for p in PLANNERS {
        assert_eq!(first.iter().filter(|r| r.planner == p).count(), 6, "{p}");
    }
    for r in &first {
        assert_eq!(r.suite, "small");
        assert!(r.dof == 2 || r.dof == 4);
        assert!(r.seed == 1 || r.seed == 2);
        assert_eq!(r.seed, 1 + r.run as u64);
        assert_eq!(r.time_limit_s, 10.0);
        assert_eq!(r.planner_threads, 1);
        assert!(!r.machine.cpu.is_empty() && r.machine.cores >= 1);
        assert_eq!(r.machine.armplan, env!("CARGO_PKG_VERSION"));
        if r.success {
            assert!(r.failure.is_none());
            assert_eq!(r.certified, "spheres", "successful paths are certified");
            assert!(r.path_length.unwrap() > 0.0);
            assert!(r.path_waypoints.unwrap() >= 2);
            assert!(r.validity_checks > 0);
        } else {
            assert!(r.failure.is_some(), "a failed run says why: {r:?}");
            assert_eq!(r.certified, "none");
            assert!(r.path_length.is_none());
        }
    }
    assert!(first.iter().any(|r| r.success));
    // Same seeds, one thread this time: the same outcomes run for run.
    let (ok, stdout, stderr) = bench(&suite, &b, &["--threads", "1"]);
    assert!(ok, "{stdout}\n{stderr}");
    let second = read_records_dir(&b).unwrap();
    assert_eq!(outcomes(&first), outcomes(&second));
    // The printed table is the report of the records.
    assert!(stdout.contains(&markdown(&second)), "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shards_partition_the_suite() {
    let dir = scratch("shards");
    let suite = write_suite(&dir, &small_suite_text());
    let (all, parts) = (dir.join("all"), dir.join("parts"));
    assert!(bench(&suite, &all, &[]).0);
    let (ok1, out1, err1) = bench(&suite, &parts, &["--shard", "1/2"]);
    assert!(ok1, "{out1}\n{err1}");
    assert!(out1.contains("jobs: 9 of 18 (shard 1/2)"), "{out1}");
    assert!(bench(&suite, &parts, &["--shard", "2/2"]).0);
    assert!(parts.join("records-1of2.jsonl").is_file());
    assert!(parts.join("records-2of2.jsonl").is_file());
    let whole: Vec<_> = read_records_dir(&all)
        .unwrap()
        .iter()
        .map(|r| r.key())
        .collect();
    let merged: Vec<_> = read_records_dir(&parts)
        .unwrap()
        .iter()
        .map(|r| r.key())
        .collect();
    assert_eq!(merged.len(), whole.len(), "shards are disjoint");
    let (w, m): (BTreeSet<_>, BTreeSet<_>) =
        (whole.into_iter().collect(), merged.into_iter().collect());
    assert_eq!(w, m);
    // Concatenating the shard files gives the same report as reading both.
    let cat = format!(
        "{}{}",
        std::fs::read_to_string(parts.join("records-1of2.jsonl")).unwrap(),
        std::fs::read_to_string(parts.join("records-2of2.jsonl")).unwrap()
    );
    let joined = dir.join("joined");
    std::fs::create_dir_all(&joined).unwrap();
    std::fs::write(joined.join("all.jsonl"), cat).unwrap();
    assert_eq!(
        markdown(&read_records_dir(&joined).unwrap())
            .lines()
            .count(),
        markdown(&read_records_dir(&parts).unwrap()).lines().count()
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shard_selection_is_by_job_number() {
    let suite = Suite::from_toml(&small_suite_text(), "small.toml").unwrap();
    let full = prepare(suite.clone(), &RunOptions::default()).unwrap();
    assert_eq!(full.total_jobs, 18);
    assert_eq!(full.jobs.len(), 18);
    let mut seen = BTreeSet::new();
    for i in 1..=4 {
        let p = prepare(
            suite.clone(),
            &RunOptions {
                shard: Some((i, 4)),
                ..Default::default()
            },
        )
        .unwrap();
        for j in &p.jobs {
            assert_eq!(j.index % 4, i - 1);
            assert!(seen.insert(j.index), "job {} in two shards", j.index);
        }
    }
    assert_eq!(seen.len(), 18);
    assert_eq!(parse_shard("2/3").unwrap(), (2, 3));
    for bad in ["0/2", "3/2", "1", "a/b", "1/0"] {
        assert!(parse_shard(bad).is_err(), "{bad}");
    }
}

#[test]
fn failed_and_capped_runs_are_records_too() {
    let dir = scratch("failures");
    // One iteration is too few for any planner here (the direct edge hits
    // the wall), so every run fails at its cap, and says so.
    let text = small_suite_text()
        .replace("iterations = 20000", "iterations = 1")
        .replace("iterations = 400", "iterations = 1");
    let suite = write_suite(&dir, &text);
    let out = dir.join("out");
    let (ok, stdout, stderr) = bench(&suite, &out, &[]);
    assert!(ok, "{stdout}\n{stderr}");
    let rs = read_records_dir(&out).unwrap();
    assert_eq!(rs.len(), 18);
    let window: Vec<_> = rs
        .iter()
        .filter(|r| r.query == "through_the_window")
        .collect();
    assert_eq!(window.len(), 12);
    for r in window {
        assert!(!r.success);
        assert_eq!(r.termination, "iteration_limit", "{r:?}");
        assert!(r.failure.as_deref().unwrap().contains("no path"));
    }
    let table = markdown(&rs);
    assert!(
        table.contains("| small | rrt-connect | 4 | 0/2 (0.0%) |"),
        "{table}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn revalidation_rejects_paths_that_clip_or_leave_the_limits() {
    let setup = Setup::load(
        format!("{ROOT}/scenes/bench/dof_scene.toml"),
        &SetupOptions {
            robot: Some(format!("{ROOT}/robots/gen/arm_2dof.urdf").into()),
            spheres: Some(format!("{ROOT}/robots/gen/arm_2dof.spheres.toml").into()),
            ..Default::default()
        },
    )
    .unwrap();
    let (start, goal) = (vec![-1.3, 2.0], vec![1.3, 2.0]);
    let problem = Problem::new(setup.checker.clone(), start.clone(), goal.clone());
    problem.validate().unwrap();
    let dense = armplan::path::certified_checker(&setup.checker);
    // Straight through the lower wall.
    let why = revalidate(&problem, &dense, &[start.clone(), goal.clone()]).unwrap();
    assert!(why.contains("not certified collision-free"), "{why}");
    // Over the limits (joint 2 allows ±2 rad).
    let why = revalidate(
        &problem,
        &dense,
        &[start.clone(), vec![-1.3, 2.5], goal.clone()],
    )
    .unwrap();
    assert!(why.contains("outside"), "{why}");
    // Not reaching the goal.
    let why = revalidate(&problem, &dense, &[start.clone(), vec![-1.2, 2.0]]).unwrap();
    assert!(why.contains("goal"), "{why}");
    // Out from under the shelf, up, through the window, down, under the
    // other shelf: valid.
    let path = vec![
        start.clone(),
        vec![-0.3, 2.0],
        vec![-0.3, 1.4],
        vec![0.3, 1.4],
        vec![0.3, 2.0],
        goal.clone(),
    ];
    let verdict = revalidate(&problem, &dense, &path);
    assert!(verdict.is_none(), "{verdict:?}");
}

#[test]
fn report_summarizes_records_and_draws_plots() {
    let dir = scratch("report");
    let suite = write_suite(&dir, &small_suite_text());
    let out = dir.join("out");
    assert!(bench(&suite, &out, &[]).0);
    let plots = dir.join("plots");
    let (ok, stdout, stderr) = armplan(&[
        "bench",
        "report",
        out.to_str().unwrap(),
        "--plots",
        plots.to_str().unwrap(),
    ]);
    assert!(ok, "{stdout}\n{stderr}");
    let rs = read_records_dir(&out).unwrap();
    assert!(stdout.starts_with(&markdown(&rs)));
    // One row per planner x DoF; success counts add up to the records.
    let rows = summarize(&rs, false);
    assert_eq!(rows.len(), 6);
    assert_eq!(rows.iter().map(|r| r.runs).sum::<usize>(), 18);
    assert_eq!(
        rows.iter().map(|r| r.successes).sum::<usize>(),
        rs.iter().filter(|r| r.success).count()
    );
    for name in ["small_success_vs_dof", "small_time_vs_dof"] {
        let png = plots.join(format!("{name}.png"));
        let img = image::open(&png).unwrap();
        assert_eq!((img.width(), img.height()), armplan::bench::plot::SIZE);
        let svg = std::fs::read_to_string(plots.join(format!("{name}.svg"))).unwrap();
        assert!(svg.starts_with("<svg"));
        for p in PLANNERS {
            assert!(svg.contains(p), "{name} has no legend entry for {p}");
        }
        assert!(stdout.contains(&format!("plot: {}", png.display())));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn statistics_follow_their_definitions() {
    let mut v = vec![5.0, 1.0, 3.0, 2.0, 4.0];
    assert_eq!(median(&mut v), Some(3.0));
    let mut v = vec![4.0, 1.0, 3.0, 2.0];
    assert_eq!(median(&mut v), Some(2.5));
    assert_eq!(median(&mut []), None);
    let mut v: Vec<f64> = (1..=20).map(f64::from).collect();
    assert_eq!(percentile(&mut v, 95.0), Some(19.0));
    assert_eq!(percentile(&mut v, 100.0), Some(20.0));
    let mut v = vec![7.0];
    assert_eq!(percentile(&mut v, 95.0), Some(7.0));
}

#[test]
fn shipped_suites_load() {
    let dof = Suite::load(format!("{ROOT}/scenes/bench/dof.toml")).unwrap();
    let p = prepare(dof, &RunOptions::default()).unwrap();
    let dofs: Vec<usize> = p.cases.iter().map(|c| c.start.len()).collect();
    // Single arms of 2 to 30 joints, then the dual-arm rows (2x7, 2x15).
    assert_eq!(dofs, [2, 3, 4, 6, 7, 10, 14, 20, 30, 14, 30]);
    assert!(p.cases[9..]
        .iter()
        .all(|c| c.checker.robot().tips().len() == 2));
    assert_eq!(p.planners.len(), armplan::planners::PLANNERS.len());
    for c in &p.cases {
        let problem = Problem::new(c.checker.clone(), c.start.clone(), c.goal.clone());
        problem.validate().unwrap();
        // The straight joint-space path hits the wall: the query needs a planner.
        assert!(!armplan::collision::MotionChecker::is_motion_valid(
            c.checker.as_ref(),
            &c.start,
            &c.goal
        ));
    }
    let panda = Suite::load(format!("{ROOT}/scenes/bench/panda.toml")).unwrap();
    let p = prepare(panda, &RunOptions::default()).unwrap();
    assert_eq!(p.cases.len(), 4);
    assert!(p.cases.iter().all(|c| c.robot == "panda"));
}

#[test]
fn the_mbm_suite_reads_all_700_problems() {
    let Some(data) = common::need_shared() else {
        return;
    };
    let mbm = Suite::load(format!("{ROOT}/scenes/bench/mbm.toml")).unwrap();
    // The suite's own `data` (../shared beside the clone) unless ARMPLAN_DATA says otherwise.
    let opts = RunOptions {
        data: std::env::var_os("ARMPLAN_DATA").map(|_| data.join("benchmarks/mbm/panda")),
        ..RunOptions::default()
    };
    let p = prepare(mbm, &opts).unwrap();
    assert_eq!(p.cases.len(), 700);
    assert_eq!(p.total_jobs, 700);
    let sets: BTreeSet<_> = p.cases.iter().map(|c| c.set.as_str()).collect();
    assert_eq!(sets.len(), 7);
    assert!(p.cases.iter().any(|c| c.scene == "table_pick/scene0041"));
}

/// Asserts that `armplan bench` rejects the suite before running anything.
fn rejected(suite_text: &str, extra: &[&str], expect: &str) {
    let dir = scratch(&format!("bad-{:x}", fxhash(suite_text, extra)));
    let suite = write_suite(&dir, suite_text);
    let out = dir.join("out");
    let (ok, stdout, stderr) = bench(&suite, &out, extra);
    assert!(!ok, "accepted: {stdout}");
    assert!(stderr.contains(expect), "expected '{expect}' in: {stderr}");
    assert!(
        !out.exists() || std::fs::read_dir(&out).unwrap().next().is_none(),
        "nothing may be written for a rejected suite"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn fxhash(a: &str, b: &[&str]) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = std::collections::hash_map::DefaultHasher::new();
    a.hash(&mut h);
    b.hash(&mut h);
    h.finish()
}

#[test]
fn bad_input_is_rejected_before_any_run() {
    let good = small_suite_text();
    rejected(
        &good.replace(
            "\"lazy-prm\", \"rrt-star\"]",
            "\"lazy-prm\", \"rrt-sideways\"]",
        ),
        &[],
        "unknown planner 'rrt-sideways'",
    );
    rejected(&good, &["--planner", "fmt-star"], "fmt-star");
    rejected(
        &good.replace("arm_4dof.urdf", "arm_5dof.urdf"),
        &[],
        "arm_5dof.urdf",
    );
    rejected(
        &good.replace("runs = 2", "runs = \"two\""),
        &[],
        "suite.toml",
    );
    rejected(
        &good.replace("runs = 2", "runs = 0"),
        &[],
        "`runs` must be at least 1",
    );
    rejected(
        &good.replace("time_limit = 10.0", "time_limit = -1.0"),
        &[],
        "time_limit",
    );
    rejected(
        &good.replace("name = \"small\"", "name = \"small\"\ncolour = 3"),
        &[],
        "colour",
    );
    rejected(
        &good.replace("start = [-1.3, 2.0]", "start = [-1.3, 2.0, 0.0]"),
        &[],
        "query 'explicit' start has 3 values but robot gen_spatial_2dof has 2 joints",
    );
    rejected(&good, &["--shard", "3/2"], "--shard");
    rejected(&good, &["--runs", "0"], "--runs");
    rejected(&good, &["--threads", "0"], "--threads");
    let mbm = format!(
        "name = \"m\"\nplanners = [\"rrt-connect\"]\ntime_limit = 1.0\n[[moveit]]\ndata = \"{ROOT}/no/such/data\"\nrobot = \"panda_spherized.urdf\"\nsets = [\"box\"]\n"
    );
    rejected(&mbm, &[], "no/such/data");
    rejected(&mbm, &["--data", "/nonexistent/mbm"], "/nonexistent/mbm");
}

#[test]
fn report_rejects_folders_without_records_and_malformed_lines() {
    let dir = scratch("report-bad");
    let (ok, _, stderr) = armplan(&["bench", "report", dir.to_str().unwrap()]);
    assert!(!ok);
    assert!(stderr.contains("no *.jsonl"), "{stderr}");
    std::fs::write(dir.join("r.jsonl"), "{\"suite\": 1}\n").unwrap();
    let (ok, _, stderr) = armplan(&["bench", "report", dir.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        stderr.contains("r.jsonl") && stderr.contains("line 1"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
