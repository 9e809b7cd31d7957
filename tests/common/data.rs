//! Where the shared benchmark data (robots, benchmarks) is: `ARMPLAN_DATA`,
//! else `../shared` beside the crate root. One helper for the tests (through
//! `tests/common`), the benches and the examples (each includes this file).

use std::path::{Path, PathBuf};

/// Where the shared data would be: `ARMPLAN_DATA`, else `<crate root>/../shared`.
pub fn shared_dir() -> PathBuf {
    std::env::var_os("ARMPLAN_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared"))
}

/// The shared data folder ([`shared_dir`]), `None` when it is missing.
pub fn shared() -> Option<PathBuf> {
    let d = shared_dir();
    d.is_dir().then_some(d)
}

/// `<shared>/<sub>` as a string, whether or not it exists.
pub fn shared_path(sub: &str) -> String {
    shared_dir().join(sub).display().to_string()
}

/// For the benches and examples that cannot run without the shared data:
/// `<shared>/<sub>`, or the process ends with one line saying what is missing.
pub fn require_shared(sub: &str) -> String {
    if shared().is_none() {
        eprintln!(
            "error: the shared benchmark data is missing: {} not found (set ARMPLAN_DATA)",
            shared_dir().display()
        );
        std::process::exit(2);
    }
    shared_path(sub)
}
