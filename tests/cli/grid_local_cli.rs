//! `armplan grid --algo potential|nav|bug1|bug2|distbug|wander|lrta|rtaa|rd`
//! contract: the `result:` line (and `trial i:` lines for the real-time
//! searches), `length:` when the goal is reached, exit 1 when it is not.

use crate::common::armplan;

const CUP: &str = "...............\n\
                   ...............\n\
                   .......####....\n\
                   ..........#....\n\
                   ..........#....\n\
                   ..........#....\n\
                   .......####....\n\
                   ...............\n\
                   ...............\n";

pub fn temp_map(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("armplan-local-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn field<'a>(stdout: &'a str, prefix: &str) -> &'a str {
    stdout
        .lines()
        .find_map(|l| l.strip_prefix(prefix))
        .unwrap_or_else(|| panic!("no '{prefix}' line in:\n{stdout}"))
}

#[test]
fn potential_field_stuck_nav_reached() {
    let map = temp_map("cup.txt", CUP);
    let args = ["grid", &map, "--start", "1,4", "--goal", "13,4"];
    let (ok, out, err) =
        armplan(&[&args[..], &["--algo", "potential", "--repulsive-gain", "0"]].concat());
    assert!(!ok, "{out}");
    assert_eq!(
        out.lines().next(),
        Some("result: stuck (local minimum at 9,4)"),
        "{out}"
    );
    assert_eq!(field(&out, "walked: "), "8");
    assert!(err.contains("potential did not reach the goal"), "{err}");
    let (ok, out, err) = armplan(&[&args[..], &["--algo", "nav"]].concat());
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "result: reached", "{out}");
    assert!(
        lines[1].starts_with("length: ") && lines[3].starts_with("time: "),
        "{out}"
    );
    let (ok, astar, _) = armplan(&[&args[..], &["--algo", "astar"]].concat());
    assert!(ok);
    assert_eq!(field(&out, "length: "), field(&astar, "length: "));
}

#[test]
fn potential_field_escapes_print_where_they_left() {
    let map = temp_map("cup-escape.txt", CUP);
    let args = [
        "grid",
        &map,
        "--start",
        "1,4",
        "--goal",
        "13,4",
        "--algo",
        "potential",
        "--repulsive-gain",
        "0",
    ];
    let (ok, out, err) = armplan(&[&args[..], &["--escape", "nav"]].concat());
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "escapes: 9,4", "{out}");
    assert_eq!(lines[1], "result: reached", "{out}");
    assert!(lines[2].starts_with("length: "), "{out}");
    let walk = [
        &args[..],
        &["--escape", "walk", "--walk-tries", "200", "--seed", "7"],
    ]
    .concat();
    let (ok, out, err) = armplan(&walk);
    assert!(ok, "{err}");
    assert!(
        out.lines().next().unwrap().starts_with("escapes: 9,4"),
        "{out}"
    );
    let (_, again, _) = armplan(&walk);
    assert_eq!(field(&out, "length: "), field(&again, "length: "));
    let (ok, _, err) = armplan(&[&args[..], &["--escape", "jump"]].concat());
    assert!(!ok && err.contains("jump"), "{err}");
}

const WALL: &str = ".........\n....#....\n....#....\n....#....\n.........\n";

const E_BOX: &str = "...............\n\
                     .#########.....\n\
                     .#.......#.....\n\
                     .#.#######.....\n\
                     .#.......#.....\n\
                     .#.#######.....\n\
                     .#.......#.....\n\
                     .#########.....\n\
                     ...............\n";

#[test]
fn bug_family_reached_and_unreachable() {
    let wall = temp_map("wall.txt", WALL);
    let e = temp_map("e.txt", E_BOX);
    for (algo, len) in [
        ("bug1", "24"),
        ("bug2", "12"),
        ("distbug", "12"),
        ("wander", "12"),
    ] {
        let (ok, out, err) = armplan(&[
            "grid", &wall, "--start", "0,2", "--goal", "8,2", "--algo", algo,
        ]);
        assert!(ok, "{algo}: {err}");
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines[0], "result: reached", "{out}");
        assert_eq!(lines[1], "hits: 3,2", "{out}");
        assert_eq!(field(&out, "length: "), len, "{algo}");
        let (ok, out, err) = armplan(&[
            "grid", &e, "--start", "12,4", "--goal", "8,4", "--algo", algo,
        ]);
        assert!(!ok, "{algo}: {out}");
        assert_eq!(
            out.lines().next(),
            Some("result: unreachable"),
            "{algo}: {out}"
        );
        assert!(
            err.contains(&format!("{algo} did not reach the goal: unreachable")),
            "{err}"
        );
    }
    // Sensor settings are checked.
    let (ok, _, err) = armplan(&[
        "grid",
        &wall,
        "--start",
        "0,2",
        "--goal",
        "8,2",
        "--algo",
        "distbug",
        "--sensor-range",
        "0",
    ]);
    assert!(!ok && err.contains("sensor range"), "{err}");
}

#[test]
fn real_time_search_prints_one_line_per_trial() {
    let map = temp_map("cup-rt.txt", CUP);
    let args = ["grid", &map, "--start", "1,4", "--goal", "13,4"];
    let (ok, astar, _) = armplan(&[&args[..], &["--algo", "astar"]].concat());
    assert!(ok);
    let opt: f64 = field(&astar, "length: ").parse().unwrap();
    for algo in ["lrta", "rtaa"] {
        let (ok, out, err) = armplan(
            &[
                &args[..],
                &["--algo", algo, "--lookahead", "2", "--trials", "40"],
            ]
            .concat(),
        );
        assert!(ok, "{algo}: {err}");
        let lines: Vec<&str> = out.lines().collect();
        assert_eq!(lines.len(), 43, "{out}");
        for (i, l) in lines[..40].iter().enumerate() {
            assert!(l.starts_with(&format!("trial {}: length ", i + 1)), "{l}");
            assert!(l.ends_with(" steps)"), "{l}");
        }
        assert!(lines[40].starts_with("length: ") && lines[42].starts_with("time: "));
        // Converged: the last trial and `length:` are the optimum (up to
        // the order of the additions).
        let len: f64 = field(&out, "length: ").parse().unwrap();
        assert!((len - opt).abs() < 1e-9, "{algo}: {out}");
        let last = lines[39].strip_prefix("trial 40: length ").unwrap();
        let last: f64 = last.split(' ').next().unwrap().parse().unwrap();
        assert_eq!(last, len);
    }
    let (ok, _, err) = armplan(&[&args[..], &["--algo", "rtaa", "--trials", "0"]].concat());
    assert!(!ok && err.contains("trials"), "{err}");
    // On the unknown map (--reveal): the same lines, converged to the optimum.
    let (ok, out, err) = armplan(
        &[
            &args[..],
            &[
                "--algo",
                "lrta",
                "--lookahead",
                "2",
                "--trials",
                "60",
                "--reveal",
                "2",
            ],
        ]
        .concat(),
    );
    assert!(ok, "{err}");
    assert!(out.starts_with("trial 1: length "), "{out}");
    let len: f64 = field(&out, "length: ").parse().unwrap();
    assert!((len - opt).abs() < 1e-9, "{out}");
    let (ok, _, err) = armplan(&[&args[..], &["--algo", "lrta", "--reveal", "1"]].concat());
    assert!(!ok && err.contains("sensing radius"), "{err}");
}

#[test]
fn reaction_diffusion_prints_like_the_searches() {
    let (ok, out, err) = armplan(&[
        "grid",
        "scenes/maps/office.txt",
        "--start",
        "2,2",
        "--goal",
        "37,15",
        "--algo",
        "rd",
    ]);
    assert!(ok, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 3, "{out}");
    let len: f64 = field(&out, "length: ").parse().unwrap();
    let (_, astar, _) = armplan(&[
        "grid",
        "scenes/maps/office.txt",
        "--start",
        "2,2",
        "--goal",
        "37,15",
    ]);
    let opt: f64 = field(&astar, "length: ").parse().unwrap();
    assert!(len >= opt - 1e-9 && len <= 1.1 * opt, "{len} vs {opt}");
}

/// The colour of the pixel at the centre of cell `(x, y)` in a `--png`
/// of scale `scale` (pixels per cell).
fn pixel(img: &image::RgbImage, (x, y): (u32, u32), scale: u32) -> [u8; 3] {
    img.get_pixel(x * scale + scale / 2, y * scale + scale / 2)
        .0
}

#[test]
fn png_shades_fields_and_marks_hits_leaves_and_stops() {
    let cup = temp_map("cup-png.txt", CUP);
    let png = temp_map("field.png", "");
    // 15 × 9 cells: 16 pixels a cell.
    let args = [
        "grid", &cup, "--start", "1,4", "--goal", "13,4", "--png", &png,
    ];
    let (ok, out, _) =
        armplan(&[&args[..], &["--algo", "potential", "--repulsive-gain", "0"]].concat());
    assert!(!ok, "{out}");
    let img = image::open(&png).unwrap().to_rgb8();
    assert_eq!((img.width(), img.height()), (15 * 16, 9 * 16));
    // The stuck cell black, the goal blue, a blocked cell black, and the
    // field's shading: free cells away from the walk are neither white nor
    // all one colour.
    assert_eq!(pixel(&img, (9, 4), 16), [0, 0, 0]);
    assert_eq!(pixel(&img, (13, 4), 16), [0, 90, 230]);
    assert_eq!(pixel(&img, (10, 3), 16), [0, 0, 0]);
    let shades: std::collections::BTreeSet<[u8; 3]> = [(14, 0), (7, 8), (0, 0), (12, 7)]
        .into_iter()
        .map(|c| pixel(&img, c, 16))
        .collect();
    assert_eq!(shades.len(), 4, "{shades:?}");
    assert!(!shades.contains(&[255, 255, 255]));
    // The navigation function is shaded too; its far corner (0, 0) is
    // higher, so shaded differently from a cell next to the goal.
    let (ok, _, err) = armplan(&[&args[..], &["--algo", "nav"]].concat());
    assert!(ok, "{err}");
    let img = image::open(&png).unwrap().to_rgb8();
    assert_ne!(pixel(&img, (0, 0), 16), pixel(&img, (13, 3), 16));

    // DistBug: its hit and leave points are marked (orange, purple).
    let (ok, out, err) = armplan(&[&args[..], &["--algo", "distbug"]].concat());
    assert!(ok, "{err}");
    let cells = |prefix: &str| -> Vec<(u32, u32)> {
        field(&out, prefix)
            .split(' ')
            .map(|c| {
                let (x, y) = c.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect()
    };
    let img = image::open(&png).unwrap().to_rgb8();
    let (hits, leaves) = (cells("hits: "), cells("leaves: "));
    assert!(!hits.is_empty() && !leaves.is_empty(), "{out}");
    for h in hits.iter().filter(|h| !leaves.contains(h)) {
        assert_eq!(pixel(&img, *h, 16), [250, 140, 0], "hit {h:?}");
    }
    for l in &leaves {
        assert_eq!(pixel(&img, *l, 16), [150, 40, 200], "leave {l:?}");
    }

    // Reaction–diffusion: the wave's arrival times shade the free cells.
    let (ok, _, err) = armplan(&[&args[..], &["--algo", "rd"]].concat());
    assert!(ok, "{err}");
    let img = image::open(&png).unwrap().to_rgb8();
    assert_ne!(pixel(&img, (8, 0), 16), [255, 255, 255]);
    assert_ne!(pixel(&img, (8, 0), 16), pixel(&img, (3, 1), 16));
}
