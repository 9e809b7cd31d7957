//! `armplan polygon` contract: `length:` / `nodes:` / `edges:` / `time:`
//! lines on polygon files and grid maps, `--radius`, `--png`, and errors on
//! stderr with a non-zero exit; `--algo boustrophedon --spacing W` (no
//! `--goal`) prints `cells:` / `length:` / `lanes:` / `time:`.

use crate::common::armplan;

fn field<'a>(stdout: &'a str, prefix: &str) -> &'a str {
    stdout
        .lines()
        .find_map(|l| l.strip_prefix(prefix))
        .unwrap_or_else(|| panic!("no '{prefix}' line in:\n{stdout}"))
}

fn temp(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("armplan-polygon-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

const SQUARE: &str = "bounds = [0, 0, 10, 10]\n[[obstacle]]\nname = \"block\"\n\
                      points = [[4, 4], [6, 4], [6, 6], [4, 6]]\n";

#[test]
fn polygon_file_prints_the_known_length() {
    let map = temp("square.toml", SQUARE);
    let png = temp("square.png", "");
    for algo in ["visibility", "reduced-visibility"] {
        let (ok, out, err) = armplan(&[
            "polygon", &map, "--start", "2,5", "--goal", "8,5", "--algo", algo, "--png", &png,
        ]);
        assert!(ok, "{err}");
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines.len(), 4, "{out}");
        assert!(lines[0].starts_with("length: ") && lines[3].starts_with("time: "));
        let len: f64 = field(&out, "length: ").parse().unwrap();
        // Two diagonals of √5 and the side of 2.
        assert!((len - (2.0 * 5f64.sqrt() + 2.0)).abs() < 1e-12, "{len}");
        assert_eq!(field(&out, "nodes: "), "4");
        let img = image::open(&png).unwrap();
        assert!(img.width() >= 100);
    }
    // The cell decomposition: through the portals (4, 2) and (6, 2), 2·√13 + 2.
    let (ok, out, err) = armplan(&[
        "polygon", &map, "--start", "2,5", "--goal", "8,5", "--algo", "cells", "--png", &png,
    ]);
    assert!(ok, "{err}");
    let len: f64 = field(&out, "length: ").parse().unwrap();
    assert!((len - (2.0 * 13f64.sqrt() + 2.0)).abs() < 1e-12, "{len}");
    assert_eq!(field(&out, "nodes: "), "4");
    // The Voronoi roadmap: round the block at a distance, longer than the
    // shortest path.
    let (ok, out, err) = armplan(&[
        "polygon", &map, "--start", "2,5", "--goal", "8,5", "--algo", "voronoi", "--png", &png,
    ]);
    assert!(ok, "{err}");
    let len: f64 = field(&out, "length: ").parse().unwrap();
    assert!(len > 2.0 * 5f64.sqrt() + 2.0 + 1.0 && len < 20.0, "{len}");
    // A disc of radius 1: longer, still round the block.
    let (ok, out, err) = armplan(&[
        "polygon", &map, "--start", "1,5", "--goal", "9,5", "--radius", "1",
    ]);
    assert!(ok, "{err}");
    let len: f64 = field(&out, "length: ").parse().unwrap();
    let exact = 6.0 + 2.0 * ((1f64 / 3.0).atan() + (0.1f64).sqrt().asin()) + 2.0;
    assert!(
        len >= exact - 1e-9 && len < exact + 0.01,
        "{len} vs {exact}"
    );
}

#[test]
fn grid_map_is_converted_and_beats_theta() {
    let args = [
        "scenes/maps/office.txt",
        "--start",
        "2,2",
        "--goal",
        "37,15",
    ];
    let (ok, grid_out, err) = armplan(&[&["grid"][..], &args, &["--algo", "theta"]].concat());
    assert!(ok, "{err}");
    let theta: f64 = field(&grid_out, "length: ").parse().unwrap();
    let mut lengths = Vec::new();
    for algo in ["visibility", "reduced-visibility"] {
        let (ok, out, err) = armplan(&[&["polygon"][..], &args, &["--algo", algo]].concat());
        assert!(ok, "{err}");
        lengths.push(field(&out, "length: ").parse::<f64>().unwrap());
    }
    assert!((lengths[0] - lengths[1]).abs() < 1e-9, "{lengths:?}");
    assert!(lengths[0] <= theta + 1e-9, "{lengths:?} vs Theta* {theta}");
}

#[test]
fn polygon_errors_exit_non_zero() {
    let map = temp("square-err.toml", SQUARE);
    let bad = temp(
        "bad.toml",
        "bounds = [0, 0, 10, 10]\n[[obstacle]]\npoints = [[1, 1]]\n",
    );
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["polygon", &map, "--start", "5,5", "--goal", "8,5"],
            "inside obstacle 'block'",
        ),
        (
            vec!["polygon", &map, "--start", "2,5", "--goal", "11,5"],
            "outside the map's box",
        ),
        (
            vec![
                "polygon", &map, "--start", "2,5", "--goal", "8,5", "--radius", "-1",
            ],
            "radius",
        ),
        (
            vec!["polygon", &map, "--start", "2", "--goal", "8,5"],
            "expected X,Y",
        ),
        (
            vec![
                "polygon", &map, "--start", "2,5", "--goal", "8,5", "--algo", "rrt",
            ],
            "rrt",
        ),
        (
            vec!["polygon", &bad, "--start", "2,5", "--goal", "8,5"],
            "at least 3 points",
        ),
        (
            vec![
                "polygon",
                "scenes/maps/office.txt",
                "--start",
                "0,0",
                "--goal",
                "37,15",
            ],
            "start cell (0, 0) is not free",
        ),
        (
            vec![
                "polygon",
                "scenes/maps/office.txt",
                "--start",
                "2.5,2",
                "--goal",
                "37,15",
            ],
            "whole numbers",
        ),
    ];
    for (args, want) in cases {
        let (ok, out, err) = armplan(&args);
        assert!(!ok, "{args:?}: {out}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

#[test]
fn polygon_boustrophedon_prints_cells_and_the_coverage_length() {
    // A 10 × 4 box, spacing 3: 4 gaps of 2.5, round the box (28) and three
    // inner lanes of 4 with joins of 2.5: 47.5; one cell, 5 lanes.
    let empty = temp("empty.toml", "bounds = [0, 0, 10, 4]\n");
    let (ok, out, err) = armplan(&[
        "polygon",
        &empty,
        "--start",
        "0,0",
        "--algo",
        "boustrophedon",
        "--spacing",
        "3",
    ]);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 4, "{out}");
    assert_eq!(lines[0], "cells: 1");
    assert_eq!(lines[1], "length: 47.5");
    assert_eq!(lines[2], "lanes: 5");
    assert!(lines[3].starts_with("time: ") && lines[3].ends_with(" ms"));
    // The square in a box: left, below, above, right; with --png and --radius.
    let map = temp("square-cover.toml", SQUARE);
    let png = temp("square-cover.png", "");
    let (ok, out, err) = armplan(&[
        "polygon",
        &map,
        "--start",
        "1,1",
        "--algo",
        "boustrophedon",
        "--spacing",
        "0.5",
        "--png",
        &png,
    ]);
    assert!(ok, "{err}");
    assert_eq!(field(&out, "cells: "), "4");
    assert!(image::open(&png).unwrap().width() >= 100);
    let (ok, out, err) = armplan(&[
        "polygon",
        &map,
        "--start",
        "1,1",
        "--algo",
        "boustrophedon",
        "--spacing",
        "0.5",
        "--radius",
        "0.5",
    ]);
    assert!(ok, "{err}");
    let len: f64 = field(&out, "length: ").parse().unwrap();
    assert!(len > 100.0, "{len}");
    // A grid map: cells stand for their centres.
    let (ok, out, err) = armplan(&[
        "polygon",
        "scenes/maps/office.txt",
        "--start",
        "2,2",
        "--algo",
        "boustrophedon",
        "--spacing",
        "1",
    ]);
    assert!(ok, "{err}");
    assert!(field(&out, "cells: ").parse::<usize>().unwrap() > 1);
}

#[test]
fn polygon_goal_and_spacing_go_with_the_algorithm() {
    let map = temp("square-args.toml", SQUARE);
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["polygon", &map, "--start", "2,5"],
            "invalid --goal: (none) (--algo visibility needs a goal (only --algo boustrophedon takes none))",
        ),
        (
            vec!["polygon", &map, "--start", "2,5", "--algo", "cells"],
            "--algo cells needs a goal",
        ),
        (
            vec![
                "polygon", &map, "--start", "2,5", "--goal", "8,5", "--spacing", "1",
            ],
            "invalid --spacing: 1 (only --algo boustrophedon takes a spacing)",
        ),
        (
            vec![
                "polygon",
                &map,
                "--start",
                "2,5",
                "--goal",
                "8,5",
                "--algo",
                "boustrophedon",
                "--spacing",
                "1",
            ],
            "takes no goal",
        ),
        (
            vec!["polygon", &map, "--start", "2,5", "--algo", "boustrophedon"],
            "invalid --spacing: (none)",
        ),
        (
            vec![
                "polygon",
                &map,
                "--start",
                "2,5",
                "--algo",
                "boustrophedon",
                "--spacing",
                "0",
            ],
            "invalid spacing: 0 (must be a positive, finite number)",
        ),
        (
            vec![
                "polygon",
                &map,
                "--start",
                "5,5",
                "--algo",
                "boustrophedon",
                "--spacing",
                "1",
            ],
            "inside obstacle 'block'",
        ),
    ];
    for (args, want) in cases {
        let (ok, out, err) = armplan(&args);
        assert!(!ok, "{args:?}: {out}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

#[test]
fn simplify_fills_a_notch_and_refuses_a_bad_tolerance() {
    // A notch 1 deep in a block's top side; the start sits in it. Filled at
    // tolerance 1 (the start is then inside the obstacle), kept at 0.5
    // (the path leaves the notch by its corner (2, 1), runs along the top
    // of cell (1, 1) to the block's corner (1, 1) and down to (0.5, 2.5)).
    let map = temp("notch.txt", "......\n.#.##.\n.####.\n......\n");
    let (ok, out, err) = armplan(&[
        "polygon",
        &map,
        "--start",
        "2,1",
        "--goal",
        "0,2",
        "--simplify",
        "0.5",
    ]);
    assert!(ok, "{err}");
    let len: f64 = field(&out, "length: ").parse().unwrap();
    let want = 0.5f64.hypot(0.5) + 1.0 + 0.5f64.hypot(1.5);
    assert!((len - want).abs() < 1e-12, "{len} vs {want}");
    let (ok, _, err) = armplan(&[
        "polygon",
        &map,
        "--start",
        "2,1",
        "--goal",
        "0,2",
        "--simplify",
        "1",
    ]);
    assert!(!ok);
    assert!(
        err.contains("start") && err.contains("inside obstacle"),
        "{err}"
    );
    let (ok, _, err) = armplan(&[
        "polygon",
        &map,
        "--start",
        "0,0",
        "--goal",
        "0,2",
        "--simplify",
        "-1",
    ]);
    assert!(!ok);
    assert!(
        err.contains("simplification tolerance") && err.contains("-1"),
        "{err}"
    );
}

#[test]
fn potential_field_stuck_exits_1_escapes_reach() {
    let map = temp("cup.toml", CUP);
    let png = temp("cup.png", "");
    let args = [
        "polygon",
        &map,
        "--start",
        "2,5",
        "--goal",
        "16.5,5",
        "--algo",
        "potential",
    ];
    let (code, out, err) = run_code(&[&args[..], &["--png", &png]].concat());
    assert_eq!(code, Some(1), "{out}{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 2, "{out}");
    let at = lines[0]
        .strip_prefix("result: stuck (local minimum at ")
        .and_then(|r| r.strip_suffix(')'))
        .unwrap_or_else(|| panic!("{out}"));
    let (x, y) = at.split_once(',').unwrap();
    let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
    assert!((x - 10.689).abs() < 0.01 && (y - 5.0).abs() < 1e-3, "{at}");
    let walked: f64 = field(&out, "walked: ").parse().unwrap();
    assert!(walked >= x - 2.0 && walked < x - 1.5, "{walked}");
    assert!(
        err.contains(&format!(
            "potential did not reach the goal: stuck (local minimum at {at})"
        )),
        "{err}"
    );
    assert!(image::open(&png).unwrap().width() >= 100);
    // Navigation escape: the visibility graph's path from the minimum.
    let (code, out, err) = run_code(&[&args[..], &["--escape", "nav"]].concat());
    assert_eq!(code, Some(0), "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 5, "{out}");
    assert_eq!(lines[0], format!("escapes: {at}"));
    assert_eq!(lines[1], "result: reached");
    assert!(lines[2].starts_with("length: ") && lines[3].starts_with("steps: "));
    assert!(
        lines[4].starts_with("time: ") && lines[4].ends_with(" ms"),
        "{out}"
    );
    // Random walks, seeded: the same lines twice.
    let walk = [
        &args[..],
        &[
            "--escape",
            "walk",
            "--walk-steps",
            "40",
            "--walk-tries",
            "20",
            "--seed",
            "5",
        ],
    ]
    .concat();
    let (code, out, err) = run_code(&walk);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(field(&out, "escapes: ").split(' ').count(), 5, "{out}");
    assert_eq!(field(&out, "result: "), "reached");
    let (_, again, _) = run_code(&walk);
    assert_eq!(field(&out, "length: "), field(&again, "length: "));
    // Bad escape, gain or start: an error naming it, exit non-zero.
    for (extra, want) in [
        (vec!["--escape", "jump"], "jump"),
        (vec!["--repulsive-gain", "NaN"], "repulsive gain"),
        (
            vec!["--walk-steps", "0", "--escape", "walk"],
            "random-walk escape steps",
        ),
    ] {
        let (code, _, err) = run_code(&[&args[..], &extra].concat());
        assert!(code != Some(0) && err.contains(want), "{extra:?}: {err}");
    }
    let (code, _, err) = run_code(&[
        "polygon",
        &map,
        "--start",
        "12.5,5",
        "--goal",
        "16.5,5",
        "--algo",
        "potential",
    ]);
    assert!(
        code == Some(1) && err.contains("inside obstacle 'cup'"),
        "{err}"
    );
}

#[test]
fn potential_field_reaches_in_an_empty_box_and_on_grid_maps() {
    let map = temp("empty.toml", "bounds = [0, 0, 20, 20]\n");
    let (code, out, err) = run_code(&[
        "polygon",
        &map,
        "--start",
        "5,10",
        "--goal",
        "15,10",
        "--algo",
        "potential",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 4, "{out}");
    assert_eq!(lines[0], "result: reached");
    let len: f64 = field(&out, "length: ").parse().unwrap();
    assert!((len - 10.0).abs() < 1e-9, "{len}");
    assert!(lines[2].starts_with("steps: ") && lines[3].starts_with("time: "));
    // scenes/maps/cup.txt as polygons, a disc of radius 0.3: stuck in the
    // cup (inside x ∈ [14, 20], y ∈ [5, 11] in cells), exit 1; with the
    // navigation escape, reached.
    let args = [
        "polygon",
        "scenes/maps/cup.txt",
        "--start",
        "2,8",
        "--goal",
        "28,8",
        "--algo",
        "potential",
        "--radius",
        "0.3",
    ];
    let (code, out, _) = run_code(&args);
    assert_eq!(code, Some(1), "{out}");
    let at = field(&out, "result: stuck (local minimum at ");
    let (x, y) = at.trim_end_matches(')').split_once(',').unwrap();
    let (x, y): (f64, f64) = (x.parse().unwrap(), y.parse().unwrap());
    assert!(x > 14.0 && x < 20.0 && y > 5.0 && y < 11.0, "{at}");
    let (code, out, err) = run_code(&[&args[..], &["--escape", "nav"]].concat());
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(field(&out, "result: "), "reached");
}

const CUP: &str = "bounds = [0, 0, 20, 10]\n[[obstacle]]\nname = \"cup\"\n\
                   points = [[10, 2], [13, 2], [13, 8], [10, 8], [10, 7], [12, 7], [12, 3], [10, 3]]\n";

/// Runs armplan: (exit code, stdout, stderr).
fn run_code(args: &[&str]) -> (Option<i32>, String, String) {
    let out = crate::common::command().args(args).output().unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}
