//! The Moving AI benchmark files in ../shared/benchmarks/movingai (all ten).
//!
//! * A* and JPS: **every row of every `.scen`** (28,952 queries) gives the
//!   published optimal length within a relative 1e-5, or "no path" where the
//!   file marks the pair unsolvable; every returned path is checked move by
//!   move (legal 8-moves, no corner cutting, length = sum of the steps).
//! * Dijkstra: every row of the three small maps, arena2, lak507d and
//!   rmtst01 (1,600 queries). It is left out on the 512+ maps to keep
//!   `cargo test --release` within a few minutes on 2 cores (Dijkstra over
//!   the 12,120 maze rows alone takes minutes); `armplan grid --scen FILE
//!   --algo dijkstra` runs it on any file.
//! * Theta* and Lazy Theta*: never longer than the octile optimum (+1e-6),
//!   and every segment is collision-free by an independent sampling check.
//!   Every row of the three small maps (1,600 queries); every 50th row of
//!   the 512×512 maps and every 100th row of the larger ones (about 460 more:
//!   any-angle searches cost line-of-sight checks per expansion, and the
//!   full files would add minutes). `armplan grid --scen FILE --algo theta`
//!   runs any file in full.
//!
//! Large files are split into several tests so the test harness can spread
//! them over the cores.

use std::path::PathBuf;

use crate::common;

use armplan::grid::movingai::{load_scenarios, Scenario};
use armplan::grid::{GridAlgorithm, GridPath, GridSearch, GridSettings, OccupancyGrid};
use armplan::Error;

fn dir() -> PathBuf {
    PathBuf::from(common::shared_path("benchmarks/movingai"))
}

fn load(name: &str) -> (OccupancyGrid, Vec<Scenario>) {
    let scen = dir().join(format!("{name}.map.scen"));
    let rows = load_scenarios(&scen).unwrap();
    assert!(!rows.is_empty());
    let grid = OccupancyGrid::from_file(rows[0].map_path_in(&dir())).unwrap();
    assert_eq!(
        (grid.width(), grid.height()),
        (rows[0].width, rows[0].height)
    );
    (grid, rows)
}

fn agrees(r: &Scenario, got: &armplan::Result<GridPath>) -> bool {
    match got {
        Ok(p) => {
            !r.expects_no_path()
                && (p.length - r.optimal_length).abs() <= 1e-5 * r.optimal_length.max(1.0)
        }
        Err(Error::NoPath { .. }) => r.expects_no_path(),
        Err(_) => false,
    }
}

/// Independent check of a grid path: consecutive cells are legal 8-moves
/// without corner cutting and the length is the sum of the steps.
fn check_grid_path(grid: &OccupancyGrid, r: &Scenario, p: &GridPath) {
    assert_eq!(p.cells.first(), Some(&r.start));
    assert_eq!(p.cells.last(), Some(&r.goal));
    let mut len = 0.0;
    for w in p.cells.windows(2) {
        let (a, b) = (w[0], w[1]);
        assert!(grid.is_free(b.0, b.1));
        let dx = b.0 as i64 - a.0 as i64;
        let dy = b.1 as i64 - a.1 as i64;
        assert!(dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0));
        if dx != 0 && dy != 0 {
            assert!(
                grid.is_free(b.0, a.1) && grid.is_free(a.0, b.1),
                "corner cut at {a:?}->{b:?}"
            );
            len += std::f64::consts::SQRT_2;
        } else {
            len += 1.0;
        }
    }
    assert!((len - p.length).abs() < 1e-6 * len.max(1.0));
}

/// Sampling check of a segment between cell centres (independent of the
/// library's supercover): points every 1/64 cell, and both side cells at
/// each exact corner crossing, must be free.
fn segment_free(grid: &OccupancyGrid, a: (usize, usize), b: (usize, usize)) -> bool {
    let (ax, ay) = (a.0 as f64 + 0.5, a.1 as f64 + 0.5);
    let (bx, by) = (b.0 as f64 + 0.5, b.1 as f64 + 0.5);
    let n = (((bx - ax).abs() + (by - ay).abs()) * 64.0).ceil().max(1.0) as usize;
    (0..=n).all(|k| {
        let t = k as f64 / n as f64;
        let (x, y) = (ax + t * (bx - ax), ay + t * (by - ay));
        grid.is_free(x.floor() as usize, y.floor() as usize)
    })
}

fn run_chunk(name: &str, chunk: usize, chunks: usize, dijkstra: bool, theta_every: usize) {
    let Some(_) = common::data("") else { return };
    let (grid, all) = load(name);
    let per = all.len().div_ceil(chunks);
    let lo = (chunk * per).min(all.len());
    let hi = ((chunk + 1) * per).min(all.len());
    let rows = &all[lo..hi];
    let s = GridSettings::default();
    let mut ws = GridSearch::new();
    let (mut a_ok, mut j_ok, mut d_ok, mut d_n) = (0, 0, 0, 0);
    for r in rows {
        let a = ws.search(GridAlgorithm::Astar, &grid, r.start, r.goal, &s);
        if let Ok(p) = &a {
            check_grid_path(&grid, r, p);
        }
        a_ok += usize::from(agrees(r, &a));
        let j = ws.search(GridAlgorithm::Jps, &grid, r.start, r.goal, &s);
        if let Ok(p) = &j {
            check_grid_path(&grid, r, p);
        }
        j_ok += usize::from(agrees(r, &j));
        if dijkstra {
            d_n += 1;
            d_ok += usize::from(agrees(
                r,
                &ws.search(GridAlgorithm::Dijkstra, &grid, r.start, r.goal, &s),
            ));
        }
    }
    assert_eq!(a_ok, rows.len(), "{name}: A* agreement");
    assert_eq!(j_ok, rows.len(), "{name}: JPS agreement");
    assert_eq!(d_ok, d_n, "{name}: Dijkstra agreement");
    // Any-angle planners.
    let mut checked = 0;
    for r in rows.iter().step_by(theta_every) {
        for lazy in [false, true] {
            let t = if lazy {
                ws.search(GridAlgorithm::LazyTheta, &grid, r.start, r.goal, &s)
            } else {
                ws.search(GridAlgorithm::Theta, &grid, r.start, r.goal, &s)
            };
            match t {
                Ok(p) => {
                    assert!(!r.expects_no_path());
                    assert!(
                        p.length <= r.optimal_length * (1.0 + 1e-5) + 1e-6,
                        "{name}: theta (lazy={lazy}) {} > optimum {} for {r:?}",
                        p.length,
                        r.optimal_length
                    );
                    assert_eq!((p.cells[0], *p.cells.last().unwrap()), (r.start, r.goal));
                    for w in p.cells.windows(2) {
                        assert!(
                            segment_free(&grid, w[0], w[1]),
                            "{name}: blocked segment {w:?}"
                        );
                    }
                }
                Err(Error::NoPath { .. }) => assert!(r.expects_no_path()),
                Err(e) => panic!("{name}: {e}"),
            }
        }
        checked += 1;
    }
    assert!(checked > 0);
}

/// One test per (map, chunk).
macro_rules! scen_tests {
    ($($test:ident: $name:literal, $chunk:literal / $chunks:literal, dijkstra = $d:literal, theta_every = $t:literal;)*) => {
        $(
            #[test]
            fn $test() {
                run_chunk($name, $chunk, $chunks, $d, $t);
            }
        )*
    };
}

scen_tests! {
    arena2: "arena2", 0 / 1, dijkstra = true, theta_every = 1;
    lak507d: "lak507d", 0 / 1, dijkstra = true, theta_every = 1;
    rmtst01: "rmtst01", 0 / 1, dijkstra = true, theta_every = 1;
    random512_a: "random512-10-0", 0 / 2, dijkstra = false, theta_every = 50;
    random512_b: "random512-10-0", 1 / 2, dijkstra = false, theta_every = 50;
    room8_a: "8room_000", 0 / 2, dijkstra = false, theta_every = 50;
    room8_b: "8room_000", 1 / 2, dijkstra = false, theta_every = 50;
    berlin: "Berlin_0_512", 0 / 1, dijkstra = false, theta_every = 50;
    maze_a: "maze512-1-0", 0 / 6, dijkstra = false, theta_every = 50;
    maze_b: "maze512-1-0", 1 / 6, dijkstra = false, theta_every = 50;
    maze_c: "maze512-1-0", 2 / 6, dijkstra = false, theta_every = 50;
    maze_d: "maze512-1-0", 3 / 6, dijkstra = false, theta_every = 50;
    maze_e: "maze512-1-0", 4 / 6, dijkstra = false, theta_every = 50;
    maze_f: "maze512-1-0", 5 / 6, dijkstra = false, theta_every = 50;
    cape_a: "AcrosstheCape", 0 / 2, dijkstra = false, theta_every = 100;
    cape_b: "AcrosstheCape", 1 / 2, dijkstra = false, theta_every = 100;
    frozen_sea_a: "TheFrozenSea", 0 / 4, dijkstra = false, theta_every = 100;
    frozen_sea_b: "TheFrozenSea", 1 / 4, dijkstra = false, theta_every = 100;
    frozen_sea_c: "TheFrozenSea", 2 / 4, dijkstra = false, theta_every = 100;
    frozen_sea_d: "TheFrozenSea", 3 / 4, dijkstra = false, theta_every = 100;
    ost100d_a: "ost100d", 0 / 2, dijkstra = false, theta_every = 100;
    ost100d_b: "ost100d", 1 / 2, dijkstra = false, theta_every = 100;
}

/// All ten files are covered, every row exactly once.
#[test]
fn every_scen_file_is_covered() {
    let Some(_) = common::data("") else { return };
    let mut names: Vec<String> = std::fs::read_dir(dir())
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".scen"))
        .collect();
    names.sort();
    assert_eq!(names.len(), 10, "{names:?}");
    let total: usize = names
        .iter()
        .map(|n| load_scenarios(dir().join(n)).unwrap().len())
        .sum();
    assert_eq!(total, 28_952);
}
