//! Inverse kinematics (`armplan::ik`): solutions checked by FK to the
//! tolerance, within the limits, never in collision with a checker; K
//! distinct solutions; same seed, same answers; bad input is a typed error.

use std::path::PathBuf;
use std::time::Duration;

use armplan::collision::StateChecker;
use armplan::ik::{target_error, IkSettings, IkSolver, IkTarget};
use armplan::scene::{RobotSpec, Scene, Setup, SetupOptions};
use armplan::space::{ConfigSpace, JointSpace};
use armplan::Error;
use nalgebra::{Isometry3, Point3};

use crate::common::{rng, ROOT};

/// The robot alone (self-collision with its SRDF and spheres, no obstacles).
fn robot_only(name: &str) -> Setup {
    let (urdf, srdf, spheres) = match name {
        "panda" | "ur5" => {
            let d = PathBuf::from(ROOT).join("robots").join(name);
            (
                d.join(format!("{name}.urdf")),
                Some(d.join(format!("{name}.srdf"))),
                d.join(format!("{name}.spheres.toml")),
            )
        }
        _ => {
            let d = PathBuf::from(ROOT).join("robots/gen");
            (
                d.join(format!("{name}.urdf")),
                None,
                d.join(format!("{name}.spheres.toml")),
            )
        }
    };
    let scene = Scene {
        file: urdf.clone(),
        robot: Some(RobotSpec {
            urdf,
            srdf,
            spheres: Some(spheres),
            ..Default::default()
        }),
        obstacles: Vec::new(),
        queries: Vec::new(),
        allowed: Vec::new(),
        named: Vec::new(),
    };
    Setup::new(scene, &SetupOptions::default()).unwrap()
}

/// A generous budget and an attempt cap: the answers depend on the seed only.
fn settings(seed: u64) -> IkSettings {
    IkSettings {
        seed,
        time_limit: Duration::from_secs(10),
        max_attempts: Some(400),
        ..Default::default()
    }
}

fn random_valid(
    space: &JointSpace,
    checker: &dyn StateChecker,
    r: &mut impl rand::Rng,
) -> Vec<f64> {
    let mut q = vec![0.0; space.dim()];
    loop {
        space.sample(r, &mut q);
        if checker.is_valid(&q) {
            return q;
        }
    }
}

fn within_limits(robot: &armplan::Robot, q: &[f64]) -> bool {
    robot
        .position_limits()
        .iter()
        .zip(q)
        .all(|(&(lo, hi), &v)| v >= lo && v <= hi)
}

#[test]
fn reachable_poses_are_solved_to_tolerance_by_fk() {
    for (name, poses) in [("panda", 200), ("ur5", 100), ("arm_14dof", 50)] {
        let s = robot_only(name);
        let robot = s.robot.as_ref();
        let checker: &dyn StateChecker = s.checker.as_ref();
        let space = JointSpace::of_robot(robot);
        let tip = robot.chain().tip;
        let mut r = rng(11);
        let mut solver = IkSolver::new(robot);
        let mut solved = 0;
        for i in 0..poses {
            let q = random_valid(&space, checker, &mut r);
            let target = IkTarget::pose(tip, robot.link_pose(&q, tip).unwrap());
            let set = settings(i);
            let rep = solver.solve(&target, &set, None, Some(checker)).unwrap();
            assert!(rep.solutions.len() <= 1);
            if let Some(sol) = rep.solutions.first() {
                let (dp, dr) = target_error(robot, &target, &sol.q).unwrap();
                assert!(dp <= set.position_tolerance, "{name}: position error {dp}");
                assert!(dr <= set.orientation_tolerance, "{name}: angle error {dr}");
                assert!((dp - sol.position_error).abs() < 1e-12);
                assert!(within_limits(robot, &sol.q), "{name}: {:?}", sol.q);
                assert!(checker.is_valid(&sol.q));
                solved += 1;
            }
        }
        assert!(
            solved * 100 >= poses * 99,
            "{name}: {solved}/{poses} solved"
        );
    }
}

#[test]
fn position_only_targets_ignore_orientation() {
    let s = robot_only("panda");
    let robot = s.robot.as_ref();
    let tip = robot.chain().tip;
    let mut solver = IkSolver::new(robot);
    let p = Point3::new(0.4, -0.2, 0.5);
    let target = IkTarget::position(tip, p);
    let rep = solver
        .solve(&target, &settings(3), None, Some(s.checker.as_ref()))
        .unwrap();
    let sol = &rep.solutions[0];
    let at = robot.link_pose(&sol.q, tip).unwrap().translation.vector;
    assert!((at - p.coords).norm() <= 1e-5);
    assert_eq!(sol.orientation_error, 0.0);
    // Far out of reach: no solution, and no error either.
    let far = IkTarget::position(tip, Point3::new(3.0, 0.0, 0.5));
    let set = IkSettings {
        max_attempts: Some(20),
        ..settings(3)
    };
    let rep = solver.solve(&far, &set, None, None).unwrap();
    assert!(rep.solutions.is_empty());
    assert_eq!(rep.attempts, 20);
}

#[test]
fn collision_aware_ik_never_returns_a_colliding_configuration() {
    // The table scene: poses of configurations that hit the box or the table.
    let s = Setup::load(
        format!("{ROOT}/scenes/panda_table.toml"),
        &SetupOptions::default(),
    )
    .unwrap();
    let robot = s.robot.as_ref();
    let checker: &dyn StateChecker = s.checker.as_ref();
    let space = JointSpace::of_robot(robot);
    let tip = robot.chain().tip;
    let mut solver = IkSolver::new(robot);
    let mut r = rng(5);
    let (mut colliding_targets, mut found, mut blind_colliding) = (0, 0, 0);
    let mut q = vec![0.0; robot.dof()];
    while colliding_targets < 30 {
        space.sample(&mut r, &mut q);
        if checker.is_valid(&q) {
            continue;
        }
        colliding_targets += 1;
        let target = IkTarget::pose(tip, robot.link_pose(&q, tip).unwrap());
        let set = IkSettings {
            max_attempts: Some(60),
            ..settings(colliding_targets)
        };
        // Seeded at the colliding configuration itself: without a checker
        // the solver returns it (the test can fail), with one it must not.
        let blind = solver.solve(&target, &set, Some(&q), None).unwrap();
        blind_colliding += blind
            .solutions
            .iter()
            .filter(|s| !checker.is_valid(&s.q))
            .count();
        let rep = solver
            .solve_many(&target, &set, Some(&q), Some(checker), 3)
            .unwrap();
        assert!(rep.rejected_invalid >= 1);
        for sol in &rep.solutions {
            assert!(checker.is_valid(&sol.q), "colliding solution {:?}", sol.q);
            let (dp, dr) = target_error(robot, &target, &sol.q).unwrap();
            assert!(dp <= 1e-5 && dr <= 1e-4);
            found += 1;
        }
    }
    assert!(blind_colliding >= 25, "{blind_colliding}");
    assert!(found > 0);
}

#[test]
fn ik_many_returns_distinct_valid_solutions() {
    let s = robot_only("ur5");
    let robot = s.robot.as_ref();
    let checker: &dyn StateChecker = s.checker.as_ref();
    let tip = robot.chain().tip;
    let q0 = [0.3, -1.2, 1.4, -0.8, 1.1, 0.4];
    let target = IkTarget::pose(tip, robot.link_pose(&q0, tip).unwrap());
    let mut solver = IkSolver::new(robot);
    let set = settings(9);
    let rep = solver
        .solve_many(&target, &set, None, Some(checker), 4)
        .unwrap();
    // A UR5 pose has up to 8 elbow/shoulder/wrist branches (and ±2π copies).
    assert_eq!(rep.solutions.len(), 4);
    for (i, a) in rep.solutions.iter().enumerate() {
        let (dp, dr) = target_error(robot, &target, &a.q).unwrap();
        assert!(dp <= 1e-5 && dr <= 1e-4);
        assert!(checker.is_valid(&a.q));
        for b in &rep.solutions[..i] {
            let gap =
                a.q.iter()
                    .zip(&b.q)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max);
            assert!(gap > set.distinct);
        }
    }
}

#[test]
fn same_seed_same_solutions() {
    let s = robot_only("panda");
    let robot = s.robot.as_ref();
    let tip = robot.chain().tip;
    let q0 = [0.5, 0.3, -0.2, -1.9, 0.1, 2.0, 0.3];
    let target = IkTarget::pose(tip, robot.link_pose(&q0, tip).unwrap());
    let run = |seed| {
        IkSolver::new(robot)
            .solve_many(&target, &settings(seed), None, Some(s.checker.as_ref()), 3)
            .unwrap()
            .solutions
    };
    let (a, b, c) = (run(4), run(4), run(5));
    assert_eq!(a, b);
    assert_eq!(a.len(), 3);
    assert_ne!(a, c);
}

#[test]
fn nullspace_bias_pulls_towards_the_preferred_configuration() {
    let s = robot_only("panda");
    let robot = s.robot.as_ref();
    let checker: &dyn StateChecker = s.checker.as_ref();
    let space = JointSpace::of_robot(robot);
    let tip = robot.chain().tip;
    let mut r = rng(21);
    let mut solver = IkSolver::new(robot);
    let (mut with, mut without) = (0.0, 0.0);
    for i in 0..30 {
        let q = random_valid(&space, checker, &mut r);
        let seed = random_valid(&space, checker, &mut r);
        let target = IkTarget::pose(tip, robot.link_pose(&q, tip).unwrap());
        let mut dist = |gain: f64| {
            let set = IkSettings {
                preferred: Some(q.clone()),
                nullspace_gain: gain,
                max_iterations: 200,
                ..settings(i)
            };
            let rep = solver
                .solve(&target, &set, Some(&seed), Some(checker))
                .unwrap();
            rep.solutions.first().map(|s| {
                s.q.iter()
                    .zip(&q)
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum::<f64>()
                    .sqrt()
            })
        };
        if let (Some(a), Some(b)) = (dist(0.3), dist(0.0)) {
            with += a;
            without += b;
        }
    }
    assert!(with < 0.8 * without, "with bias {with}, without {without}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let s = robot_only("panda");
    let robot = s.robot.as_ref();
    let tip = robot.chain().tip;
    let mut solver = IkSolver::new(robot);
    let good = IkTarget::pose(tip, Isometry3::translation(0.4, 0.0, 0.4));
    let invalid = |r: armplan::Result<_>| {
        matches!(
            r,
            Err(Error::InvalidArgument { .. } | Error::NotPositive { .. })
        )
    };
    let set = IkSettings::default();
    let bad_link = IkTarget { link: 999, ..good };
    assert!(invalid(solver.solve(&bad_link, &set, None, None)));
    let root = IkTarget {
        link: robot.root(),
        ..good
    };
    let e = solver.solve(&root, &set, None, None).unwrap_err();
    assert!(e.to_string().contains("no planning joint"), "{e}");
    let nan = IkTarget::position(tip, Point3::new(f64::NAN, 0.0, 0.0));
    assert!(invalid(solver.solve(&nan, &set, None, None)));
    for bad in [
        IkSettings {
            position_tolerance: 0.0,
            ..set.clone()
        },
        IkSettings {
            orientation_tolerance: f64::NAN,
            ..set.clone()
        },
        IkSettings {
            nullspace_gain: -1.0,
            ..set.clone()
        },
        IkSettings {
            max_iterations: 0,
            ..set.clone()
        },
        IkSettings {
            preferred: Some(vec![0.0; 3]),
            ..set.clone()
        },
    ] {
        assert!(invalid(solver.solve(&good, &bad, None, None)), "{bad:?}");
    }
    assert!(invalid(solver.solve(&good, &set, Some(&[0.0; 6]), None)));
    assert!(invalid(solver.solve(
        &good,
        &set,
        Some(&[f64::NAN; 7]),
        None
    )));
}
