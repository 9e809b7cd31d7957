//! Helpers shared by the CLI tests.

use std::process::Command;

/// Runs the built `armplan` binary in the crate root: (success, stdout, stderr).
#[allow(dead_code)]
pub fn armplan(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_armplan"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the armplan binary runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Every state at `resolution` (largest joint step, rad) along `path`
/// passes the exact (parry3d) checker of `s`.
#[allow(dead_code)]
pub fn exact_dense_ok(s: &armplan::scene::Setup, path: &[Vec<f64>], resolution: f64) -> bool {
    use armplan::space::ConfigSpace;
    let exact = s.exact().unwrap();
    let space = armplan::space::JointSpace::of_robot(&s.robot);
    let mut q = vec![0.0; s.robot.dof()];
    for w in path.windows(2) {
        let m = w[0]
            .iter()
            .zip(&w[1])
            .map(|(a, b)| (b - a).abs())
            .fold(0.0, f64::max);
        let n = ((m / resolution).ceil() as usize).max(1);
        for k in 0..=n {
            space.interpolate(&w[0], &w[1], k as f64 / n as f64, &mut q);
            if !exact.is_collision_free(&q).unwrap() {
                return false;
            }
        }
    }
    true
}
