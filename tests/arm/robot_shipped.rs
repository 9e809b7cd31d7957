//! The robots this project ships: primitives enclose the vendor meshes; generated arms.

use crate::common;

use armplan::mesh::load_mesh;
use armplan::robot::generate::{generate_arm, ArmKind, ArmSpec, BASE_HEIGHT};
use armplan::{ChainSpec, Robot};
use nalgebra::Point3;
use rand::RngExt;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Every vertex of the vendor's collision meshes, carried through the vendor's
/// FK into world and back through ours into our link frame, lies inside one
/// of our primitives for that link (1 mm tolerance for the meshes' float noise).
fn primitives_enclose_vendor_meshes(ours: &str, vendor: &str, tip: &str) {
    let Some(shared) = common::data("") else {
        return;
    };
    let ours = Robot::from_urdf_file(format!("{ROOT}/robots/{ours}")).unwrap();
    let vendor =
        Robot::from_urdf_file_with(format!("{shared}/robots/{vendor}"), &ChainSpec::to_tip(tip))
            .unwrap();
    let mut rng = common::rng(9);
    let q: Vec<f64> = vendor
        .position_limits()
        .iter()
        .map(|&(a, b)| rng.random_range(a..=b))
        .collect();
    let (mut fo, mut fv) = (ours.new_frames(), vendor.new_frames());
    ours.fk(&q, &mut fo).unwrap();
    vendor.fk(&q, &mut fv).unwrap();
    let mut checked = 0;
    for (vl, link) in vendor.links().iter().enumerate() {
        let Some(ol) = ours.link_index(&link.name) else {
            continue;
        };
        for g in &link.collision {
            let armplan::robot::Shape::Mesh { uri, scale } = &g.shape else {
                continue;
            };
            let mesh = load_mesh(&vendor.resolve_mesh(&link.name, uri).unwrap(), *scale).unwrap();
            let to_ours = fo[ol].inverse() * fv[vl] * g.origin;
            for v in &mesh.vertices {
                let p = to_ours * Point3::new(v[0] as f64, v[1] as f64, v[2] as f64);
                assert!(
                    ours.links()[ol]
                        .collision
                        .iter()
                        .any(|c| c.contains(&p, 1e-3)),
                    "{}: vertex {p} of {uri} outside our primitives",
                    link.name
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 5000, "only {checked} vertices checked");
}

#[test]
fn panda_primitives_enclose_vendor_meshes() {
    primitives_enclose_vendor_meshes("panda/panda.urdf", "panda/panda.urdf", "panda_hand");
}

#[test]
fn ur5_primitives_enclose_vendor_meshes() {
    primitives_enclose_vendor_meshes("ur5/ur5.urdf", "ur5/ur5.urdf", "tool0");
}

#[test]
fn generated_arms_keep_their_reach() {
    for dof in [2, 3, 7, 14, 30, 64] {
        for kind in [ArmKind::Planar, ArmKind::Spatial] {
            let text = generate_arm(&ArmSpec {
                dof,
                kind,
                reach: 1.2,
            })
            .unwrap();
            let r = Robot::from_urdf_str(&text, ".").unwrap();
            assert_eq!(r.dof(), dof);
            let tip = r
                .end_effector_pose(&vec![0.0; dof])
                .unwrap()
                .translation
                .vector;
            let first_joint = nalgebra::Vector3::new(0.0, 0.0, BASE_HEIGHT);
            assert!(
                ((tip - first_joint).norm() - 1.2).abs() < 1e-9,
                "{dof} {kind:?}"
            );
            let axes: Vec<_> = r.active_joints().map(|j| j.axis.into_inner()).collect();
            match kind {
                ArmKind::Planar => assert!(axes.iter().all(|a| a.z == 1.0)),
                ArmKind::Spatial | ArmKind::Dual => {
                    assert_eq!(axes[0].z, 1.0);
                    assert_eq!(axes[1].y, 1.0);
                }
            }
        }
    }
    assert!(generate_arm(&ArmSpec {
        dof: 1,
        ..Default::default()
    })
    .is_err());
    // Dual: two arms of `dof` joints on a torso; both reach 1.2 m from their
    // first joint, which stands DUAL_SPACING / 2 beside the torso.
    use armplan::robot::generate::{generate_dual_srdf, DUAL_SPACING};
    for dof in [2, 7, 15] {
        let spec = ArmSpec {
            dof,
            kind: ArmKind::Dual,
            reach: 1.2,
        };
        let r = armplan::Robot::from_urdf_str(&generate_arm(&spec).unwrap(), ".").unwrap();
        let srdf = armplan::robot::Srdf::parse(&generate_dual_srdf(&spec), "d.srdf").unwrap();
        let both = r.with_group(&srdf, "both_arms").unwrap();
        assert_eq!(both.dof(), 2 * dof);
        assert_eq!(both.tips().len(), 2);
        let mut frames = both.new_frames();
        both.fk(&vec![0.0; 2 * dof], &mut frames).unwrap();
        for (tip, y) in [
            ("l_flange", DUAL_SPACING / 2.0),
            ("r_flange", -DUAL_SPACING / 2.0),
        ] {
            let t = frames[r.link_index(tip).unwrap()].translation.vector;
            let first = nalgebra::Vector3::new(0.0, y, BASE_HEIGHT);
            assert!(((t - first).norm() - 1.2).abs() < 1e-9, "{dof} {tip}");
        }
    }
    assert!(generate_arm(&ArmSpec {
        dof: 65,
        ..Default::default()
    })
    .is_err());
    assert!(generate_arm(&ArmSpec {
        reach: f64::NAN,
        ..Default::default()
    })
    .is_err());
}

#[test]
fn committed_samples_match_the_generator() {
    for dof in [2, 3, 4, 6, 7, 10, 14, 20, 30] {
        let path = format!("{ROOT}/robots/gen/arm_{dof}dof.urdf");
        let committed = std::fs::read_to_string(&path).unwrap();
        let fresh = generate_arm(&ArmSpec {
            dof,
            kind: ArmKind::Spatial,
            reach: 1.0,
        })
        .unwrap();
        assert_eq!(
            committed, fresh,
            "{path} is stale: regenerate with armplan gen-arm"
        );
        assert_eq!(Robot::from_urdf_file(&path).unwrap().dof(), dof);
    }
}
