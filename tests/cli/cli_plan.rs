//! CLI contract of `armplan plan`: the default job, the summary, the trajectory JSON keys.

use crate::common::armplan;

#[test]
fn default_job_plans_the_bundled_panda_and_writes_the_trajectory() {
    let out_file = std::env::temp_dir().join(format!("armplan-plan-{}.json", std::process::id()));
    let csv = out_file.with_extension("csv");
    let o = out_file.to_str().unwrap();
    let (ok, out, err) = armplan(&[
        "plan",
        "--out",
        o,
        "--csv",
        csv.to_str().unwrap(),
        "--seed",
        "3",
    ]);
    assert!(ok, "{err}");
    for prefix in [
        "planner: rrt-connect (seed 3)",
        "result: exact",
        "path: ",
        "dense re-check (0.005 rad): valid",
        "duration: ",
        "trajectory: ",
    ] {
        assert!(
            out.lines().any(|l| l.starts_with(prefix)),
            "missing '{prefix}' in\n{out}"
        );
    }
    // The continuous-check line comes right after the dense re-check line.
    let lines: Vec<&str> = out.lines().collect();
    let dense = lines
        .iter()
        .position(|l| *l == "dense re-check (0.005 rad): valid")
        .unwrap();
    assert_eq!(
        lines[dense + 1],
        "continuous check: certified (sphere model)"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
    let names = v["joint_names"].as_array().unwrap();
    assert_eq!(names.len(), 7);
    assert_eq!(v["planner"], "rrt-connect");
    assert_eq!(v["seed"], 3);
    for key in [
        "planning_time_s",
        "simplify_time_s",
        "iterations",
        "nodes",
        "validity_checks",
        "motion_checks",
        "path_length_raw",
        "path_length",
    ] {
        assert!(v["stats"][key].is_number(), "stats.{key}");
    }
    assert_eq!(v["stats"]["certified"], "spheres");
    let points = v["points"].as_array().unwrap();
    assert_eq!(points[0]["t"], 0.0);
    let start = [-0.7, 0.6, 0.0, -1.6, 0.0, 2.2, 0.785];
    let goal = [0.7, 0.6, 0.0, -1.6, 0.0, 2.2, 0.785];
    let q = |p: &serde_json::Value| {
        p["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect::<Vec<_>>()
    };
    assert_eq!(q(&points[0]), start);
    assert_eq!(q(points.last().unwrap()), goal);
    assert!(points
        .iter()
        .all(|p| p["qd"].as_array().unwrap().len() == 7));
    let t: Vec<f64> = points.iter().map(|p| p["t"].as_f64().unwrap()).collect();
    assert!(t.windows(2).all(|w| w[1] > w[0]));
    assert!(std::fs::read_to_string(&csv)
        .unwrap()
        .starts_with("t,panda_joint1"));
    // The same seed gives the same trajectory.
    let (ok2, _, _) = armplan(&["plan", "--out", o, "--seed", "3"]);
    let v2: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
    assert!(ok2);
    assert_eq!(v["points"], v2["points"]);
}

#[test]
fn exact_certify_adds_its_line_and_says_exact_in_the_stats() {
    let out_file =
        std::env::temp_dir().join(format!("armplan-plan-exact-{}.json", std::process::id()));
    let (ok, out, err) = armplan(&[
        "plan",
        "scenes/gen_arm_7.toml",
        "--exact-certify",
        "--out",
        out_file.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    let dense = lines
        .iter()
        .position(|l| *l == "dense re-check (0.005 rad): valid")
        .unwrap();
    assert_eq!(
        lines[dense + 1],
        "continuous check: certified (sphere model)"
    );
    assert_eq!(
        lines[dense + 2],
        "continuous check: certified (exact geometry)"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
    assert_eq!(v["stats"]["certified"], "exact");
    let _ = std::fs::remove_file(&out_file);
}

#[test]
fn plan_bad_input() {
    for args in [
        vec!["plan", "--planner", "nope"],
        vec!["plan", "--time", "-1"],
        vec!["plan", "--time", "1e300"],
        vec!["plan", "--max-accel", "0"],
        vec!["plan", "scenes/panda_table.toml", "--query", "missing"],
        vec!["plan", "no_such.toml"],
    ] {
        let (ok, _, err) = armplan(&args);
        assert!(!ok, "{args:?}");
        assert!(err.starts_with("error: "), "{err}");
    }
}

#[cfg(not(feature = "rerun"))]
#[test]
fn rrd_needs_the_rerun_feature() {
    let rrd = std::env::temp_dir().join(format!("armplan-no-rerun-{}.rrd", std::process::id()));
    for args in [
        vec!["plan", "--rrd", rrd.to_str().unwrap()],
        vec!["view", "--rrd", rrd.to_str().unwrap()],
        vec!["view"],
        vec![
            "bench",
            "scenes/bench/dof.toml",
            "--rrd",
            rrd.to_str().unwrap(),
        ],
    ] {
        let (ok, _, err) = armplan(&args);
        assert!(!ok, "{args:?}");
        assert!(err.contains("without the `rerun` feature"), "{err}");
    }
    assert!(!rrd.exists());
}
