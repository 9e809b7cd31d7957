//! URDF loading: every vendor file loads; each validation error has its own variant.

use crate::common;

use armplan::{ChainSpec, Error, Robot};

fn urdf(joints: &str, links: &str) -> String {
    format!("<robot name=\"t\">{links}{joints}</robot>")
}

const LINKS: &str = r#"<link name="a"/><link name="b"/><link name="c"/>"#;

fn joint(name: &str, kind: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>{extra}</joint>"#
    )
}

const LIM: &str = r#"<axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/>"#;

fn load(text: &str) -> armplan::Result<Robot> {
    Robot::from_urdf_str(text, ".")
}

#[test]
fn every_vendor_urdf_loads() {
    let Some(shared) = common::data("") else {
        return;
    };
    let mut n = 0;
    for dir in [
        "robots/panda",
        "robots/ur5",
        "robots/iiwa",
        "benchmarks/mbm/panda",
    ] {
        for entry in std::fs::read_dir(format!("{shared}/{dir}")).unwrap() {
            let p = entry.unwrap().path();
            if p.extension().map(|e| e == "urdf").unwrap_or(false) {
                let r =
                    Robot::from_urdf_file(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                assert!(r.dof() >= 6, "{}: dof {}", p.display(), r.dof());
                n += 1;
            }
        }
    }
    assert!(n >= 7, "only {n} URDFs found");
}

#[test]
fn vendor_panda_chain_selection() {
    let Some(shared) = common::data("") else {
        return;
    };
    let p = format!("{shared}/robots/panda/panda.urdf");
    // Default: the longest chain runs into a finger (7 arm joints + finger 1; finger 2 mimics it).
    let r = Robot::from_urdf_file(&p).unwrap();
    assert_eq!(r.dof(), 8);
    let arm = Robot::from_urdf_file_with(&p, &ChainSpec::new("panda_link0", "panda_hand")).unwrap();
    assert_eq!(arm.dof(), 7);
    assert_eq!(
        arm.joint_names(),
        (1..=7)
            .map(|i| format!("panda_joint{i}"))
            .collect::<Vec<_>>()
    );
    // A sub-chain from link2 to link5 has joints 3, 4, 5.
    let sub = arm
        .with_chain(&ChainSpec::new("panda_link2", "panda_link5"))
        .unwrap();
    assert_eq!(
        sub.joint_names(),
        ["panda_joint3", "panda_joint4", "panda_joint5"]
    );
}

#[test]
fn mimic_joint_follows_its_leader() {
    let Some(shared) = common::data("") else {
        return;
    };
    let p = format!("{shared}/robots/panda/panda.urdf");
    let r = Robot::from_urdf_file(&p).unwrap();
    let f1 = r.joint_index("panda_finger_joint1").unwrap();
    let f2 = r.joint_index("panda_finger_joint2").unwrap();
    assert!(r.joints()[f2].mimic.is_some());
    let mut q = vec![0.0; 8];
    q[3] = -1.0;
    q[7] = 0.03;
    assert_eq!(r.joint_value(f1, &q), 0.03);
    assert_eq!(r.joint_value(f2, &q), 0.03);
    let mut frames = r.new_frames();
    r.fk(&q, &mut frames).unwrap();
    let l = frames[r.link_index("panda_leftfinger").unwrap()]
        .translation
        .vector;
    let rt = frames[r.link_index("panda_rightfinger").unwrap()]
        .translation
        .vector;
    assert!(((l - rt).norm() - 0.06).abs() < 1e-9, "fingers 6 cm apart");
}

#[test]
fn held_position_moves_off_chain_joint() {
    let Some(shared) = common::data("") else {
        return;
    };
    let p = format!("{shared}/robots/panda/panda.urdf");
    let arm = Robot::from_urdf_file_with(&p, &ChainSpec::to_tip("panda_hand")).unwrap();
    let arm = arm.with_held_position("panda_finger_joint1", 0.04).unwrap();
    let mut frames = arm.new_frames();
    arm.fk(&[0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0], &mut frames)
        .unwrap();
    let l = frames[arm.link_index("panda_leftfinger").unwrap()]
        .translation
        .vector;
    let r = frames[arm.link_index("panda_rightfinger").unwrap()]
        .translation
        .vector;
    assert!(((l - r).norm() - 0.08).abs() < 1e-9);
    assert!(matches!(
        arm.clone().with_held_position("panda_joint1", 0.1),
        Err(Error::InvalidArgument { .. })
    ));
}

#[test]
fn malformed_xml() {
    assert!(matches!(
        load("<robot name='x'><link name="),
        Err(Error::UrdfParse { .. })
    ));
    assert!(matches!(
        load("<robot name='x'></robot>"),
        Err(Error::UrdfParse { .. })
    ));
}

#[test]
fn unknown_parent_and_child() {
    let t = urdf(&joint("j", "revolute", "nope", "b", LIM), LINKS);
    match load(&t) {
        Err(Error::UnknownJointLink {
            joint, role, link, ..
        }) => {
            assert_eq!(
                (joint.as_str(), role, link.as_str()),
                ("j", "parent", "nope")
            )
        }
        other => panic!("{other:?}"),
    }
    let t = urdf(&joint("j", "revolute", "a", "zz", LIM), LINKS);
    assert!(matches!(
        load(&t),
        Err(Error::UnknownJointLink { role: "child", .. })
    ));
}

#[test]
fn two_roots() {
    let t = urdf(&joint("j", "revolute", "a", "b", LIM), LINKS);
    match load(&t) {
        Err(Error::MultipleRoots { roots, .. }) => assert_eq!(roots, ["a", "c"]),
        other => panic!("{other:?}"),
    }
}

#[test]
fn cycle() {
    let j = joint("j1", "revolute", "a", "b", LIM)
        + &joint("j2", "revolute", "b", "c", LIM)
        + &joint("j3", "revolute", "c", "a", LIM);
    assert!(matches!(load(&urdf(&j, LINKS)), Err(Error::Cycle { .. })));
    // A cycle beside a proper root.
    let links = r#"<link name="a"/><link name="b"/><link name="c"/><link name="d"/>"#;
    let j = joint("j1", "revolute", "a", "b", LIM)
        + &joint("j2", "revolute", "c", "d", LIM)
        + &joint("j3", "revolute", "d", "c", LIM);
    let e = load(&urdf(&j, links));
    assert!(
        matches!(e, Err(Error::Cycle { .. }) | Err(Error::TwoParents { .. })),
        "{e:?}"
    );
}

#[test]
fn two_parents() {
    let j = joint("j1", "revolute", "a", "c", LIM) + &joint("j2", "revolute", "b", "c", LIM);
    assert!(matches!(
        load(&urdf(&j, LINKS)),
        Err(Error::TwoParents { .. })
    ));
}

#[test]
fn duplicate_names() {
    let links = r#"<link name="a"/><link name="a"/>"#;
    assert!(matches!(
        load(&urdf("", links)),
        Err(Error::DuplicateName { kind: "link", .. })
    ));
    let j = joint("j", "revolute", "a", "b", LIM) + &joint("j", "revolute", "b", "c", LIM);
    match load(&urdf(&j, LINKS)) {
        Err(Error::DuplicateName { kind, name, .. }) => {
            assert_eq!((kind, name.as_str()), ("joint", "j"))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn lower_above_upper() {
    let lim = r#"<axis xyz="0 0 1"/><limit lower="1.5" upper="-1" velocity="1" effort="1"/>"#;
    let j = joint("j1", "revolute", "a", "b", lim) + &joint("j2", "revolute", "b", "c", LIM);
    match load(&urdf(&j, LINKS)) {
        Err(Error::InvalidLimits {
            joint,
            lower,
            upper,
            ..
        }) => {
            assert_eq!((joint.as_str(), lower, upper), ("j1", 1.5, -1.0))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn non_finite_numbers() {
    for (extra, field) in [
        (
            r#"<origin xyz="0 NaN 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/>"#,
            "origin xyz",
        ),
        (
            r#"<origin rpy="0 0 inf"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/>"#,
            "origin rpy",
        ),
        (
            r#"<axis xyz="0 nan 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/>"#,
            "axis xyz",
        ),
        (
            r#"<axis xyz="0 0 1"/><limit lower="-inf" upper="1" velocity="1" effort="1"/>"#,
            "limit lower",
        ),
        (
            r#"<axis xyz="0 0 1"/><limit lower="-1" upper="NaN" velocity="1" effort="1"/>"#,
            "limit upper",
        ),
        (
            r#"<axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="NaN" effort="1"/>"#,
            "limit velocity",
        ),
    ] {
        let j = joint("j1", "revolute", "a", "b", extra) + &joint("j2", "revolute", "b", "c", LIM);
        match load(&urdf(&j, LINKS)) {
            Err(Error::NonFinite {
                element, field: f, ..
            }) => {
                assert_eq!(element, "joint 'j1'");
                assert_eq!(f, field);
            }
            other => panic!("{field}: {other:?}"),
        }
    }
}

#[test]
fn zero_axis() {
    let lim = r#"<axis xyz="0 0 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/>"#;
    let j = joint("j1", "revolute", "a", "b", lim) + &joint("j2", "revolute", "b", "c", LIM);
    assert!(matches!(
        load(&urdf(&j, LINKS)),
        Err(Error::ZeroAxis { .. })
    ));
}

#[test]
fn unsupported_joint_types() {
    for kind in ["floating", "planar"] {
        let j = joint("j1", kind, "a", "b", "") + &joint("j2", "revolute", "b", "c", LIM);
        match load(&urdf(&j, LINKS)) {
            Err(Error::UnsupportedJoint { joint, kind: k, .. }) => {
                assert_eq!((joint.as_str(), k.as_str()), ("j1", kind))
            }
            other => panic!("{kind}: {other:?}"),
        }
    }
}

#[test]
fn bad_mimic() {
    let m = format!("{LIM}<mimic joint=\"ghost\"/>");
    let j = joint("j1", "revolute", "a", "b", LIM) + &joint("j2", "revolute", "b", "c", &m);
    assert!(matches!(
        load(&urdf(&j, LINKS)),
        Err(Error::BadMimic { .. })
    ));
    let m1 = format!("{LIM}<mimic joint=\"j2\"/>");
    let m2 = format!("{LIM}<mimic joint=\"j1\"/>");
    let j = joint("j1", "revolute", "a", "b", &m1) + &joint("j2", "revolute", "b", "c", &m2);
    assert!(matches!(
        load(&urdf(&j, LINKS)),
        Err(Error::BadMimic { .. })
    ));
}

#[test]
fn unknown_tip_and_base() {
    let j = joint("j1", "revolute", "a", "b", LIM) + &joint("j2", "revolute", "b", "c", LIM);
    let t = urdf(&j, LINKS);
    match Robot::from_urdf_str_with(&t, ".", &ChainSpec::to_tip("hand")) {
        Err(Error::UnknownLink { role, link, .. }) => {
            assert_eq!((role, link.as_str()), ("tip", "hand"))
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        Robot::from_urdf_str_with(&t, ".", &ChainSpec::new("nowhere", "c")),
        Err(Error::UnknownLink { role: "base", .. })
    ));
    assert!(matches!(
        Robot::from_urdf_str_with(&t, ".", &ChainSpec::new("c", "a")),
        Err(Error::NotAChain { .. })
    ));
    let r = Robot::from_urdf_str_with(&t, ".", &ChainSpec::new("b", "c")).unwrap();
    assert_eq!(r.joint_names(), ["j2"]);
}

#[test]
fn negative_geometry_is_rejected() {
    let links = r#"<link name="a"><collision><geometry><sphere radius="-0.1"/></geometry></collision></link><link name="b"/>"#;
    let j = joint("j1", "revolute", "a", "b", LIM);
    let e = load(&urdf(&j, links)).unwrap_err();
    assert!(e.to_string().contains("sphere radius"), "{e}");
}

#[test]
fn error_messages_name_file_element_and_value() {
    let dir = std::env::temp_dir().join(format!("armplan-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("bad.urdf");
    let lim = r#"<axis xyz="0 0 1"/><limit lower="2" upper="1" velocity="1" effort="1"/>"#;
    std::fs::write(
        &p,
        urdf(
            &joint("elbow", "revolute", "a", "b", lim),
            r#"<link name="a"/><link name="b"/>"#,
        ),
    )
    .unwrap();
    let msg = Robot::from_urdf_file(&p).unwrap_err().to_string();
    assert!(
        msg.contains("bad.urdf") && msg.contains("elbow") && msg.contains('2'),
        "{msg}"
    );
    assert!(matches!(
        Robot::from_urdf_file(dir.join("missing.urdf")),
        Err(Error::Io { .. })
    ));
}

#[test]
fn mesh_paths_resolve_lazily() {
    let dir = std::env::temp_dir().join(format!("armplan-mesh-{}", std::process::id()));
    let pkg = dir.join("share").join("my_robot_description");
    std::fs::create_dir_all(pkg.join("meshes")).unwrap();
    std::fs::write(pkg.join("meshes/a.stl"), b"solid x\nendsolid x\n").unwrap();
    let urdf_dir = pkg.join("urdf");
    std::fs::create_dir_all(&urdf_dir).unwrap();
    let links = r#"<link name="a"><collision><geometry><mesh filename="package://my_robot_description/meshes/a.stl"/></geometry></collision></link>
        <link name="b"><collision><geometry><mesh filename="../meshes/a.stl"/></geometry></collision></link>
        <link name="c"><collision><geometry><mesh filename="package://other_pkg/meshes/missing.stl"/></geometry></collision></link>"#;
    let j = joint("j1", "revolute", "a", "b", LIM) + &joint("j2", "revolute", "b", "c", LIM);
    // Loading succeeds although one mesh is missing: geometry was not asked for.
    let r = Robot::from_urdf_str(&urdf(&j, links), &urdf_dir).unwrap();
    let want = pkg.join("meshes/a.stl");
    let uris: Vec<String> = (0..3)
        .map(|l| match &r.links()[l].collision[0].shape {
            armplan::robot::Shape::Mesh { uri, .. } => uri.clone(),
            s => panic!("{s:?}"),
        })
        .collect();
    let uri = |l: usize| uris[l].clone();
    assert_eq!(r.resolve_mesh("a", &uri(0)).unwrap(), want);
    assert_eq!(
        r.resolve_mesh("b", &uri(1))
            .unwrap()
            .canonicalize()
            .unwrap(),
        want.canonicalize().unwrap()
    );
    assert!(matches!(
        r.resolve_mesh("c", &uri(2)),
        Err(Error::MeshNotFound { .. })
    ));
    let abs = want.display().to_string();
    assert_eq!(r.resolve_mesh("a", &abs).unwrap(), want);
    // A caller-given search path finds a package elsewhere.
    let other = dir.join("elsewhere").join("other_pkg").join("meshes");
    std::fs::create_dir_all(&other).unwrap();
    std::fs::write(other.join("missing.stl"), b"solid x\nendsolid x\n").unwrap();
    let r = r.with_mesh_search_path([dir.join("elsewhere")]);
    assert_eq!(
        r.resolve_mesh("c", &uri(2)).unwrap(),
        other.join("missing.stl")
    );
}

#[test]
fn robot_is_send_and_sync() {
    fn check<T: Send + Sync>() {}
    check::<Robot>();
}
