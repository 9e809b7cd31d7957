//! Theta* (A. Nash, K. Daniel, S. Koenig & A. Felner, "Theta*: Any-Angle Path
//! Planning on Grids", AAAI 2007), basic form, on cell centres.
//!
//! A* in which a generated cell may take its parent's parent as its own
//! parent when the two see each other ([`super::line_of_sight`]), so paths
//! are not confined to grid edges. The heuristic is the Euclidean distance
//! (admissible for any-angle paths). Paths are usually shorter than the
//! octile optimum but not guaranteed to be the shortest any-angle path.

use super::los::los_padded;
use super::search::{key, GridSearch, Query};
use super::{steps, GridPath};
use crate::Result;

#[inline]
pub(crate) fn euclid(pw: usize, a: usize, b: usize) -> f64 {
    let dx = (a % pw) as f64 - (b % pw) as f64;
    let dy = (a / pw) as f64 - (b / pw) as f64;
    (dx * dx + dy * dy).sqrt()
}

impl GridSearch {
    /// Theta* from `start` to `goal`. `cells` holds the turning points;
    /// consecutive ones see each other. The moves of `settings` (connectivity,
    /// corner rule) decide which cells are generated.
    ///
    /// ```
    /// use armplan::grid::{GridAlgorithm, GridSearch, GridSettings, OccupancyGrid};
    ///
    /// let grid = OccupancyGrid::new(30, 30)?;
    /// let p = GridSearch::new().search(GridAlgorithm::Theta, &grid, (0, 0), (29, 10), &GridSettings::default())?;
    /// assert_eq!(p.cells, vec![(0, 0), (29, 10)]);
    /// assert!((p.length - (29f64 * 29.0 + 100.0).sqrt()).abs() < 1e-9);
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub(crate) fn theta_star(&mut self, q: &Query<'_>) -> Result<GridPath> {
        let (grid, s, t, settings) = (q.grid, q.s, q.t, q.settings);
        let gen = self.gen;
        let pw = grid.pw();
        let pass = &grid.pass[..];
        self.seed(s, euclid(pw, s, t));
        let mut expansions = 0;
        while let Some(u) = self.pop_unexpanded() {
            if u == t {
                return Ok(self.path_by_polyline(grid, t, expansions));
            }
            expansions += 1;
            let pu = self.node[u].parent;
            for step in steps(grid, settings, u) {
                let v = step.v;
                if self.node[v].stamp == gen + 1 || !step.legal() {
                    continue;
                }
                let (ng, par) = if pu != u32::MAX && los_padded(pass, pw, pu as usize, v) {
                    (self.node[pu as usize].g + euclid(pw, pu as usize, v), pu)
                } else {
                    (self.node[u].g + step.cost, u as u32)
                };
                if self.improve(v, ng, par) {
                    self.open.push(key(ng + euclid(pw, v, t), ng, v));
                }
            }
        }
        Err(q.no_path())
    }
}
