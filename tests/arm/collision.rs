//! Collision checking: known answers, limits, edges, ACM/SRDF, exact checker,
//! point clouds, bad scene input.

use crate::common;

use std::f64::consts::FRAC_PI_2;
use std::path::PathBuf;
use std::sync::Arc;

use armplan::collision::world::{Obstacle, ObstacleShape};
use armplan::collision::{
    AllowedCollisionMatrix, CollisionChecker, Contact, ExactChecker, MotionChecker, StateChecker,
    World,
};
use armplan::math::pose_rpy;
use armplan::robot::generate::{generate_arm, ArmKind, ArmSpec};
use armplan::robot::{Sphere, SphereModel};
use armplan::scene::{moveit, Scene, Setup, SetupOptions};
use armplan::space::{ConfigSpace, JointSpace};
use armplan::{Error, Robot};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn tmp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("armplan-coll-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// `n` configurations of `robot` drawn by its joint space's sampler.
fn samples(robot: &Robot, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let space = JointSpace::of_robot(robot);
    let mut rng = common::rng(seed);
    (0..n)
        .map(|_| {
            let mut q = vec![0.0; space.dim()];
            space.sample(&mut rng, &mut q);
            q
        })
        .collect()
}

/// A planar 2-link arm (links along x, 0.5 m each) with one sphere per half link.
fn planar() -> (Arc<Robot>, SphereModel) {
    let text = generate_arm(&ArmSpec {
        dof: 2,
        kind: ArmKind::Planar,
        reach: 1.0,
    })
    .unwrap();
    let robot = Arc::new(Robot::from_urdf_str(&text, ".").unwrap());
    let mut per_link = vec![Vec::new(); robot.links().len()];
    for l in ["link1", "link2"] {
        let i = robot.link_index(l).unwrap();
        per_link[i] = vec![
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
    (robot, SphereModel::from_link_spheres(&per_link))
}

fn ball(name: &str, at: [f64; 3], r: f64) -> Obstacle {
    Obstacle::new(
        name,
        pose_rpy(at, [0.0; 3]),
        ObstacleShape::Sphere { radius: r },
    )
}

fn checker(world: Vec<Obstacle>) -> CollisionChecker {
    let (robot, spheres) = planar();
    let acm = AllowedCollisionMatrix::adjacent(&robot, |l| !spheres.ranges[l].is_empty());
    CollisionChecker::new(
        robot,
        spheres,
        Arc::new(World::new(world, "<test>").unwrap()),
        acm,
    )
    .unwrap()
}

#[test]
fn known_answers_on_a_planar_arm() {
    // Arm along +x at height 0.1; a ball at (0.9, 0, 0.1) touches link2 at q = 0.
    let c = checker(vec![ball("ball", [0.9, 0.0, 0.1], 0.05)]);
    assert!(!c.is_valid(&[0.0, 0.0]));
    assert_eq!(
        c.contacts(&[0.0, 0.0]).unwrap(),
        [Contact::World {
            link: "link2".into(),
            obstacle: "ball".into()
        }]
    );
    // Swing the arm to +y: free.
    assert!(c.is_valid(&[FRAC_PI_2, 0.0]));
    // Outside limits (planar arms: ±2.6 rad), NaN and the wrong length are invalid.
    assert!(!c.is_valid(&[2.7, 0.0]));
    assert!(!c.is_valid(&[f64::NAN, 0.0]));
    assert!(!c.is_valid(&[0.0]));
    assert!(matches!(
        c.check(&[0.0]),
        Err(Error::WrongJointCount {
            expected: 2,
            got: 1
        })
    ));
    assert!(matches!(
        c.check(&[f64::NAN, 0.0]),
        Err(Error::NonFiniteJoint { .. })
    ));
    assert_eq!(c.limit_violations(&[2.7, 0.0]).unwrap()[0].0, "joint1");
    assert!(c.validity_checks() >= 5);
}

#[test]
fn self_collision_and_acm() {
    let c = checker(vec![]);
    // Folding link2 back onto link1 is a self-collision only if they are not adjacent:
    // they are adjacent (link2's parent is link1), so it is allowed.
    assert!(c.is_valid(&[0.0, 2.5]));
    let (robot, spheres) = planar();
    let none = AllowedCollisionMatrix::none(robot.links().len());
    let strict =
        CollisionChecker::new(robot.clone(), spheres, Arc::new(World::empty()), none).unwrap();
    assert!(!strict.is_valid(&[0.0, 2.5]));
    assert_eq!(
        strict.contacts(&[0.0, 2.5]).unwrap(),
        [Contact::SelfCollision {
            a: "link1".into(),
            b: "link2".into()
        }]
    );
}

#[test]
fn edges_check_far_end_in_the_first_group_then_bisect() {
    let c = checker(vec![ball("ball", [0.0, 0.9, 0.1], 0.05)]);
    // 0 -> pi/2 sweeps link2 through the ball at +y: invalid; the end itself is in collision too.
    let before = c.validity_checks();
    assert!(!c.is_motion_valid(&[0.0, 0.0], &[FRAC_PI_2, 0.0]));
    // The far end rides in the first 8-lane group, with the coarsest
    // interior states: found colliding by that one group, nothing after it.
    assert_eq!(
        c.validity_checks() - before,
        8,
        "far end in the first group"
    );
    // 0 -> -pi/2 is free: every interior state at 0.02 rad was tested.
    let before = c.validity_checks();
    assert!(c.is_motion_valid(&[0.0, 0.0], &[-FRAC_PI_2, 0.0]));
    let n = (FRAC_PI_2 / 0.02).ceil() as u64;
    assert_eq!(c.validity_checks() - before, n);
    // Ball sitting mid-sweep (at 45 degrees) with free ends: caught by bisection.
    let c = checker(vec![ball("ball", [0.6364, 0.6364, 0.1], 0.03)]);
    let (a, b) = ([0.0, 0.0], [FRAC_PI_2, 0.0]);
    assert!(c.is_valid(&a) && c.is_valid(&b));
    let (before, motions) = (c.validity_checks(), c.motion_checks());
    assert!(!c.is_motion_valid(&a, &b));
    let tested = c.validity_checks() - before;
    assert_eq!(c.motion_checks() - motions, 1);
    // The first colliding state from `a`, at the same resolution: where a
    // linear sweep would stop.
    let n = (FRAC_PI_2 / 0.02).ceil() as u64;
    let first = (1..n)
        .find(|&k| !c.is_valid(&[FRAC_PI_2 * k as f64 / n as f64, 0.0]))
        .expect("the ball blocks the sweep");
    assert!(first > 30, "the ball is mid-sweep: state {first} of {n}");
    // Far end, then the coarse states first, 8 at a time: the midpoint is in
    // the first group of 8, so the verdict comes after at most 1 + 8 states.
    assert!(
        tested <= 9 && tested < first,
        "{tested} states tested, a linear sweep needs {first}"
    );
}

#[test]
fn sampling_is_deterministic_for_a_seed() {
    let (robot, _) = planar();
    let space = JointSpace::of_robot(&robot);
    let draw = |seed| {
        let mut rng = common::rng(seed);
        let mut out = vec![0.0; 20];
        for q in out.chunks_mut(2) {
            space.sample(&mut rng, q);
        }
        out
    };
    assert_eq!(draw(3), draw(3));
    assert_ne!(draw(3), draw(4));
    assert!(draw(3).chunks(2).all(|q| space.contains(q)));
    let c = checker(vec![]);
    assert_eq!(c.sample_acm(500, 9), c.sample_acm(500, 9));
}

#[test]
fn srdf_and_scene_acm_are_honoured() {
    let Some(mbm) = common::data("benchmarks/mbm/panda") else {
        return;
    };
    let urdf = PathBuf::from(format!("{mbm}/panda_spherized.urdf"));
    let scene = Scene::load(format!("{mbm}/problems/box_panda/scene0001.yaml")).unwrap();
    let bare = Setup::new(
        Scene {
            allowed: vec![],
            ..scene.clone()
        },
        &SetupOptions {
            robot: Some(urdf.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    let with_srdf = Setup::new(
        Scene {
            allowed: vec![],
            ..scene.clone()
        },
        &SetupOptions {
            robot: Some(urdf.clone()),
            srdf: Some(format!("{mbm}/panda.srdf").into()),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(with_srdf.checker.self_pairs().len() < bare.checker.self_pairs().len());
    let l = |n: &str| bare.robot.link_index(n).unwrap();
    assert!(!bare.acm.is_allowed(l("panda_link0"), l("panda_link2")));
    assert!(with_srdf.acm.is_allowed(l("panda_link0"), l("panda_link2")));
    // The scene's own allowed_collision_matrix allows hand–link3 (not hand–link5).
    let scene_acm = Setup::new(
        scene,
        &SetupOptions {
            robot: Some(urdf),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(scene_acm.acm.is_allowed(l("panda_hand"), l("panda_link3")));
    assert!(!scene_acm.acm.is_allowed(l("panda_hand"), l("panda_link5")));
    assert!(!bare.acm.is_allowed(l("panda_hand"), l("panda_link3")));
    // A malformed SRDF is an error.
    let bad = tmp(
        "bad.srdf",
        "<robot><disable_collisions link1=\"a\"/></robot>",
    );
    let mut acm = AllowedCollisionMatrix::none(bare.robot.links().len());
    assert!(matches!(
        acm.merge_srdf_file(&bare.robot, &bad),
        Err(Error::Format { .. })
    ));
}

#[test]
fn exact_checker_on_shipped_primitives_and_vendor_meshes() {
    let Some(shared) = common::data("") else {
        return;
    };
    let robot = Arc::new(Robot::from_urdf_file(format!("{ROOT}/robots/panda/panda.urdf")).unwrap());
    let table = Obstacle::new(
        "table",
        pose_rpy([0.5, 0.0, 0.3], [0.0; 3]),
        ObstacleShape::Cuboid {
            size: [0.4, 0.8, 0.04],
        },
    );
    let world = Arc::new(World::new(vec![table], "<test>").unwrap());
    // The vendor SRDF's pairs (same link names) on top of adjacency.
    let srdf = PathBuf::from(format!("{shared}/robots/panda/panda.srdf"));
    let mut acm =
        AllowedCollisionMatrix::adjacent(&robot, |l| !robot.links()[l].collision.is_empty());
    acm.merge_srdf_file(&robot, &srdf).unwrap();
    let exact = ExactChecker::new(robot.clone(), world.clone(), acm.clone()).unwrap();
    // Ready pose: hand above the table (hand at z ≈ 0.48), no contact.
    let ready = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    assert!(
        exact.is_collision_free(&ready).unwrap(),
        "{:?}",
        exact.contacts(&ready)
    );
    // Reaching down into the table top.
    let down = [0.0, 0.9, 0.0, -1.2, 0.0, 2.0, 0.785];
    let contacts = exact.contacts(&down).unwrap();
    assert!(
        contacts
            .iter()
            .any(|c| matches!(c, Contact::World { obstacle, .. } if obstacle == "table")),
        "{contacts:?}"
    );
    // Vendor meshes load (resolved relative to the URDF) and work the same way.
    let vendor = Arc::new(
        Robot::from_urdf_file_with(
            format!("{shared}/robots/panda/panda.urdf"),
            &armplan::ChainSpec::to_tip("panda_hand"),
        )
        .unwrap(),
    );
    let mut vacm =
        AllowedCollisionMatrix::adjacent(&vendor, |l| !vendor.links()[l].collision.is_empty());
    vacm.merge_srdf_file(&vendor, &srdf).unwrap();
    let vexact = ExactChecker::new(vendor, world, vacm).unwrap();
    assert!(vexact.is_collision_free(&ready).unwrap());
    assert!(!vexact.is_collision_free(&down).unwrap());
}

#[test]
fn point_cloud_obstacles() {
    use rand::RngExt;
    let mut rng = common::rng(5);
    let pts: Vec<[f32; 3]> = (0..20_000)
        .map(|_| {
            [
                rng.random_range(0.3f32..0.7),
                rng.random_range(-0.2f32..0.2),
                rng.random_range(0.0f32..0.02),
            ]
        })
        .collect();
    let cloud = Obstacle::new(
        "cloud",
        pose_rpy([0.0; 3], [0.0; 3]),
        ObstacleShape::Points {
            points: Arc::new(pts.clone()),
            radius: 0.005,
        },
    );
    let c = checker(vec![cloud]);
    let spheres = c.spheres().clone();
    let (mut hits, mut misses) = (0, 0);
    for _ in 0..300 {
        let q = [rng.random_range(-2.6..2.6), rng.random_range(-2.6..2.6)];
        let ws = c.world_spheres(&q).unwrap();
        let brute = ws.iter().any(|(_, p, r)| {
            pts.iter().any(|x| {
                let d =
                    ((x[0] - p[0]).powi(2) + (x[1] - p[1]).powi(2) + (x[2] - p[2]).powi(2)).sqrt();
                d <= r + 0.005
            })
        });
        let self_ok = c
            .contacts(&q)
            .unwrap()
            .iter()
            .all(|k| matches!(k, Contact::World { .. }));
        if self_ok {
            assert_eq!(!c.is_valid(&q), brute, "q {q:?}");
            if brute {
                hits += 1;
            } else {
                misses += 1;
            }
        }
    }
    // Both answers were compared: a checker blind to point clouds fails.
    assert!(
        hits > 10 && misses > 10,
        "{hits} in the cloud, {misses} clear"
    );
    assert_eq!(spheres.len(), 4);
}

fn scene_error(body: &str) -> Error {
    let p = tmp("s.toml", body);
    Scene::load(&p)
        .map(|_| ())
        .and_then(|_| {
            let s = Scene::load(&p)?;
            World::new(s.obstacles, "s.toml").map(|_| ())
        })
        .unwrap_err()
}

#[test]
fn bad_scene_input() {
    let Some(mbm) = common::data("benchmarks/mbm/panda") else {
        return;
    };
    let e = scene_error("[[obstacles]]\nname = \"x\"\nshape = \"cone\"\nradius = 1.0\n");
    assert!(
        matches!(&e, Error::InvalidObstacle { obstacle, message, .. } if obstacle == "x" && message.contains("cone")),
        "{e}"
    );
    let e = scene_error("[[obstacles]]\nname = \"b\"\nshape = \"sphere\"\nradius = -0.1\n");
    assert!(
        matches!(&e, Error::InvalidObstacle { message, .. } if message.contains("-0.1")),
        "{e}"
    );
    let e =
        scene_error("[[obstacles]]\nname = \"c\"\nshape = \"cuboid\"\nsize = [1.0, -2.0, 1.0]\n");
    assert!(matches!(&e, Error::InvalidObstacle { .. }), "{e}");
    let e = scene_error("[[obstacles]]\nname = \"m\"\nshape = \"mesh\"\nfile = \"no_such.stl\"\n");
    assert!(matches!(&e, Error::Io { .. }), "{e}");
    let malformed = format!("{ROOT}/tests/data/malformed.stl");
    let e = scene_error(&format!(
        "[[obstacles]]\nname = \"m\"\nshape = \"mesh\"\nfile = \"{malformed}\"\n"
    ));
    assert!(matches!(&e, Error::Format { .. }), "{e}");
    let e = scene_error("[[obstacles]]\nname = \"c\"\nshape = \"cylinder\"\nradius = 0.1\n");
    assert!(
        matches!(&e, Error::InvalidObstacle { message, .. } if message.contains("length")),
        "{e}"
    );
    let e = scene_error("obstacles = 3\n");
    assert!(matches!(&e, Error::Format { .. }), "{e}");
    // MoveIt: a start state naming a joint the robot lacks is read (the
    // name is reported in `ignored`), a goal naming one is an error.
    let robot = Robot::from_urdf_file(format!("{mbm}/panda_spherized.urdf")).unwrap();
    let joints: Vec<String> = robot.joint_names();
    let list = joints.join(", ");
    let zeros = vec!["0"; joints.len()].join(", ");
    let goal: String = joints
        .iter()
        .map(|j| format!("      - {{joint_name: {j}, position: 0}}\n"))
        .collect();
    let req = tmp(
        "req.yaml",
        &format!("start_state:\n  joint_state:\n    name: [{list}, elbow_of_doom]\n    position: [{zeros}, 0]\ngoal_constraints:\n  - joint_constraints:\n{goal}"),
    );
    let r = moveit::load_motion_plan_request(&req, &robot).unwrap();
    assert_eq!(r.ignored, vec!["elbow_of_doom".to_string()]);
    let req = tmp(
        "req2.yaml",
        &format!("start_state:\n  joint_state:\n    name: [{list}]\n    position: [{zeros}]\ngoal_constraints:\n  - joint_constraints:\n{goal}      - {{joint_name: elbow_of_doom, position: 0}}\n"),
    );
    match moveit::load_motion_plan_request(&req, &robot) {
        Err(Error::GroupJointMismatch { extra, missing, .. }) => {
            assert_eq!(extra, vec!["elbow_of_doom".to_string()]);
            assert!(missing.is_empty());
        }
        other => panic!("{other:?}"),
    }
    // A MoveIt scene with a cone.
    let scene = tmp(
        "cone.yaml",
        "world:\n  collision_objects:\n    - id: c\n      primitives:\n        - {type: cone, dimensions: [1, 1]}\n      primitive_poses:\n        - {position: [0, 0, 0], orientation: [0, 0, 0, 1]}\n",
    );
    assert!(matches!(
        Scene::load(&scene),
        Err(Error::InvalidObstacle { .. })
    ));
}

#[test]
fn moveit_scene_poses_compose() {
    // Object pose (translate x by 1, yaw 90°) ∘ primitive pose (translate x by 0.5) = (1, 0.5, 0).
    let scene = tmp(
        "pose.yaml",
        "world:\n  collision_objects:\n    - id: o\n      pose: {position: [1, 0, 0], orientation: [0, 0, 0.7071067811865476, 0.7071067811865476]}\n      primitives:\n        - {type: box, dimensions: [0.1, 0.2, 0.3]}\n      primitive_poses:\n        - {position: [0.5, 0, 0], orientation: [0, 0, 0, 1]}\n",
    );
    let s = Scene::load(&scene).unwrap();
    let t = s.obstacles[0].pose.translation.vector;
    assert!((t - nalgebra::Vector3::new(1.0, 0.5, 0.0)).norm() < 1e-12);
}

#[test]
fn sphere_padding_grows_every_radius_and_is_validated() {
    let text = std::fs::read_to_string(format!("{ROOT}/scenes/panda_table.toml")).unwrap();
    let dir = format!("{ROOT}/scenes");
    let write = |name: &str, body: String| {
        let p = PathBuf::from(&dir).join(name);
        std::fs::write(&p, body).unwrap();
        p
    };
    let none = write(
        ".pad0.toml",
        text.replace("sphere_padding = 0.002", "sphere_padding = 0.0"),
    );
    let bad = write(
        ".padbad.toml",
        text.replace("sphere_padding = 0.002", "sphere_padding = -0.01"),
    );
    let padded = Setup::load(format!("{dir}/panda_table.toml"), &SetupOptions::default()).unwrap();
    let plain = Setup::load(&none, &SetupOptions::default()).unwrap();
    let (a, b) = (padded.checker.spheres(), plain.checker.spheres());
    assert_eq!(a.len(), b.len());
    for (x, y) in a.r.iter().zip(&b.r) {
        assert!((x - y - 0.002).abs() < 1e-6, "{x} vs {y}");
    }
    let e = Setup::load(&bad, &SetupOptions::default()).unwrap_err();
    assert!(e.to_string().contains("sphere_padding"), "{e}");
    let _ = std::fs::remove_file(none);
    let _ = std::fs::remove_file(bad);
}

#[test]
fn clearance_checker_demands_the_margin_from_obstacles() {
    // A ball beyond the arm's tip at q = 0, some centimetres clear of it.
    let c = checker(vec![ball("ball", [1.2, 0.0, 0.1], 0.05)]);
    let q = [0.0, 0.0];
    assert!(c.is_valid(&q));
    let gap = c
        .world_spheres(&q)
        .unwrap()
        .iter()
        .map(|&(_, p, r)| {
            let d =
                ((p[0] as f64 - 1.2).powi(2) + (p[1] as f64).powi(2) + (p[2] as f64 - 0.1).powi(2))
                    .sqrt();
            d - r as f64 - 0.05
        })
        .fold(f64::INFINITY, f64::min);
    assert!(gap > 0.01 && gap < 0.5, "gap {gap}");
    let near = c.with_clearance(0.9 * gap).unwrap();
    let far = c.with_clearance(1.1 * gap).unwrap();
    assert!(near.is_valid(&q), "clearance {} < gap {gap}", 0.9 * gap);
    assert!(!far.is_valid(&q), "clearance {} > gap {gap}", 1.1 * gap);
    // Swung away from the ball, both pass; the plain checker is unchanged.
    assert!(far.is_valid(&[FRAC_PI_2, 0.0]));
    assert!(c.is_valid(&q));
    // The same margin again shares the model built first; another builds its own.
    assert!(!c.with_clearance(1.1 * gap).unwrap().is_valid(&q));
    assert!(c.with_clearance(0.9 * gap).unwrap().is_valid(&q));
    // Zero is the checker itself; negative and non-finite margins are errors.
    assert!(c.with_clearance(0.0).unwrap().is_valid(&q));
    for bad in [-0.01, f64::NAN, f64::INFINITY] {
        let e = c.with_clearance(bad).unwrap_err();
        assert!(matches!(e, Error::InvalidArgument { .. }), "{e}");
        assert!(e.to_string().contains("clearance"), "{e}");
    }
}

#[test]
fn clearance_checker_keeps_twice_the_margin_between_moving_links() {
    // One sphere per link, each 0.3 m along it.
    let (robot, _) = planar();
    let mut per_link = vec![Vec::new(); robot.links().len()];
    for l in ["link1", "link2"] {
        per_link[robot.link_index(l).unwrap()] = vec![Sphere {
            center: [0.3, 0.0, 0.0],
            radius: 0.07,
        }];
    }
    let spheres = SphereModel::from_link_spheres(&per_link);
    let none = AllowedCollisionMatrix::none(robot.links().len());
    let strict = CollisionChecker::new(robot, spheres, Arc::new(World::empty()), none).unwrap();
    // Fold link2 back over link1 until the two links' spheres are about to touch.
    let gap_at = |q2: f64| {
        let ws = strict.world_spheres(&[0.0, q2]).unwrap();
        let l1 = ws[0].0;
        let mut g = f64::INFINITY;
        for a in ws.iter().filter(|s| s.0 == l1) {
            for b in ws.iter().filter(|s| s.0 != l1) {
                let d = ((a.1[0] - b.1[0]) as f64)
                    .hypot((a.1[1] - b.1[1]) as f64)
                    .hypot((a.1[2] - b.1[2]) as f64);
                g = g.min(d - (a.2 + b.2) as f64);
            }
        }
        g
    };
    let q2 = (0..=250)
        .map(|k| k as f64 * 0.01)
        .find(|&q2| (0.02..0.05).contains(&gap_at(q2)))
        .expect("a fold with a 2-5 cm gap");
    let gap = gap_at(q2);
    assert!(strict.is_valid(&[0.0, q2]));
    // Both links grow: a margin of a little over half the gap closes it.
    assert!(strict
        .with_clearance(0.45 * gap)
        .unwrap()
        .is_valid(&[0.0, q2]));
    assert!(!strict
        .with_clearance(0.55 * gap)
        .unwrap()
        .is_valid(&[0.0, q2]));
}

/// A link that no planned joint moves is tested against the world once, when
/// the checker is built: touching an obstacle, it makes every configuration
/// invalid in the single, batch and certified checks (and the contact is
/// named); clear of it, the same configurations are valid as before.
#[test]
fn a_link_that_does_not_move_is_tested_against_the_world_once() {
    let s = Setup::load(
        format!("{ROOT}/scenes/panda_table.toml"),
        &SetupOptions::default(),
    )
    .unwrap();
    let robot = s.checker.robot().clone();
    let q0 = s.scene.queries[0].start.clone();
    let (link, centre, _) = s
        .checker
        .world_spheres(&q0)
        .unwrap()
        .into_iter()
        .find(|&(l, _, _)| !robot.link_moves(l))
        .expect("a sphere on a link that does not move");
    let c = centre.map(|v| v as f64);
    let mut touching = s.scene.clone();
    touching.obstacles.push(Obstacle::new(
        "at_the_base",
        pose_rpy(c, [0.0; 3]),
        ObstacleShape::Sphere { radius: 0.005 },
    ));
    let blocked = Setup::new(touching, &SetupOptions::default()).unwrap();
    let qs = samples(&robot, 64, 9);
    let free_before = qs.iter().filter(|q| s.checker.is_valid_f64(q)).count();
    assert!(free_before > 0);
    assert!(qs.iter().all(|q| !blocked.checker.is_valid_f64(q)));
    let flat: Vec<f32> = qs.iter().flatten().map(|&v| v as f32).collect();
    let mut out = vec![true; qs.len()];
    let mut x8 = blocked.checker.scratch_x8();
    blocked.checker.valid_batch32(&flat, &mut out, &mut x8);
    assert!(out.iter().all(|v| !v));
    assert!(!blocked.checker.is_motion_valid(&qs[0], &qs[1]));
    assert!(blocked
        .checker
        .contacts(&q0)
        .unwrap()
        .contains(&Contact::World {
            link: robot.links()[link].name.clone(),
            obstacle: "at_the_base".into(),
        }));
    // The same configurations, the batch and the single check agreeing.
    let mut out = vec![false; qs.len()];
    let mut x8 = s.checker.scratch_x8();
    s.checker.valid_batch32(&flat, &mut out, &mut x8);
    for (q, v) in qs.iter().zip(&out) {
        assert_eq!(*v, s.checker.is_valid_f64(q));
    }
}

/// The padded model of `with_clearance` (built from the checker's own, only
/// the moving links' radii changed) gives the verdicts of a checker built
/// from scratch with the padded spheres: single and batch checks, edges,
/// certification, on a scene whose base link does not move.
#[test]
fn clearance_checker_equals_a_checker_built_from_the_padded_spheres() {
    use armplan::collision::Certification;
    use rand::RngExt;
    let s = Setup::load(
        format!("{ROOT}/scenes/panda_shelf.toml"),
        &SetupOptions::default(),
    )
    .unwrap();
    let robot = s.checker.robot().clone();
    // (3 mm would already bring the bundled Panda's link5 and hand together.)
    let margin = 0.001;
    let moves: Vec<bool> = (0..robot.links().len())
        .map(|l| robot.link_moves(l))
        .collect();
    assert!(moves.iter().any(|m| !m) && moves.iter().any(|&m| m));
    let fresh = CollisionChecker::new(
        robot.clone(),
        s.checker.spheres().padded_links(margin, &moves),
        s.checker.world().clone(),
        s.checker.acm().clone(),
    )
    .unwrap();
    let padded = s.checker.with_clearance(margin).unwrap();
    // Uniform (mostly colliding) and around the queries' ends (mostly free).
    let mut qs = samples(&robot, 100, 4);
    let mut rng = common::rng(4);
    let lim = robot.position_limits();
    let ends = s.scene.queries.iter().flat_map(|q| [&q.start, &q.goal]);
    for e in ends.cycle().take(200) {
        qs.push(
            e.iter()
                .zip(&lim)
                .map(|(&v, &(a, b))| (v + rng.random_range(-0.3..0.3)).clamp(a, b))
                .collect(),
        );
    }
    let mut both = [0usize; 2];
    for q in &qs {
        let v = fresh.is_valid_f64(q);
        assert_eq!(padded.is_valid_f64(q), v);
        both[v as usize] += 1;
    }
    assert!(both[0] > 0 && both[1] > 0, "{both:?}");
    let flat: Vec<f32> = qs.iter().flatten().map(|&v| v as f32).collect();
    let (mut a, mut b) = (vec![false; qs.len()], vec![false; qs.len()]);
    fresh.valid_batch32(&flat, &mut a, &mut fresh.scratch_x8());
    padded.valid_batch32(&flat, &mut b, &mut padded.scratch_x8());
    assert_eq!(a, b);
    for w in qs.windows(2).take(60) {
        assert_eq!(
            padded.is_motion_valid(&w[0], &w[1]),
            fresh.is_motion_valid(&w[0], &w[1])
        );
        let (cp, cf) = (
            padded.certify_motion(&w[0], &w[1]).unwrap(),
            fresh.certify_motion(&w[0], &w[1]).unwrap(),
        );
        assert_eq!(cp, cf);
        assert!(
            cp != Certification::Free || s.checker.certify_motion(&w[0], &w[1]).unwrap().is_free()
        );
    }
}

/// A two-link arm on a 3 m rail (a prismatic joint, then a mimic of it
/// carrying a second arm half as far): links near the base reach a ball of
/// obstacles that the rail's travel grows.
const RAIL_URDF: &str = r#"<robot name="rail">
  <link name="world"/>
  <link name="cart"/><link name="upper"/><link name="fore"/><link name="slave"/>
  <joint name="rail" type="prismatic"><parent link="world"/><child link="cart"/>
    <origin xyz="0 0 0.2"/><axis xyz="1 0 0"/><limit lower="-1.5" upper="1.5" velocity="1" effort="1"/></joint>
  <joint name="shoulder" type="revolute"><parent link="cart"/><child link="upper"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="follow" type="prismatic"><parent link="world"/><child link="slave"/>
    <origin xyz="0 0.6 0.2"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/>
    <mimic joint="rail" multiplier="-0.5" offset="0.1"/></joint>
</robot>"#;

/// Obstacles of every primitive kind scattered over the box `lo`–`hi`.
fn scattered(n: usize, seed: u64, lo: [f64; 3], hi: [f64; 3]) -> Vec<Obstacle> {
    use rand::RngExt;
    let mut rng = common::rng(seed);
    (0..n)
        .map(|i| {
            let at: [f64; 3] = std::array::from_fn(|k| rng.random_range(lo[k]..hi[k]));
            let rpy = [
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
                0.0,
            ];
            let s = rng.random_range(0.02..0.15);
            let shape = match i % 4 {
                0 => ObstacleShape::Sphere { radius: s },
                1 => ObstacleShape::Cuboid {
                    size: [2.0 * s, 0.5 * s, 6.0 * s],
                },
                2 => ObstacleShape::Capsule {
                    radius: 0.3 * s,
                    length: 4.0 * s,
                },
                _ => ObstacleShape::Cylinder {
                    radius: 0.5 * s,
                    length: 5.0 * s,
                },
            };
            Obstacle::new(format!("o{i}"), pose_rpy(at, rpy), shape)
        })
        .collect()
}

/// The coarse pass skips the primitives a link cannot reach from the first
/// joint that moves it (its reach ball, the rail's travel included): the
/// verdicts are those of the complete contact report, in the single and
/// the batch check and for the padded models, on the rail robot and on
/// Panda among scattered obstacles.
#[test]
fn skipping_obstacles_out_of_a_links_reach_keeps_every_verdict() {
    let rail = Arc::new(Robot::from_urdf_str(RAIL_URDF, ".").unwrap());
    let mut per_link = vec![Vec::new(); rail.links().len()];
    let sphere = |x: f64, r: f64| Sphere {
        center: [x, 0.0, 0.0],
        radius: r,
    };
    per_link[rail.link_index("cart").unwrap()] = vec![sphere(0.0, 0.08)];
    per_link[rail.link_index("upper").unwrap()] = vec![sphere(0.1, 0.05), sphere(0.3, 0.05)];
    per_link[rail.link_index("fore").unwrap()] = vec![sphere(0.15, 0.04), sphere(0.35, 0.04)];
    per_link[rail.link_index("slave").unwrap()] = vec![sphere(0.0, 0.1)];
    let spheres = SphereModel::from_link_spheres(&per_link);
    let acm = AllowedCollisionMatrix::adjacent(&rail, |l| !spheres.ranges[l].is_empty());
    // Everywhere, and crowded at the rail's ends, where the cart and the
    // arm are at the edge of their reach.
    let mut rail_world = scattered(80, 21, [-2.5, -1.0, 0.0], [2.5, 1.5, 1.2]);
    for (i, x) in [(24, [1.3, 2.0]), (25, [-2.0, -1.3])] {
        let mut end = scattered(30, i, [x[0], -0.6, 0.0], [x[1], 1.0, 0.8]);
        for (k, o) in end.iter_mut().enumerate() {
            o.name = format!("end{i}_{k}");
        }
        rail_world.extend(end);
    }
    let rail_checker = CollisionChecker::new(
        rail,
        spheres,
        Arc::new(World::new(rail_world, "<test>").unwrap()),
        acm,
    )
    .unwrap();
    let mut scene = Setup::load(
        format!("{ROOT}/scenes/panda_table.toml"),
        &SetupOptions::default(),
    )
    .unwrap()
    .scene;
    scene.obstacles = scattered(20, 22, [-1.2, -1.2, 0.0], [1.2, 1.2, 1.4]);
    let panda = Setup::new(scene, &SetupOptions::default()).unwrap().checker;
    for (name, c) in [("rail", &rail_checker), ("panda", &*panda)] {
        let robot = c.robot().clone();
        let qs = samples(&robot, 600, 23);
        let flat: Vec<f32> = qs.iter().flatten().map(|&v| v as f32).collect();
        for checker in [c.clone(), c.with_clearance(0.003).unwrap()] {
            let mut batch = vec![false; qs.len()];
            checker.valid_batch32(&flat, &mut batch, &mut checker.scratch_x8());
            let mut counts = [0usize; 2];
            for (q, &b) in qs.iter().zip(&batch) {
                let contacts = checker.contacts(q).unwrap();
                let free = contacts.is_empty() && checker.limit_violations(q).unwrap().is_empty();
                assert_eq!(
                    checker.is_valid_f64(q),
                    free,
                    "{name} at {q:?}: {contacts:?}"
                );
                assert_eq!(b, free, "{name} batch at {q:?}");
                let world = contacts.iter().any(|c| matches!(c, Contact::World { .. }));
                counts[world as usize] += 1;
            }
            assert!(counts[0] > 50 && counts[1] > 50, "{name}: {counts:?}");
        }
    }
}

/// A lead screw: a continuous joint drives a prismatic nut (mimic,
/// 0.05 m per radian). Continuous values are not held to ±π, so the nut's
/// travel has no bound and no obstacle is out of its reach: 20 rad puts it
/// 1 m along, in a ball there, in every form of the check.
#[test]
fn a_nut_driven_by_a_continuous_screw_reaches_every_obstacle() {
    let urdf = r#"<robot name="screw">
  <link name="world"/><link name="screw"/><link name="nut"/>
  <joint name="turn" type="continuous"><parent link="world"/><child link="screw"/>
    <origin xyz="0 0 0.5"/><axis xyz="1 0 0"/></joint>
  <joint name="slide" type="prismatic"><parent link="world"/><child link="nut"/>
    <origin xyz="0 0 0.5"/><axis xyz="1 0 0"/><limit lower="-100" upper="100" velocity="1" effort="1"/>
    <mimic joint="turn" multiplier="0.05" offset="0"/></joint>
</robot>"#;
    let robot = Arc::new(Robot::from_urdf_str(urdf, ".").unwrap());
    assert_eq!(robot.dof(), 1);
    let mut per_link = vec![Vec::new(); robot.links().len()];
    per_link[robot.link_index("nut").unwrap()] = vec![Sphere {
        center: [0.0; 3],
        radius: 0.05,
    }];
    let spheres = SphereModel::from_link_spheres(&per_link);
    let acm = AllowedCollisionMatrix::adjacent(&robot, |l| !spheres.ranges[l].is_empty());
    let world = World::new(vec![ball("far", [1.0, 0.0, 0.5], 0.05)], "<test>").unwrap();
    let c = CollisionChecker::new(robot, spheres, Arc::new(world), acm).unwrap();
    assert!(c.is_valid_f64(&[0.0]));
    assert!(!c.contacts(&[20.0]).unwrap().is_empty());
    assert!(!c.is_valid_f64(&[20.0]));
    let mut out = [true; 2];
    c.valid_batch32(&[0.0, 20.0], &mut out, &mut c.scratch_x8());
    assert_eq!(out, [true, false]);
    assert!(!c.is_motion_valid(&[0.0], &[20.0]));
}

/// Vertex reduction within a budget of edge checks: no more checks than
/// allowed, the rest of the path kept as it is once they are spent, every
/// new segment valid, the full reduction with an unlimited budget.
#[test]
fn vertex_reduction_keeps_to_its_budget_of_checks() {
    use armplan::path::{reduce_vertices, reduce_vertices_within};
    let c = checker(vec![ball("b", [0.7, 0.0, 0.1], 0.1)]);
    // Around the ball: elbow bent while the shoulder swings across +x.
    let corners = [[-2.0, 0.0], [-2.0, 2.5], [0.0, 2.5], [2.0, 2.5], [2.0, 0.0]];
    let mut path: Vec<Vec<f64>> = Vec::new();
    for w in corners.windows(2) {
        for k in 0..4 {
            let t = k as f64 / 4.0;
            path.push((0..2).map(|i| w[0][i] + t * (w[1][i] - w[0][i])).collect());
        }
    }
    path.push(corners[4].to_vec());
    assert!(path.windows(2).all(|w| c.is_motion_valid(&w[0], &w[1])));
    assert!(!c.is_motion_valid(&path[0], &path[path.len() - 1]));
    let full = reduce_vertices(&c, &path);
    assert!(full.len() < path.len());
    assert_eq!(reduce_vertices_within(&c, &path, usize::MAX), full);
    assert_eq!(reduce_vertices_within(&c, &path, 0), path);
    for budget in [1, 3, 7, 15] {
        let probe = c.clone();
        let out = reduce_vertices_within(&probe, &path, budget);
        assert!(probe.motion_checks() <= budget as u64, "{budget}");
        assert_eq!((out.first(), out.last()), (path.first(), path.last()));
        assert!(out.windows(2).all(|w| c.is_motion_valid(&w[0], &w[1])));
        // Every kept waypoint is one of the path's, in order.
        let mut at = 0;
        for q in &out {
            at += path[at..]
                .iter()
                .position(|p| p == q)
                .expect("a waypoint of the path");
        }
    }
}
