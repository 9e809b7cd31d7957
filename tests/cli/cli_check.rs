//! CLI contract of `armplan check`: exact line forms and exit codes.

use crate::common;
use crate::common::armplan;

#[test]
fn start_valid_goal_in_collision() {
    let Some(mbm) = common::data("benchmarks/mbm/panda") else {
        return;
    };
    let scene = format!("{mbm}/problems/table_pick_panda/scene0041.yaml");
    let request = format!("{mbm}/problems/table_pick_panda/request0041.yaml");
    let robot = format!("{mbm}/panda_spherized.urdf");
    let srdf = format!("{mbm}/panda.srdf");
    let (ok, out, err) = armplan(&[
        "check",
        "--robot",
        &robot,
        "--srdf",
        &srdf,
        &scene,
        "--request",
        &request,
    ]);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines,
        [
            "start: valid",
            "goal: in collision (panda_hand <-> Object3)"
        ]
    );
    // A self-collision names both links; limits are reported as such.
    let (ok, out, _) = armplan(&[
        "check",
        "--robot",
        &robot,
        "--srdf",
        &srdf,
        &scene,
        "--q",
        "0,0,0,-0.2,0,0,0",
    ]);
    assert!(ok);
    assert!(
        out.starts_with("q: in collision (panda_link5 <-> panda_hand"),
        "{out}"
    );
    let (ok, out, _) = armplan(&["check", "--robot", &robot, &scene, "--q", "0,0,0,0.5,0,1,0"]);
    assert!(ok);
    assert_eq!(
        out.trim(),
        "q: outside joint limits (panda_joint4 = 0.5 not in [-3.1416, 0.0873])"
    );
    let (ok, out, _) = armplan(&[
        "check", "--robot", &robot, "--srdf", &srdf, &scene, "--sample", "200",
    ]);
    assert!(ok);
    assert!(
        out.starts_with("sampled: ") && out.contains("checks per second"),
        "{out}"
    );
}

#[test]
fn bad_input_exits_non_zero() {
    let Some(mbm) = common::data("benchmarks/mbm/panda") else {
        return;
    };
    let scene = format!("{mbm}/problems/table_pick_panda/scene0041.yaml");
    let robot = format!("{mbm}/panda_spherized.urdf");
    for args in [
        vec!["check", scene.as_str()], // MoveIt scene without --robot
        vec![
            "check",
            "--robot",
            robot.as_str(),
            scene.as_str(),
            "--q",
            "0,0",
        ], // wrong joint count
        vec!["check", "--robot", robot.as_str(), "no_such_scene.yaml"],
        vec!["check", "--robot", robot.as_str(), scene.as_str()], // nothing to check
    ] {
        let (ok, _, err) = armplan(&args);
        assert!(!ok, "{args:?}");
        assert!(err.starts_with("error: "), "{err}");
    }
}
