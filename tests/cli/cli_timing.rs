//! `armplan plan --timing totg|trapezoid --dt S --joint-limits F --out F.yaml`:
//! the trajectory points carry t, q, qd, qdd; the limits hold at every
//! 1 ms sample; every sample of the blended trajectory is collision-free;
//! a `moveit_msgs/RobotTrajectory` YAML file reads back.

use armplan::collision::StateChecker;
use armplan::path::output::RobotTrajectory;
use armplan::scene::{Setup, SetupOptions};

use crate::common::{armplan, ROOT};

fn tmp(name: &str) -> String {
    std::env::temp_dir()
        .join(format!("armplan-timing-{}-{name}", std::process::id()))
        .to_str()
        .unwrap()
        .to_string()
}

fn duration_line(out: &str) -> (f64, String) {
    let l = out.lines().find(|l| l.starts_with("duration: ")).unwrap();
    let v = l["duration: ".len()..]
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    (v, l.to_string())
}

/// Points of the JSON trajectory file: (t, q, qd, qdd).
type Points = Vec<(f64, Vec<f64>, Vec<f64>, Vec<f64>)>;

fn points(file: &str) -> Points {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap();
    let vec = |p: &serde_json::Value, k: &str| -> Vec<f64> {
        p[k].as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    v["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            (
                p["t"].as_f64().unwrap(),
                vec(p, "q"),
                vec(p, "qd"),
                vec(p, "qdd"),
            )
        })
        .collect()
}

/// Velocity limits at every sample and accelerations by finite differences.
fn check_limits(pts: &Points, vmax: &[f64], amax: &[f64]) {
    for (_, _, qd, qdd) in pts {
        for i in 0..vmax.len() {
            assert!(qd[i].abs() <= vmax[i] * (1.0 + 1e-6), "qd {}", qd[i]);
            assert!(qdd[i].abs() <= amax[i] * (1.0 + 1e-3), "qdd {}", qdd[i]);
        }
    }
    for w in pts.windows(2) {
        let h = w[1].0 - w[0].0;
        assert!(h > 0.0);
        for i in 0..vmax.len() {
            assert!(((w[1].1[i] - w[0].1[i]) / h).abs() <= vmax[i] * (1.0 + 1e-6));
            assert!(((w[1].2[i] - w[0].2[i]) / h).abs() <= amax[i] * (1.0 + 1e-3));
        }
    }
}

#[test]
fn totg_is_the_default_within_limits_collision_free_and_faster_than_trapezoids() {
    for scene in ["panda_table", "ur5_table"] {
        let out_file = tmp(&format!("{scene}.json"));
        let (ok, out, err) = armplan(&[
            "plan",
            &format!("scenes/{scene}.toml"),
            "--out",
            &out_file,
            "--dt",
            "0.001",
            "--seed",
            "2",
        ]);
        assert!(ok, "{err}");
        let (d, line) = duration_line(&out);
        assert!(line.contains("time-optimal (TOTG)"), "{line}");
        let trap: f64 = line
            .rsplit("trapezoids ")
            .next()
            .unwrap()
            .trim_end_matches(" s)")
            .parse()
            .unwrap();
        assert!(d <= trap + 1e-3, "{line}");
        let pts = points(&out_file);
        assert!((pts.last().unwrap().0 - d).abs() < 1e-3);
        let setup = Setup::load(
            format!("{ROOT}/scenes/{scene}.toml"),
            &SetupOptions::default(),
        )
        .unwrap();
        let vmax = setup.robot.velocity_limits();
        check_limits(&pts, &vmax, &vec![2.0; vmax.len()]);
        for (t, q, _, _) in &pts {
            assert!(
                setup.checker.is_valid(q),
                "{scene}: sample at t = {t} collides"
            );
        }
    }
}

#[test]
fn trapezoid_timing_is_kept_and_resampled_at_dt() {
    let out_file = tmp("trap.json");
    let (ok, out, err) = armplan(&[
        "plan",
        "--timing",
        "trapezoid",
        "--dt",
        "0.001",
        "--out",
        &out_file,
        "--seed",
        "2",
    ]);
    assert!(ok, "{err}");
    let (d, line) = duration_line(&out);
    assert!(line.contains("(trapezoidal; "), "{line}");
    let pts = points(&out_file);
    assert!(pts.windows(2).all(|w| w[1].0 - w[0].0 <= 0.001 + 1e-12));
    assert!((pts.last().unwrap().0 - d).abs() < 1e-3);
    let v = armplan::Robot::from_urdf_file(format!("{ROOT}/robots/panda/panda.urdf"))
        .unwrap()
        .velocity_limits();
    check_limits(&pts, &v, &[2.0; 7]);
}

#[test]
fn joint_limits_yaml_and_scaling_factors_set_the_limits() {
    let limits = tmp("joint_limits.yaml");
    std::fs::write(
        &limits,
        "default_velocity_scaling_factor: 0.5\ndefault_acceleration_scaling_factor: 1.0\njoint_limits:\n  panda_joint1:\n    has_velocity_limits: true\n    max_velocity: 0.4\n    has_acceleration_limits: true\n    max_acceleration: 1.0\n",
    )
    .unwrap();
    let out_file = tmp("scaled.json");
    let (ok, out, err) = armplan(&[
        "plan",
        "--joint-limits",
        &limits,
        "--acceleration-scaling",
        "0.5",
        "--dt",
        "0.001",
        "--out",
        &out_file,
        "--seed",
        "2",
    ]);
    assert!(ok, "{err}");
    let (_, line) = duration_line(&out);
    assert!(
        line.contains("scaled 0.5 (velocity) 0.5 (acceleration)"),
        "{line}"
    );
    let mut v = armplan::Robot::from_urdf_file(format!("{ROOT}/robots/panda/panda.urdf"))
        .unwrap()
        .velocity_limits();
    v[0] = 0.4;
    let v: Vec<f64> = v.iter().map(|x| x * 0.5).collect();
    let mut a = vec![1.0; 7];
    a[0] = 0.5;
    check_limits(&points(&out_file), &v, &a);
    // A bad file names the joint and the value.
    std::fs::write(&limits, "joint_limits:\n  panda_joint2:\n    has_acceleration_limits: true\n    max_acceleration: -3\n").unwrap();
    let (ok, _, err) = armplan(&["plan", "--joint-limits", &limits, "--out", &out_file]);
    assert!(
        !ok && err.contains("panda_joint2") && err.contains("-3"),
        "{err}"
    );
}

#[test]
fn yaml_out_is_a_moveit_robot_trajectory_that_reads_back() {
    let out_file = tmp("traj.yaml");
    let (ok, out, err) = armplan(&["plan", "--out", &out_file, "--seed", "3"]);
    assert!(ok, "{err}");
    let (d, _) = duration_line(&out);
    let text = std::fs::read_to_string(&out_file).unwrap();
    let r = RobotTrajectory::from_yaml(&text, &out_file).unwrap();
    let jt = &r.joint_trajectory;
    assert_eq!(jt.joint_names[0], "panda_joint1");
    assert_eq!(jt.joint_names.len(), 7);
    assert_eq!(
        jt.points[0].positions,
        vec![-0.7, 0.6, 0.0, -1.6, 0.0, 2.2, 0.785]
    );
    assert_eq!(
        jt.points.last().unwrap().positions,
        vec![0.7, 0.6, 0.0, -1.6, 0.0, 2.2, 0.785]
    );
    let times: Vec<f64> = jt
        .points
        .iter()
        .map(|p| p.time_from_start.as_secs())
        .collect();
    assert!(times.windows(2).all(|w| w[1] > w[0]));
    assert!((times.last().unwrap() - d).abs() < 1e-3);
    assert!(jt
        .points
        .iter()
        .all(|p| p.time_from_start.nanosec < 1_000_000_000
            && p.velocities.len() == 7
            && p.accelerations.len() == 7));
    // A truncated point is an error naming the file.
    let bad = text.replacen("    - -0.7\n", "", 1);
    let e = RobotTrajectory::from_yaml(&bad, "t.yaml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("t.yaml") && e.contains("positions"), "{e}");
}

#[test]
fn bad_timing_options_name_the_option() {
    for (flag, value) in [
        ("--timing", "fast"),
        ("--dt", "0"),
        ("--dt", "nan"),
        ("--max-deviation", "-1"),
        ("--velocity-scaling", "1.5"),
        ("--acceleration-scaling", "0"),
        ("--max-jerk", "0"),
    ] {
        let (ok, _, err) = armplan(&["plan", flag, value, "--out", &tmp("bad.json")]);
        assert!(!ok, "{flag} {value}");
        assert!(err.contains(flag), "{flag}: {err}");
    }
}

#[test]
fn jerk_timing_bounds_the_jerk_and_reports_totg_beside() {
    let out_file = tmp("jerk.json");
    let (ok, out, err) = armplan(&[
        "plan",
        "--timing",
        "jerk",
        "--max-jerk",
        "5",
        "--dt",
        "0.001",
        "--out",
        &out_file,
        "--seed",
        "2",
    ]);
    assert!(ok, "{err}");
    let (d, line) = duration_line(&out);
    assert!(
        line.contains("jerk-limited S-curves per segment") && line.contains("; TOTG "),
        "{line}"
    );
    let totg: f64 = line
        .rsplit("TOTG ")
        .next()
        .unwrap()
        .trim_end_matches(" s)")
        .parse()
        .unwrap();
    assert!(totg < d, "{line}");
    let pts = points(&out_file);
    let v = armplan::Robot::from_urdf_file(format!("{ROOT}/robots/panda/panda.urdf"))
        .unwrap()
        .velocity_limits();
    check_limits(&pts, &v, &[2.0; 7]);
    for w in pts.windows(2) {
        let h = w[1].0 - w[0].0;
        for i in 0..7 {
            let jerk = (w[1].3[i] - w[0].3[i]) / h;
            assert!(
                jerk.abs() <= 5.0 * (1.0 + 1e-3),
                "jerk {jerk} at t = {}",
                w[0].0
            );
        }
    }
}

/// A MoveIt request's `max_velocity_scaling_factor` /
/// `max_acceleration_scaling_factor` scale the limits (0 is MoveIt's
/// "default"); `--velocity-scaling` overrides the request; a factor
/// outside (0, 1] is refused, naming the field and the value.
#[test]
fn request_scaling_factors_scale_the_limits() {
    let base =
        std::fs::read_to_string(format!("{ROOT}/scenes/moveit/panda_pose_request.yaml")).unwrap();
    let request = |name: &str, v: &str, a: &str| {
        let f = tmp(name);
        std::fs::write(
            &f,
            format!(
                "{base}\nmax_velocity_scaling_factor: {v}\nmax_acceleration_scaling_factor: {a}\n"
            ),
        )
        .unwrap();
        f
    };
    let out_file = tmp("req-scaled.json");
    let plan = |req: &str, extra: &[&str]| {
        let mut args = vec![
            "plan",
            "scenes/panda_table.toml",
            "--request",
            req,
            "--dt",
            "0.001",
            "--out",
            &out_file,
        ];
        args.extend_from_slice(extra);
        armplan(&args)
    };
    let (ok, out, err) = plan(&request("req-default.yaml", "0", "0"), &[]);
    assert!(ok, "{err}");
    let (_, line) = duration_line(&out);
    assert!(!line.contains("scaled"), "{line}");
    let (ok, out, err) = plan(&request("req-half.yaml", "0.5", "0.25"), &[]);
    assert!(ok, "{err}");
    let (_, line) = duration_line(&out);
    assert!(
        line.contains("scaled 0.5 (velocity) 0.25 (acceleration)"),
        "{line}"
    );
    let v: Vec<f64> = armplan::Robot::from_urdf_file(format!("{ROOT}/robots/panda/panda.urdf"))
        .unwrap()
        .velocity_limits()
        .iter()
        .map(|x| x * 0.5)
        .collect();
    check_limits(&points(&out_file), &v, &[2.0 * 0.25; 7]);
    let (ok, out, err) = plan(
        &request("req-override.yaml", "0.5", "0.25"),
        &["--velocity-scaling", "1", "--acceleration-scaling", "0.5"],
    );
    assert!(ok, "{err}");
    let (_, line) = duration_line(&out);
    assert!(
        line.contains("scaled 1 (velocity) 0.5 (acceleration)"),
        "{line}"
    );
    let (ok, _, err) = plan(&request("req-bad.yaml", "1.5", "0"), &[]);
    assert!(
        !ok && err.contains("max_velocity_scaling_factor") && err.contains("1.5"),
        "{err}"
    );
}
