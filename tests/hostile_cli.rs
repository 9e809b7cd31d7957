//! Hostile command lines (#15): resource caps checked before any work,
//! one rule for output files (temporary file + rename, directories refused,
//! nothing left behind on error), negative numbers reaching the commands'
//! own checks, and map files that are not regular files or are too large.

mod common;

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

use common::armplan;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("armplan-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn map_and_graph_files_are_checked_before_reading() {
    let dir = scratch("files");
    for (args, expect) in [
        (
            vec!["grid", "/dev/zero", "--start", "0,0", "--goal", "1,1"],
            "/dev/zero: is not a regular file",
        ),
        (
            vec!["grid", "scenes/maps", "--start", "0,0", "--goal", "1,1"],
            "scenes/maps: is a directory",
        ),
        (
            vec!["grid", "--scen", "/dev/zero"],
            "/dev/zero: is not a regular file",
        ),
        (
            vec!["graph", "/dev/zero", "--from", "a", "--to", "b"],
            "/dev/zero: is not a regular file",
        ),
    ] {
        let (ok, _, stderr) = armplan(&args);
        assert!(!ok, "{args:?}");
        assert!(stderr.contains(expect), "{args:?}: {stderr}");
    }
    // ARMPLAN_MAX_FILE caps every read, named in the error.
    let run_capped = |cap: &str, args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_armplan"))
            .args(args)
            .current_dir(ROOT)
            .env("ARMPLAN_MAX_FILE", cap)
            .output()
            .unwrap();
        (
            out.status.success(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let office = [
        "grid",
        "scenes/maps/office.txt",
        "--start",
        "2,2",
        "--goal",
        "3,2",
    ];
    let (ok, stderr) = run_capped("100", &office);
    assert!(!ok);
    assert!(
        stderr.contains("office.txt")
            && stderr.contains("more than the 100 accepted")
            && stderr.contains("ARMPLAN_MAX_FILE"),
        "{stderr}"
    );
    let (ok, stderr) = run_capped("100000", &office);
    assert!(ok, "{stderr}");
    // A tiny PNG declaring 20000 x 20000 pixels is refused from its header.
    let pgm = dir.join("huge.pgm");
    std::fs::write(&pgm, b"P5\n20000 20000\n255\n\x00\x00").unwrap();
    let t = Instant::now();
    let (ok, _, stderr) = armplan(&[
        "grid",
        pgm.to_str().unwrap(),
        "--start",
        "0,0",
        "--goal",
        "1,1",
    ]);
    assert!(
        !ok && stderr.contains("huge.pgm") && stderr.contains("20000x20000"),
        "{stderr}"
    );
    assert!(t.elapsed() < Duration::from_secs(10));
    let _ = std::fs::remove_dir_all(&dir);
}
