//! Robots as users bring them: kinematic trees and SRDF planning groups
//! (YuMi's two arms, the Shadow Hand's five fingers), full MoveIt robot
//! states, SRDFs with gaps, and the errors for requests that do not match
//! their group. The robots are read from `../shared/robots/robowflex_resources`
//! (`ARMPLAN_DATA` overrides `../shared`); without it these tests say so and
//! pass.

use crate::common;

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use armplan::path::output::{TrajectoryFile, TrajectoryStats};
use armplan::path::{
    certified_checker, first_invalid_segment, path_certified, postprocess, time_parameterize,
};
use armplan::planners::{planner_by_name, Problem, Stop, PLANNERS};
use armplan::robot::Srdf;
use armplan::scene::{Setup, SetupOptions};
use armplan::space::ConfigSpace;
use armplan::{Error, Robot};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn yumi(shared: &Path) -> (PathBuf, PathBuf) {
    let y = shared.join("robots/robowflex_resources/yumi");
    (y.join("urdf/yumi.urdf"), y.join("config/yumi.srdf"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("armplan-groups-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// Resolution of the exact (mesh) re-check: the sphere model is re-checked at
/// DENSE_RESOLUTION; the exact checker on YuMi's meshes costs ~10 ms a state,
/// so it samples every 0.05 rad (≈ 50–100 states a path).
const EXACT_RESOLUTION: f64 = 0.05;

/// Plans, post-processes and checks a path densely (and exactly when asked).
fn plan_and_check(s: &Setup, planner: &str, seed: u64, exact: bool) -> Vec<Vec<f64>> {
    let q = &s.scene.queries[0];
    let problem = Problem::new(s.checker.clone(), q.start.clone(), q.goal.clone());
    // RRT* refines until its limit (10 s here; it finds its first path on
    // the two-arm shelf query after a few seconds on a 2-core machine).
    let stop = Stop::after(Duration::from_secs(10));
    let sol = planner_by_name(planner, seed)
        .unwrap()
        .solve(&problem, &stop)
        .unwrap();
    let raw = sol
        .path
        .unwrap_or_else(|| panic!("{planner} seed {seed}: no path"));
    let dense = Arc::new(certified_checker(&s.checker));
    let path = postprocess(
        &s.checker,
        &dense,
        &problem.space,
        &raw,
        50,
        seed,
        &Stop::after(Duration::from_secs(5)),
    )
    .unwrap();
    assert_eq!(first_invalid_segment(&dense, &path), None, "{planner}");
    assert!(path_certified(&s.checker, &path), "{planner}: certified");
    assert_eq!(path.first(), Some(&q.start));
    assert_eq!(path.last(), Some(&q.goal));
    assert!(path.iter().all(|p| problem.space.contains(p)), "limits");
    if exact {
        assert!(
            common::exact_dense_ok(s, &path, EXACT_RESOLUTION),
            "{planner}: exact re-check"
        );
    }
    path
}

#[test]
fn yumi_both_arms_plans_with_every_planner() {
    let Some(_) = common::need_shared() else {
        return;
    };
    let s = Setup::load(
        format!("{ROOT}/scenes/yumi_shelf.toml"),
        &SetupOptions::default(),
    )
    .unwrap();
    assert_eq!(s.robot.dof(), 14);
    assert_eq!(s.robot.group_name(), Some("both_arms"));
    let names = s.robot.joint_names();
    assert!(names[..7].iter().all(|n| n.ends_with("_l")), "{names:?}");
    assert!(names[7..].iter().all(|n| n.ends_with("_r")), "{names:?}");
    let tips: Vec<&str> = s
        .robot
        .tips()
        .iter()
        .map(|&l| s.robot.links()[l].name.as_str())
        .collect();
    assert_eq!(tips, vec!["yumi_link_7_l", "yumi_link_7_r"]);
    for planner in PLANNERS {
        let path = plan_and_check(&s, planner, 1, true);
        // Both arms move.
        let (a, b) = (&path[0], path.last().unwrap());
        assert!(
            (0..7).any(|i| (a[i] - b[i]).abs() > 0.1),
            "{planner}: left arm"
        );
        assert!(
            (7..14).any(|i| (a[i] - b[i]).abs() > 0.1),
            "{planner}: right arm"
        );
    }
}

#[test]
fn group_fk_equals_the_chain_fk() {
    // The two-arm group is the union of the two chains: at the same joint
    // values every link sits where the single-chain robots put it.
    let Some(d) = common::need_shared() else {
        return;
    };
    let (urdf, srdf) = yumi(&d);
    let base = Robot::from_urdf_file(&urdf).unwrap();
    let srdf = Srdf::load(&srdf).unwrap();
    let both = base.with_group(&srdf, "both_arms").unwrap();
    let left = base.with_group(&srdf, "left_arm").unwrap();
    let right = base.with_group(&srdf, "right_arm").unwrap();
    assert_eq!(left.joint_names()[..], both.joint_names()[..7]);
    assert_eq!(right.joint_names()[..], both.joint_names()[7..]);
    let q: Vec<f64> = (0..14).map(|i| 0.3 * ((i as f64) * 1.7).sin()).collect();
    let (mut fb, mut fl, mut fr) = (both.new_frames(), left.new_frames(), right.new_frames());
    both.fk(&q, &mut fb).unwrap();
    left.fk(&q[..7], &mut fl).unwrap();
    right.fk(&q[7..], &mut fr).unwrap();
    for name in ["yumi_link_7_l", "gripper_l_finger_r"] {
        let l = base.link_index(name).unwrap();
        assert!((fb[l].translation.vector - fl[l].translation.vector).norm() < 1e-12);
    }
    for name in ["yumi_link_7_r", "gripper_r_finger_l"] {
        let l = base.link_index(name).unwrap();
        assert!((fb[l].translation.vector - fr[l].translation.vector).norm() < 1e-12);
    }
    // The f32 and 8-lane paths agree with f64 on the tree.
    let q32: Vec<f32> = q.iter().map(|&v| v as f32).collect();
    let mut f32s = both.new_frames32();
    both.fk32(&q32, &mut f32s);
    let lanes: Vec<wide::f32x8> = q32.iter().map(|&v| wide::f32x8::splat(v)).collect();
    let mut f8 = vec![armplan::robot::Pose32x8::IDENTITY; both.links().len()];
    both.fk32x8(&lanes, &mut f8);
    for l in 0..both.links().len() {
        let t = f32s[l].translation();
        let p = fb[l].translation.vector;
        for k in 0..3 {
            assert!((t[k] as f64 - p[k]).abs() < 1e-5, "link {l}");
        }
        assert_eq!(f8[l].lane(3), f32s[l], "8 lanes vs scalar, link {l}");
    }
    // Jacobian of a left-arm link has no right-arm columns.
    let tip = base.link_index("yumi_link_7_l").unwrap();
    let j = both.jacobian(&q, tip).unwrap();
    for c in 7..14 {
        assert!(j.column(c).norm() == 0.0, "column {c}");
    }
}

#[test]
fn yumi_moveit_pair_with_the_full_robot_state() {
    let Some(d) = common::need_shared() else {
        return;
    };
    let (urdf, srdf) = yumi(&d);
    let request = PathBuf::from(format!("{ROOT}/scenes/moveit/yumi_shelf_request.yaml"));
    let opts = SetupOptions {
        robot: Some(urdf.clone()),
        srdf: Some(srdf.clone()),
        spheres: Some(format!("{ROOT}/robots/yumi/yumi.spheres.toml").into()),
        request: Some(request.clone()),
        ..Default::default()
    };
    let mut s = Setup::load(format!("{ROOT}/scenes/moveit/yumi_shelf_scene.yaml"), &opts).unwrap();
    assert_eq!(
        s.robot.group_name(),
        Some("both_arms"),
        "group from the request"
    );
    let req = s.request.clone().unwrap();
    assert_eq!(req.held.len(), 4, "the gripper joints: {:?}", req.held);
    assert!(req.ignored.is_empty());
    // The request is the bundled TOML scene's query.
    let toml = Setup::load(
        format!("{ROOT}/scenes/yumi_shelf.toml"),
        &SetupOptions::default(),
    )
    .unwrap();
    assert_eq!(req.query.start, toml.scene.queries[0].start);
    assert_eq!(req.query.goal, toml.scene.queries[0].goal);
    s.scene.queries = vec![req.query.clone()];
    let path = plan_and_check(&s, "rrt-connect", 1, true);
    let vmax = s.robot.velocity_limits();
    let traj = time_parameterize(&path, &vmax, &vec![2.0; vmax.len()]).unwrap();
    let joint_names = s.robot.joint_names();
    let file = TrajectoryFile::new(
        &joint_names,
        &traj,
        "rrt-connect",
        1,
        TrajectoryStats::default(),
    );
    let json: serde_json::Value = serde_json::from_str(&file.to_json()).unwrap();
    let names: Vec<&str> = json["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(names.len(), 14);
    assert_eq!(names[0], "yumi_joint_1_l");
    assert_eq!(names[13], "yumi_joint_6_r");
    let last = json["points"].as_array().unwrap().last().unwrap()["q"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect::<Vec<_>>();
    assert_eq!(
        last, req.query.goal,
        "the trajectory ends at the 14-joint goal"
    );

    // Joints outside the group hold the request's values, not 0: with the
    // grippers open, the left gripper's finger touches the shelf at the start.
    let text = std::fs::read_to_string(&request).unwrap();
    let open = text.replace(", 0.0, 0.0, 0.0, 0.0]", ", 0.025, 0.025, 0.025, 0.025]");
    assert_ne!(open, text);
    let open_req = tmp("yumi_open_request.yaml");
    std::fs::write(&open_req, open).unwrap();
    let s2 = Setup::load(
        format!("{ROOT}/scenes/moveit/yumi_shelf_scene.yaml"),
        &SetupOptions {
            request: Some(open_req),
            ..opts.clone()
        },
    )
    .unwrap();
    let c = s2
        .checker
        .contacts(&s2.request.as_ref().unwrap().query.start)
        .unwrap();
    assert!(
        c.iter().any(|c| c.to_string().contains("gripper_l_finger")),
        "{c:?}"
    );
}

#[test]
fn shadow_hand_all_fingers_plans_with_rrt_connect_and_lazy_prm() {
    let Some(_) = common::need_shared() else {
        return;
    };
    let s = Setup::load(
        format!("{ROOT}/scenes/shadowhand_grasp.toml"),
        &SetupOptions::default(),
    )
    .unwrap();
    assert_eq!(s.robot.dof(), 31);
    assert_eq!(s.robot.tips().len(), 5);
    let names = s.robot.joint_names();
    for finger in ["FF", "MF", "RF", "LF", "TH"] {
        assert!(
            names.iter().filter(|n| n.starts_with(finger)).count() >= 4,
            "{finger}: {names:?}"
        );
    }
    for planner in ["rrt-connect", "lazy-prm"] {
        let path = plan_and_check(&s, planner, 1, false);
        let vmax = s.robot.velocity_limits();
        let traj = time_parameterize(&path, &vmax, &vec![2.0; vmax.len()]).unwrap();
        let csv = traj.to_csv(&names);
        let header = csv.lines().next().unwrap();
        for n in &names {
            assert!(header.contains(n.as_str()), "{n} not in {header}");
        }
        // Every finger closes: the four fingers' J3 and the thumb's J4.
        let (a, b) = (&path[0], path.last().unwrap());
        for n in ["FFJ3", "MFJ3", "RFJ3", "LFJ3", "THJ4"] {
            let i = names.iter().position(|x| x == n).unwrap();
            assert!((a[i] - b[i]).abs() > 0.5, "{planner}: {n}");
        }
    }
}

fn run(args: &[&str]) -> std::process::Output {
    common::command().args(args).output().unwrap()
}

#[test]
fn requests_that_do_not_match_their_group_are_errors() {
    let Some(d) = common::need_shared() else {
        return;
    };
    let (urdf, srdf) = yumi(&d);
    let (urdf, srdf) = (urdf.to_str().unwrap(), srdf.to_str().unwrap());
    let spheres = format!("{ROOT}/robots/yumi/yumi.spheres.toml");
    let scene = format!("{ROOT}/scenes/moveit/yumi_shelf_scene.yaml");
    let text =
        std::fs::read_to_string(format!("{ROOT}/scenes/moveit/yumi_shelf_request.yaml")).unwrap();
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        // The goal names only the left arm of a two-arm group.
        (
            "partial",
            text.lines()
                .filter(|l| !(l.contains("joint_name: yumi_joint_") && l.contains("_r,")))
                .collect::<Vec<_>>()
                .join("\n"),
            vec!["missing", "yumi_joint_1_r", "yumi_joint_6_r", "both_arms"],
        ),
        // The goal names a joint outside the group (a gripper, and a wheel).
        (
            "extra",
            format!(
                "{text}      - {{joint_name: gripper_l_joint, position: 0.01}}\n      - {{joint_name: wheel_joint, position: 0}}\n"
            ),
            vec!["not in the group", "gripper_l_joint", "wheel_joint"],
        ),
        // A group the SRDF does not define.
        (
            "nogroup",
            text.replace("group_name: both_arms", "group_name: three_arms"),
            vec!["three_arms", "left_arm", "right_arm", "both_arms"],
        ),
    ];
    for (name, body, needles) in cases {
        let req = tmp(&format!("{name}_request.yaml"));
        std::fs::write(&req, body).unwrap();
        let out = tmp(&format!("{name}_trajectory.json"));
        let o = run(&[
            "plan",
            "--robot",
            urdf,
            "--srdf",
            srdf,
            "--spheres",
            &spheres,
            &scene,
            "--request",
            req.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{name}: {err}");
        let line = err.lines().find(|l| l.starts_with("error: ")).unwrap_or("");
        for n in needles {
            assert!(line.contains(n), "{name}: '{n}' not in {line}");
        }
        assert!(!out.exists(), "{name}: nothing written");
    }
    // --group on the command line names an unknown group too.
    let o = run(&[
        "check",
        &format!("{ROOT}/scenes/yumi_shelf.toml"),
        "--group",
        "tentacle",
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("no planning group 'tentacle'"));
}

#[test]
fn srdf_gaps_are_found_warned_and_kept_with_strict_acm() {
    let Some(d) = common::need_shared() else {
        return;
    };
    let scene = format!("{ROOT}/scenes/yumi_shelf.toml");
    let out = tmp("gap_trajectory.json");
    // Default: the pairs the vendor SRDF misses (the sphere model makes them
    // touch in every configuration) are disabled with one warning each.
    let o = run(&["plan", &scene, "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    let warn: Vec<&str> = err.lines().filter(|l| l.starts_with("warning: ")).collect();
    assert!(
        warn.iter()
            .any(|l| l.contains("'yumi_link_5_l' and 'yumi_link_7_l'")
                && l.contains("random configurations")
                && l.contains("--strict-acm")),
        "{err}"
    );
    // --strict-acm: the SRDF as written, so the start is in collision, named,
    // with the hint.
    let o = run(&[
        "plan",
        &scene,
        "--strict-acm",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("error: start is in collision ("), "{err}");
    assert!(err.contains("yumi_link_5_l <-> yumi_link_7_l"), "{err}");
    assert!(err.contains("armplan acm"), "{err}");
    assert!(!err.contains("warning: "), "{err}");

    // `armplan acm --srdf IN -o OUT` keeps IN and adds the missing pairs.
    let (urdf, srdf) = yumi(&d);
    let merged = tmp("yumi_merged.srdf");
    let o = run(&[
        "acm",
        urdf.to_str().unwrap(),
        "--spheres",
        &format!("{ROOT}/robots/yumi/yumi.spheres.toml"),
        "--samples",
        "2000",
        "--srdf",
        srdf.to_str().unwrap(),
        "-o",
        merged.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let before = Srdf::load(&srdf).unwrap();
    let after = Srdf::load(&merged).unwrap();
    assert_eq!(after.groups, before.groups);
    assert_eq!(after.passive_joints, before.passive_joints);
    assert_eq!(after.end_effectors, before.end_effectors);
    assert_eq!(after.disabled[..before.disabled.len()], before.disabled[..]);
    let added = &after.disabled[before.disabled.len()..];
    assert!(added.iter().any(|p| {
        let pair = [p.link1.as_str(), p.link2.as_str()];
        // In contact at the default pose too, so its reason is "Default".
        pair.contains(&"yumi_link_5_l")
            && pair.contains(&"yumi_link_7_l")
            && (p.reason == "Always" || p.reason == "Default")
    }));
    // With the merged SRDF there is no gap left to warn about.
    let o = run(&[
        "check",
        &scene,
        "--srdf",
        merged.to_str().unwrap(),
        "--strict-acm",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{err}");
    assert!(stdout.contains("start: valid"), "{stdout}");
}

#[test]
fn start_state_joints_the_urdf_lacks_are_ignored_with_one_warning() {
    let Some(d) = common::need_shared() else {
        return;
    };
    let (urdf, srdf) = yumi(&d);
    let (urdf, srdf) = (urdf.to_str().unwrap(), srdf.to_str().unwrap());
    let spheres = format!("{ROOT}/robots/yumi/yumi.spheres.toml");
    let scene = format!("{ROOT}/scenes/moveit/yumi_shelf_scene.yaml");
    let plain = format!("{ROOT}/scenes/moveit/yumi_shelf_request.yaml");
    let text = std::fs::read_to_string(&plain).unwrap();
    // A mobile base's wheels and a head, as a full robot state would have them.
    let more = text
        .replacen(
            "    name: [",
            "    name: [wheel_left_joint, wheel_right_joint, head_pan_joint, ",
            1,
        )
        .replacen("    position: [", "    position: [1.5, -2.0, 0.3, ", 1);
    let extra = tmp("extra_request.yaml");
    std::fs::write(&extra, more).unwrap();
    let mut outs = Vec::new();
    for (req, tag) in [
        (plain.as_str(), "plain"),
        (extra.to_str().unwrap(), "extra"),
    ] {
        let out = tmp(&format!("{tag}.json"));
        let o = run(&[
            "plan",
            "--robot",
            urdf,
            "--srdf",
            srdf,
            "--spheres",
            &spheres,
            &scene,
            "--request",
            req,
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(o.status.success(), "{err}");
        let ignored: Vec<&str> = err.lines().filter(|l| l.contains("ignored")).collect();
        if tag == "extra" {
            assert_eq!(ignored.len(), 1, "{err}");
            assert!(ignored[0].starts_with("warning: "), "{err}");
            for n in ["wheel_left_joint", "wheel_right_joint", "head_pan_joint"] {
                assert!(ignored[0].contains(n), "{err}");
            }
        } else {
            assert!(ignored.is_empty(), "{err}");
        }
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        outs.push(json["points"].clone());
    }
    assert_eq!(outs[0], outs[1], "the same plan with and without them");
}

#[test]
fn inspect_lists_groups_in_the_pinned_form() {
    let Some(d) = common::need_shared() else {
        return;
    };
    let (urdf, srdf) = yumi(&d);
    let o = run(&[
        "inspect",
        urdf.to_str().unwrap(),
        "--srdf",
        srdf.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    let groups: Vec<&str> = out.lines().filter(|l| l.starts_with("group ")).collect();
    assert_eq!(groups.len(), 5, "{out}");
    assert!(groups.contains(&"group left_arm: 7 dof (yumi_joint_1_l, yumi_joint_2_l, yumi_joint_7_l, yumi_joint_3_l, yumi_joint_4_l, yumi_joint_5_l, yumi_joint_6_l)"), "{out}");
    assert!(groups
        .iter()
        .any(|l| l.starts_with("group both_arms: 14 dof (yumi_joint_1_l, ")));
    // The gripper groups hold only passive (and mimic) joints: nothing to plan.
    assert!(groups.contains(&"group left_gripper: 0 dof ()"), "{out}");
    let o = run(&[
        "inspect",
        urdf.to_str().unwrap(),
        "--srdf",
        srdf.to_str().unwrap(),
        "--group",
        "both_arms",
    ]);
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("dof: 14"), "{out}");
    assert!(out.contains("tips: yumi_link_7_l, yumi_link_7_r"), "{out}");
    assert!(out.contains("yumi_joint_6_r"), "{out}");
}

#[test]
fn named_states_serve_as_query_ends() {
    // The MotionBenchMaker Panda SRDF names `ready`, `extended`, `transport`.
    let Some(shared) = common::need_shared() else {
        return;
    };
    let dir = shared.join("benchmarks/mbm/panda");
    let scene = tmp("named.toml");
    std::fs::write(
        &scene,
        format!(
            "[robot]\nurdf = \"{d}/panda_spherized.urdf\"\nsrdf = \"{d}/panda.srdf\"\ngroup = \"panda_arm\"\n\n[[queries]]\nname = \"r2e\"\nstart = \"ready\"\ngoal = \"extended\"\n",
            d = dir.display()
        ),
    )
    .unwrap();
    let s = Setup::load(&scene, &SetupOptions::default()).unwrap();
    let srdf = s.srdf.as_ref().unwrap();
    let ready = srdf.group_state("ready", Some("panda_arm")).unwrap();
    let q = &s.scene.queries[0];
    let names = s.robot.joint_names();
    for (i, n) in names.iter().enumerate() {
        let v = ready.values.iter().find(|(j, _)| j == n).unwrap().1;
        assert_eq!(q.start[i], v, "{n}");
    }
    assert_eq!(q.goal, s.named_state("extended").unwrap());
    match s.named_state("dance") {
        Err(e @ Error::UnknownName { .. }) => {
            let m = e.to_string();
            assert!(m.contains("unknown named state 'dance'"), "{m}");
            assert!(m.contains("extended"), "lists the known states: {m}");
        }
        other => panic!("{other:?}"),
    }
    // plan --start/--goal NAME on the command line.
    let out = tmp("named.json");
    let o = run(&[
        "plan",
        scene.to_str().unwrap(),
        "--start",
        "transport",
        "--goal",
        "ready",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let last: Vec<f64> = json["points"].as_array().unwrap().last().unwrap()["q"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(last, s.named_state("ready").unwrap());
}

#[test]
fn srdf_comments_do_not_disable_collisions() {
    // Substring reading used to obey a commented-out pair: an XML parser does not.
    let robot = Robot::from_urdf_file(format!("{ROOT}/robots/panda/panda.urdf")).unwrap();
    let text = "<robot name='panda'>\n<!-- <disable_collisions link1='panda_link1' link2='panda_link5' reason='Never'/> -->\n<disable_collisions link1='panda_link1' link2='panda_link6' reason='Never'/>\n</robot>";
    let mut acm = armplan::collision::AllowedCollisionMatrix::none(robot.links().len());
    acm.merge_srdf_str(&robot, text, "t.srdf").unwrap();
    let (l1, l5, l6) = (
        robot.link_index("panda_link1").unwrap(),
        robot.link_index("panda_link5").unwrap(),
        robot.link_index("panda_link6").unwrap(),
    );
    assert!(!acm.is_allowed(l1, l5));
    assert!(acm.is_allowed(l1, l6));
    for bad in ["not xml at all", "<robot><group name='a'></robot>"] {
        assert!(matches!(
            acm.merge_srdf_str(&robot, bad, "bad.srdf"),
            Err(Error::Format { .. })
        ));
    }
}

#[test]
fn a_sphere_model_must_cover_every_moving_link() {
    // Only the base has spheres: every configuration would be "valid".
    let spheres = tmp("base_only.spheres.toml");
    std::fs::write(
        &spheres,
        "[collision_spheres]\npanda_link0 = [{ center = [0.0, 0.0, 0.05], radius = 0.1 }]\n",
    )
    .unwrap();
    let e = Setup::load(
        format!("{ROOT}/scenes/panda_table.toml"),
        &SetupOptions {
            spheres: Some(spheres.clone()),
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("no spheres for links"), "{e}");
    assert!(e.contains("panda_link1") && e.contains("panda_hand"), "{e}");
    assert!(e.contains(spheres.to_str().unwrap()), "{e}");
}

#[test]
fn empty_files_and_requests_are_not_scenes() {
    let empty_toml = tmp("empty.toml");
    std::fs::write(&empty_toml, "\n  \n").unwrap();
    let empty_yaml = tmp("empty.yaml");
    std::fs::write(&empty_yaml, "").unwrap();
    let request = tmp("request_as_scene.yaml");
    std::fs::copy(
        format!("{ROOT}/scenes/moveit/yumi_shelf_request.yaml"),
        &request,
    )
    .unwrap();
    for (p, needle) in [
        (&empty_toml, "empty file"),
        (&empty_yaml, "empty file"),
        (&request, "MotionPlanRequest"),
    ] {
        match armplan::scene::Scene::load(p) {
            Err(Error::Format { file, message }) => {
                assert_eq!(file, p.display().to_string());
                assert!(message.contains(needle), "{message}");
            }
            other => panic!("{}: {other:?}", p.display()),
        }
    }
}
