//! Helpers shared by the test binaries (`tests/arm`, `tests/base`,
//! `tests/cli`, `tests/fuzz`, `tests/viz.rs`): the CLI runner, the seeded
//! RNG and the shared benchmark data (`ARMPLAN_DATA`, see `data.rs`).

mod data;

use std::path::PathBuf;
use std::process::Command;

#[allow(unused_imports)]
pub use data::{shared, shared_dir, shared_path};

use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

/// The crate root.
pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The built `armplan` binary, to run in the crate root (for the tests that
/// set its environment or read its exit status; the others use [`armplan`]).
pub fn command() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_armplan"));
    c.current_dir(ROOT);
    c
}

/// Runs the built `armplan` binary in the crate root: (success, stdout, stderr).
pub fn armplan(args: &[&str]) -> (bool, String, String) {
    let out = command()
        .args(args)
        .output()
        .expect("the armplan binary runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The tests' random numbers: Xoshiro256++ from `seed`.
pub fn rng(seed: u64) -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(seed)
}

/// For the tests that need the shared data: [`shared`], or, when the folder
/// is missing, one line on stderr (not captured by the test harness) saying
/// that the test skips, and `None`:
/// `let Some(d) = common::need_shared() else { return };`
pub fn need_shared() -> Option<PathBuf> {
    use std::io::Write;
    let d = shared();
    if d.is_none() {
        let test = std::thread::current().name().unwrap_or("?").to_string();
        // Straight to stderr: `eprintln!` would be captured with the test's output.
        writeln!(
            std::io::stderr(),
            "skipped: {test}: {} not found (set ARMPLAN_DATA)",
            shared_dir().display()
        )
        .ok();
    }
    d
}

/// [`need_shared`] for format strings: `<shared>/<sub>` as a string (`sub`
/// may be empty):
/// `let Some(mbm) = common::data("benchmarks/mbm/panda") else { return };`
pub fn data(sub: &str) -> Option<String> {
    need_shared().map(|d| d.join(sub).display().to_string())
}

/// Every state at `resolution` (largest joint step, rad) along `path`
/// passes the exact (parry3d) checker of `s`.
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
