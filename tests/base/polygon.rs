//! Polygon maps: the file format and its errors, the exact conversion from
//! grids, growth by a radius, and the visibility graphs — known answers
//! worked out by hand, agreement with a brute-force search over every cell
//! corner, and the bound by Theta* on the same grid.

use armplan::grid::{CellState, GridAlgorithm, GridSearch, GridSettings, OccupancyGrid};
use armplan::polygon::{PolygonAlgorithm, PolygonMap, VisibilityGraph, ARC_SEGMENTS};
use armplan::Error;
use rand::RngExt;

use crate::common;

const SQUARE: &str = "bounds = [0, 0, 10, 10]\n\
                      [[obstacle]]\n\
                      name = \"block\"\n\
                      points = [[4, 4], [6, 4], [6, 6], [4, 6]]\n";

fn vis(map: &PolygonMap, reduced: bool, s: (f64, f64), g: (f64, f64)) -> Option<f64> {
    match VisibilityGraph::build(map, reduced).query(s, g) {
        Ok(p) => Some(p.length),
        Err(Error::NoPath { .. }) => None,
        Err(e) => panic!("{e}"),
    }
}

pub(crate) fn centre(c: (usize, usize)) -> (f64, f64) {
    (c.0 as f64 + 0.5, c.1 as f64 + 0.5)
}

#[test]
fn square_in_a_box_known_lengths() {
    let map = PolygonMap::from_toml_str(SQUARE, "<square>").unwrap();
    // (2, 5) → corner (4, 4): √5; along the side: 2; → (8, 5): √5.
    let want = 2.0 * 5f64.sqrt() + 2.0;
    for reduced in [false, true] {
        let p = VisibilityGraph::build(&map, reduced)
            .query((2.0, 5.0), (8.0, 5.0))
            .unwrap();
        assert!((p.length - want).abs() < 1e-12, "{}", p.length);
        assert_eq!(p.points.len(), 4);
    }
    // In plain sight: the straight line, grazing the side y = 4.
    let l = vis(&map, false, (1.0, 4.0), (9.0, 4.0)).unwrap();
    assert_eq!(l, 8.0);
    // Start on a corner, goal on the opposite corner: round the square, 4.
    let l = vis(&map, false, (4.0, 4.0), (6.0, 6.0)).unwrap();
    assert_eq!(l, 4.0);
    // Same start and goal.
    assert_eq!(vis(&map, false, (1.0, 1.0), (1.0, 1.0)), Some(0.0));
    // JSON reads the same map.
    let json =
        r#"{"bounds": [0, 0, 10, 10], "obstacle": [{"points": [[4, 4], [4, 6], [6, 6], [6, 4]]}]}"#;
    let map = PolygonMap::from_json_str(json, "<json>").unwrap();
    assert!((vis(&map, true, (2.0, 5.0), (8.0, 5.0)).unwrap() - want).abs() < 1e-12);
}

#[test]
fn non_convex_polygon_known_length() {
    // A U open to the top (y up): the goal sits inside the cup.
    let u = "bounds = [0, 0, 10, 10]\n[[obstacle]]\n\
             points = [[2, 2], [8, 2], [8, 8], [7, 8], [7, 3], [3, 3], [3, 8], [2, 8]]\n";
    let map = PolygonMap::from_toml_str(u, "<u>").unwrap();
    assert_eq!(map.obstacles()[0].pieces().len(), 6); // 8 corners: 6 triangles
                                                      // From below the cup (5, 1) to (5, 4) inside: round (2, 2)? No: the
                                                      // shortest way goes over a rim corner: (5,1) → (8,2) → (8,8) → (7,8) → (5,4)?
                                                      // Symmetric; by hand: (5,1)→(8,2): √10; (8,2)→(8,8): 6; (8,8)→(7,8): 1;
                                                      // (7,8)→(5,4): √20.
    let want = 10f64.sqrt() + 6.0 + 1.0 + 20f64.sqrt();
    for reduced in [false, true] {
        let l = vis(&map, reduced, (5.0, 1.0), (5.0, 4.0)).unwrap();
        assert!((l - want).abs() < 1e-12, "{l} vs {want}");
    }
    // Inside the cup's wall: refused.
    let e = VisibilityGraph::build(&map, false)
        .query((2.5, 5.0), (5.0, 4.0))
        .unwrap_err();
    assert!(
        e.to_string().contains("inside obstacle 'obstacle 1'"),
        "{e}"
    );
}

#[test]
fn grid_conversion_rings_and_pieces() {
    // An L of three cells: one obstacle, one ring of six corners, two rectangles.
    let g = OccupancyGrid::from_ascii_str("....\n.##.\n.#..\n", "<l>").unwrap();
    let m = PolygonMap::from_grid(&g);
    assert_eq!(m.obstacles().len(), 1);
    let o = &m.obstacles()[0];
    assert_eq!(o.rings().len(), 1);
    let mut ring = o.rings()[0].clone();
    ring.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(
        ring,
        vec![
            (1.0, 1.0),
            (1.0, 3.0),
            (2.0, 2.0),
            (2.0, 3.0),
            (3.0, 1.0),
            (3.0, 2.0)
        ]
    );
    assert_eq!(o.pieces().len(), 2);
    // A ring of eight cells round a free one: an outer ring and a hole.
    let g = OccupancyGrid::from_ascii_str(".....\n.###.\n.#.#.\n.###.\n.....\n", "<o>").unwrap();
    let m = PolygonMap::from_grid(&g);
    assert_eq!(m.obstacles().len(), 1);
    assert_eq!(m.obstacles()[0].rings().len(), 2);
    assert!(m.is_free((2.5, 2.5)) && !m.is_free((1.5, 2.5)) && m.is_free((0.5, 0.5)));
    // The hole is unreachable from outside.
    assert_eq!(vis(&m, false, (0.5, 0.5), (2.5, 2.5)), None);
    // Two cells that meet at a corner are two obstacles; a zero-radius path
    // may pass through the shared corner (free space is closed).
    let g = OccupancyGrid::from_ascii_str("#.\n.#\n", "<x>").unwrap();
    let m = PolygonMap::from_grid(&g);
    assert_eq!(m.obstacles().len(), 2);
    let l = vis(&m, false, (1.5, 0.5), (0.5, 1.5)).unwrap();
    assert!((l - 2f64.sqrt()).abs() < 1e-12);
}

#[test]
fn grown_grid_pieces_cover_their_cells() {
    // A column of four cells: one rectangle piece, counter-clockwise for
    // orient (grow_convex pushes its edges out only then). Grown by 0.4 it
    // blocks the column and 0.4 round it, and leaves 0.5 away free.
    let g = OccupancyGrid::from_ascii_str("...\n.#.\n.#.\n.#.\n.#.\n...\n", "<col>").unwrap();
    let m = PolygonMap::from_grid(&g);
    let piece = &m.obstacles()[0].pieces()[0];
    for k in 0..piece.len() {
        let (a, b, c) = (piece[k], piece[(k + 1) % 4], piece[(k + 2) % 4]);
        assert!(
            armplan::polygon::geometry::orient(a, b, c) > 0.0,
            "{piece:?}"
        );
    }
    let grown = m.grown(0.4, ARC_SEGMENTS).unwrap();
    for p in [
        (1.5, 3.0),
        (1.1, 1.5),
        (1.9, 4.5),
        (1.5, 0.7),
        (0.7, 3.0),
        (2.3, 3.0),
    ] {
        assert!(!grown.is_free(p), "{p:?}");
    }
    for p in [(0.5, 3.0), (2.5, 3.0)] {
        assert!(grown.is_free(p), "{p:?}");
    }
}

#[test]
fn grid_map_known_length() {
    // Cells (1,1) and (2,1) blocked: the square [1,3] × [1,2]. From the
    // centre of (0,1) = (0.5,1.5) to (4,1) = (4.5,1.5): over the corner
    // (1,1), along the top side to (3,1), down to the goal:
    // √(0.5² + 0.5²) + 2 + √(1.5² + 0.5²).
    let g = OccupancyGrid::from_ascii_str(".....\n.##..\n.....\n", "<g>").unwrap();
    let m = PolygonMap::from_grid(&g);
    let want = 0.5f64.sqrt() + 2.0 + 2.5f64.sqrt();
    for algo in [
        PolygonAlgorithm::Visibility,
        PolygonAlgorithm::ReducedVisibility,
    ] {
        let p = algo.run(&m, (0.5, 1.5), (4.5, 1.5)).unwrap().path;
        assert!((p.length - want).abs() < 1e-12, "{algo:?}: {}", p.length);
    }
}

#[test]
fn radius_growth_known_length() {
    // Square [4,6]² grown by 1: a rounded square. From (1,5) to (9,5) the
    // path is tangent to the arc round (4,6), runs along y = 7 and back down:
    // two tangents of √(10 − 1) = 3, two arcs of angle atan(1/3) + asin(1/√10)
    // (radius 1), and the top side 2.
    let map = PolygonMap::from_toml_str(SQUARE, "<square>").unwrap();
    let arc = (1f64 / 3.0).atan() + (1.0 / 10f64.sqrt()).asin();
    let exact = 2.0 * 3.0 + 2.0 * arc + 2.0;
    let grown = map.grown(1.0, ARC_SEGMENTS).unwrap();
    for reduced in [false, true] {
        let l = vis(&grown, reduced, (1.0, 5.0), (9.0, 5.0)).unwrap();
        // Circumscribed arcs: never shorter, at most 1/cos(π/32) longer on the arcs.
        assert!(
            l >= exact - 1e-9 && l <= exact + 2.0 * arc * 0.005,
            "{l} vs {exact}"
        );
    }
    // The robot's centre stays 1 from the obstacle and from the walls.
    assert!(!grown.is_free((3.2, 5.0)) && grown.is_free((2.9, 5.0)));
    assert!(!grown.is_free((0.5, 5.0)));
    let e = VisibilityGraph::build(&grown, false)
        .query((0.5, 5.0), (9.0, 5.0))
        .unwrap_err();
    assert!(e.to_string().contains("outside the map's box"), "{e}");
    // A robot too wide for the box, a negative radius.
    assert!(map.grown(5.5, ARC_SEGMENTS).is_err());
    assert!(matches!(
        map.grown(-1.0, ARC_SEGMENTS),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(map.grown(f64::NAN, ARC_SEGMENTS).is_err());
}

#[test]
fn file_errors_name_file_obstacle_and_value() {
    let cases: &[(&str, &str)] = &[
        ("bounds = [0, 0, 10]\n", "bounds"),
        (
            "bounds = [0, 0, 10, 10]\nobstacel = []\n",
            "did you mean `obstacle`",
        ),
        ("bounds = [5, 0, 1, 10]\n", "xmin < xmax"),
        (
            "bounds = [0, 0, 10, 10]\n[[obstacle]]\nname = \"a\"\npoints = [[1, 1], [2, 2]]\n",
            "obstacle 'a': a polygon needs at least 3 points, got 2",
        ),
        (
            "bounds = [0, 0, 10, 10]\n[[obstacle]]\npoints = [[1, 1], [2, 1], [2, 1e9]]\n",
            "point 3 y",
        ),
        (
            "bounds = [0, 0, 10, 10]\n[[obstacle]]\npoints = [[1, 1], [12, 1], [2, 2]]\n",
            "point 2 (12, 1) is outside the bounds",
        ),
        (
            "bounds = [0, 0, 10, 10]\n[[obstacle]]\npoints = [[1, 1], [3, 3], [3, 1], [1, 3]]\n",
            "not simple",
        ),
        (
            "bounds = [0, 0, 10, 10]\n[[obstacle]]\npoints = [[1, 1], [2, 2], [3, 3]]\n",
            "edge 1–2 meets edge 3–1",
        ),
        (
            "bounds = [0, 0, 10, 10]\n[[obstacle]]\npoints = [[1, 1], [1, 1], [3, 3], [1, 3]]\n",
            "points 1 and 2 are the same",
        ),
    ];
    for (text, want) in cases {
        let e = PolygonMap::from_toml_str(text, "bad.toml").unwrap_err();
        let m = e.to_string();
        assert!(m.contains("bad.toml") && m.contains(want), "{text}: {m}");
    }
    let e =
        PolygonMap::from_json_str("{\"bounds\": [0, 0, 1, 1], \"x\": 1}", "bad.json").unwrap_err();
    assert!(e.to_string().contains("bad.json"), "{e}");
    let e = PolygonMap::from_file("/nonexistent/map.toml").unwrap_err();
    assert!(matches!(e, Error::Io { .. }), "{e}");
}

/// Whether the open segment `p q` avoids the interior of the blocked cells
/// of `g` — an independent test: split it where it crosses grid lines; the
/// midpoint of each piece is interior when every cell whose closure holds it
/// is blocked.
pub(crate) fn brute_segment_free(g: &OccupancyGrid, p: (f64, f64), q: (f64, f64)) -> bool {
    let mut ts = vec![0.0, 1.0];
    for (a, b) in [(p.0, q.0), (p.1, q.1)] {
        if a != b {
            let (lo, hi) = (a.min(b).ceil() as i64, a.max(b).floor() as i64);
            for k in lo..=hi {
                ts.push((k as f64 - a) / (b - a));
            }
        }
    }
    ts.sort_by(f64::total_cmp);
    ts.windows(2).all(|w| {
        let t = 0.5 * (w[0] + w[1]);
        !interior(g, (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)))
    })
}

pub(crate) fn interior(g: &OccupancyGrid, m: (f64, f64)) -> bool {
    let span = |v: f64| -> Vec<i64> {
        if v.fract() == 0.0 {
            vec![v as i64 - 1, v as i64]
        } else {
            vec![v.floor() as i64]
        }
    };
    span(m.0).iter().all(|&x| {
        span(m.1)
            .iter()
            .all(|&y| g.contains(x, y) && !g.is_free(x as usize, y as usize))
    })
}

/// Dijkstra over every cell corner plus start and goal, edges by
/// [`brute_segment_free`].
fn brute_shortest(g: &OccupancyGrid, s: (f64, f64), t: (f64, f64)) -> Option<f64> {
    let mut pts = vec![s, t];
    for y in 0..=g.height() {
        for x in 0..=g.width() {
            let p = (x as f64, y as f64);
            if !interior(g, p) {
                pts.push(p);
            }
        }
    }
    let n = pts.len();
    let mut d = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    d[0] = 0.0;
    loop {
        let u = (0..n)
            .filter(|&i| !done[i] && d[i].is_finite())
            .min_by(|&a, &b| d[a].total_cmp(&d[b]))?;
        if u == 1 {
            return Some(d[1]);
        }
        done[u] = true;
        for v in 0..n {
            if !done[v] && brute_segment_free(g, pts[u], pts[v]) {
                let c = d[u] + (pts[u].0 - pts[v].0).hypot(pts[u].1 - pts[v].1);
                if c < d[v] {
                    d[v] = c;
                }
            }
        }
    }
}

pub(crate) fn random_grid(
    rng: &mut impl rand::Rng,
    w: usize,
    h: usize,
    blocked: f64,
) -> OccupancyGrid {
    let cells = (0..w * h)
        .map(|_| {
            if rng.random_bool(blocked) {
                CellState::Occupied
            } else {
                CellState::Free
            }
        })
        .collect();
    OccupancyGrid::from_cells(w, h, cells).unwrap()
}

pub(crate) fn random_free(rng: &mut impl rand::Rng, g: &OccupancyGrid) -> (usize, usize) {
    loop {
        let c = (
            rng.random_range(0..g.width()),
            rng.random_range(0..g.height()),
        );
        if g.is_free(c.0, c.1) {
            return c;
        }
    }
}

#[test]
fn visibility_equals_brute_force_on_small_grids() {
    let mut rng = common::rng(18);
    let mut found = 0;
    for _ in 0..150 {
        let (w, h) = (rng.random_range(2..7), rng.random_range(2..7));
        let g = random_grid(&mut rng, w, h, 0.35);
        if g.free_count() < 2 {
            continue;
        }
        let (s, t) = (random_free(&mut rng, &g), random_free(&mut rng, &g));
        let m = PolygonMap::from_grid(&g);
        let want = brute_shortest(&g, centre(s), centre(t));
        for reduced in [false, true] {
            let got = vis(&m, reduced, centre(s), centre(t));
            match (got, want) {
                (Some(a), Some(b)) => {
                    assert!((a - b).abs() < 1e-9, "{g:?} {s:?} {t:?}: {a} vs {b}")
                }
                (None, None) => {}
                _ => panic!("{g:?} {s:?} {t:?}: {got:?} vs {want:?} (reduced {reduced})"),
            }
        }
        found += usize::from(want.is_some());
    }
    assert!(found > 80, "{found}");
}

#[test]
fn visibility_never_longer_than_theta_star() {
    let mut rng = common::rng(1979);
    let mut compared = 0;
    for _ in 0..40 {
        let g = random_grid(&mut rng, 24, 18, 0.25);
        let m = PolygonMap::from_grid(&g);
        let full = VisibilityGraph::build(&m, false);
        let reduced = VisibilityGraph::build(&m, true);
        assert!(reduced.edge_count() <= full.edge_count());
        for _ in 0..5 {
            let (s, t) = (random_free(&mut rng, &g), random_free(&mut rng, &g));
            let theta =
                GridSearch::new().search(GridAlgorithm::Theta, &g, s, t, &GridSettings::default());
            let a = full.query(centre(s), centre(t)).map(|p| p.length);
            let b = reduced.query(centre(s), centre(t)).map(|p| p.length);
            match (&a, &b) {
                (Ok(a), Ok(b)) => assert!((a - b).abs() < 1e-9, "{a} vs {b}"),
                (Err(Error::NoPath { .. }), Err(Error::NoPath { .. })) => {}
                _ => panic!("{a:?} vs {b:?}"),
            }
            if let Ok(th) = theta {
                let a = a.expect("Theta* found a path, so the visibility graph must");
                assert!(
                    a <= th.length + 1e-9,
                    "visibility {a} > Theta* {}",
                    th.length
                );
                compared += 1;
            }
        }
    }
    assert!(compared > 100, "{compared}");
}

#[test]
fn grown_grid_obstacle_known_margin() {
    // A 3 × 2 block of cells, [1, 4] × [1, 3], grown by 0.25 with 32 arc
    // segments: blocked within 0.25 of it, free beyond 0.25 / cos(π/32)
    // (the circumscribed arcs) — on every side and round every corner.
    let g = OccupancyGrid::from_ascii_str(".....\n.###.\n.###.\n.....\n", "<b>").unwrap();
    let m = PolygonMap::from_grid(&g);
    for piece in m.obstacles()[0].pieces() {
        // Counter-clockwise in the orient sense (the piece on the left).
        let n = piece.len();
        let area: f64 = (0..n)
            .map(|i| piece[i].0 * piece[(i + 1) % n].1 - piece[(i + 1) % n].0 * piece[i].1)
            .sum();
        assert!(area > 0.0, "{piece:?}");
    }
    let r = 0.25;
    let far = r / (std::f64::consts::PI / 32.0).cos() + 1e-6;
    let grown = m.grown(r, 32).unwrap();
    for (p, out) in [
        ((0.76, 2.0), (0.74, 2.0)),
        ((4.24, 1.5), (4.26, 1.5)),
        ((2.5, 0.76), (2.5, 0.74)),
        ((2.5, 3.24), (2.5, 3.26)),
    ] {
        assert!(!grown.is_free(p), "{p:?} is within the radius");
        assert!(grown.is_free(out), "{out:?} is beyond it");
    }
    let d = std::f64::consts::FRAC_1_SQRT_2;
    for (cx, cy, sx, sy) in [
        (1.0, 1.0, -1.0, -1.0),
        (4.0, 1.0, 1.0, -1.0),
        (4.0, 3.0, 1.0, 1.0),
        (1.0, 3.0, -1.0, 1.0),
    ] {
        let at = |k: f64| (cx + sx * k * d, cy + sy * k * d);
        assert!(!grown.is_free(at(r - 1e-6)), "corner ({cx}, {cy})");
        assert!(grown.is_free(at(far)), "corner ({cx}, {cy})");
    }
}

#[test]
fn grown_grid_paths_keep_the_radius_and_agree() {
    let mut rng = common::rng(7);
    for _ in 0..20 {
        let g = random_grid(&mut rng, 16, 12, 0.12);
        let m = PolygonMap::from_grid(&g).grown(0.3, 16).unwrap();
        let (s, t) = (random_free(&mut rng, &g), random_free(&mut rng, &g));
        if !(m.is_free(centre(s)) && m.is_free(centre(t))) {
            continue;
        }
        let a = vis(&m, false, centre(s), centre(t));
        let b = vis(&m, true, centre(s), centre(t));
        match (a, b) {
            (Some(a), Some(b)) => assert!((a - b).abs() < 1e-9, "{a} vs {b}"),
            (None, None) => {}
            _ => panic!("{a:?} vs {b:?}"),
        }
        if let Ok(p) = VisibilityGraph::build(&m, true).query(centre(s), centre(t)) {
            // Every leg keeps 0.3 from every blocked cell (sampled).
            for w in p.points.windows(2) {
                for k in 0..=50 {
                    let f = k as f64 / 50.0;
                    let q = (
                        w[0].0 + f * (w[1].0 - w[0].0),
                        w[0].1 + f * (w[1].1 - w[0].1),
                    );
                    for y in 0..g.height() {
                        for x in 0..g.width() {
                            if !g.is_free(x, y) {
                                let dx = (x as f64 - q.0).max(q.0 - x as f64 - 1.0).max(0.0);
                                let dy = (y as f64 - q.1).max(q.1 - y as f64 - 1.0).max(0.0);
                                assert!(dx.hypot(dy) >= 0.3 - 1e-9, "{q:?} near ({x}, {y})");
                            }
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn cell_decomposition_known_path() {
    // Four trapezoids round the square: left and right full height, below
    // and above it. Portals at (4, 2), (6, 2), (4, 8), (6, 8); from (2, 5)
    // through (4, 2) and (6, 2) to (8, 5): 2·√13 + 2.
    let map = PolygonMap::from_toml_str(SQUARE, "<square>").unwrap();
    let cd = armplan::polygon::CellDecomposition::build(&map);
    assert_eq!(cd.cell_count(), 4);
    let mut portals = cd.portals();
    portals.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(
        portals,
        vec![(4.0, 2.0), (4.0, 8.0), (6.0, 2.0), (6.0, 8.0)]
    );
    let p = cd.query(&map, (2.0, 5.0), (8.0, 5.0)).unwrap();
    assert!(
        (p.length - (2.0 * 13f64.sqrt() + 2.0)).abs() < 1e-12,
        "{}",
        p.length
    );
    assert_eq!(p.points.len(), 4);
    // Same cell: straight.
    let p = cd.query(&map, (1.0, 1.0), (3.0, 9.0)).unwrap();
    assert!((p.length - 68f64.sqrt()).abs() < 1e-12);
}

#[test]
fn cell_decomposition_paths_are_free_and_connect_like_the_grid() {
    let mut rng = common::rng(1991);
    let four = GridSettings::with_connectivity(armplan::grid::Connectivity::Four);
    let mut found = 0;
    for round in 0..60 {
        let g = random_grid(&mut rng, 14, 10, 0.3);
        let radius = if round % 3 == 2 { 0.25 } else { 0.0 };
        let m = PolygonMap::from_grid(&g).grown(radius, 16).unwrap();
        let cd = armplan::polygon::CellDecomposition::build(&m);
        let vg = VisibilityGraph::build(&m, true);
        for _ in 0..4 {
            let (s, t) = (random_free(&mut rng, &g), random_free(&mut rng, &g));
            if !(m.is_free(centre(s)) && m.is_free(centre(t))) {
                continue;
            }
            let c = cd.query(&m, centre(s), centre(t));
            if radius == 0.0 {
                // Free cells connect through shared sides only: 4-connectivity.
                let bfs = GridSearch::new()
                    .search(GridAlgorithm::Bfs, &g, s, t, &four)
                    .is_ok();
                assert_eq!(c.is_ok(), bfs, "{g:?} {s:?} {t:?}");
            }
            if let Ok(p) = c {
                found += 1;
                for w in p.points.windows(2) {
                    assert!(m.segment_free(w[0], w[1]), "{:?}", w);
                }
                let v = vg.query(centre(s), centre(t)).unwrap();
                assert!(p.length >= v.length - 1e-9, "{} < {}", p.length, v.length);
            }
        }
    }
    assert!(found > 60, "{found}");
}

/// Distance from `p` to the boundary of the free space of a map from a
/// file with convex obstacles (boundary segments: the rings and the box).
fn clearance(map: &PolygonMap, p: (f64, f64)) -> f64 {
    let seg = |a: (f64, f64), b: (f64, f64)| {
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let t = (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
        (a.0 + t * dx - p.0).hypot(a.1 + t * dy - p.1)
    };
    let [x0, y0, x1, y1] = map.bounds();
    let mut d = (p.0 - x0).min(x1 - p.0).min(p.1 - y0).min(y1 - p.1);
    for o in map.obstacles() {
        for (a, b) in o.edges() {
            d = d.min(seg(a, b));
        }
    }
    d
}

#[test]
fn voronoi_path_keeps_the_gap_centre() {
    // A wall at x ∈ [9, 11] with a gap y ∈ [3, 7]: every path from (8, 1)
    // to (12, 9) crosses the gap, where no point is more than 2 from the
    // wall. The Voronoi path crosses on the centre line y = 5 (clearance 2,
    // up to the sample spacing); the shortest path, the straight line,
    // grazes the corners (9, 3) and (11, 7).
    let map = PolygonMap::from_toml_str(
        "bounds = [0, 0, 20, 10]\n\
         [[obstacle]]\npoints = [[9, 0], [11, 0], [11, 3], [9, 3]]\n\
         [[obstacle]]\npoints = [[9, 7], [11, 7], [11, 10], [9, 10]]\n",
        "<gap>",
    )
    .unwrap();
    let spacing = armplan::polygon::VoronoiRoadmap::default_spacing(&map);
    assert_eq!(spacing, 0.1);
    let vr = armplan::polygon::VoronoiRoadmap::build(&map, spacing).unwrap();
    let p = vr.query((8.0, 1.0), (12.0, 9.0)).unwrap();
    let mut in_gap = 0;
    for w in p.points.windows(2) {
        assert!(map.segment_free(w[0], w[1]));
        for k in 0..=20 {
            let f = k as f64 / 20.0;
            let q = (
                w[0].0 + f * (w[1].0 - w[0].0),
                w[0].1 + f * (w[1].1 - w[0].1),
            );
            if (9.0..=11.0).contains(&q.0) {
                in_gap += 1;
                assert!(
                    clearance(&map, q) >= 2.0 - spacing,
                    "{q:?}: {}",
                    clearance(&map, q)
                );
            }
        }
    }
    assert!(in_gap > 0);
    // Vertex clearances are the distances to the nearest samples.
    for (&v, &c) in vr.nodes().iter().zip(vr.clearances()) {
        assert!((c - clearance(&map, v)).abs() <= spacing, "{v:?}: {c}");
    }
    let shortest = VisibilityGraph::build(&map, true)
        .query((8.0, 1.0), (12.0, 9.0))
        .unwrap();
    let graze = shortest
        .points
        .windows(2)
        .flat_map(|w| {
            (0..=40).map(move |k| {
                let f = k as f64 / 40.0;
                (
                    w[0].0 + f * (w[1].0 - w[0].0),
                    w[0].1 + f * (w[1].1 - w[0].1),
                )
            })
        })
        .map(|q| clearance(&map, q))
        .fold(f64::INFINITY, f64::min);
    assert!(graze < 1e-9);
    assert!(p.length > shortest.length);
    assert!(armplan::polygon::VoronoiRoadmap::build(&map, 0.0).is_err());
}

#[test]
fn voronoi_paths_are_free_on_random_grids() {
    let mut rng = common::rng(1985);
    let four = GridSettings::with_connectivity(armplan::grid::Connectivity::Four);
    let mut found = 0;
    for _ in 0..30 {
        let g = random_grid(&mut rng, 16, 12, 0.25);
        let m = PolygonMap::from_grid(&g);
        let vr = armplan::polygon::VoronoiRoadmap::build(&m, 0.2).unwrap();
        for _ in 0..4 {
            let (s, t) = (random_free(&mut rng, &g), random_free(&mut rng, &g));
            let v = vr.query(centre(s), centre(t));
            let bfs = GridSearch::new()
                .search(GridAlgorithm::Bfs, &g, s, t, &four)
                .is_ok();
            if let Ok(p) = &v {
                for w in p.points.windows(2) {
                    assert!(m.segment_free(w[0], w[1]), "{w:?}");
                }
                assert!(vis(&m, true, centre(s), centre(t)).is_some());
            }
            // With samples 0.2 apart even corridors one cell wide keep their
            // centre line: the roadmap connects what 4-connectivity does.
            assert_eq!(v.is_ok(), bfs, "{g:?} {s:?} {t:?}");
            found += usize::from(bfs);
        }
    }
    assert!(found > 40, "{found}");
}
