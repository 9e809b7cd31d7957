//! Goal regions (`armplan::planners::Goal`): a set of configurations, a
//! pose by IK (a sampler). Every path ends exactly at the goal
//! configuration the solution names, within the pose tolerance, and is
//! certified collision-free; same seed, same answer.

use std::sync::Arc;
use std::time::Duration;

use armplan::collision::StateChecker;
use armplan::ik::{target_error, IkSettings, IkTarget};
use armplan::path::path_certified;
use armplan::planners::{planner_by_name, solve_goal, Goal, IkGoalSampler, Problem, Stop};
use armplan::scene::{Setup, SetupOptions};
use armplan::Error;

use crate::common::ROOT;

const SCENES: [&str; 6] = [
    "panda_table",
    "panda_shelf",
    "panda_narrow",
    "ur5_table",
    "ur5_shelf",
    "ur5_narrow",
];

fn setup(name: &str) -> Setup {
    Setup::load(
        format!("{ROOT}/scenes/{name}.toml"),
        &SetupOptions::default(),
    )
    .unwrap()
}

#[test]
fn pose_goals_are_reached_within_tolerance_in_every_bundled_scene() {
    for name in SCENES {
        let s = setup(name);
        let robot = s.robot.as_ref();
        let tip = robot.chain().tip;
        for q in &s.scene.queries {
            // The pose of the query's goal: reachable and free at least there.
            let target = IkTarget::pose(tip, robot.link_pose(&q.goal, tip).unwrap());
            let settings = IkSettings {
                position_tolerance: 1e-4,
                orientation_tolerance: 1e-3,
                seed: 2,
                ..Default::default()
            };
            let sampler = IkGoalSampler::new(s.checker.clone(), target, settings);
            let goal = Goal::Sampler(Arc::new(sampler));
            // PRM (goals in turn) on the table scenes only: it builds a roadmap per goal.
            let planners: &[&str] = if name.ends_with("_table") {
                &["rrt-connect", "prm"]
            } else {
                &["rrt-connect"]
            };
            for &planner in planners {
                let p = planner_by_name(planner, 1).unwrap();
                let problem = Problem::new(s.checker.clone(), q.start.clone(), q.start.clone());
                let r = solve_goal(
                    p.as_ref(),
                    &problem,
                    &goal,
                    &Stop::after(Duration::from_secs(10)),
                )
                .unwrap();
                let path = r
                    .solution
                    .path
                    .as_ref()
                    .unwrap_or_else(|| panic!("{name}/{}: {planner} found no path", q.name));
                let end = path.last().unwrap();
                assert_eq!(Some(end), r.goal.as_ref());
                assert!(r.goal_index.unwrap() < r.goals_known);
                assert_eq!(path[0], q.start);
                let (dp, dr) = target_error(robot, &target, end).unwrap();
                assert!(dp <= 1e-4 && dr <= 1e-3, "{name}: {dp} m, {dr} rad");
                let certified = armplan::path::certified_checker(&s.checker);
                assert!(
                    path_certified(&certified, path),
                    "{name}/{}: {planner}",
                    q.name
                );
            }
        }
    }
}

#[test]
fn a_goal_set_is_reached_at_one_of_its_members() {
    let s = setup("panda_table");
    let q = &s.scene.queries[0];
    let other = s.scene.queries[1].start.clone();
    let goal = Goal::Set(vec![q.goal.clone(), other.clone()]);
    let problem = Problem::new(s.checker.clone(), q.start.clone(), q.start.clone());
    let run = |seed| {
        let p = planner_by_name("rrt-connect", seed).unwrap();
        solve_goal(p.as_ref(), &problem, &goal, &Stop::iterations(100_000)).unwrap()
    };
    let (a, b) = (run(3), run(3));
    let path = a.solution.path.clone().unwrap();
    let k = a.goal_index.unwrap();
    assert_eq!(path.last().unwrap(), &[q.goal.clone(), other][k]);
    assert_eq!(a.goals_known, 2);
    assert_eq!(Some(path), b.solution.path, "same seed, same path");
    assert!(s.checker.is_valid(a.goal.as_ref().unwrap()));
}

#[test]
fn bad_goals_are_errors_and_an_unreachable_region_is_no_path() {
    let s = setup("panda_table");
    let q = &s.scene.queries[0];
    let problem = Problem::new(s.checker.clone(), q.start.clone(), q.start.clone());
    let p = planner_by_name("rrt-connect", 1).unwrap();
    let stop = Stop::after(Duration::from_millis(200));
    assert!(matches!(
        solve_goal(p.as_ref(), &problem, &Goal::Set(vec![]), &stop),
        Err(Error::InvalidArgument { .. })
    ));
    // A member in collision.
    let space = armplan::space::JointSpace::of_robot(&s.robot);
    let mut r = crate::common::rng(4);
    let mut inside = q.goal.clone();
    while s.checker.is_valid(&inside) {
        armplan::space::ConfigSpace::sample(&space, &mut r, &mut inside);
    }
    let e = solve_goal(
        p.as_ref(),
        &problem,
        &Goal::Set(vec![q.goal.clone(), inside]),
        &stop,
    )
    .unwrap_err();
    assert!(matches!(e, Error::InCollision { which: "goal", .. }), "{e}");
    // Out of reach: no goal configuration, no path, no error.
    let tip = s.robot.chain().tip;
    let far = IkTarget::position(tip, nalgebra::Point3::new(3.0, 0.0, 0.5));
    let sampler = IkGoalSampler::new(
        s.checker.clone(),
        far,
        IkSettings {
            time_limit: Duration::from_millis(1),
            ..Default::default()
        },
    );
    for planner in ["rrt-connect", "prm"] {
        let p = planner_by_name(planner, 1).unwrap();
        let r = solve_goal(
            p.as_ref(),
            &problem,
            &Goal::Sampler(Arc::new(sampler_clone(&sampler, &s))),
            &stop,
        )
        .unwrap();
        assert!(
            r.solution.path.is_none() && r.goal.is_none() && r.goals_known == 0,
            "{planner}"
        );
    }
}

fn sampler_clone(s: &IkGoalSampler, setup: &Setup) -> IkGoalSampler {
    IkGoalSampler::new(
        setup.checker.clone(),
        *s.target(),
        IkSettings {
            time_limit: Duration::from_millis(1),
            ..Default::default()
        },
    )
}

#[test]
fn moveit_pose_constraints_are_read_and_bad_ones_named() {
    use armplan::scene::moveit::{load_motion_plan_request, PositionRegion};
    let robot = armplan::Robot::from_urdf_file(format!("{ROOT}/robots/panda/panda.urdf")).unwrap();
    let file = format!("{ROOT}/scenes/moveit/panda_pose_request.yaml");
    let r = load_motion_plan_request(std::path::Path::new(&file), &robot).unwrap();
    let g = r.pose_goal.unwrap();
    assert_eq!(g.link, "panda_hand");
    assert_eq!(g.region, PositionRegion::Sphere(0.005));
    assert_eq!(g.position_tolerance(), 0.005);
    assert_eq!(g.orientation_tolerance(), Some(0.01));
    assert!(
        (g.region_pose.translation.vector - nalgebra::Vector3::new(0.530442, 0.446785, 0.280940))
            .norm()
            < 1e-12
    );
    assert_eq!(r.query.goal, r.query.start);
    let text = std::fs::read_to_string(&file).unwrap();
    let dir = std::env::temp_dir();
    for (i, (from, to, needle)) in [
        (
            "{type: 2, dimensions: [0.005]}",
            "{type: 1, dimensions: [0.1, 0.1]}",
            "box dimensions",
        ),
        (
            "{type: 2, dimensions: [0.005]}",
            "{type: 3, dimensions: [0.1, 0.1]}",
            "BOX (1) or SPHERE (2)",
        ),
        (
            "frame_id: panda_link0}\n        link_name: panda_hand\n        target",
            "frame_id: camera}\n        link_name: panda_hand\n        target",
            "'camera'",
        ),
        (
            "link_name: panda_hand\n        target_point_offset",
            "link_name: no_such_link\n        target_point_offset",
            "no_such_link",
        ),
        (
            "absolute_y_axis_tolerance: 0.01",
            "absolute_y_axis_tolerance: -1",
            "axis tolerances",
        ),
        (
            "target_point_offset: {x: 0, y: 0, z: 0}",
            "target_point_offset: {x: 0.1, y: 0, z: 0}",
            "target_point_offset",
        ),
    ]
    .iter()
    .enumerate()
    {
        assert!(text.contains(from), "{from}");
        let p = dir.join(format!("armplan-pose-req-{}-{i}.yaml", std::process::id()));
        std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
        let e = load_motion_plan_request(&p, &robot)
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle), "{needle}: {e}");
        std::fs::remove_file(&p).ok();
    }
}
