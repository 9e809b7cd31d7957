//! `armplan grid` contract: `length:` / `expansions:` / `time:` lines, the
//! PNG and JSON outputs, the Moving AI runner's final `agreement:` line, and
//! errors on stderr with a non-zero exit.

use crate::common::armplan;

use crate::common;

fn field<'a>(stdout: &'a str, prefix: &str) -> &'a str {
    stdout
        .lines()
        .find_map(|l| l.strip_prefix(prefix))
        .unwrap_or_else(|| panic!("no '{prefix}' line in:\n{stdout}"))
}

#[test]
fn grid_prints_length_expansions_time() {
    let dir = std::env::temp_dir().join(format!("armplan-grid-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("p.png");
    let json = dir.join("p.json");
    let mut lengths = Vec::new();
    for algo in [
        "astar",
        "dijkstra",
        "jps",
        "dt",
        "dstar-lite",
        "bfs",
        "theta",
        "lazy-theta",
    ] {
        let (ok, out, err) = armplan(&[
            "grid",
            "scenes/maps/office.txt",
            "--start",
            "2,2",
            "--goal",
            "37,15",
            "--algo",
            algo,
            "--png",
            png.to_str().unwrap(),
            "--out",
            json.to_str().unwrap(),
        ]);
        assert!(ok, "{algo}: {err}");
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines.len(), 3, "{out}");
        assert!(
            lines[0].starts_with("length: ")
                && lines[1].starts_with("expansions: ")
                && lines[2].starts_with("time: ")
        );
        let len: f64 = field(&out, "length: ").parse().unwrap();
        let exp: usize = field(&out, "expansions: ").parse().unwrap();
        assert!(field(&out, "time: ").ends_with(" ms"));
        assert!(exp > 0);
        lengths.push((algo, len));
        let img = image::open(&png).unwrap();
        assert!(img.width() >= 40 && img.height() >= 18);
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        assert_eq!(v["cells"][0], serde_json::json!([2, 2]));
        assert_eq!(v["length_cells"].as_f64().unwrap(), len);
    }
    // The optimal planners agree; any-angle ones are no longer; BFS no shorter.
    let opt = lengths[0].1;
    for &(algo, l) in &lengths {
        match algo {
            "astar" | "dijkstra" | "jps" | "dt" | "dstar-lite" => {
                assert!((l - opt).abs() < 1e-9, "{algo} {l}")
            }
            "bfs" => assert!(l >= opt - 1e-9),
            _ => assert!(l <= opt + 1e-9, "{algo} {l}"),
        }
    }
}

#[test]
fn grid_world_coordinates_and_inflation() {
    // office.yaml: 0.1 m cells, origin (-2, -1). Cell (2, 2) has its centre
    // at (-1.75, 0.55); (37, 15) at (1.75, -0.75).
    let (ok, out, err) = armplan(&[
        "grid",
        "scenes/maps/office.yaml",
        "--world",
        "--start",
        "-1.75,0.55",
        "--goal",
        "1.75,-0.75",
    ]);
    assert!(ok, "{err}");
    let (ok2, out2, _) = armplan(&[
        "grid",
        "scenes/maps/office.txt",
        "--start",
        "2,2",
        "--goal",
        "37,15",
    ]);
    assert!(ok2);
    assert_eq!(field(&out, "length: "), field(&out2, "length: "));
    // Inflating by 0.1 m closes the one-cell doors.
    let (ok, _, err) = armplan(&[
        "grid",
        "scenes/maps/office.yaml",
        "--world",
        "--start",
        "-1.75,0.55",
        "--goal",
        "1.75,-0.75",
        "--inflate",
        "0.1",
    ]);
    assert!(!ok);
    assert!(err.starts_with("error: no path"), "{err}");
}

#[test]
fn grid_errors_exit_non_zero() {
    for (args, want) in [
        (
            vec![
                "grid",
                "scenes/maps/office.txt",
                "--start",
                "99,2",
                "--goal",
                "3,3",
            ],
            "outside",
        ),
        (
            vec![
                "grid",
                "scenes/maps/office.txt",
                "--start",
                "0,0",
                "--goal",
                "3,3",
            ],
            "not free",
        ),
        (
            vec![
                "grid",
                "scenes/maps/office.txt",
                "--start",
                "1,1",
                "--goal",
                "3,3",
                "--connectivity",
                "6",
            ],
            "4 or 8",
        ),
        (
            vec![
                "grid",
                "scenes/maps/nope.map",
                "--start",
                "1,1",
                "--goal",
                "3,3",
            ],
            "nope.map",
        ),
        (
            vec![
                "grid",
                "scenes/maps/office.txt",
                "--start",
                "1.5,1",
                "--goal",
                "3,3",
            ],
            "whole numbers",
        ),
    ] {
        let (ok, out, err) = armplan(&args);
        assert!(!ok, "{args:?}: {out}");
        assert!(
            err.starts_with("error: ") && err.contains(want),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn scen_runner_prints_agreement_line() {
    let Some(shared) = common::data("") else {
        return;
    };
    let scen = format!("{shared}/benchmarks/movingai/arena2.map.scen");
    for algo in ["astar", "jps"] {
        let (ok, out, err) = armplan(&["grid", "--scen", &scen, "--algo", algo]);
        assert!(ok, "{err}");
        let last = out.lines().last().unwrap();
        assert_eq!(last, "agreement: 910/910 within 1e-5", "{out}");
        assert!(out.contains("time per query: "));
    }
    // With an explicit --map, and a disagreeing planner (any-angle is shorter).
    let map = format!("{shared}/benchmarks/movingai/rmtst01.map");
    let scen = format!("{shared}/benchmarks/movingai/rmtst01.map.scen");
    let (ok, out, _) = armplan(&["grid", "--scen", &scen, "--map", &map, "--algo", "dijkstra"]);
    assert!(ok);
    assert_eq!(
        out.lines().last().unwrap(),
        "agreement: 470/470 within 1e-5"
    );
    let (ok, out, _) = armplan(&["grid", "--scen", &scen, "--algo", "theta"]);
    assert!(ok);
    let last = out.lines().last().unwrap();
    let n: usize = last
        .strip_prefix("agreement: ")
        .unwrap()
        .split('/')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(n < 470 && last.ends_with("/470 within 1e-5"), "{last}");
}

#[test]
fn voronoi_prints_length_along_the_corridor_midline() {
    // A corridor three cells wide (rows 1–3) between walls in rows 0 and 4:
    // the skeleton is the middle row. From (0, 1) the retraction climbs one
    // diagonal step to (1, 2) (clearance 2), the path runs along row 2 to
    // (7, 2) and steps down to the goal: √2 + 6 + √2 cells.
    let map = crate::grid_local_cli::temp_map(
        "voronoi-corridor.txt",
        "#########\n.........\n.........\n.........\n#########\n",
    );
    let dir = std::env::temp_dir().join(format!("armplan-grid-cli-vor-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("p.json");
    let (ok, out, err) = armplan(&[
        "grid",
        &map,
        "--start",
        "0,1",
        "--goal",
        "8,3",
        "--algo",
        "voronoi",
        "--out",
        json.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "length: 8.82842712474619", "{out}");
    assert!(lines[1].starts_with("expansions: ") && lines[2].starts_with("time: "));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let mut cells = vec![[0, 1]];
    cells.extend((1..=7).map(|x| [x, 2]));
    cells.push([8, 3]);
    assert_eq!(v["cells"], serde_json::json!(cells));
    // A blocked start is refused like every other planner's.
    let (ok, _, err) = armplan(&[
        "grid", &map, "--start", "0,0", "--goal", "8,3", "--algo", "voronoi",
    ]);
    assert!(!ok && err.contains("start"), "{err}");
}
