//! The mobile-base planners of issue 18 on the Moving AI maps:
//!
//! * `visibility/build` and `visibility/query`: the reduced visibility graph
//!   of a 64 × 64 window of a Moving AI map (converted exactly from the
//!   grid: the full 512 × 512 maps have tens of thousands of corners, and the
//!   build is O(n²·e)), then 20 queries between fixed free cells. The
//!   window is the one, among those at multiples of 64, whose share of
//!   blocked cells is nearest the whole map's (the top-left window of
//!   Berlin_0_512 is all free: an empty map measures nothing);
//! * `rtaa/trial`: one RTAA* trial (lookahead 16, fresh heuristic) on a full
//!   512 × 512 map for medium scenarios (published optimum 40–60); the
//!   throughput figure is moves per second. A trial also pays a fixed set-up
//!   (the reachability check, a heuristic table of every cell), which
//!   `rtaa/setup` measures alone (the same call with the goal as start, no
//!   move; its reachability check ends at once): the time per step (one
//!   lookahead search, one update, one move) is `(trial − setup) / moves`.
//!
//! Run: `cargo bench --bench mobile`.

#[allow(dead_code)]
#[path = "../tests/common/data.rs"]
mod data;

use std::hint::black_box;
use std::path::PathBuf;

use armplan::grid::movingai::load_scenarios;
use armplan::grid::{rtaa_star, CellState, GridSettings, LocalSettings, OccupancyGrid};
use armplan::polygon::{PolygonMap, VisibilityGraph};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn dir() -> PathBuf {
    PathBuf::from(data::require_shared("benchmarks/movingai"))
}

/// The `size × size` window of `grid` at `(x0, y0)`.
fn window(grid: &OccupancyGrid, x0: usize, y0: usize, size: usize) -> OccupancyGrid {
    let cells = (0..size * size)
        .map(|i| {
            grid.state(x0 + i % size, y0 + i / size)
                .unwrap_or(CellState::Occupied)
        })
        .collect();
    OccupancyGrid::from_cells(size, size, cells).expect("window")
}

/// The 64 × 64 window at multiples of 64 whose share of blocked cells is
/// nearest the whole map's: `(x0, y0)`.
fn representative_window(grid: &OccupancyGrid, size: usize) -> (usize, usize) {
    let blocked = |x0: usize, y0: usize, w: usize, h: usize| {
        let mut n = 0usize;
        for y in y0..y0 + h {
            for x in x0..x0 + w {
                n += usize::from(!grid.is_free(x, y));
            }
        }
        n as f64 / (w * h) as f64
    };
    let whole = blocked(0, 0, grid.width(), grid.height());
    let mut best = ((0, 0), f64::INFINITY);
    for y0 in (0..=grid.height() - size).step_by(size) {
        for x0 in (0..=grid.width() - size).step_by(size) {
            let d = (blocked(x0, y0, size, size) - whole).abs();
            if d < best.1 {
                best = ((x0, y0), d);
            }
        }
    }
    best.0
}

/// 20 fixed query pairs between free cells of `g` (a splitmix walk).
fn pairs(g: &OccupancyGrid) -> Vec<((f64, f64), (f64, f64))> {
    let free: Vec<(usize, usize)> = (0..g.height())
        .flat_map(|y| (0..g.width()).map(move |x| (x, y)))
        .filter(|&(x, y)| g.is_free(x, y))
        .collect();
    let mut s = 18u64;
    let mut next = || {
        s = s.wrapping_add(armplan::util::mix::GOLDEN_GAMMA);
        free[(armplan::util::mix64(s) % free.len() as u64) as usize]
    };
    let c = |(x, y): (usize, usize)| (x as f64 + 0.5, y as f64 + 0.5);
    (0..20).map(|_| (c(next()), c(next()))).collect()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("visibility");
    group.sample_size(10);
    for name in ["8room_000", "Berlin_0_512"] {
        let grid = OccupancyGrid::from_file(dir().join(format!("{name}.map"))).expect("map");
        let (x0, y0) = representative_window(&grid, 64);
        let win = window(&grid, x0, y0, 64);
        let map = PolygonMap::from_grid(&win);
        let vg = VisibilityGraph::build(&map, true);
        let qs = pairs(&win);
        let answered = qs.iter().filter(|&&(s, t)| vg.query(s, t).is_ok()).count();
        eprintln!(
            "{name} 64x64 window at ({x0}, {y0}): {} obstacles, {} corners, {} reduced edges, {answered}/20 queries with a path",
            map.obstacles().len(),
            vg.nodes().len(),
            vg.edge_count()
        );
        group.bench_function(format!("build/{name}"), |b| {
            b.iter(|| VisibilityGraph::build(black_box(&map), true))
        });
        group.bench_function(format!("query/{name}"), |b| {
            b.iter(|| {
                qs.iter()
                    .filter_map(|&(s, t)| vg.query(s, t).ok())
                    .map(|p| p.length)
                    .sum::<f64>()
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("rtaa");
    group.sample_size(10);
    let ls = LocalSettings {
        lookahead: 16,
        trials: 1,
        ..LocalSettings::default()
    };
    for name in ["8room_000", "maze512-1-0"] {
        let rows = load_scenarios(dir().join(format!("{name}.map.scen"))).expect("scen");
        let grid = OccupancyGrid::from_file(rows[0].map_path_in(&dir())).expect("map");
        let row = rows
            .iter()
            .find(|r| (40.0..=60.0).contains(&r.optimal_length))
            .expect("a medium scenario");
        let s = GridSettings::default();
        let steps = rtaa_star(&grid, row.start, row.goal, &s, &ls)
            .expect("rtaa")
            .trials[0]
            .steps;
        eprintln!(
            "{name}: scenario optimum {}, RTAA* trial of {steps} moves",
            row.optimal_length
        );
        group.throughput(Throughput::Elements(steps as u64));
        group.bench_function(format!("trial/{name}"), |b| {
            b.iter(|| rtaa_star(black_box(&grid), row.start, row.goal, &s, &ls).expect("rtaa"))
        });
        group.throughput(Throughput::Elements(1));
        group.bench_function(format!("setup/{name}"), |b| {
            b.iter(|| rtaa_star(black_box(&grid), row.goal, row.goal, &s, &ls).expect("rtaa"))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
