//! A* on an occupancy grid (Hart, Nilsson & Raphael, "A Formal Basis for the
//! Heuristic Determination of Minimum Cost Paths", IEEE Trans. SSC 4(2),
//! 1968) with Manhattan, octile or Euclidean heuristics, and weighted A*
//! (Pohl, "Heuristic search viewed as path finding in a graph", Artificial
//! Intelligence 1(3), 1970).
//!
//! Ties on `f` are broken toward the larger `g`, which on grids with many
//! equal-cost paths expands far fewer cells.

use super::search::{GridSearch, Query};
use super::{octile, Connectivity, GridPath, Heuristic};
use crate::graph::check_weight;
use crate::Result;

impl GridSearch {
    /// A* from `start` to `goal` with `settings.heuristic` and
    /// `settings.weight` (weighted A* when > 1: the length is then at most
    /// `weight` times the optimum).
    ///
    /// With weight 1 the result is optimal for the chosen move set as long as
    /// the heuristic is admissible for it: Manhattan on 4-connected grids,
    /// octile or Euclidean on either.
    ///
    /// ```
    /// use armplan::grid::{GridAlgorithm, GridSearch, GridSettings, OccupancyGrid};
    ///
    /// let grid = OccupancyGrid::new(10, 10)?;
    /// let p = GridSearch::new().search(GridAlgorithm::Astar, &grid, (0, 0), (9, 3), &GridSettings::default())?;
    /// assert!((p.length - (6.0 + 3.0 * 2f64.sqrt())).abs() < 1e-9);
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub(crate) fn astar(&mut self, q: &Query<'_>) -> Result<GridPath> {
        check_weight(q.settings.weight)?;
        let w = q.settings.weight;
        let h = match q.settings.heuristic {
            Heuristic::Auto => match q.settings.connectivity {
                Connectivity::Four => Heuristic::Manhattan,
                Connectivity::Eight => Heuristic::Octile,
            },
            h => h,
        };
        match h {
            Heuristic::Manhattan => self.best_first(q, w == 1.0, |dx, dy| w * (dx + dy)),
            Heuristic::Octile | Heuristic::Auto => {
                self.best_first(q, w == 1.0, |dx, dy| w * octile(dx, dy))
            }
            Heuristic::Euclidean => {
                self.best_first(q, w == 1.0, |dx, dy| w * (dx * dx + dy * dy).sqrt())
            }
            Heuristic::Zero => self.best_first(q, w == 1.0, |_, _| 0.0),
        }
    }
}
