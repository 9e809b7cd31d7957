//! Dijkstra's algorithm on an occupancy grid (E. W. Dijkstra, "A note on two
//! problems in connexion with graphs", Numerische Mathematik 1, 1959): to one
//! goal, or from one source to every cell.

use super::search::{GridSearch, Query};
use super::{moves, Cell, GridPath, GridSettings, OccupancyGrid};
use crate::Result;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

impl GridSearch {
    /// Cheapest path from `start` to `goal` (A* without heuristic).
    ///
    /// ```
    /// use armplan::grid::{GridAlgorithm, GridSearch, GridSettings, OccupancyGrid};
    ///
    /// let grid = OccupancyGrid::from_ascii_str("...\n.#.\n...\n", "<string>")?;
    /// let p = GridSearch::new().search(GridAlgorithm::Dijkstra, &grid, (0, 1), (2, 1), &GridSettings::default())?;
    /// assert_eq!(p.length, 4.0); // around the block: no corner cutting
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub(crate) fn dijkstra(&mut self, q: &Query<'_>) -> Result<GridPath> {
        self.best_first(q, true, |_, _| 0.0)
    }
}

/// Cheapest-path distance (cells) from `source` to every cell, row-major;
/// `f64::INFINITY` where unreachable (and at blocked cells). Moves and costs
/// as in `settings` (the heuristic and weight are ignored).
///
/// ```
/// use armplan::grid::{dijkstra_distances, GridSettings, OccupancyGrid};
///
/// let grid = OccupancyGrid::new(3, 1)?;
/// let d = dijkstra_distances(&grid, (0, 0), &GridSettings::default())?;
/// assert_eq!(d, vec![0.0, 1.0, 2.0]);
/// # Ok::<(), armplan::Error>(())
/// ```
pub fn dijkstra_distances(
    grid: &OccupancyGrid,
    source: Cell,
    settings: &GridSettings,
) -> Result<Vec<f64>> {
    grid.check_free("source", source)?;
    let n = grid.pass.len();
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    let s = grid.pidx(source.0, source.1);
    dist[s] = 0.0;
    let mut open = BinaryHeap::from([Reverse((0u64, s))]);
    while let Some(Reverse((_, u))) = open.pop() {
        if done[u] {
            continue;
        }
        done[u] = true;
        for (v, c) in moves(grid, settings, u) {
            let nd = dist[u] + c;
            if nd < dist[v] {
                dist[v] = nd;
                open.push(Reverse((nd.to_bits(), v)));
            }
        }
    }
    let mut out = vec![f64::INFINITY; grid.width() * grid.height()];
    for y in 0..grid.height() {
        for x in 0..grid.width() {
            out[y * grid.width() + x] = dist[grid.pidx(x, y)];
        }
    }
    Ok(out)
}
