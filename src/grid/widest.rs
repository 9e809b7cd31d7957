//! Widest (maximin, bottleneck) path: the greatest `b` such that some
//! path from `s` to `t` keeps every cell's value at or above `b`. A
//! Dijkstra-like label-setting search on the max-heap of bottlenecks
//! (T. C. Hu, "The maximum capacity route problem", Operations Research
//! 9(6), 1961; Pollack 1960): the bottleneck of a path is the smallest
//! value along it, and `min` is monotone, so the first time a cell is
//! popped its label is final.

use std::collections::BinaryHeap;

use super::{moves, GridSettings, OccupancyGrid};

/// The bottleneck of the widest path from padded index `s` to `t` through
/// cells with `allowed[i]`, by the legal moves of `settings`, with the
/// non-negative per-cell `value` (padded, like `allowed`); `None` when `t`
/// cannot be reached. Also the number of cells expanded.
pub(crate) fn widest_bottleneck(
    grid: &OccupancyGrid,
    settings: &GridSettings,
    value: &[f64],
    allowed: &[bool],
    s: usize,
    t: usize,
) -> (Option<f64>, usize) {
    let n = grid.pass.len();
    let mut best = vec![-1.0f64; n];
    let mut done = vec![false; n];
    // Non-negative f64s order like their bit patterns.
    let mut heap = BinaryHeap::new();
    best[s] = value[s];
    heap.push((value[s].to_bits(), s));
    let mut expansions = 0;
    while let Some((_, u)) = heap.pop() {
        if done[u] {
            continue;
        }
        done[u] = true;
        expansions += 1;
        if u == t {
            return (Some(best[t]), expansions);
        }
        for (v, _) in moves(grid, settings, u) {
            if !allowed[v] || done[v] {
                continue;
            }
            let b = best[u].min(value[v]);
            if b > best[v] {
                best[v] = b;
                heap.push((b.to_bits(), v));
            }
        }
    }
    (None, expansions)
}
