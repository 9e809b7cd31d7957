//! CLI: `armplan inspect` and `armplan gen-arm`.

use crate::common::armplan;

#[test]
fn inspect_prints_dof_and_flange() {
    let (ok, out, _) = armplan(&[
        "inspect",
        "robots/panda/panda.urdf",
        "--tip-link",
        "panda_link8",
    ]);
    assert!(ok);
    assert!(out.lines().any(|l| l == "dof: 7"), "{out}");
    assert!(out.contains("panda_joint4"));
    assert!(
        out.contains("end effector (panda_link8): position [0.088000, 0.000000, 0.926000]"),
        "{out}"
    );
}

#[test]
fn inspect_at_q() {
    let (ok, out, _) = armplan(&[
        "inspect",
        "robots/ur5/ur5.urdf",
        "--q",
        "0,-1.5707963267948966,0,0,0,0",
    ]);
    assert!(ok);
    // Shoulder lifted straight up: the tool sits above the shoulder.
    let line = out.lines().find(|l| l.starts_with("end effector")).unwrap();
    assert!(line.contains("(tool0)"), "{line}");
}

#[test]
fn inspect_bad_input_fails() {
    let (ok, _, err) = armplan(&["inspect", "robots/panda/panda.urdf", "--q", "0,0"]);
    assert!(!ok);
    assert!(err.contains("7 active joints"), "{err}");
    let (ok, _, err) = armplan(&["inspect", "no/such.urdf"]);
    assert!(!ok && err.contains("no/such.urdf"), "{err}");
    let (ok, _, err) = armplan(&["inspect", "robots/panda/panda.urdf", "--tip-link", "nope"]);
    assert!(!ok && err.contains("nope"), "{err}");
    let (ok, _, err) = armplan(&["inspect", "robots/panda/panda.urdf", "--q", "a,b"]);
    assert!(!ok && err.contains("not a number"), "{err}");
}

#[test]
fn gen_arm_writes_a_loadable_urdf() {
    let out = std::env::temp_dir().join(format!("armplan-gen-{}.urdf", std::process::id()));
    let o = out.to_str().unwrap();
    let (ok, stdout, _) = armplan(&[
        "gen-arm", "--dof", "9", "--kind", "planar", "--reach", "2", "-o", o,
    ]);
    assert!(ok, "{stdout}");
    let r = armplan::Robot::from_urdf_file(&out).unwrap();
    assert_eq!(r.dof(), 9);
    let (ok, _, err) = armplan(&["gen-arm", "--dof", "70", "-o", o]);
    assert!(!ok && err.contains("2 to 64"), "{err}");
}
