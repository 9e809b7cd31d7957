//! Planners: every bundled query over many seeds, dense and exact
//! re-validation, determinism, unsolvable problems, bad input, cancellation.

use crate::common;

use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::{Duration, Instant};

use armplan::collision::world::{Obstacle, ObstacleShape};
use armplan::collision::{CollisionChecker, World};
use armplan::math::pose_rpy;
use armplan::path::{
    certified_checker, first_invalid_segment, path_certified, postprocess, DENSE_RESOLUTION,
};
use armplan::planners::{planner_by_name, Problem, Stop, Termination, PLANNERS};
use armplan::scene::{Setup, SetupOptions};
use armplan::space::ConfigSpace;
use armplan::Error;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The tests of this file run one at a time: two of them measure the
/// deadline to ±5 ms, and the parallel planners (PRMs, parallel-rrt-connect)
/// of the others would take the cores from them on a small machine.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}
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
fn every_planner_solves_every_bundled_query() {
    let _one = serial();
    for name in SCENES {
        let s = setup(name);
        // The output pipeline's checker: certified edges.
        let dense = Arc::new(certified_checker(&s.checker));
        for query in &s.scene.queries {
            for planner in PLANNERS {
                let mut solved = 0;
                // rrt-star is anytime: it refines until the 2 s limit on every
                // query without a straight-line solution, so 50 seeds would
                // take ~10 min alone; 3 seeds (all of which must solve, as
                // 98 % of 3 rounds up to 3) keep it to ~30 s.
                let seeds = if *planner == "rrt-star" { 3 } else { 50 };
                for seed in 0..seeds {
                    let p = planner_by_name(planner, seed).unwrap();
                    let problem =
                        Problem::new(s.checker.clone(), query.start.clone(), query.goal.clone());
                    let sol = p
                        .solve(&problem, &Stop::after(Duration::from_secs(2)))
                        .unwrap();
                    let Some(raw) = sol.path else { continue };
                    solved += 1;
                    assert_eq!(raw.first(), Some(&query.start));
                    assert_eq!(raw.last(), Some(&query.goal));
                    assert!(raw.iter().all(|q| problem.space.contains(q)), "limits");
                    assert!(
                        raw.iter().all(|q| s.checker.is_valid_f64(q)),
                        "waypoints valid"
                    );
                    // The output pipeline makes every edge certified free…
                    let path = postprocess(
                        &s.checker,
                        &dense,
                        &problem.space,
                        &raw,
                        50,
                        seed,
                        &Stop::after(Duration::from_secs(2)),
                    )
                    .unwrap_or_else(|i| {
                        panic!("{name} {planner} seed {seed}: segment {i} not repaired")
                    });
                    assert_eq!(first_invalid_segment(&dense, &path), None);
                    assert!(path_certified(&s.checker, &path));
                    assert_eq!(
                        (path.first(), path.last()),
                        (Some(&query.start), Some(&query.goal))
                    );
                    // …and, for a few seeds, the exact checker on the link geometry.
                    if seed < 3 {
                        assert!(
                            common::exact_dense_ok(&s, &path, DENSE_RESOLUTION),
                            "{name} {planner} seed {seed}: exact re-check"
                        );
                    }
                }
                assert!(
                    solved * 100 >= seeds * 98,
                    "{name}/{} {planner}: {solved}/{seeds}",
                    query.name
                );
            }
        }
    }
}

#[test]
fn same_seed_same_path() {
    let _one = serial();
    let s = setup("panda_narrow");
    let q = &s.scene.queries[0];
    for planner in PLANNERS {
        // An anytime planner (rrt-star) runs until the deadline, so how far
        // it got depends on the clock: it is compared under an iteration cap.
        let stop = || {
            if *planner == "rrt-star" {
                Stop::iterations(3000)
            } else {
                Stop::after(Duration::from_secs(2))
            }
        };
        let run = |seed| {
            let problem = Problem::new(s.checker.clone(), q.start.clone(), q.goal.clone());
            planner_by_name(planner, seed)
                .unwrap()
                .solve(&problem, &stop())
                .unwrap()
                .path
        };
        assert_eq!(run(7), run(7), "{planner}");
    }
}

/// A planar 2-link arm whose first link is walled in: balls at angle 0 and
/// beyond the joint limits' reach on the far side leave start (+1 rad) and
/// goal (−1 rad) in two separate components of the free space.
fn walled_planar() -> (Arc<CollisionChecker>, Vec<f64>, Vec<f64>) {
    use armplan::collision::AllowedCollisionMatrix;
    use armplan::robot::generate::{generate_arm, ArmKind, ArmSpec};
    use armplan::robot::{Sphere, SphereModel};
    let text = generate_arm(&ArmSpec {
        dof: 2,
        kind: ArmKind::Planar,
        reach: 1.0,
    })
    .unwrap();
    let robot = Arc::new(armplan::Robot::from_urdf_str(&text, ".").unwrap());
    let mut per_link = vec![Vec::new(); robot.links().len()];
    for l in ["link1", "link2"] {
        per_link[robot.link_index(l).unwrap()] = vec![
            Sphere {
                center: [0.125, 0.0, 0.0],
                radius: 0.13,
            },
            Sphere {
                center: [0.375, 0.0, 0.0],
                radius: 0.13,
            },
        ];
    }
    let spheres = SphereModel::from_link_spheres(&per_link);
    let acm = AllowedCollisionMatrix::adjacent(&robot, |l| !spheres.ranges[l].is_empty());
    let wall = Obstacle::new(
        "wall",
        pose_rpy([0.35, 0.0, 0.1], [0.0; 3]),
        ObstacleShape::Sphere { radius: 0.05 },
    );
    let world = Arc::new(World::new(vec![wall], "<test>").unwrap());
    (
        Arc::new(CollisionChecker::new(robot, spheres, world, acm).unwrap()),
        vec![1.0, 0.0],
        vec![-1.0, 0.0],
    )
}

#[test]
fn unsolvable_problem_stops_at_the_deadline() {
    let _one = serial();
    let (checker, start, goal) = walled_planar();
    let problem = Problem::new(checker, start, goal);
    for planner in PLANNERS {
        let limit = Duration::from_millis(300);
        let t = Instant::now();
        let sol = planner_by_name(planner, 1)
            .unwrap()
            .solve(&problem, &Stop::after(limit))
            .unwrap();
        let took = t.elapsed();
        assert!(sol.path.is_none());
        assert_eq!(sol.termination, Termination::Timeout);
        assert!(sol.stats.iterations > 100);
        // Not a timing benchmark: the bound only tells "stops at the
        // deadline" from "runs on"; it is loose because machines are
        // shared (63 ms late was seen with a fuzz run and two builds on
        // two cores).
        let late = took.as_secs_f64() - limit.as_secs_f64();
        assert!(
            (-0.005..=0.25).contains(&late),
            "{planner}: stopped {late} s off the deadline"
        );
    }
}

#[test]
fn bad_problems_are_typed_errors() {
    let _one = serial();
    let s = setup("panda_table");
    let q = &s.scene.queries[0];
    let p = planner_by_name("rrt-connect", 1).unwrap();
    let stop = Stop::after(Duration::from_secs(1));
    let solve = |start: Vec<f64>, goal: Vec<f64>| {
        p.solve(&Problem::new(s.checker.clone(), start, goal), &stop)
    };
    assert!(matches!(
        solve(vec![0.0; 6], q.goal.clone()),
        Err(Error::WrongJointCount {
            expected: 7,
            got: 6
        })
    ));
    let mut nan = q.start.clone();
    nan[1] = f64::NAN;
    assert!(matches!(
        solve(nan, q.goal.clone()),
        Err(Error::NonFiniteJoint { .. })
    ));
    let mut out = q.goal.clone();
    out[3] = 0.5; // joint 4 upper limit is -0.0698
    match solve(q.start.clone(), out) {
        Err(Error::OutOfLimits { which, joint, .. }) => {
            assert_eq!((which, joint.as_str()), ("goal", "panda_joint4"))
        }
        other => panic!("{other:?}"),
    }
    // Start reaching into the table.
    let into_table = vec![0.0, 1.2, 0.0, -0.5, 0.0, 1.8, 0.785];
    match solve(into_table, q.goal.clone()) {
        Err(Error::InCollision { which, contacts }) => {
            assert_eq!(which, "start");
            assert!(contacts.contains(" <-> "), "{contacts}");
        }
        other => panic!("{other:?}"),
    }
    match planner_by_name("rrt-sharp", 1) {
        Err(e @ Error::UnknownName { .. }) => {
            let m = e.to_string();
            assert!(m.contains("unknown planner 'rrt-sharp'"), "{m}");
            assert!(m.contains("(did you mean 'rrt-star'?)"), "{m}");
        }
        other => panic!("{:?}", other.err()),
    }
}

#[test]
fn another_thread_can_cancel() {
    let _one = serial();
    let (checker, start, goal) = walled_planar();
    let problem = Problem::new(checker, start, goal);
    for planner in PLANNERS {
        let flag = Arc::new(AtomicBool::new(false));
        let stop = Stop::after(Duration::from_secs(30)).with_cancel(flag.clone());
        let setter = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(50));
            flag.store(true, std::sync::atomic::Ordering::Relaxed);
        });
        let t = Instant::now();
        let sol = planner_by_name(planner, 1)
            .unwrap()
            .solve(&problem, &stop)
            .unwrap();
        setter.join().unwrap();
        assert_eq!(sol.termination, Termination::Cancelled);
        assert!(t.elapsed() < Duration::from_secs(2));
    }
    // An iteration cap stops too.
    let sol = planner_by_name("rrt", 1)
        .unwrap()
        .solve(&problem, &Stop::iterations(500))
        .unwrap();
    assert_eq!(
        (sol.termination, sol.stats.iterations),
        (Termination::IterationLimit, 500)
    );
}

#[test]
fn smoothing_cuts_corners_and_stays_valid() {
    use armplan::path::{max_turn, smooth_chaikin};
    let s = setup("panda_narrow");
    let q = &s.scene.queries[0];
    let dense = Arc::new(certified_checker(&s.checker));
    let problem = Problem::new(s.checker.clone(), q.start.clone(), q.goal.clone());
    let raw = planner_by_name("rrt-connect", 2)
        .unwrap()
        .solve(&problem, &Stop::after(Duration::from_secs(2)))
        .unwrap()
        .path
        .unwrap();
    let path = postprocess(
        &s.checker,
        &dense,
        &problem.space,
        &raw,
        0,
        2,
        &Stop::after(Duration::from_secs(2)),
    )
    .unwrap();
    let smooth = smooth_chaikin(&dense, &problem.space, &path, 3);
    assert_eq!(first_invalid_segment(&dense, &smooth), None);
    assert!(path_certified(&s.checker, &smooth));
    assert_eq!((smooth.first(), smooth.last()), (path.first(), path.last()));
    // The narrow passage leaves corners to cut (a straight path would make
    // the claims below vacuous).
    assert!(path.len() >= 3, "{} waypoints", path.len());
    assert!(smooth.len() > path.len());
    assert!(
        max_turn(&smooth) < max_turn(&path),
        "{} !< {}",
        max_turn(&smooth),
        max_turn(&path)
    );
}

/// RRT-Connect's optional growth settings (Halton samples, dynamic domain,
/// tree balance, each alone and together) solve every bundled query on
/// most seeds with valid waypoints and edges, exact endpoints, and the same
/// path for the same seed; the goal-set form (one goal tree rooted at
/// several goals) likewise.
#[test]
fn rrt_connect_growth_settings_solve_and_repeat() {
    use armplan::collision::MotionChecker;
    use armplan::planners::{DynamicDomain, Goal, Planner, RrtConnect, RrtConnectSettings};
    use armplan::space::Sampling;
    let _one = serial();
    let variants = [
        (Sampling::Halton, None, None),
        (Sampling::Uniform, Some(DynamicDomain::default()), None),
        (Sampling::Uniform, None, Some(0.5)),
        (Sampling::Halton, Some(DynamicDomain::default()), Some(0.0)),
    ];
    for name in SCENES {
        let s = setup(name);
        for query in &s.scene.queries {
            for &(sampling, dynamic_domain, balance) in &variants {
                let planner = |seed| {
                    RrtConnect::new(RrtConnectSettings {
                        seed,
                        sampling,
                        dynamic_domain,
                        balance,
                        try_direct: false,
                        ..Default::default()
                    })
                };
                let problem =
                    Problem::new(s.checker.clone(), query.start.clone(), query.goal.clone());
                let stop = || Stop::after(Duration::from_secs(2));
                let what = format!(
                    "{name}/{} {sampling:?} {dynamic_domain:?} {balance:?}",
                    query.name
                );
                let mut solved = 0;
                for seed in 0..10 {
                    let Some(path) = planner(seed).solve(&problem, &stop()).unwrap().path else {
                        continue;
                    };
                    solved += 1;
                    assert_eq!(path.first(), Some(&query.start), "{what}");
                    assert_eq!(path.last(), Some(&query.goal), "{what}");
                    assert!(path.iter().all(|q| problem.space.contains(q)), "{what}");
                    assert!(path.iter().all(|q| s.checker.is_valid_f64(q)), "{what}");
                    assert!(
                        path.windows(2)
                            .all(|w| s.checker.is_motion_valid(&w[0], &w[1])),
                        "{what} seed {seed}: edges"
                    );
                    if seed < 2 {
                        let again = planner(seed).solve(&problem, &stop()).unwrap().path;
                        assert_eq!(again.as_ref(), Some(&path), "{what} seed {seed}: repeat");
                    }
                }
                assert!(solved >= 9, "{what}: {solved}/10");
                // Every query's goal of the scene: the plan ends exactly at one.
                let goals: Vec<Vec<f64>> = s.scene.queries.iter().map(|q| q.goal.clone()).collect();
                let r = planner(1)
                    .solve_goal(&problem, &Goal::Set(goals.clone()), &stop())
                    .unwrap();
                if let Some(path) = r.solution.path {
                    assert!(goals.contains(path.last().unwrap()), "{what}: goal set");
                    assert!(path
                        .windows(2)
                        .all(|w| s.checker.is_motion_valid(&w[0], &w[1])));
                }
            }
        }
    }
}
