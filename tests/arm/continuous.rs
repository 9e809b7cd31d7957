//! Continuous joints follow the one rule of the space: straight lines in
//! joint values, unwrapped — the checked edge is the executed motion.

use std::sync::Arc;
use std::time::Duration;

use armplan::collision::{Certification, MotionChecker, StateChecker};
use armplan::path::{certified_checker, path_certified, postprocess, time_parameterize};
use armplan::planners::{planner_by_name, Problem, Stop};
use armplan::scene::{Setup, SetupOptions};
use armplan::space::{ConfigSpace, JointSpace};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The generated planar 3-DoF arm with its first joint continuous, and a
/// box on the −x axis that the straight arm hits when joint 1 is near π.
fn setup() -> Setup {
    let dir = std::env::temp_dir().join(format!("armplan-continuous-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let urdf = std::fs::read_to_string(format!("{ROOT}/robots/gen/planar_3dof.urdf")).unwrap();
    let urdf = urdf.replacen(
        r#"<joint name="joint1" type="revolute">"#,
        r#"<joint name="joint1" type="continuous">"#,
        1,
    );
    assert!(urdf.contains(r#"name="joint1" type="continuous""#));
    std::fs::write(dir.join("planar_continuous.urdf"), urdf).unwrap();
    let scene = format!(
        r#"[robot]
urdf = "planar_continuous.urdf"
spheres = "{ROOT}/robots/gen/planar_3dof.spheres.toml"

[[obstacles]]
name = "block"
shape = "cuboid"
size = [0.25, 0.2, 0.3]
position = [-0.75, 0.0, 0.1]
"#
    );
    std::fs::write(dir.join("scene.toml"), scene).unwrap();
    Setup::load(dir.join("scene.toml"), &SetupOptions::default()).unwrap()
}

#[test]
fn the_space_interpolates_continuous_joints_straight_and_unwrapped() {
    let s = setup();
    let space = JointSpace::of_robot(&s.robot);
    assert_eq!(space.unbounded(), &[true, false, false]);
    let (a, b) = ([2.5, 0.0, 0.0], [3.8, 0.0, 0.0]);
    assert!((space.distance(&a, &b) - 1.3).abs() < 1e-12);
    let mut mid = [0.0; 3];
    space.interpolate(&a, &b, 0.5, &mut mid);
    assert!((mid[0] - 3.15).abs() < 1e-12, "{mid:?}");
    // Beyond ±π is a configuration of a continuous joint, not an error.
    assert!(space.contains(&b));
    assert!(s.checker.check(&b).unwrap());
    assert!(s.checker.check(&[9.0, 0.0, 0.0]).unwrap());
}

#[test]
fn planning_across_pi_checks_what_it_returns() {
    let s = setup();
    let (start, goal) = (vec![2.5, 0.0, 0.0], vec![3.8, 0.0, 0.0]);
    // The straight arm swinging through π hits the block.
    assert!(!s.checker.is_motion_valid(&start, &goal));
    assert_ne!(
        s.checker.certify_motion(&start, &goal).unwrap(),
        Certification::Free
    );
    let certified = Arc::new(certified_checker(&s.checker));
    for name in ["rrt-connect", "rrt", "prm", "lazy-prm"] {
        let problem = Problem::new(s.checker.clone(), start.clone(), goal.clone());
        let sol = planner_by_name(name, 3)
            .unwrap()
            .solve(&problem, &Stop::after(Duration::from_secs(10)))
            .unwrap();
        let raw = sol.path.unwrap_or_else(|| panic!("{name}: no path"));
        let path = postprocess(
            &s.checker,
            &certified,
            &problem.space,
            &raw,
            50,
            3,
            &Stop::after(Duration::from_secs(10)),
        )
        .unwrap();
        assert_eq!(
            (path.first(), path.last()),
            (Some(&start), Some(&goal)),
            "{name}"
        );
        assert!(path_certified(&s.checker, &path), "{name}");
        // The executed motion: the trajectory's samples lie on the checked
        // straight segments, so each is valid.
        let vmax = s.robot.velocity_limits();
        let traj = time_parameterize(&path, &vmax, &[2.0; 3]).unwrap();
        for p in &traj.points {
            assert!(
                s.checker.is_valid(&p.q),
                "{name}: trajectory state {:?}",
                p.q
            );
        }
        // The path moves joint 1 through every value between its ends (no
        // wrap-around jump between waypoints).
        for w in path.windows(2) {
            assert!(
                (w[1][0] - w[0][0]).abs() < std::f64::consts::PI,
                "{name}: {w:?}"
            );
        }
    }
}
