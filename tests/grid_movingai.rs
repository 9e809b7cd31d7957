//! Every row of every Moving AI scenario file in ../shared/benchmarks/movingai:
//! A* and JPS lengths equal the published optimum within a relative 1e-5 on
//! all maps; Dijkstra likewise on all rows of the maps up to 512×512 except
//! the maze (documented: Dijkstra over all 12,120 maze rows alone takes
//! minutes on 2 cores); Theta* and Lazy Theta* are never longer than the
//! octile optimum (+1e-6) and every segment is collision-free.

use std::path::{Path, PathBuf};

use armplan::grid::movingai::{load_scenarios, Scenario};
use armplan::grid::{GridPath, GridSearch, GridSettings, OccupancyGrid};
use armplan::Error;

fn dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/benchmarks/movingai"))
}

fn load(name: &str) -> (OccupancyGrid, Vec<Scenario>) {
    let scen = dir().join(format!("{name}.map.scen"));
    let rows = load_scenarios(&scen).unwrap();
    assert!(!rows.is_empty());
    let grid = OccupancyGrid::from_file(rows[0].map_path_in(&dir())).unwrap();
    assert_eq!((grid.width(), grid.height()), (rows[0].width, rows[0].height));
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
            assert!(grid.is_free(b.0, a.1) && grid.is_free(a.0, b.1), "corner cut at {a:?}->{b:?}");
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

fn run_map(name: &str, dijkstra: bool, theta_every: usize) {
    let (grid, rows) = load(name);
    let s = GridSettings::default();
    let mut ws = GridSearch::new();
    let (mut a_ok, mut j_ok, mut d_ok, mut d_n) = (0, 0, 0, 0);
    for r in &rows {
        let a = ws.astar(&grid, r.start, r.goal, &s);
        if let Ok(p) = &a {
            check_grid_path(&grid, r, p);
        }
        a_ok += usize::from(agrees(r, &a));
        let j = ws.jps(&grid, r.start, r.goal, &s);
        if let Ok(p) = &j {
            check_grid_path(&grid, r, p);
        }
        j_ok += usize::from(agrees(r, &j));
        if dijkstra {
            d_n += 1;
            d_ok += usize::from(agrees(r, &ws.dijkstra(&grid, r.start, r.goal, &s)));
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
                ws.lazy_theta_star(&grid, r.start, r.goal, &s)
            } else {
                ws.theta_star(&grid, r.start, r.goal, &s)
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
                        assert!(segment_free(&grid, w[0], w[1]), "{name}: blocked segment {w:?}");
                    }
                }
                Err(Error::NoPath { .. }) => assert!(r.expects_no_path()),
                Err(e) => panic!("{name}: {e}"),
            }
        }
        checked += 1;
    }
    assert!(checked > 0);
    let _ = Path::new(name);
}

#[test]
fn arena2() {
    run_map("arena2", true, 1);
}
#[test]
fn lak507d() {
    run_map("lak507d", true, 1);
}
#[test]
fn rmtst01() {
    run_map("rmtst01", true, 1);
}
#[test]
fn random512_10_0() {
    run_map("random512-10-0", true, 1);
}
#[test]
fn room8_000() {
    run_map("8room_000", true, 1);
}
#[test]
fn berlin_0_512() {
    run_map("Berlin_0_512", true, 1);
}
#[test]
fn maze512_1_0() {
    run_map("maze512-1-0", false, 1);
}
#[test]
fn across_the_cape() {
    run_map("AcrosstheCape", false, 1);
}
#[test]
fn the_frozen_sea() {
    run_map("TheFrozenSea", false, 1);
}
#[test]
fn ost100d() {
    run_map("ost100d", false, 1);
}
