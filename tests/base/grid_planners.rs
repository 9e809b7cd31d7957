//! Grid planners: known answers, cross-checks between planners on random
//! maps, the exact Euclidean distance transform against brute force,
//! inflation, world ↔ cell conversion and path simplification.

use armplan::grid::{
    dijkstra_distances, line_of_sight, simplify_path, CellState, Connectivity, DistanceMap,
    GridAlgorithm, GridSearch, GridSettings, Heuristic, NavigationFunction, OccupancyGrid,
};
use armplan::Error;

const INF: f64 = f64::INFINITY;

/// A small deterministic PRNG.
struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> u64 {
        // splitmix64: advance the state, mix it.
        self.0 = self.0.wrapping_add(armplan::util::mix::GOLDEN_GAMMA);
        armplan::util::mix64(self.0)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

fn random_grid(rng: &mut SplitMix, w: usize, h: usize, percent_blocked: usize) -> OccupancyGrid {
    let cells = (0..w * h)
        .map(|_| {
            if rng.below(100) < percent_blocked {
                CellState::Occupied
            } else {
                CellState::Free
            }
        })
        .collect();
    OccupancyGrid::from_cells(w, h, cells).unwrap()
}

fn random_free(rng: &mut SplitMix, g: &OccupancyGrid) -> (usize, usize) {
    loop {
        let c = (rng.below(g.width()), rng.below(g.height()));
        if g.is_free(c.0, c.1) {
            return c;
        }
    }
}

const FOUR_MAP: &str = ".....\n\
                        .###.\n\
                        ...#.\n\
                        .#...\n";

#[test]
fn four_connected_dijkstra_wavefront_cell_by_cell() {
    let grid = OccupancyGrid::from_ascii_str(FOUR_MAP, "<four>").unwrap();
    let s = GridSettings::with_connectivity(Connectivity::Four);
    #[rustfmt::skip]
    let want = vec![
        0.0, 1.0, 2.0, 3.0, 4.0,
        1.0, INF, INF, INF, 5.0,
        2.0, 3.0, 4.0, INF, 6.0,
        3.0, INF, 5.0, 6.0, 7.0,
    ];
    assert_eq!(dijkstra_distances(&grid, (0, 0), &s).unwrap(), want);
    let nav = NavigationFunction::compute(&grid, (0, 0), &s).unwrap();
    assert_eq!(nav.costs(), &want[..]);
    // Every planner agrees on the cell-by-cell answer at (4, 3).
    let mut ws = GridSearch::new();
    assert_eq!(
        ws.search(GridAlgorithm::Dijkstra, &grid, (4, 3), (0, 0), &s)
            .unwrap()
            .length,
        7.0
    );
    assert_eq!(
        ws.search(GridAlgorithm::Astar, &grid, (4, 3), (0, 0), &s)
            .unwrap()
            .length,
        7.0
    );
    let b = ws
        .search(GridAlgorithm::Bfs, &grid, (4, 3), (0, 0), &s)
        .unwrap();
    assert_eq!((b.length, b.cells.len()), (7.0, 8));
    assert_eq!(nav.descend(&grid, (4, 3)).unwrap().length, 7.0);
}

#[test]
fn eight_connected_known_answers() {
    let grid = OccupancyGrid::from_ascii_str(
        "......\n\
         .####.\n\
         ......\n",
        "<8>",
    )
    .unwrap();
    let s = GridSettings::default();
    let mut ws = GridSearch::new();
    // No corner cutting: the wall blocks the diagonals at both of its ends,
    // so the path goes up, along the top row and down: 1 + 5 + 1.
    let want = 7.0;
    for p in [
        ws.search(GridAlgorithm::Astar, &grid, (0, 1), (5, 1), &s)
            .unwrap(),
        ws.search(GridAlgorithm::Dijkstra, &grid, (0, 1), (5, 1), &s)
            .unwrap(),
        ws.search(GridAlgorithm::Jps, &grid, (0, 1), (5, 1), &s)
            .unwrap(),
    ] {
        assert!((p.length - want).abs() < 1e-12, "{}", p.length);
        assert_eq!(p.cells.len(), 8);
    }
    // With corner cutting forbidden, (0,0) → (1,1)... is blocked; the
    // diagonal (0,1)→(1,0) needs (0,0) and (1,1): (1,1) is a wall.
    let d = dijkstra_distances(&grid, (0, 1), &s).unwrap();
    assert_eq!(d[1], 2.0); // (1,0): up then right
    let cut = GridSettings {
        corner_cutting: true,
        ..s
    };
    let d = dijkstra_distances(&grid, (0, 1), &cut).unwrap();
    assert_eq!(d[1], std::f64::consts::SQRT_2);
    // Weighted A* stays within its factor; heuristics all give the optimum.
    for h in [Heuristic::Octile, Heuristic::Euclidean, Heuristic::Zero] {
        let p = ws
            .search(
                GridAlgorithm::Astar,
                &grid,
                (0, 0),
                (5, 2),
                &GridSettings { heuristic: h, ..s },
            )
            .unwrap();
        assert!((p.length - 7.0).abs() < 1e-12);
    }
    let w = ws
        .search(
            GridAlgorithm::Astar,
            &grid,
            (0, 0),
            (5, 2),
            &GridSettings { weight: 3.0, ..s },
        )
        .unwrap();
    assert!(w.length <= 3.0 * 7.0);
}

#[test]
fn random_maps_planners_agree() {
    let mut rng = SplitMix(11);
    let mut ws = GridSearch::new();
    for trial in 0..300 {
        let (w, h, pct) = (5 + rng.below(40), 5 + rng.below(40), rng.below(40));
        let grid = random_grid(&mut rng, w, h, pct);
        let (s, t) = (random_free(&mut rng, &grid), random_free(&mut rng, &grid));
        for conn in [Connectivity::Four, Connectivity::Eight] {
            let st = GridSettings::with_connectivity(conn);
            let d = dijkstra_distances(&grid, t, &st).unwrap();
            let want = d[s.1 * grid.width() + s.0];
            // The wavefront equals Dijkstra's distances from the goal, cell by cell.
            let nav = NavigationFunction::compute(&grid, t, &st).unwrap();
            for (a, b) in nav.costs().iter().zip(&d) {
                assert!(
                    a == b || (a - b).abs() < 1e-9,
                    "trial {trial}: wave {a} vs dijkstra {b}"
                );
            }
            let mut results = vec![
                ws.search(GridAlgorithm::Astar, &grid, s, t, &st),
                ws.search(GridAlgorithm::Dijkstra, &grid, s, t, &st),
                nav.descend(&grid, s),
                armplan::grid::DStarLite::new(&grid, s, t, &st)
                    .unwrap()
                    .plan(),
            ];
            if conn == Connectivity::Eight {
                results.push(ws.search(GridAlgorithm::Jps, &grid, s, t, &st));
            }
            for (k, r) in results.into_iter().enumerate() {
                match r {
                    Ok(p) => {
                        assert!(
                            (p.length - want).abs() < 1e-9,
                            "trial {trial} {conn:?} planner {k}: {} vs {want}",
                            p.length
                        );
                        assert_eq!((p.cells[0], *p.cells.last().unwrap()), (s, t));
                    }
                    Err(Error::NoPath { .. }) => {
                        assert!(want.is_infinite(), "trial {trial} planner {k}")
                    }
                    Err(e) => panic!("{e}"),
                }
            }
            // Any-angle and simplified paths: never longer, always visible.
            if want.is_finite() {
                let a = ws.search(GridAlgorithm::Astar, &grid, s, t, &st).unwrap();
                let simple = simplify_path(&grid, &a);
                assert!(simple.length <= a.length + 1e-9);
                for p in [
                    simple,
                    ws.search(GridAlgorithm::Theta, &grid, s, t, &st).unwrap(),
                    ws.search(GridAlgorithm::LazyTheta, &grid, s, t, &st)
                        .unwrap(),
                ] {
                    assert!(p.cells.windows(2).all(|w| line_of_sight(&grid, w[0], w[1])));
                    if conn == Connectivity::Eight {
                        assert!(
                            p.length <= want + 1e-6,
                            "trial {trial}: {} > {want} {:?}",
                            p.length,
                            p.cells
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn edt_equals_brute_force() {
    let mut rng = SplitMix(5);
    for _ in 0..100 {
        let (w, h, pct) = (1 + rng.below(25), 1 + rng.below(25), rng.below(30));
        let grid = random_grid(&mut rng, w, h, pct);
        let dm = DistanceMap::from_grid(&grid);
        let obstacles: Vec<(usize, usize)> = (0..grid.height())
            .flat_map(|y| (0..grid.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| grid.state(x, y) == Some(CellState::Occupied))
            .collect();
        for y in 0..grid.height() {
            for x in 0..grid.width() {
                let brute = obstacles
                    .iter()
                    .map(|&(ox, oy)| {
                        (ox as f64 - x as f64).powi(2) + (oy as f64 - y as f64).powi(2)
                    })
                    .fold(INF, f64::min);
                assert_eq!(
                    dm.squared_cells()[y * grid.width() + x],
                    brute,
                    "cell ({x}, {y})"
                );
            }
        }
    }
}

#[test]
fn inflation_by_radius() {
    let grid = OccupancyGrid::from_ascii_str(
        ".........\n\
         .........\n\
         ....#....\n\
         .........\n\
         .........\n",
        "<i>",
    )
    .unwrap()
    .with_geometry(0.05, [0.0; 3])
    .unwrap();
    let fat = grid.inflate(0.1).unwrap(); // 2 cells
    for y in 0..5 {
        for x in 0..9 {
            let d2 = (x as i64 - 4).pow(2) + (y as i64 - 2).pow(2);
            assert_eq!(fat.is_free(x, y), d2 > 4, "({x}, {y})");
        }
    }
    assert_eq!(fat.resolution(), 0.05);
    assert!(matches!(
        grid.inflate(-1.0),
        Err(Error::InvalidArgument { .. })
    ));
    let dm = DistanceMap::from_grid(&grid);
    assert!((dm.metres(0, 2) - 0.2).abs() < 1e-12);
    assert_eq!(dm.clearance_cost(4, 2, 0.1, 10.0), 1.0);
    assert!(dm.clearance_cost(0, 2, 0.1, 10.0) < 1.0);
}

#[test]
fn world_cell_round_trip() {
    let grid = OccupancyGrid::new(40, 18)
        .unwrap()
        .with_geometry(0.1, [-2.0, -1.0, 0.0])
        .unwrap();
    // Lower-left corner cell is (0, height-1).
    assert_eq!(grid.world_to_cell(-1.95, -0.95), Some((0, 17)));
    assert_eq!(grid.world_to_cell(1.95, 0.75), Some((39, 0)));
    assert_eq!(grid.world_to_cell(-2.05, 0.0), None);
    let (x, y) = grid.cell_to_world(3, 4);
    assert!((x - (-2.0 + 0.35)).abs() < 1e-12 && (y - (-1.0 + 1.35)).abs() < 1e-12);
    assert_eq!(grid.world_to_cell(x, y), Some((3, 4)));
    // A rotated origin.
    let rot = OccupancyGrid::new(10, 10)
        .unwrap()
        .with_geometry(1.0, [1.0, 2.0, std::f64::consts::FRAC_PI_2])
        .unwrap();
    for (cx, cy) in [(0, 0), (3, 7), (9, 9)] {
        let (wx, wy) = rot.cell_to_world(cx, cy);
        assert_eq!(rot.world_to_cell(wx, wy), Some((cx, cy)));
    }
}

#[test]
fn simplify_and_line_of_sight() {
    let grid = OccupancyGrid::from_ascii_str(
        "..........\n\
         ..........\n\
         ....##....\n\
         ....##....\n\
         ..........\n",
        "<s>",
    )
    .unwrap();
    let mut ws = GridSearch::new();
    let p = ws
        .search(
            GridAlgorithm::Astar,
            &grid,
            (0, 3),
            (9, 3),
            &GridSettings::default(),
        )
        .unwrap();
    let s = simplify_path(&grid, &p);
    assert!(s.cells.len() >= 3 && s.cells.len() < p.cells.len());
    assert!(s.length < p.length);
    assert!(s.cells.windows(2).all(|w| line_of_sight(&grid, w[0], w[1])));
    assert!(!line_of_sight(&grid, (0, 3), (9, 3)));
    // Touching a corner of the block is not line of sight.
    assert!(!line_of_sight(&grid, (3, 1), (4, 2)) || grid.is_free(4, 2));
    assert!(!line_of_sight(&grid, (3, 4), (6, 1)));
    assert!(line_of_sight(&grid, (0, 0), (9, 1)));
}

#[test]
fn clearance_aware_wavefront_keeps_away_from_walls() {
    // A wide corridor with a pillar near the straight line.
    let grid = OccupancyGrid::from_ascii_str(
        "....................\n\
         ....................\n\
         ....................\n\
         .........##.........\n\
         ....................\n\
         ....................\n\
         ....................\n",
        "<c>",
    )
    .unwrap();
    let s = GridSettings::default();
    let dm = DistanceMap::from_grid(&grid);
    let extra: Vec<f64> = (0..grid.height())
        .flat_map(|y| (0..grid.width()).map(move |x| (x, y)))
        .map(|(x, y)| 5.0 * dm.clearance_cost(x, y, 1.0, 1.0))
        .collect();
    let plain = NavigationFunction::compute(&grid, (19, 3), &s)
        .unwrap()
        .descend(&grid, (0, 3))
        .unwrap();
    let safe = NavigationFunction::compute_with_costs(&grid, (19, 3), &s, Some(&extra))
        .unwrap()
        .descend(&grid, (0, 3))
        .unwrap();
    let min_clear = |p: &armplan::grid::GridPath| {
        p.cells
            .iter()
            .map(|&(x, y)| dm.cells(x, y))
            .fold(INF, f64::min)
    };
    assert!(
        min_clear(&safe) > min_clear(&plain),
        "{} vs {}",
        min_clear(&safe),
        min_clear(&plain)
    );
    assert!(safe.length >= plain.length);
    assert_eq!(*safe.cells.last().unwrap(), (19, 3));
    // Bad extra costs are refused.
    assert!(matches!(
        NavigationFunction::compute_with_costs(&grid, (19, 3), &s, Some(&[1.0])),
        Err(Error::InvalidArgument { .. })
    ));
}

/// Whether consecutive turning points see each other, or are neighbours by
/// a legal move (with corner cutting, a diagonal past one blocked cell has
/// no line of sight but is a move the settings allow).
fn segments_ok(grid: &OccupancyGrid, st: &GridSettings, cells: &[(usize, usize)]) -> bool {
    cells.windows(2).all(|w| {
        let (a, b) = (w[0], w[1]);
        if line_of_sight(grid, a, b) {
            return true;
        }
        let (dx, dy) = (a.0.abs_diff(b.0), a.1.abs_diff(b.1));
        st.corner_cutting
            && dx == 1
            && dy == 1
            && (grid.is_free(a.0, b.1) || grid.is_free(b.0, a.1))
    })
}

#[test]
fn lazy_theta_terminates_with_corner_cutting() {
    // Regression: the fallback parent of a cell whose line of sight failed
    // could be a corner-cutting diagonal neighbour, whose line of sight
    // fails again, and the cell went back on the open list for ever
    // (`armplan grid office.txt --start 2,2 --goal 37,15 --algo lazy-theta
    // --corner-cutting` never finished).
    let grid = OccupancyGrid::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/maps/office.txt"
    ))
    .unwrap();
    let st = GridSettings {
        corner_cutting: true,
        ..GridSettings::default()
    };
    let mut ws = GridSearch::new();
    let (s, t) = ((2, 2), (37, 15));
    let lazy = ws
        .search(GridAlgorithm::LazyTheta, &grid, s, t, &st)
        .unwrap();
    let theta = ws.search(GridAlgorithm::Theta, &grid, s, t, &st).unwrap();
    let astar = ws.search(GridAlgorithm::Astar, &grid, s, t, &st).unwrap();
    assert_eq!((lazy.cells[0], *lazy.cells.last().unwrap()), (s, t));
    assert!(segments_ok(&grid, &st, &lazy.cells), "{:?}", lazy.cells);
    // The usual bounds: never longer than the 8-connected optimum, and
    // within 2 % of Theta*.
    assert!(
        lazy.length <= astar.length + 1e-6,
        "{} > {}",
        lazy.length,
        astar.length
    );
    assert!(
        (lazy.length - theta.length).abs() <= 0.02 * theta.length,
        "lazy {} vs theta {}",
        lazy.length,
        theta.length
    );
    // And on random maps with corner cutting: every search ends.
    let mut rng = SplitMix(11);
    for trial in 0..300 {
        let (w, h, pct) = (2 + rng.below(30), 2 + rng.below(30), rng.below(40));
        let grid = random_grid(&mut rng, w, h, pct);
        if grid.cells().iter().all(|&c| c != CellState::Free) {
            continue;
        }
        let (s, t) = (random_free(&mut rng, &grid), random_free(&mut rng, &grid));
        match (
            ws.search(GridAlgorithm::Astar, &grid, s, t, &st),
            ws.search(GridAlgorithm::LazyTheta, &grid, s, t, &st),
        ) {
            (Ok(a), Ok(l)) => {
                assert!(
                    segments_ok(&grid, &st, &l.cells),
                    "trial {trial}: {:?}",
                    l.cells
                );
                assert!(
                    l.length <= a.length + 1e-6,
                    "trial {trial}: {} > {}",
                    l.length,
                    a.length
                );
            }
            (Err(Error::NoPath { .. }), Err(Error::NoPath { .. })) => {}
            (a, l) => panic!("trial {trial}: A* {a:?}, Lazy Theta* {l:?}"),
        }
    }
}
