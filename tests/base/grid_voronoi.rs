//! The grid Voronoi roadmap (`GridAlgorithm::Voronoi`, `VoronoiRoadmap`):
//! skeletons and clearances worked out by hand on small maps, and on random
//! maps and maps with a known corridor the path's smallest clearance against
//! the widest path of the free space (found here by binary search on the
//! clearance and breadth-first search), against A*'s, and the path's cells
//! and moves against the grid's rule.

use std::collections::VecDeque;

use armplan::grid::{
    CellState, Connectivity, DistanceMap, GridAlgorithm, GridSearch, GridSettings, OccupancyGrid,
    VoronoiRoadmap,
};
use armplan::Error;
use rand::RngExt;

type Cell = (usize, usize);

fn grid(s: &str) -> OccupancyGrid {
    OccupancyGrid::from_ascii_str(s, "<test>").unwrap()
}

/// The skeleton as text (`+` skeleton, `#` blocked, `.` free), for messages.
fn show(g: &OccupancyGrid, r: &VoronoiRoadmap) -> String {
    let mut out = String::new();
    for y in 0..g.height() {
        for x in 0..g.width() {
            out.push(if !g.is_free(x, y) {
                '#'
            } else if r.is_skeleton(x, y) {
                '+'
            } else {
                '.'
            });
        }
        out.push('\n');
    }
    out
}

/// Clearance the independent way: the `DistanceMap` of the grid inside a
/// ring of occupied cells, unknown cells made occupied.
fn reference_clearance(g: &OccupancyGrid) -> Vec<f64> {
    let (w, h) = (g.width(), g.height());
    let mut cells = vec![CellState::Occupied; (w + 2) * (h + 2)];
    for y in 0..h {
        for x in 0..w {
            if g.is_free(x, y) {
                cells[(y + 1) * (w + 2) + x + 1] = CellState::Free;
            }
        }
    }
    let padded = OccupancyGrid::from_cells(w + 2, h + 2, cells).unwrap();
    let d = DistanceMap::from_grid(&padded);
    let mut out = vec![0.0; w * h];
    for y in 0..h {
        for x in 0..w {
            out[y * w + x] = d.cells(x + 1, y + 1);
        }
    }
    out
}

/// The move rule, written out again: a step to one of the 4 (or 8)
/// neighbours, onto a free cell; a diagonal needs both side cells free
/// (one with corner cutting).
fn legal(g: &OccupancyGrid, st: &GridSettings, a: Cell, b: Cell) -> bool {
    let (dx, dy) = (b.0 as i64 - a.0 as i64, b.1 as i64 - a.1 as i64);
    if dx.abs() > 1 || dy.abs() > 1 || (dx == 0 && dy == 0) || !g.is_free(b.0, b.1) {
        return false;
    }
    if dx != 0 && dy != 0 {
        if st.connectivity == Connectivity::Four {
            return false;
        }
        let s1 = g.is_free(b.0, a.1);
        let s2 = g.is_free(a.0, b.1);
        return if st.corner_cutting {
            s1 || s2
        } else {
            s1 && s2
        };
    }
    true
}

/// Whether `s` reaches `t` through free cells of clearance ≥ `floor`.
fn connected(
    g: &OccupancyGrid,
    st: &GridSettings,
    clr: &[f64],
    s: Cell,
    t: Cell,
    floor: f64,
) -> bool {
    let w = g.width();
    if clr[s.1 * w + s.0] < floor {
        return false;
    }
    let mut seen = vec![false; w * g.height()];
    seen[s.1 * w + s.0] = true;
    let mut queue = VecDeque::from([s]);
    while let Some(a) = queue.pop_front() {
        if a == t {
            return true;
        }
        for dy in -1..=1i64 {
            for dx in -1..=1i64 {
                let (x, y) = (a.0 as i64 + dx, a.1 as i64 + dy);
                if !g.contains(x, y) {
                    continue;
                }
                let b = (x as usize, y as usize);
                let i = b.1 * w + b.0;
                if !seen[i] && clr[i] >= floor && legal(g, st, a, b) {
                    seen[i] = true;
                    queue.push_back(b);
                }
            }
        }
    }
    false
}

/// The greatest smallest-clearance of any path from `s` to `t`: binary
/// search over the clearances that occur, each tried by breadth-first search.
fn max_bottleneck(g: &OccupancyGrid, st: &GridSettings, clr: &[f64], s: Cell, t: Cell) -> f64 {
    let mut values: Vec<f64> = clr.iter().copied().filter(|&c| c > 0.0).collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    // connected() holds for values[..k], not after.
    let (mut lo, mut hi) = (0usize, values.len());
    while lo < hi {
        let mid = (lo + hi) / 2;
        if connected(g, st, clr, s, t, values[mid]) {
            lo = mid + 1;
        } else {
            hi = mid;
        }
    }
    assert!(lo > 0, "{s:?} and {t:?} are not connected");
    values[lo - 1]
}

fn min_clearance(g: &OccupancyGrid, clr: &[f64], cells: &[Cell]) -> f64 {
    cells
        .iter()
        .map(|&(x, y)| clr[y * g.width() + x])
        .fold(f64::INFINITY, f64::min)
}

/// A path's cells are free, start and end right, consecutive cells legal
/// moves, and the length is the polyline's.
fn check_path(g: &OccupancyGrid, st: &GridSettings, s: Cell, t: Cell, cells: &[Cell], length: f64) {
    assert_eq!(cells.first(), Some(&s));
    assert_eq!(cells.last(), Some(&t));
    assert!(cells.iter().all(|&(x, y)| g.is_free(x, y)));
    let mut total = 0.0;
    for w in cells.windows(2) {
        assert!(legal(g, st, w[0], w[1]), "{:?} -> {:?}", w[0], w[1]);
        total += ((w[0].0 as f64 - w[1].0 as f64).powi(2)
            + (w[0].1 as f64 - w[1].1 as f64).powi(2))
        .sqrt();
    }
    assert!((total - length).abs() < 1e-9, "{total} vs {length}");
}

/// 21 × 9: two wall blocks (columns 5–15, rows 0–2 and 6–8, touching the
/// map's top and bottom edges) leave a corridor three cells wide, rows 3–5.
fn corridor_map() -> OccupancyGrid {
    let mut s = String::new();
    for y in 0..9 {
        for x in 0..21 {
            let wall = (5..=15).contains(&x) && !(3..=5).contains(&y);
            s.push(if wall { '#' } else { '.' });
        }
        s.push('\n');
    }
    grid(&s)
}

#[test]
fn corridor_skeleton_on_the_midline_with_half_width_clearance() {
    let g = corridor_map();
    let r = VoronoiRoadmap::new(&g);
    let pic = show(&g, &r);
    // Inside the corridor the middle row is 2 from both walls (rows 2 and
    // 6), the rows beside it 1 from one wall: only the midline is skeleton.
    for x in 6..=14 {
        assert!(r.is_skeleton(x, 4), "({x}, 4)\n{pic}");
        assert!(
            !r.is_skeleton(x, 3) && !r.is_skeleton(x, 5),
            "({x}, 3/5)\n{pic}"
        );
        assert_eq!(r.clearance(x, 4), 2.0);
        assert_eq!(r.clearance(x, 3), 1.0);
    }
    // (2, 1): 3 from the left edge (outside column −1), 2 from the top
    // (outside row −1), √10 from the wall corner (5, 2).
    assert_eq!(r.clearance(2, 1), 2.0);
    assert_eq!(r.clearance(5, 2), 0.0);
    let st = GridSettings::default();
    let mut ws = GridSearch::new();
    let (s, t) = ((2, 1), (18, 7));
    let p = ws.search(GridAlgorithm::Voronoi, &g, s, t, &st).unwrap();
    check_path(&g, &st, s, t, &p.cells, p.length);
    // Through the corridor on its midline: clearance 2 (the half-width, and
    // the start's own), the most any path has.
    for &(x, y) in &p.cells {
        if (6..=14).contains(&x) {
            assert_eq!(y, 4, "{:?}\n{pic}", p.cells);
        }
    }
    assert_eq!(r.path_clearance(&p.cells), 2.0);
    let clr = reference_clearance(&g);
    assert_eq!(max_bottleneck(&g, &st, &clr, s, t), 2.0);
    // A* takes the corridor's corner cells (5, 3) / (15, 5), 1 from a wall.
    let a = ws.search(GridAlgorithm::Astar, &g, s, t, &st).unwrap();
    assert_eq!(r.path_clearance(&a.cells), 1.0);
}

#[test]
fn two_wide_corridor_marks_both_middle_cells_and_one_wide_passage_its_cells() {
    // Corridor rows 1–2 between walls in rows 0 and 3 that reach the map's
    // sides: both rows are 1 from a wall and stand equally far from the
    // bisector, so both are skeleton, except near the ends: there the two
    // walls' cells (x, 0) and (x, 3) are joined round the map's edge by a
    // path through blocked cells of 2x + 3 steps, within the straight 3 plus
    // the 2 allowed (x ≤ 1, and x ≥ 8 on the right), so one side.
    let g = grid(
        "##########\n\
         ..........\n\
         ..........\n\
         ##########\n",
    );
    let r = VoronoiRoadmap::new(&g);
    for x in 0..10 {
        let inside = (2..8).contains(&x);
        assert_eq!(r.is_skeleton(x, 1), inside, "{}", show(&g, &r));
        assert_eq!(r.is_skeleton(x, 2), inside, "{}", show(&g, &r));
    }
    // A passage one cell wide: each of its cells has blocked cells on two
    // opposite sides, (x, 0) and (x, 2), joined round the edge in 2x + 2
    // steps: more than 2 + 2 from x = 2 to 4.
    let g = grid(
        "#######\n\
         .......\n\
         #######\n",
    );
    let r = VoronoiRoadmap::new(&g);
    for x in 0..7 {
        assert_eq!(
            r.is_skeleton(x, 1),
            (2..=4).contains(&x),
            "{}",
            show(&g, &r)
        );
        assert_eq!(r.clearance(x, 1), 1.0);
    }
    let p = GridSearch::new()
        .search(
            GridAlgorithm::Voronoi,
            &g,
            (0, 1),
            (6, 1),
            &GridSettings::default(),
        )
        .unwrap();
    assert_eq!(p.length, 6.0);
    assert_eq!(p.cells.len(), 7);
}

#[test]
fn one_obstacle_round_a_region_has_a_skeleton_inside() {
    // A U open to the right, clear of the map's edges, so one obstacle of
    // its own: inside it, the middle row (3) is 2 from both arms (rows 1
    // and 5), two sides of the same obstacle.
    let g = grid(
        "...............\n\
         .#########.....\n\
         .#.............\n\
         .#.............\n\
         .#.............\n\
         .#########.....\n\
         ...............\n",
    );
    let r = VoronoiRoadmap::new(&g);
    let pic = show(&g, &r);
    for x in 4..=8 {
        assert!(r.is_skeleton(x, 3), "({x}, 3)\n{pic}");
        assert!(
            !r.is_skeleton(x, 2) && !r.is_skeleton(x, 4),
            "({x}, 2/4)\n{pic}"
        );
        assert_eq!(r.clearance(x, 3), 2.0);
    }
    // From deep inside the U to the open side: out along its midline.
    let st = GridSettings::default();
    let p = GridSearch::new()
        .search(GridAlgorithm::Voronoi, &g, (3, 3), (13, 3), &st)
        .unwrap();
    check_path(&g, &st, (3, 3), (13, 3), &p.cells, p.length);
    assert!(
        p.cells
            .iter()
            .filter(|c| (3..=9).contains(&c.0))
            .all(|c| c.1 == 3),
        "{:?}\n{pic}",
        p.cells
    );
}

#[test]
fn clearance_is_the_exact_distance_to_blocked_cells_and_the_edge() {
    let mut rng = crate::common::rng(518);
    for _ in 0..40 {
        let (w, h) = (rng.random_range(1..25), rng.random_range(1..25));
        let cells = (0..w * h)
            .map(|_| match rng.random_range(0..10) {
                0..=1 => CellState::Occupied,
                2 => CellState::Unknown,
                _ => CellState::Free,
            })
            .collect();
        let g = OccupancyGrid::from_cells(w, h, cells).unwrap();
        let r = VoronoiRoadmap::new(&g);
        let clr = reference_clearance(&g);
        for y in 0..h {
            for x in 0..w {
                let want = if g.is_free(x, y) { clr[y * w + x] } else { 0.0 };
                assert_eq!(r.clearance(x, y), want, "({x}, {y})");
                assert!(!r.is_skeleton(x, y) || g.is_free(x, y));
            }
        }
    }
}

/// A random map, and sometimes one wall across it with a gap `width` cells
/// wide (the known corridor every path takes).
fn random_map(rng: &mut impl rand::RngExt, corridor: bool) -> OccupancyGrid {
    let (w, h) = (rng.random_range(6..32), rng.random_range(6..32));
    let p = rng.random_range(0..30);
    let mut cells: Vec<CellState> = (0..w * h)
        .map(|_| {
            if rng.random_range(0..100) < p {
                CellState::Occupied
            } else {
                CellState::Free
            }
        })
        .collect();
    if corridor {
        let col = rng.random_range(2..w - 2);
        let width = rng.random_range(1..h.min(8));
        let at = rng.random_range(0..=h - width);
        for y in 0..h {
            let thick = rng.random_range(1..3).min(w - col);
            for x in col..col + thick {
                cells[y * w + x] = if (at..at + width).contains(&y) {
                    CellState::Free
                } else {
                    CellState::Occupied
                };
            }
        }
    }
    OccupancyGrid::from_cells(w, h, cells).unwrap()
}

/// How far below the widest path's bottleneck the roadmap's path may fall:
/// the skeleton is that of cell centres (see the module notes).
const SLACK: f64 = 1.0;

#[test]
fn random_maps_path_is_legal_and_as_clear_as_the_widest_path() {
    let mut rng = crate::common::rng(2013);
    let mut ws = GridSearch::new();
    let (mut queries, mut no_path, mut short) = (0, 0, 0);
    let mut worst: f64 = 0.0;
    for round in 0..400 {
        let g = random_map(&mut rng, round % 2 == 0);
        let st = match round % 4 {
            1 => GridSettings::with_connectivity(Connectivity::Four),
            3 => GridSettings {
                corner_cutting: true,
                ..GridSettings::default()
            },
            _ => GridSettings::default(),
        };
        let free: Vec<Cell> = (0..g.height())
            .flat_map(|y| (0..g.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| g.is_free(x, y))
            .collect();
        if free.len() < 2 {
            continue;
        }
        let clr = reference_clearance(&g);
        let roadmap = VoronoiRoadmap::new(&g);
        for _ in 0..5 {
            let s = free[rng.random_range(0..free.len())];
            let t = free[rng.random_range(0..free.len())];
            let astar = ws.search(GridAlgorithm::Astar, &g, s, t, &st);
            let vor = roadmap.plan(&mut ws, &g, s, t, &st);
            let Ok(a) = astar else {
                assert!(matches!(vor, Err(Error::NoPath { .. })), "{vor:?}");
                continue;
            };
            queries += 1;
            let p = match vor {
                Ok(p) => p,
                Err(Error::NoPath { .. }) => {
                    no_path += 1;
                    continue;
                }
                Err(e) => panic!("{e}"),
            };
            check_path(&g, &st, s, t, &p.cells, p.length);
            let c = min_clearance(&g, &clr, &p.cells);
            assert_eq!(c, roadmap.path_clearance(&p.cells));
            let best = max_bottleneck(&g, &st, &clr, s, t);
            let ca = min_clearance(&g, &clr, &a.cells);
            worst = worst.max(best - c);
            if c < best {
                short += 1;
            }
            assert!(
                c >= best - SLACK,
                "{c} < {best} - {SLACK}: {s:?} {t:?} {:?}\n{}",
                p.cells,
                show(&g, &roadmap)
            );
            assert!(c >= ca - SLACK, "{c} < A* {ca}");
        }
    }
    eprintln!(
        "voronoi: {queries} connected queries, {no_path} NoPath, \
         {short} below the widest path (worst by {worst})"
    );
    // Not a theorem of the digital skeleton (see the module notes), but
    // none of these queries misses.
    assert_eq!(no_path, 0);
    assert!(queries > 1500);
}

#[test]
fn empty_grid_climbs_to_the_skeleton_then_runs_along_it() {
    // 10 × 10, no obstacles but the map's edge: from the corner (0, 0)
    // (clearance 1) the clearance rises along the diagonal to (3, 3)
    // (clearance 4), and the path runs along row 3 to (9, 3): 3·√2 + 6,
    // the octile optimum (the Python test's empty-grid expectation).
    let g = OccupancyGrid::new(10, 10).unwrap();
    let p = GridSearch::new()
        .search(
            GridAlgorithm::Voronoi,
            &g,
            (0, 0),
            (9, 3),
            &GridSettings::default(),
        )
        .unwrap();
    let mut want = vec![(0, 0), (1, 1), (2, 2)];
    want.extend((3..=9).map(|x| (x, 3)));
    assert_eq!(p.cells, want);
    assert!((p.length - (6.0 + 3.0 * 2f64.sqrt())).abs() < 1e-12);
    // Start = goal: the one cell.
    let p = GridSearch::new()
        .search(
            GridAlgorithm::Voronoi,
            &g,
            (4, 4),
            (4, 4),
            &GridSettings::default(),
        )
        .unwrap();
    assert_eq!((p.cells, p.length), (vec![(4, 4)], 0.0));
}

#[test]
fn roadmap_refuses_another_grid_and_bad_cells() {
    let g = corridor_map();
    let r = VoronoiRoadmap::new(&g);
    let st = GridSettings::default();
    let mut ws = GridSearch::new();
    let other = OccupancyGrid::new(5, 5).unwrap();
    assert!(matches!(
        r.plan(&mut ws, &other, (0, 0), (1, 1), &st),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        r.plan(&mut ws, &g, (21, 0), (0, 0), &st),
        Err(Error::OutOfGrid { what: "start", .. })
    ));
    assert!(matches!(
        r.plan(&mut ws, &g, (0, 0), (5, 0), &st),
        Err(Error::BlockedCell { what: "goal", .. })
    ));
    // Two rooms with no way between them: NoPath, as A* says.
    let g = grid("..#..\n..#..\n");
    assert!(matches!(
        ws.search(GridAlgorithm::Voronoi, &g, (0, 0), (4, 1), &st),
        Err(Error::NoPath { .. })
    ));
    assert_eq!(r.clearance(99, 99), 0.0);
    assert!(!r.is_skeleton(99, 99));
}
