//! Forward kinematics and Jacobian: known answers, vendor agreement, finite differences.

use crate::common;

use armplan::{ChainSpec, Error, Robot};
use nalgebra::{Isometry3, Vector3};
use rand::RngExt;
use rand_xoshiro::Xoshiro256PlusPlus;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn shipped(name: &str) -> Robot {
    Robot::from_urdf_file(format!("{ROOT}/robots/{name}")).unwrap()
}

fn random_q(r: &Robot, rng: &mut Xoshiro256PlusPlus) -> Vec<f64> {
    r.position_limits()
        .iter()
        .map(|&(lo, hi)| rng.random_range(lo..=hi))
        .collect()
}

fn pose_err(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}

#[test]
fn panda_flange_at_zero() {
    let panda = shipped("panda/panda.urdf");
    assert_eq!(panda.dof(), 7);
    let mut frames = panda.new_frames();
    panda.fk(&[0.0; 7], &mut frames).unwrap();
    let f = frames[panda.link_index("panda_link8").unwrap()];
    assert!((f.translation.vector - Vector3::new(0.088, 0.0, 0.926)).norm() < 1e-6);
    // Flange z points down at q = 0 (rotation pi about x).
    let z = f.rotation * Vector3::z();
    assert!((z - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-9);
}

#[test]
fn ur5_tool_at_zero_matches_dh_by_hand() {
    // Standard DH, theta = 0: T = prod Tz(d_i) Tx(a_i) Rx(alpha_i) (UR5 table).
    // Worked by hand: frame 1 has x0, z0->-y0 after Rx(pi/2); a2, a3 move along x0;
    // d4 along -y0, Rx(pi/2) turns z to -z0; d5 along -z0; Rx(-pi/2) turns z to -y0; d6 along -y0.
    // In DH base: (a2 + a3, -(d4 + d6), d1 - d5); base_link = Rz(pi) * base.
    let (d1, a2, a3, d4, d5, d6) = (0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823);
    let want = Vector3::new(-(a2 + a3), d4 + d6, d1 - d5);
    let ur5 = shipped("ur5/ur5.urdf");
    assert_eq!(ur5.dof(), 6);
    let tool = ur5.end_effector_pose(&[0.0; 6]).unwrap();
    assert!(
        (tool.translation.vector - want).norm() < 1e-9,
        "{}",
        tool.translation.vector
    );
    // Tool z (approach) along -y0 of DH base = +y of base_link.
    let z = tool.rotation * Vector3::z();
    assert!((z - Vector3::y()).norm() < 1e-9, "{z}");
}

fn agree(ours: &Robot, vendor: &Robot, links: &[&str], seed: u64) {
    assert_eq!(ours.dof(), vendor.dof());
    assert_eq!(ours.joint_names(), vendor.joint_names());
    let mut rng = common::rng(seed);
    let (mut fa, mut fb) = (ours.new_frames(), vendor.new_frames());
    for _ in 0..1000 {
        let q = random_q(vendor, &mut rng);
        ours.fk(&q, &mut fa).unwrap();
        vendor.fk(&q, &mut fb).unwrap();
        for l in links {
            let (dp, dr) = pose_err(
                &fa[ours.link_index(l).unwrap()],
                &fb[vendor.link_index(l).unwrap()],
            );
            assert!(dp < 1e-5 && dr < 1e-5, "{l} at {q:?}: {dp} m, {dr} rad");
        }
    }
}

#[test]
fn panda_agrees_with_vendor_urdf() {
    let Some(shared) = common::data("") else {
        return;
    };
    let ours = shipped("panda/panda.urdf");
    let vendor = Robot::from_urdf_file_with(
        format!("{shared}/robots/panda/panda.urdf"),
        &ChainSpec::to_tip("panda_hand"),
    )
    .unwrap();
    let links = [
        "panda_link1",
        "panda_link4",
        "panda_link7",
        "panda_link8",
        "panda_hand",
    ];
    agree(&ours, &vendor, &links, 1);
    let mbm = Robot::from_urdf_file_with(
        format!("{shared}/benchmarks/mbm/panda/panda.urdf"),
        &ChainSpec::to_tip("panda_hand"),
    )
    .unwrap();
    agree(&ours, &mbm, &links, 2);
}

#[test]
fn ur5_agrees_with_vendor_urdf() {
    let Some(shared) = common::data("") else {
        return;
    };
    let ours = shipped("ur5/ur5.urdf");
    let vendor = Robot::from_urdf_file_with(
        format!("{shared}/robots/ur5/ur5.urdf"),
        &ChainSpec::to_tip("tool0"),
    )
    .unwrap();
    agree(&ours, &vendor, &["tool0"], 3);
}

#[test]
fn fk32_matches_fk64() {
    let Some(shared) = common::data("") else {
        return;
    };
    for name in ["panda/panda.urdf", "ur5/ur5.urdf", "gen/arm_14dof.urdf"] {
        let r = shipped(name);
        let mut rng = common::rng(4);
        let (mut f64s, mut f32s) = (r.new_frames(), r.new_frames32());
        for _ in 0..200 {
            let q = random_q(&r, &mut rng);
            let q32: Vec<f32> = q.iter().map(|&v| v as f32).collect();
            r.fk(&q, &mut f64s).unwrap();
            r.fk32(&q32, &mut f32s);
            for (a, b) in f64s.iter().zip(&f32s) {
                let (dp, dr) = pose_err(a, &b.to_isometry());
                assert!(dp < 2e-5 && dr < 1e-4, "{name}: {dp} {dr}");
            }
        }
    }
    // Vendor iiwa has general (non-principal) joint origins and a fixed world link.
    let iiwa = Robot::from_urdf_file(format!("{shared}/robots/iiwa/iiwa14.urdf")).unwrap();
    let q = vec![0.3; iiwa.dof()];
    let q32 = vec![0.3f32; iiwa.dof()];
    let (mut a, mut b) = (iiwa.new_frames(), iiwa.new_frames32());
    iiwa.fk(&q, &mut a).unwrap();
    iiwa.fk32(&q32, &mut b);
    for (x, y) in a.iter().zip(&b) {
        assert!(pose_err(x, &y.to_isometry()).0 < 2e-5);
    }
}

#[test]
fn general_axis_and_prismatic_joints() {
    let t = r#"<robot name="t"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="r" type="revolute"><parent link="a"/><child link="b"/><axis xyz="1 1 0"/>
        <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
      <joint name="p" type="prismatic"><parent link="b"/><child link="c"/><origin xyz="0 0 1"/><axis xyz="0 0 2"/>
        <limit lower="0" upper="1" velocity="1" effort="1"/></joint></robot>"#;
    let r = Robot::from_urdf_str(t, ".").unwrap();
    let pi = std::f64::consts::PI;
    // Rotating pi about (1,1,0)/sqrt2 maps z to -z; the slide of 0.5 along z then points down.
    let tip = r.end_effector_pose(&[pi, 0.5]).unwrap();
    assert!((tip.translation.vector - Vector3::new(0.0, 0.0, -1.5)).norm() < 1e-12);
    let mut f32s = r.new_frames32();
    r.fk32(&[pi as f32, 0.5], &mut f32s);
    assert!((f32s[2].m[3][2] + 1.5).abs() < 1e-5);
}

#[test]
fn jacobian_matches_finite_differences() {
    let mut rng = common::rng(5);
    for name in ["panda/panda.urdf", "ur5/ur5.urdf", "gen/arm_7dof.urdf"] {
        let r = shipped(name);
        let tip = r.chain().tip;
        for _ in 0..50 {
            let q = random_q(&r, &mut rng);
            let jac = r.jacobian(&q, tip).unwrap();
            let p0 = r.link_pose(&q, tip).unwrap();
            let h = 1e-6;
            for i in 0..r.dof() {
                let mut qp = q.clone();
                qp[i] += h;
                let p1 = r.link_pose(&qp, tip).unwrap();
                let v = (p1.translation.vector - p0.translation.vector) / h;
                let w = (p1.rotation * p0.rotation.inverse()).scaled_axis() / h;
                for k in 0..3 {
                    assert!((jac[(k, i)] - v[k]).abs() < 1e-5, "{name} lin col {i}");
                    assert!((jac[(k + 3, i)] - w[k]).abs() < 1e-5, "{name} ang col {i}");
                }
            }
        }
    }
}

#[test]
fn jacobian_of_mimic_and_prismatic_chain() {
    let Some(shared) = common::data("") else {
        return;
    };
    // Vendor Panda default chain ends in a prismatic finger: its column is the finger axis.
    let r = Robot::from_urdf_file(format!("{shared}/robots/panda/panda.urdf")).unwrap();
    let finger = r.chain().tip;
    let q = [0.1, -0.3, 0.2, -1.5, 0.1, 1.2, 0.3, 0.02];
    let jac = r.jacobian(&q, finger).unwrap();
    let col = jac.column(7);
    assert!((col.fixed_rows::<3>(0).norm() - 1.0).abs() < 1e-9);
    assert!(col.fixed_rows::<3>(3).norm() < 1e-12);
}

#[test]
fn bad_configurations_are_errors() {
    let panda = shipped("panda/panda.urdf");
    let mut frames = panda.new_frames();
    assert!(matches!(
        panda.fk(&[0.0; 6], &mut frames),
        Err(Error::WrongJointCount {
            expected: 7,
            got: 6
        })
    ));
    let mut q = [0.0; 7];
    q[2] = f64::NAN;
    match panda.fk(&q, &mut frames) {
        Err(Error::NonFiniteJoint { joint, .. }) => assert_eq!(joint, "panda_joint3"),
        other => panic!("{other:?}"),
    }
    let mut short = vec![Isometry3::identity(); 3];
    assert!(matches!(
        panda.fk(&[0.0; 7], &mut short),
        Err(Error::WrongFrameCount { .. })
    ));
    assert!(matches!(
        panda.jacobian(&[0.0; 7], 99),
        Err(Error::IndexOutOfRange { index: 99, len, .. }) if len == panda.links().len()
    ));
    assert!(matches!(
        panda.end_effector_pose(&[f64::INFINITY; 7]),
        Err(Error::NonFiniteJoint { .. })
    ));
}
