//! Lazy Theta* (A. Nash, S. Koenig & C. Tovey, "Lazy Theta*: Any-Angle Path
//! Planning and Path Length Analysis in 3D", AAAI 2010), on cell centres.
//!
//! Like Theta*, but a generated cell optimistically takes its expanding
//! cell's parent as parent *without* a line-of-sight check; the check is
//! made once, when the cell is expanded, and if it fails the cell falls back
//! to the best already-expanded neighbour. One line-of-sight check per
//! expansion instead of one per generated neighbour.
//!
//! The fallback parent is a neighbour reached by a legal move, so it is
//! accepted without a line-of-sight check when the cell comes up again
//! (with `corner_cutting`, a diagonal move past one blocked cell is legal
//! but has no line of sight; checking it again would send the cell back to
//! the open list for ever).
//!
//! One deviation from the paper: when the check fails and the cell's `g`
//! rises, the cell goes back on the open list with its corrected key instead
//! of being expanded at once. Expansions then stay in true `f` order; in
//! the tests its paths are never longer than the 8-connected optimum, which
//! the paper's version exceeded on some random maps.

use super::los::los_padded;
use super::search::{key, GridSearch, Query};
use super::theta::euclid;
use super::{steps, GridPath};
use crate::Result;

impl GridSearch {
    /// Lazy Theta* from `start` to `goal`; `cells` holds the turning points.
    ///
    /// ```
    /// use armplan::grid::{GridAlgorithm, GridSearch, GridSettings, OccupancyGrid, line_of_sight};
    ///
    /// let grid = OccupancyGrid::from_ascii_str(
    ///     "..........\n\
    ///      .....#....\n\
    ///      .....#....\n\
    ///      ..........\n",
    ///     "<string>",
    /// )?;
    /// let p = GridSearch::new().search(GridAlgorithm::LazyTheta, &grid, (0, 1), (9, 2), &GridSettings::default())?;
    /// assert!(p.cells.windows(2).all(|w| line_of_sight(&grid, w[0], w[1])));
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub(crate) fn lazy_theta_star(&mut self, q: &Query<'_>) -> Result<GridPath> {
        let (grid, s, t, settings) = (q.grid, q.s, q.t, q.settings);
        let gen = self.gen;
        let pw = grid.pw();
        let pass = &grid.pass[..];
        self.seed(s, euclid(pw, s, t));
        let mut expansions = 0;
        while let Some(u) = self.pop_unexpanded() {
            // SetVertex: verify the optimistic parent. A parent next to `u`
            // by a legal move needs no line of sight: that is the edge the
            // move rule allows (with corner cutting, a diagonal past a
            // blocked corner, which the line-of-sight rule refuses).
            let pu = self.node[u].parent;
            if pu != u32::MAX
                && !los_padded(pass, pw, pu as usize, u)
                && !steps(grid, settings, u).any(|st| st.v == pu as usize && st.legal())
            {
                let mut best = (f64::INFINITY, u32::MAX);
                // The reverse move v → u is legal iff u → v is.
                for step in steps(grid, settings, u) {
                    let v = step.v;
                    if self.node[v].stamp == gen + 1 && step.legal() {
                        let cand = self.node[v].g + step.cost;
                        if cand < best.0 {
                            best = (cand, v as u32);
                        }
                    }
                }
                self.node[u].g = best.0;
                self.node[u].parent = best.1;
                // The optimistic g was too low: put the cell back with its
                // true key, so that cells are still expanded in f order.
                self.node[u].stamp = gen;
                self.open.push(key(best.0 + euclid(pw, u, t), best.0, u));
                continue;
            }
            if u == t {
                return Ok(self.path_by_polyline(grid, t, expansions));
            }
            expansions += 1;
            let pu = self.node[u].parent;
            let (p, gp) = if pu == u32::MAX {
                (u, self.node[u].g)
            } else {
                (pu as usize, self.node[pu as usize].g)
            };
            for step in steps(grid, settings, u) {
                let v = step.v;
                if self.node[v].stamp == gen + 1 || !step.legal() {
                    continue;
                }
                let ng = gp + euclid(pw, p, v);
                if self.improve(v, ng, p as u32) {
                    self.open.push(key(ng + euclid(pw, v, t), ng, v));
                }
            }
        }
        Err(q.no_path())
    }
}
