//! Hostile robot, SRDF, scene and request input (issue #15, the loaders of
//! robot/ and scene/): each defect class found by hand gets its regression
//! test here — a typed error naming file, element and value, never a panic,
//! never a silent different answer.

use crate::common;

use std::path::PathBuf;

use armplan::scene::{moveit, Scene, Setup, SetupOptions};
use armplan::{Error, Robot};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn tmp(name: &str, text: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("armplan-hostile-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn panda_urdf() -> String {
    std::fs::read_to_string(format!("{ROOT}/robots/panda/panda.urdf")).unwrap()
}

/// A two-link arm; `joint` is the text of its one joint element.
fn one_joint_urdf(joint: &str) -> String {
    format!(
        "<robot name='t'><link name='a'/><link name='b'><collision><geometry><sphere radius='0.1'/></geometry></collision></link>{joint}</robot>"
    )
}

#[test]
fn srdf_groups_are_read_as_xml() {
    let robot = Robot::from_urdf_file(format!("{ROOT}/robots/panda/panda.urdf")).unwrap();
    let parse = |t: &str| armplan::robot::Srdf::parse(t, "t.srdf");
    // A commented-out group that comes first does not win.
    let s = parse(
        "<robot name='panda'>\n<!-- <group name='arm'><chain base_link='panda_link0' tip_link='panda_link3'/></group> -->\n<group name='arm'><chain base_link='panda_link0' tip_link='panda_link8'/></group></robot>",
    )
    .unwrap();
    assert_eq!(robot.with_group(&s, "arm").unwrap().dof(), 7);
    // A self-closing group is empty: it does not take the next group's chain.
    let s = parse(
        "<robot name='panda'><group name='arm'/><group name='other'><chain base_link='panda_link0' tip_link='panda_link8'/></group></robot>",
    )
    .unwrap();
    let e = robot.with_group(&s, "arm").unwrap_err().to_string();
    assert!(e.contains("group 'arm' has no movable joint"), "{e}");
    // A group the SRDF lacks is an error listing the ones it has.
    match robot.with_group(&s, "panda_arm") {
        Err(Error::UnknownGroup { group, known, .. }) => {
            assert_eq!(group, "panda_arm");
            assert_eq!(known, vec!["arm".to_string(), "other".to_string()]);
        }
        other => panic!("{other:?}"),
    }
    // Not XML, and XML that is not an SRDF.
    for bad in [
        "just some words",
        "<urdf name='x'/>",
        "<robot><group name='a'></robot>",
    ] {
        assert!(matches!(parse(bad), Err(Error::Format { .. })), "{bad}");
    }
    // A request naming a group the SRDF lacks: an error, not the default chain.
    let srdf = tmp("panda.srdf", "<robot name='panda'><group name='arm'><chain base_link='panda_link0' tip_link='panda_link8'/></group></robot>");
    let req = tmp(
        "req_group.yaml",
        "group_name: panda_arm\nstart_state:\n  joint_state:\n    name: [panda_joint1]\n    position: [0]\ngoal_constraints:\n  - joint_constraints:\n      - {joint_name: panda_joint1, position: 0}\n",
    );
    let e = Setup::load(
        format!("{ROOT}/scenes/panda_table.toml"),
        &SetupOptions {
            srdf: Some(srdf),
            request: Some(req),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert!(matches!(e, Error::UnknownGroup { .. }), "{e}");
}

#[test]
fn joint_axes_and_numbers_beyond_range() {
    // An axis of huge components keeps its direction (its norm overflowed).
    let r = Robot::from_urdf_str(
        &one_joint_urdf("<joint name='j' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 1e308 1e308'/><limit lower='-1' upper='1' velocity='1' effort='1'/></joint>"),
        ".",
    )
    .unwrap();
    let a = r.joints()[0].axis.into_inner();
    assert!((a - nalgebra::Vector3::new(0.0, 1.0, 1.0).normalize()).norm() < 1e-12);
    let q = r.end_effector_pose(&[0.7]).unwrap().rotation;
    assert!((q.coords.norm() - 1.0).abs() < 1e-12);
    // Values beyond ±1e4 (m, rad) are refused, naming joint and field.
    for (joint, field) in [
        ("<joint name='j' type='revolute'><parent link='a'/><child link='b'/><origin xyz='1e39 0 0'/><limit lower='-1' upper='1' velocity='1' effort='1'/></joint>", "origin xyz"),
        ("<joint name='j' type='revolute'><parent link='a'/><child link='b'/><limit lower='-1e39' upper='1e39' velocity='1' effort='1'/></joint>", "limit lower"),
        ("<joint name='j' type='prismatic'><parent link='a'/><child link='b'/><limit lower='0' upper='2e4' velocity='1' effort='1'/></joint>", "limit upper"),
    ] {
        match Robot::from_urdf_str(&one_joint_urdf(joint), ".") {
            Err(Error::OutOfRange { element, field: f, .. }) => {
                assert_eq!(element, "joint 'j'");
                assert_eq!(f, field);
            }
            other => panic!("{field}: {other:?}"),
        }
    }
    let big = "<robot name='t'><link name='a'><collision><geometry><box size='1e30 1 1'/></geometry></collision></link></robot>";
    assert!(matches!(
        Robot::from_urdf_str(big, "."),
        Err(Error::OutOfRange { .. })
    ));
}

#[test]
fn a_revolute_joint_needs_a_limit_and_plan_needs_velocities() {
    let e = Robot::from_urdf_str(
        &one_joint_urdf("<joint name='elbow' type='revolute'><parent link='a'/><child link='b'/><axis xyz='0 0 1'/></joint>"),
        ".",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("revolute joint 'elbow' has no <limit>"), "{e}");
    // velocity="0": refused by `plan` before it plans, naming the joint.
    let urdf = panda_urdf().replacen("velocity=\"2.175\"", "velocity=\"0\"", 1);
    assert_ne!(urdf, panda_urdf(), "the Panda URDF has velocity=\"2.175\"");
    let dir = std::env::temp_dir().join(format!("armplan-hostile-v0-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let u = dir.join("panda_v0.urdf");
    std::fs::write(&u, urdf).unwrap();
    let out = dir.join("never.json");
    let o = common::command()
        .args([
            "plan",
            "--robot",
            u.to_str().unwrap(),
            "--spheres",
            &format!("{ROOT}/robots/panda/panda.spheres.toml"),
            &format!("{ROOT}/scenes/panda_table.toml"),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("velocity limit") && err.contains("panda_joint"),
        "{err}"
    );
    assert!(
        !String::from_utf8_lossy(&o.stdout).contains("result:"),
        "planned first"
    );
    assert!(!out.exists());
}

#[test]
fn deep_nesting_and_huge_joint_counts_are_refused_quickly() {
    let deep = format!(
        "<robot name='x'>{}{}</robot>",
        "<a>".repeat(50_000),
        "</a>".repeat(50_000)
    );
    let e = Robot::from_urdf_str(&deep, ".").unwrap_err().to_string();
    assert!(e.contains("nested more than"), "{e}");
    let mut many = String::from("<robot name='x'><link name='l0'/>");
    for i in 1..=100_000 {
        many.push_str(&format!(
            "<link name='l{i}'/><joint name='j{i}' type='fixed'><parent link='l{}'/><child link='l{i}'/></joint>",
            i - 1
        ));
    }
    many.push_str("</robot>");
    let t = std::time::Instant::now();
    let e = Robot::from_urdf_str(&many, ".").unwrap_err().to_string();
    assert!(e.contains("100000 joints, more than the 1024"), "{e}");
    assert!(t.elapsed().as_secs() < 30);
}

#[test]
fn only_regular_files_within_the_size_cap_are_read() {
    let dir = std::env::temp_dir();
    // Meshes are picked by extension first: names ending in .stl that are a
    // device (a link to /dev/zero) and a directory.
    let d = std::env::temp_dir().join(format!("armplan-hostile-files-{}", std::process::id()));
    std::fs::create_dir_all(d.join("dir.stl")).unwrap();
    let zero = d.join("zero.stl");
    if !zero.exists() {
        std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    }
    for (path, mesh, needle) in [
        (
            PathBuf::from("/dev/zero"),
            zero.clone(),
            "not a regular file",
        ),
        (dir.clone(), d.join("dir.stl"), "is a directory"),
    ] {
        for e in [
            Robot::from_urdf_file(&path).unwrap_err(),
            armplan::robot::Srdf::load(&path).unwrap_err(),
            armplan::mesh::load_mesh(&mesh, [1.0; 3]).unwrap_err(),
        ] {
            let m = e.to_string();
            assert!(m.contains(needle), "{}: {m}", path.display());
        }
    }
    let scene_dir = dir.join(format!("armplan-hostile-{}-scene.toml", std::process::id()));
    std::fs::create_dir_all(&scene_dir).unwrap();
    let m = Scene::load(&scene_dir).unwrap_err().to_string();
    assert!(m.contains("is a directory"), "{m}");
    // ARMPLAN_MAX_FILE caps every input, named in the error.
    let o = common::command()
        .args(["inspect", &format!("{ROOT}/robots/panda/panda.urdf")])
        .env("ARMPLAN_MAX_FILE", "100")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("ARMPLAN_MAX_FILE") && err.contains("100 accepted"),
        "{err}"
    );
}

#[test]
fn a_mesh_path_that_is_a_directory_says_so() {
    let dir = std::env::temp_dir().join(format!("armplan-hostile-mesh-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("meshdir.stl")).unwrap();
    let urdf = "<robot name='t'><link name='a'><collision><geometry><mesh filename='meshdir.stl'/></geometry></collision></link></robot>";
    let r = Robot::from_urdf_str(urdf, &dir).unwrap();
    let e = r.resolve_mesh("a", "meshdir.stl").unwrap_err().to_string();
    assert!(e.contains("is a directory"), "{e}");
}

#[test]
fn obstacles_beyond_range_and_bad_quaternions() {
    let robot = "[robot]\nurdf = \"ROOT/robots/panda/panda.urdf\"\nspheres = \"ROOT/robots/panda/panda.spheres.toml\"\n".replace("ROOT", ROOT);
    let load = |body: &str| {
        let p = tmp("obst.toml", &format!("{robot}{body}"));
        Setup::load(&p, &SetupOptions::default())
    };
    for (body, needle) in [
        ("[[obstacles]]\nname = \"far\"\nshape = \"sphere\"\nradius = 0.1\nposition = [1e30, 0, 0]\n", "position"),
        ("[[obstacles]]\nname = \"huge\"\nshape = \"cuboid\"\nsize = [1e39, 1, 1]\n", "size[0]"),
        ("[[obstacles]]\nname = \"cloud\"\nshape = \"points\"\nradius = 0.01\npoints = [[0, 0, 0], [1e30, 1e30, 1e30]]\n", "point"),
        ("[[obstacles]]\nname = \"cloud12\"\nshape = \"points\"\nradius = 0.01\npoints = [[0, 0, 0], [1e12, 0, 0]]\n", "point"),
        ("[[obstacles]]\nname = \"tilted\"\nshape = \"sphere\"\nradius = 0.1\nquat_xyzw = [0, 0, 0, 2]\n", "unit quaternion"),
    ] {
        match load(body) {
            Err(Error::InvalidObstacle { message, obstacle, .. }) => {
                assert!(message.contains(needle), "{obstacle}: {message}");
            }
            other => panic!("{body}: {other:?}"),
        }
    }
    // A quaternion within rounding of unit length is normalised.
    assert!(load("[[obstacles]]\nname = \"ok\"\nshape = \"sphere\"\nradius = 0.1\nposition = [2, 0, 0]\nquat_xyzw = [0, 0, 0, 1.0004]\n").is_ok());
    // A sphere file with a sphere beyond range.
    let spheres = tmp(
        "far.spheres.toml",
        &std::fs::read_to_string(format!("{ROOT}/robots/panda/panda.spheres.toml"))
            .unwrap()
            .replacen("radius = ", "radius = 1e30, r = ", 1),
    );
    let e = Setup::load(
        format!("{ROOT}/scenes/panda_table.toml"),
        &SetupOptions {
            spheres: Some(spheres),
            ..Default::default()
        },
    );
    assert!(e.is_err(), "{e:?}");
}

#[test]
fn moveit_scene_defects() {
    // A NaN mesh vertex in a PlanningScene.
    let nan = tmp(
        "nan.yaml",
        "world:\n  collision_objects:\n    - id: tri\n      meshes:\n        - vertices: [[0, 0, 0], [1, 0, 0], [.nan, 1, 0]]\n          triangles: [{vertex_indices: [0, 1, 2]}]\n      mesh_poses:\n        - {position: [5, 0, 0], orientation: [0, 0, 0, 1]}\n",
    );
    let robot = Robot::from_urdf_file(format!("{ROOT}/robots/panda/panda.urdf")).unwrap();
    let e = Scene::load(&nan)
        .and_then(|s| armplan::collision::World::new(s.obstacles, &s.file.display().to_string()));
    match e {
        Err(Error::InvalidObstacle {
            obstacle, message, ..
        }) => {
            assert_eq!(obstacle, "tri");
            assert!(message.contains("mesh vertex 2"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    // ACM rows of the wrong length.
    let acm = tmp(
        "acm.yaml",
        "world:\n  collision_objects: []\nallowed_collision_matrix:\n  entry_names: [a, b, c]\n  entry_values:\n    - [false, true]\n    - [true, false, false]\n    - [false, false, false]\n",
    );
    let e = Scene::load(&acm).unwrap_err().to_string();
    assert!(e.contains("row 0 ('a') has 2 values, expected 3"), "{e}");
    // Duplicate joint names and NaN in a request.
    let names = robot.joint_names().join(", ");
    let zeros = ["0"; 7].join(", ");
    let goal: String = robot
        .joint_names()
        .iter()
        .map(|j| format!("      - {{joint_name: {j}, position: 0}}\n"))
        .collect();
    for (start, needle) in [
        (
            format!("    name: [{names}, panda_joint1]\n    position: [{zeros}, 1]\n"),
            "names joint 'panda_joint1' twice",
        ),
        (
            format!("    name: [{names}]\n    position: [.nan, 0, 0, 0, 0, 0, 0]\n"),
            "position is NaN",
        ),
    ] {
        let req = tmp(
            "req.yaml",
            &format!("start_state:\n  joint_state:\n{start}goal_constraints:\n  - joint_constraints:\n{goal}"),
        );
        let e = moveit::load_motion_plan_request(&req, &robot)
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle) && e.contains("req.yaml"), "{e}");
    }
}

#[test]
fn scene_queries_and_allowed_pairs_are_checked_at_load() {
    let base = std::fs::read_to_string(format!("{ROOT}/scenes/panda_table.toml"))
        .unwrap()
        .replace("\"../", &format!("\"{ROOT}/"));
    // A query with 8 values for the 7-joint Panda names the scene and query.
    let eight = tmp(
        "eight.toml",
        &format!("{base}\n[[queries]]\nname = \"eight\"\nstart = [0, 0, 0, 0, 0, 0, 0, 0]\ngoal = [0, 0, 0, -1, 0, 1, 0]\n"),
    );
    let err = Setup::load(&eight, &SetupOptions::default()).unwrap_err();
    let e = err.to_string();
    assert!(
        e.contains("eight.toml") && e.contains("query 'eight' start"),
        "{e}"
    );
    // The context names file and query; the typed error underneath survives.
    assert!(matches!(err, Error::Context { .. }), "{err:?}");
    assert!(
        matches!(
            err.root(),
            Error::WrongJointCount {
                expected: 7,
                got: 8
            }
        ),
        "{err:?}"
    );
    // allowed_collisions naming neither a link nor an obstacle.
    let typo = tmp(
        "typo.toml",
        &base.replace(
            "[robot]",
            "allowed_collisions = [[\"panda_link0\", \"tabel\"]]\n\n[robot]",
        ),
    );
    let e = Setup::load(&typo, &SetupOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("'tabel'"), "{e}");
    let fine = tmp(
        "fine.toml",
        &base.replace(
            "[robot]",
            "allowed_collisions = [[\"panda_link0\", \"table\"]]\n\n[robot]",
        ),
    );
    assert!(Setup::load(&fine, &SetupOptions::default()).is_ok());
}
