//! Breadth-first search on an occupancy grid (E. F. Moore, "The shortest
//! path through a maze", 1959): the path with the fewest moves. On an
//! 8-connected grid a diagonal counts as one move, so the path is not the
//! shortest in length; its `length` is still its true Euclidean length.

use std::collections::VecDeque;

use super::search::{GridSearch, Query};
use super::{steps, GridPath};
use crate::Result;

impl GridSearch {
    /// Fewest-moves path from `start` to `goal`.
    ///
    /// ```
    /// use armplan::grid::{Connectivity, GridAlgorithm, GridSearch, GridSettings, OccupancyGrid};
    ///
    /// let grid = OccupancyGrid::new(5, 5)?;
    /// let s = GridSettings::with_connectivity(Connectivity::Four);
    /// let p = GridSearch::new().search(GridAlgorithm::Bfs, &grid, (0, 0), (4, 4), &s)?;
    /// assert_eq!(p.cells.len(), 9);
    /// assert_eq!(p.length, 8.0);
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub(crate) fn bfs(&mut self, q: &Query<'_>) -> Result<GridPath> {
        let (grid, s, t, settings) = (q.grid, q.s, q.t, q.settings);
        let gen = self.gen;
        self.reach_start(s);
        let mut queue = VecDeque::from([s]);
        let mut expansions = 0;
        while let Some(u) = queue.pop_front() {
            self.node[u].stamp = gen + 1;
            if u == t {
                return Ok(self.path_by_polyline(grid, t, expansions));
            }
            expansions += 1;
            for step in steps(grid, settings, u) {
                let v = step.v;
                if self.node[v].stamp < gen && step.legal() {
                    self.node[v].stamp = gen;
                    self.node[v].parent = u as u32;
                    queue.push_back(v);
                }
            }
        }
        Err(q.no_path())
    }
}
