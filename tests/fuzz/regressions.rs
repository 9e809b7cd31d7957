//! Regression tests for the defects the fuzzing harness found (issue #15):
//! every input under `tests/fuzz_regressions/inputs/<target>/` once made its
//! loader panic or break a property; each must now end in a typed error or
//! a model whose invariants hold (the same property `tests/fuzz` checks).
//! A file named `<ctx>--<what>.<ext>` runs against context `<ctx>` (the
//! robot a sphere file or request is for).

use std::path::Path;

use armplan::collision::{Obstacle, ObstacleShape, World};

use crate::{common, engine, targets};

fn inputs() -> std::path::PathBuf {
    Path::new(targets::ROOT).join("tests/fuzz_regressions/inputs")
}

/// Every saved input of every target: no panic, a typed error or a valid model.
#[test]
fn saved_inputs_hold_their_property() {
    // The targets check their models against robots of the shared data.
    let Some(_) = common::data("") else { return };
    let mut checked = 0;
    let mut bad = Vec::new();
    let mut dirs: Vec<_> = std::fs::read_dir(inputs())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    dirs.sort();
    for dir in dirs {
        let name = dir.file_name().unwrap().to_str().unwrap().to_string();
        let t = targets::target(&name);
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        files.sort();
        for f in files {
            let stem = f.file_stem().unwrap().to_str().unwrap();
            let ctx = stem.split_once("--").map_or("", |(c, _)| c);
            // The targets take `'static` extensions and contexts.
            let ext: &'static str = f.extension().unwrap().to_str().unwrap().to_string().leak();
            let ctx: &'static str = ctx.to_string().leak();
            let bytes = std::fs::read(&f).unwrap();
            let v = engine::execute(&t, &bytes, ext, ctx);
            if v.is_err() {
                bad.push(format!("{}: {v:?}", f.display()));
            }
            checked += 1;
        }
    }
    for name in targets::TARGETS {
        targets::remove_temp(name);
    }
    assert!(checked > 0, "no saved inputs");
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// A size of `-0.0` passes the `>= 0` checks; parry asserts sign-positive
/// sizes, so a cylinder or capsule of radius or length `-0` used to panic
/// in `World::new` (found in a scene file and a MoveIt scene).
#[test]
fn negative_zero_sizes_build_a_world() {
    let pose = nalgebra::Isometry3::translation(0.5, 0.0, 0.3);
    for shape in [
        ObstacleShape::Cylinder {
            radius: -0.0,
            length: 0.2,
        },
        ObstacleShape::Cylinder {
            radius: 0.1,
            length: -0.0,
        },
        ObstacleShape::Capsule {
            radius: -0.0,
            length: -0.0,
        },
        ObstacleShape::Cuboid {
            size: [-0.0, 0.1, 0.1],
        },
        ObstacleShape::Sphere { radius: -0.0 },
    ] {
        let w = World::new(vec![Obstacle::new("o", pose, shape.clone())], "<test>");
        assert!(w.is_ok(), "{shape:?}: {w:?}");
    }
}

/// The same for robot link geometry: a URDF cylinder of radius `-0` used to
/// panic when the exact checker built its parry shapes.
#[test]
fn negative_zero_link_sizes_build_an_exact_checker() {
    use armplan::collision::{AllowedCollisionMatrix, ExactChecker};
    for geometry in [
        "<cylinder radius='-0' length='0.2'/>",
        "<cylinder radius='0.1' length='-0.0'/>",
        "<box size='-0 0.1 0.1'/>",
        "<sphere radius='-0'/>",
    ] {
        let urdf = format!(
            "<robot name='t'><link name='a'/><link name='b'><collision><geometry>{geometry}</geometry></collision></link>\
             <joint name='j' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>"
        );
        let robot = std::sync::Arc::new(armplan::Robot::from_urdf_str(&urdf, ".").unwrap());
        let acm = AllowedCollisionMatrix::adjacent(&robot, |_| true);
        let exact = ExactChecker::new(robot, std::sync::Arc::new(World::empty()), acm);
        assert!(exact.is_ok(), "{geometry}: {exact:?}");
    }
}

/// A MotionPlanRequest holding a joint off the group (a YuMi gripper) at
/// 1e308 m used to load, and every link pose beyond it was infinite: start
/// and goal positions are now held to the ±1e4 range cap, and so are
/// `Robot::with_held_positions`' values.
#[test]
fn held_positions_beyond_the_range_cap_are_refused() {
    // scenes/yumi_shelf.toml reads YuMi from ../shared.
    let Some(_) = common::data("") else { return };
    let f = Path::new(targets::ROOT)
        .join("tests/fuzz_regressions/inputs/moveit_request/yumi--held_finger_1e308.yaml");
    let setup = armplan::scene::Setup::load(
        Path::new(targets::ROOT).join("scenes/yumi_shelf.toml"),
        &armplan::scene::SetupOptions {
            acm_samples: 0,
            ..Default::default()
        },
    )
    .unwrap();
    match armplan::scene::moveit::load_motion_plan_request(&f, &setup.robot) {
        Err(armplan::Error::OutOfRange { field, value, .. }) => {
            assert!(field.contains("gripper_r_joint"), "{field}");
            assert_eq!(value, 1e308);
        }
        other => panic!("{other:?}"),
    }
    let r = setup
        .robot
        .as_ref()
        .clone()
        .with_held_positions(&[("gripper_r_joint".into(), 2e4)]);
    assert!(
        matches!(r, Err(armplan::Error::InvalidArgument { .. })),
        "{r:?}"
    );
}
