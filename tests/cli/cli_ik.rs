//! CLI contract of `armplan ik`: `q: a,b,c,…` per solution, then
//! `solutions: K`; `error: no solution …` and exit status 1 when none.

use armplan::collision::StateChecker;
use armplan::scene::{Setup, SetupOptions};
use armplan::Robot;
use nalgebra::{UnitQuaternion, Vector3};

use crate::common::{command, ROOT};

/// The `q:` lines, parsed (every value a number).
fn solutions(out: &str) -> Vec<Vec<f64>> {
    out.lines()
        .filter_map(|l| l.strip_prefix("q: "))
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect()
}

fn run(args: &[&str]) -> (Option<i32>, String, String) {
    let o = command().arg("ik").args(args).output().unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn prints_each_solution_then_the_count_and_solutions_reach_the_pose() {
    let (code, out, err) = run(&[
        "robots/panda/panda.urdf",
        "--pose",
        "0.4,0.1,0.5,1,0,0,0",
        "--n",
        "3",
        "--time",
        "0.5",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let qs = solutions(&out);
    assert_eq!(qs.len(), 3, "{out}");
    let lines: Vec<&str> = out.lines().collect();
    assert!(lines[..3].iter().all(|l| l.starts_with("q: ")));
    assert_eq!(lines[3], "solutions: 3");
    let robot = Robot::from_urdf_file(format!("{ROOT}/robots/panda/panda.urdf")).unwrap();
    let hand = robot.link_index("panda_hand").unwrap();
    let want = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(0.0, 1.0, 0.0, 0.0));
    for q in &qs {
        assert_eq!(q.len(), 7);
        let p = robot.link_pose(q, hand).unwrap();
        assert!((p.translation.vector - Vector3::new(0.4, 0.1, 0.5)).norm() <= 1e-5);
        assert!(p.rotation.angle_to(&want) <= 1e-4);
    }
    // Same seed, same answer.
    let (_, again, _) = run(&[
        "robots/panda/panda.urdf",
        "--pose",
        "0.4,0.1,0.5,1,0,0,0",
        "--n",
        "3",
        "--time",
        "0.5",
    ]);
    assert_eq!(solutions(&again), qs);
}

#[test]
fn position_only_and_a_named_tip() {
    let (code, out, err) = run(&[
        "robots/ur5/ur5.urdf",
        "--pose",
        "0.3,-0.2,0.4",
        "--tip",
        "wrist_3_link",
        "--time",
        "0.5",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let qs = solutions(&out);
    assert_eq!(qs.len(), 1);
    assert!(out.lines().any(|l| l == "solutions: 1"));
    let robot = Robot::from_urdf_file(format!("{ROOT}/robots/ur5/ur5.urdf")).unwrap();
    let l = robot.link_index("wrist_3_link").unwrap();
    let p = robot.link_pose(&qs[0], l).unwrap().translation.vector;
    assert!((p - Vector3::new(0.3, -0.2, 0.4)).norm() <= 1e-5);
}

#[test]
fn in_a_scene_solutions_are_collision_free() {
    let (code, out, err) = run(&[
        "scenes/panda_table.toml",
        "--pose",
        "0.5,0.0,0.62,1,0,0,0",
        "--n",
        "4",
        "--time",
        "1",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let setup = Setup::load(
        format!("{ROOT}/scenes/panda_table.toml"),
        &SetupOptions::default(),
    )
    .unwrap();
    let qs = solutions(&out);
    assert_eq!(qs.len(), 4);
    for q in &qs {
        assert!(setup.checker.is_valid(q), "{q:?}");
    }
}

#[test]
fn no_solution_is_exit_1_with_error_no_solution() {
    // Out of reach; and inside the box of the table scene.
    for (robot, pose) in [
        ("robots/panda/panda.urdf", "2.5,0,0.5"),
        ("scenes/panda_table.toml", "0.5,0.0,0.3,1,0,0,0"),
    ] {
        let (code, out, err) = run(&[robot, "--pose", pose]);
        assert_eq!(code, Some(1), "{out}");
        assert!(
            err.starts_with("error: no solution for link 'panda_hand'"),
            "{err}"
        );
        assert!(solutions(&out).is_empty());
    }
}

#[test]
fn bad_arguments_name_the_option() {
    for (args, needle) in [
        (vec!["--pose", "0.4,0.1"], "--pose"),
        (vec!["--pose", "0.4,0.1,x"], "--pose"),
        (vec!["--pose", "0.4,0.1,0.5,0,0,0,0"], "quaternion"),
        (vec!["--pose", "0.4,0.1,0.5", "--time", "-1"], "--time"),
        (vec!["--pose", "0.4,0.1,0.5", "--n", "0"], "--n"),
        (
            vec!["--pose", "0.4,0.1,0.5", "--tolerance", "0.1"],
            "--tolerance",
        ),
        (vec!["--pose", "0.4,0.1,0.5", "--tip", "nope"], "nope"),
    ] {
        let mut all = vec!["robots/panda/panda.urdf"];
        all.extend(args.iter());
        let (code, _, err) = run(&all);
        assert_eq!(code, Some(1), "{args:?}: {err}");
        assert!(
            err.starts_with("error: ") && err.contains(needle),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn plan_to_a_goal_pose_ends_within_tolerance() {
    for (scene, urdf, goal) in [
        (
            "panda_table",
            "robots/panda/panda.urdf",
            vec![0.7, 0.6, 0.0, -1.6, 0.0, 2.2, 0.785],
        ),
        ("ur5_table", "robots/ur5/ur5.urdf", vec![]),
    ] {
        let setup = Setup::load(
            format!("{ROOT}/scenes/{scene}.toml"),
            &SetupOptions::default(),
        )
        .unwrap();
        let goal = if goal.is_empty() {
            setup.scene.queries[0].goal.clone()
        } else {
            goal
        };
        let robot = Robot::from_urdf_file(format!("{ROOT}/{urdf}")).unwrap();
        let tip = setup.robot.chain().tip;
        let p = setup.robot.link_pose(&goal, tip).unwrap();
        let (t, r) = (p.translation.vector, p.rotation.coords);
        let pose = format!("{},{},{},{},{},{},{}", t.x, t.y, t.z, r.x, r.y, r.z, r.w);
        let out_file = std::env::temp_dir().join(format!(
            "armplan-goalpose-{}-{scene}.json",
            std::process::id()
        ));
        let o = command()
            .args([
                "plan",
                &format!("scenes/{scene}.toml"),
                "--goal-pose",
                &pose,
                "--tolerance",
                "1e-4,1e-3",
                "--out",
                out_file.to_str().unwrap(),
            ])
            .output()
            .unwrap();
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let tip_name = &setup.robot.links()[tip].name;
        assert!(
            out.lines().any(|l| l.starts_with(&format!(
                "goal: pose of {tip_name} reached at goal configuration "
            ))),
            "{out}"
        );
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
        let last: Vec<f64> = v["points"].as_array().unwrap().last().unwrap()["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let end = robot.link_pose(&last, tip).unwrap();
        assert!((end.translation.vector - t).norm() <= 1e-4);
        assert!(end.rotation.angle_to(&p.rotation) <= 1e-3);
        assert!(setup.checker.is_valid(&last));
    }
}

#[test]
fn a_moveit_request_with_position_and_orientation_constraints_plans() {
    let out_file =
        std::env::temp_dir().join(format!("armplan-posereq-{}.json", std::process::id()));
    let o = command()
        .args([
            "plan",
            "scenes/panda_table.toml",
            "--request",
            "scenes/moveit/panda_pose_request.yaml",
            "--out",
            out_file.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        out.lines()
            .any(|l| l.starts_with("goal: pose of panda_hand reached")),
        "{out}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out_file).unwrap()).unwrap();
    let last: Vec<f64> = v["points"].as_array().unwrap().last().unwrap()["q"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    let robot = Robot::from_urdf_file(format!("{ROOT}/robots/panda/panda.urdf")).unwrap();
    let p = robot
        .link_pose(&last, robot.link_index("panda_hand").unwrap())
        .unwrap();
    assert!((p.translation.vector - Vector3::new(0.530442, 0.446785, 0.280940)).norm() <= 0.005);
    let want =
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(0.0, 0.939304, 0.343085, 0.0));
    assert!(p.rotation.angle_to(&want) <= 0.01);
}
