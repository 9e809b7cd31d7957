//! Grid search on the 512×512 Moving AI maps: our A*, JPS and Dijkstra next
//! to the `pathfinding` crate's A* on the same queries and the same grid.
//!
//! Each map contributes the 20 hardest scenarios (the last rows of its
//! `.scen`, the highest buckets). Before timing, every planner's lengths are
//! checked against the published optima (relative 1e-5), so the bench is
//! also a correctness check. One iteration answers all 20 queries; divide
//! the time by 20 for the time per query.
//!
//! `pathfinding` needs `Ord` costs, so its A* gets integer costs in
//! micro-cells (orthogonal 1 000 000, diagonal 1 414 214) and the octile
//! heuristic in the same unit; the successor function applies the same
//! no-corner-cutting rule.
//!
//! Run: `cargo bench --bench grid`. After criterion's wall-clock figures it
//! prints a table of CPU time per query (thread CPU time, which a busy
//! shared machine disturbs much less than wall time).

#[allow(dead_code)]
#[path = "../tests/common/data.rs"]
mod data;

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

use armplan::grid::movingai::{load_scenarios, Scenario};
use armplan::grid::{GridAlgorithm, GridSearch, GridSettings, OccupancyGrid};
use criterion::{criterion_group, Criterion};

const MAPS: [&str; 4] = ["random512-10-0", "8room_000", "Berlin_0_512", "maze512-1-0"];
const QUERIES: usize = 20;

fn load(name: &str) -> (OccupancyGrid, Vec<Scenario>) {
    let dir = PathBuf::from(data::require_shared("benchmarks/movingai"));
    let rows = load_scenarios(dir.join(format!("{name}.map.scen"))).expect("scen");
    let grid = OccupancyGrid::from_file(rows[0].map_path_in(&dir)).expect("map");
    let hard: Vec<Scenario> = rows[rows.len() - QUERIES..].to_vec();
    (grid, hard)
}

const ORTH: u64 = 1_000_000;
const DIAG: u64 = 1_414_214;

fn pf_successors(grid: &OccupancyGrid, n: u32) -> Vec<(u32, u64)> {
    let w = grid.width() as i64;
    let h = grid.height() as i64;
    let (x, y) = ((n as i64) % w, (n as i64) / w);
    let free =
        |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h && grid.is_free(x as usize, y as usize);
    let mut out = Vec::with_capacity(8);
    for (dx, dy) in [
        (1, 0),
        (-1, 0),
        (0, 1),
        (0, -1),
        (1, 1),
        (-1, 1),
        (1, -1),
        (-1, -1),
    ] {
        let (nx, ny) = (x + dx, y + dy);
        if !free(nx, ny) {
            continue;
        }
        if dx != 0 && dy != 0 {
            if !(free(x + dx, y) && free(x, y + dy)) {
                continue;
            }
            out.push(((ny * w + nx) as u32, DIAG));
        } else {
            out.push(((ny * w + nx) as u32, ORTH));
        }
    }
    out
}

fn pf_astar(grid: &OccupancyGrid, r: &Scenario) -> Option<f64> {
    let w = grid.width() as u32;
    let start = r.start.1 as u32 * w + r.start.0 as u32;
    let goal = r.goal.1 as u32 * w + r.goal.0 as u32;
    let (gx, gy) = (r.goal.0 as i64, r.goal.1 as i64);
    pathfinding::directed::astar::astar(
        &start,
        |&n| pf_successors(grid, n),
        |&n| {
            let dx = ((n % w) as i64 - gx).unsigned_abs();
            let dy = ((n / w) as i64 - gy).unsigned_abs();
            let (hi, lo) = (dx.max(dy), dx.min(dy));
            (hi - lo) * ORTH + lo * (DIAG - 1) // slightly below octile: admissible
        },
        |&n| n == goal,
    )
    .map(|(_, c)| c as f64 / ORTH as f64)
}

fn check(name: &str, grid: &OccupancyGrid, rows: &[Scenario]) {
    let s = GridSettings::default();
    let mut ws = GridSearch::new();
    for r in rows {
        let want = r.optimal_length;
        let ok = |l: f64| (l - want).abs() <= 1e-5 * want.max(1.0);
        assert!(
            ok(ws
                .search(GridAlgorithm::Astar, grid, r.start, r.goal, &s)
                .unwrap()
                .length),
            "{name} A* {r:?}"
        );
        assert!(
            ok(ws
                .search(GridAlgorithm::Jps, grid, r.start, r.goal, &s)
                .unwrap()
                .length),
            "{name} JPS {r:?}"
        );
        assert!(
            ok(ws
                .search(GridAlgorithm::Dijkstra, grid, r.start, r.goal, &s)
                .unwrap()
                .length),
            "{name} Dijkstra {r:?}"
        );
        assert!(ok(pf_astar(grid, r).unwrap()), "{name} pathfinding {r:?}");
    }
}

fn bench(c: &mut Criterion) {
    let s = GridSettings::default();
    for name in MAPS {
        let (grid, rows) = load(name);
        check(name, &grid, &rows);
        let mut g = c.benchmark_group(format!("grid/{name}/{QUERIES}-queries"));
        g.sample_size(10)
            .warm_up_time(Duration::from_secs(1))
            .measurement_time(Duration::from_secs(4));
        let mut ws = GridSearch::new();
        g.bench_function("armplan-astar", |b| {
            b.iter(|| {
                for r in &rows {
                    black_box(
                        ws.search(GridAlgorithm::Astar, &grid, r.start, r.goal, &s)
                            .unwrap()
                            .length,
                    );
                }
            })
        });
        g.bench_function("armplan-jps", |b| {
            b.iter(|| {
                for r in &rows {
                    black_box(
                        ws.search(GridAlgorithm::Jps, &grid, r.start, r.goal, &s)
                            .unwrap()
                            .length,
                    );
                }
            })
        });
        g.bench_function("armplan-dijkstra", |b| {
            b.iter(|| {
                for r in &rows {
                    black_box(
                        ws.search(GridAlgorithm::Dijkstra, &grid, r.start, r.goal, &s)
                            .unwrap()
                            .length,
                    );
                }
            })
        });
        g.bench_function("pathfinding-astar", |b| {
            b.iter(|| {
                for r in &rows {
                    black_box(pf_astar(&grid, r).unwrap());
                }
            })
        });
        g.finish();
    }
}

/// CPU time (user + system) of this thread in seconds, from
/// `/proc/thread-self/stat` (Linux; clock ticks of 10 ms). Unlike wall
/// time it does not count the time other processes hold the cores, so the
/// ratios below stay meaningful on a shared machine.
fn thread_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// Runs `f` (one pass over the queries) until it has used about 3 s of CPU
/// and returns the CPU milliseconds per query.
fn cpu_ms_per_query(n_queries: usize, mut f: impl FnMut()) -> Option<f64> {
    f(); // warm up
    let t0 = thread_cpu_seconds()?;
    let mut passes = 0usize;
    loop {
        f();
        passes += 1;
        let t = thread_cpu_seconds()? - t0;
        if t >= 3.0 {
            return Some(t * 1e3 / (passes * n_queries) as f64);
        }
    }
}

/// The CPU-time table printed after the criterion runs.
fn cpu_summary() {
    let s = GridSettings::default();
    println!();
    println!("CPU time per query (ms), 20 hardest scenarios per map:");
    println!("| map | armplan A* | armplan JPS | armplan Dijkstra | pathfinding A* | A* speed-up vs pathfinding | JPS speed-up vs A* |");
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for name in MAPS {
        let (grid, rows) = load(name);
        let mut ws = GridSearch::new();
        let n = rows.len();
        let a = cpu_ms_per_query(n, || {
            for r in &rows {
                black_box(
                    ws.search(GridAlgorithm::Astar, &grid, r.start, r.goal, &s)
                        .unwrap()
                        .length,
                );
            }
        });
        let j = cpu_ms_per_query(n, || {
            for r in &rows {
                black_box(
                    ws.search(GridAlgorithm::Jps, &grid, r.start, r.goal, &s)
                        .unwrap()
                        .length,
                );
            }
        });
        let d = cpu_ms_per_query(n, || {
            for r in &rows {
                black_box(
                    ws.search(GridAlgorithm::Dijkstra, &grid, r.start, r.goal, &s)
                        .unwrap()
                        .length,
                );
            }
        });
        let p = cpu_ms_per_query(n, || {
            for r in &rows {
                black_box(pf_astar(&grid, r).unwrap());
            }
        });
        if let (Some(a), Some(j), Some(d), Some(p)) = (a, j, d, p) {
            println!(
                "| {name} | {a:.2} | {j:.2} | {d:.2} | {p:.2} | {:.2}x | {:.2}x |",
                p / a,
                a / j
            );
        }
    }
}

criterion_group!(benches, bench);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    // `cargo bench --bench grid -- <filter>` runs only the criterion part.
    if std::env::args().skip(1).all(|a| a.starts_with('-')) {
        cpu_summary();
    }
}
