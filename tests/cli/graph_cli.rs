//! `armplan graph` contract: `path:` and `cost:` lines, integral costs
//! without `.0`, JSON input, and errors on stderr with a non-zero exit.

use crate::common::armplan;

#[test]
fn graph_prints_path_and_cost() {
    for algo in ["dijkstra", "astar", "bidirectional"] {
        let (ok, out, err) = armplan(&[
            "graph",
            "scenes/graphs/example.toml",
            "--from",
            "A",
            "--to",
            "Z",
            "--algo",
            algo,
        ]);
        assert!(ok, "{err}");
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines[0], "path: A C B D Z", "{algo}");
        assert_eq!(lines[1], "cost: 14", "{algo}");
        assert!(lines[2].starts_with("expansions: "));
    }
    let (ok, out, _) = armplan(&[
        "graph",
        "scenes/graphs/romania.toml",
        "--from",
        "Arad",
        "--to",
        "Bucharest",
        "--algo",
        "astar",
    ]);
    assert!(ok);
    assert!(
        out.starts_with("path: Arad Sibiu Rimnicu_Vilcea Pitesti Bucharest\ncost: 418\n"),
        "{out}"
    );
    // BFS: fewest edges; the cost is that path's weight.
    let (ok, out, _) = armplan(&[
        "graph",
        "scenes/graphs/romania.toml",
        "--from",
        "Arad",
        "--to",
        "Bucharest",
        "--algo",
        "bfs",
    ]);
    assert!(ok);
    assert!(
        out.starts_with("path: Arad Sibiu Fagaras Bucharest\ncost: 450\n"),
        "{out}"
    );
}

#[test]
fn graph_json_and_fractional_cost() {
    let dir = std::env::temp_dir().join(format!("armplan-graph-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("g.json");
    std::fs::write(
        &p,
        r#"{"directed": true, "edges": [{"from": "s", "to": "m", "cost": 0.1}, {"from": "m", "to": "t", "cost": 0.2}],
            "nodes": {"s": {"x": 0, "y": 0}, "m": {"x": 0.1, "y": 0}, "t": {"x": 0.2, "y": 0.1}}}"#,
    )
    .unwrap();
    let (ok, out, err) = armplan(&[
        "graph",
        p.to_str().unwrap(),
        "--from",
        "s",
        "--to",
        "t",
        "--algo",
        "astar",
    ]);
    assert!(ok, "{err}");
    assert!(
        out.starts_with("path: s m t\ncost: 0.30000000000000004\n"),
        "{out}"
    );
    // Directed: no way back.
    let (ok, _, err) = armplan(&["graph", p.to_str().unwrap(), "--from", "t", "--to", "s"]);
    assert!(!ok);
    assert_eq!(err.trim(), "error: no path from 't' to 's'");
}

#[test]
fn graph_errors_exit_non_zero() {
    let (ok, _, err) = armplan(&[
        "graph",
        "scenes/graphs/example.toml",
        "--from",
        "A",
        "--to",
        "Q",
    ]);
    assert!(!ok && err.contains("unknown graph node 'Q'"), "{err}");
    let (ok, _, err) = armplan(&[
        "graph",
        "scenes/graphs/missing.toml",
        "--from",
        "A",
        "--to",
        "Z",
    ]);
    assert!(
        !ok && err.starts_with("error: ") && err.contains("missing.toml"),
        "{err}"
    );
}
