//! Hostile command lines (#15): resource caps checked before any work,
//! one rule for output files (temporary file + rename, directories refused,
//! nothing left behind on error), negative numbers reaching the commands'
//! own checks, and map files that are not regular files or are too large.

use crate::common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::common::armplan;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("armplan-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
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
        let out = common::command()
            .args(args)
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

/// A one-case suite: the 2-joint arm in the DoF scene, one planner.
fn tiny_suite(dir: &Path) -> PathBuf {
    let text = format!(
        r#"
name = "tiny"
planners = ["rrt-connect"]
runs = 1
time_limit = 2.0
[[arms]]
scene = "{ROOT}/scenes/bench/dof_scene.toml"
robots = [{{ urdf = "{ROOT}/robots/gen/arm_2dof.urdf", spheres = "{ROOT}/robots/gen/arm_2dof.spheres.toml" }}]
[[arms.queries]]
name = "explicit"
start = [-1.3, 2.0]
goal = [-0.4, 1.2]
"#
    );
    let p = dir.join("suite.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Runs `armplan bench SUITE --out OUT EXTRA…`, timed.
fn bench(suite: &Path, out: &Path, extra: &[&str]) -> (bool, String, String, Duration) {
    let mut args = vec![
        "bench",
        suite.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let t = Instant::now();
    let (ok, stdout, stderr) = armplan(&args);
    (ok, stdout, stderr, t.elapsed())
}

#[test]
fn bench_caps_runs_and_threads_before_any_work() {
    let dir = scratch("bench-caps");
    let suite = tiny_suite(&dir);
    let out = dir.join("out");
    let cores = std::thread::available_parallelism().unwrap().get();
    let too_many = (100_000usize).max(4 * cores + 1).to_string();
    let cases: [(&[&str], &[&str]); 4] = [
        // 5e8 runs: the job list alone would be 16 GB.
        (&["--runs", "500000000"], &["500000000", "1000000"]),
        // u64::MAX runs and shards: hung walking the job numbers.
        (
            &[
                "--runs",
                "18446744073709551615",
                "--shard",
                "1/18446744073709551615",
            ],
            &["18446744073709551615", "1000000"],
        ),
        // 1e6 runs of 1 case x 1 planner is the cap itself; one more is over.
        (&["--runs", "1000001"], &["1000001", "cap of 1000000"]),
        (&["--threads", &too_many], &["--threads", &too_many]),
    ];
    for (args, expect) in cases {
        let (ok, stdout, stderr, took) = bench(&suite, &out, args);
        assert!(!ok, "{args:?} accepted: {stdout}");
        for e in expect {
            assert!(stderr.contains(e), "{args:?}: expected '{e}' in: {stderr}");
        }
        assert!(took < Duration::from_secs(20), "{args:?} took {took:?}");
        assert!(!out.exists(), "{args:?} left {:?}", listing(&out));
    }
    // The threads cap names the limit: 4 x cores.
    let (_, _, stderr, _) = bench(&suite, &out, &["--threads", &too_many]);
    assert!(stderr.contains(&format!("1 to {}", 4 * cores)), "{stderr}");
    // A shard with no runs is refused too, rather than writing an empty file.
    let (ok, _, stderr, _) = bench(&suite, &out, &["--shard", "2/5"]);
    assert!(
        !ok && stderr.contains("--shard") && stderr.contains("only 1 runs"),
        "{stderr}"
    );
    assert!(!out.exists());
    // At the cap of threads, the suite runs and leaves exactly its records.
    let (ok, stdout, stderr, _) = bench(&suite, &out, &["--threads", &(4 * cores).to_string()]);
    assert!(ok, "{stdout}\n{stderr}");
    assert_eq!(listing(&out), vec!["records.jsonl"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bench_refuses_bad_output_targets_and_leaves_nothing() {
    let dir = scratch("bench-out");
    let suite = tiny_suite(&dir);
    // --out is a file.
    let file = dir.join("not-a-dir");
    std::fs::write(&file, "x").unwrap();
    let (ok, _, stderr, _) = bench(&suite, &file, &[]);
    assert!(!ok);
    assert!(
        stderr.contains("not-a-dir") && stderr.contains("not a directory"),
        "{stderr}"
    );
    // The records file would replace a directory.
    let out = dir.join("out");
    std::fs::create_dir_all(out.join("records.jsonl")).unwrap();
    let (ok, stdout, stderr, _) = bench(&suite, &out, &[]);
    assert!(!ok);
    assert!(
        stderr.contains("records.jsonl") && stderr.contains("is a directory"),
        "{stderr}"
    );
    assert!(
        !stdout.contains("loaded in"),
        "checked before loading: {stdout}"
    );
    assert_eq!(listing(&out), vec!["records.jsonl"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn plan_out_directory_is_refused_and_leaves_no_tmp() {
    let dir = scratch("plan-out");
    let target = dir.join("traj");
    std::fs::create_dir_all(&target).unwrap();
    let (ok, stdout, stderr) = armplan(&["plan", "--time", "2", "--out", target.to_str().unwrap()]);
    assert!(!ok, "{stdout}");
    assert!(
        stderr.contains(target.to_str().unwrap()) && stderr.contains("is a directory"),
        "{stderr}"
    );
    assert_eq!(listing(&dir), vec!["traj"], "nothing beside the directory");
    assert!(listing(&target).is_empty());
    // The CSV target too, checked before planning: nothing is written.
    let json = dir.join("t.json");
    let (ok, _, stderr) = armplan(&[
        "plan",
        "--time",
        "2",
        "--out",
        json.to_str().unwrap(),
        "--csv",
        target.to_str().unwrap(),
    ]);
    assert!(!ok && stderr.contains("is a directory"), "{stderr}");
    assert_eq!(listing(&dir), vec!["traj"]);
    // A missing folder is created for the output, and only the file is left.
    let nested = dir.join("a/b/t.json");
    let (ok, _, stderr) = armplan(&["plan", "--time", "2", "--out", nested.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    assert_eq!(listing(&dir.join("a/b")), vec!["t.json"]);
    let _ = std::fs::remove_dir_all(&dir);
}

fn grid_args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut v = vec![
        "grid",
        "scenes/maps/office.txt",
        "--start",
        "2,2",
        "--goal",
        "37,15",
    ];
    v.extend_from_slice(extra);
    v
}

#[test]
fn grid_checks_every_argument_before_searching() {
    let dir = scratch("grid-args");
    let jpg = dir.join("x.jpg");
    let png_dir = dir.join("d.png");
    std::fs::create_dir_all(&png_dir).unwrap();
    let json_dir = dir.join("j");
    std::fs::create_dir_all(&json_dir).unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--png", jpg.to_str().unwrap()], "x.jpg"),
        (vec!["--png", png_dir.to_str().unwrap()], "is a directory"),
        (vec!["--out", json_dir.to_str().unwrap()], "is a directory"),
        (vec!["--block", "5,5"], "--block"),
        (vec!["--algo", "dstar-lite", "--block", "99,99"], "outside"),
    ];
    for (extra, expect) in cases {
        let (ok, stdout, stderr) = armplan(&grid_args(&extra));
        assert!(!ok, "{extra:?} accepted");
        assert!(
            stderr.contains(expect),
            "{extra:?}: expected '{expect}' in {stderr}"
        );
        assert!(
            !stdout.contains("length:"),
            "{extra:?}: searched first: {stdout}"
        );
    }
    assert_eq!(listing(&dir), vec!["d.png", "j"], "nothing written");
    assert!(listing(&png_dir).is_empty() && listing(&json_dir).is_empty());
    // Good targets are written whole, with no temporary file left.
    let png = dir.join("p.png");
    let json = dir.join("p.json");
    let (ok, _, stderr) = armplan(&grid_args(&[
        "--png",
        png.to_str().unwrap(),
        "--out",
        json.to_str().unwrap(),
    ]));
    assert!(ok, "{stderr}");
    assert_eq!(listing(&dir), vec!["d.png", "j", "p.json", "p.png"]);
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn other_writers_refuse_directories_and_leave_nothing() {
    let dir = scratch("writers");
    let target = dir.join("out.urdf");
    std::fs::create_dir_all(&target).unwrap();
    let t = target.to_str().unwrap();
    for args in [
        vec!["gen-arm", "--dof", "3", "-o", t],
        vec![
            "acm",
            "robots/gen/arm_2dof.urdf",
            "--spheres",
            "robots/gen/arm_2dof.spheres.toml",
            "--samples",
            "50",
            "-o",
            t,
        ],
    ] {
        let (ok, _, stderr) = armplan(&args);
        assert!(!ok, "{args:?}");
        assert!(
            stderr.contains(t) && stderr.contains("is a directory"),
            "{args:?}: {stderr}"
        );
        assert_eq!(listing(&dir), vec!["out.urdf"], "{args:?}");
    }
    let spheres = dir.join("s.toml");
    std::fs::create_dir_all(&spheres).unwrap();
    let (ok, stdout, stderr) = armplan(&[
        "spherize",
        "robots/gen/arm_2dof.urdf",
        "-o",
        spheres.to_str().unwrap(),
    ]);
    assert!(!ok && stderr.contains("is a directory"), "{stderr}");
    assert!(stdout.is_empty(), "checked before spherizing: {stdout}");
    assert_eq!(listing(&dir), vec!["out.urdf", "s.toml"]);
    // A good target: the file and nothing else.
    let ok_target = dir.join("arm.urdf");
    let (ok, _, stderr) = armplan(&["gen-arm", "--dof", "3", "-o", ok_target.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    assert_eq!(listing(&dir), vec!["arm.urdf", "out.urdf", "s.toml"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn negative_numbers_reach_the_commands_own_checks() {
    let cases: [(&[&str], &str); 6] = [
        (&["plan", "--time", "-1"], "invalid --time: -1"),
        (&["plan", "--time", "-0.5"], "invalid --time: -0.5"),
        (&["plan", "--seed", "-1"], "'-1' for '--seed"),
        (
            &[
                "grid",
                "scenes/maps/office.txt",
                "--start",
                "2,2",
                "--goal",
                "3,2",
                "--inflate",
                "-1",
            ],
            "inflation radius: -1",
        ),
        (
            &["bench", "scenes/bench/dof.toml", "--runs", "-3"],
            "'-3' for '--runs",
        ),
        (
            &["gen-arm", "--dof", "-2", "-o", "/tmp/never.urdf"],
            "'-2' for '--dof",
        ),
    ];
    for (args, expect) in cases {
        let (ok, _, stderr) = armplan(args);
        assert!(!ok, "{args:?} accepted");
        assert!(
            !stderr.contains("unexpected argument"),
            "{args:?}: {stderr}"
        );
        assert!(
            stderr.contains(expect),
            "{args:?}: expected '{expect}' in {stderr}"
        );
    }
    // A negative value that is valid is accepted (start/goal and tolerance
    // already were).
    let (ok, _, stderr) = armplan(&[
        "grid",
        "scenes/maps/office.yaml",
        "--world",
        "--start",
        "-1.75,0.55",
        "--goal",
        "-1.65,0.55",
    ]);
    assert!(ok, "{stderr}");
}

#[test]
fn plan_refuses_a_directory_as_output_before_planning() {
    let dir = std::env::temp_dir().join(format!("armplan-plan-outdir-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let o = common::command()
        .args(["plan", "--out", dir.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(!out.contains("result:"), "it planned first: {out}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("error: "));
    let mut tmp = dir.clone().into_os_string();
    tmp.push(".tmp");
    assert!(!std::path::Path::new(&tmp).exists());
}
