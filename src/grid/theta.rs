//! Theta* (A. Nash, K. Daniel, S. Koenig & A. Felner, "Theta*: Any-Angle Path
//! Planning on Grids", AAAI 2007), basic form, on cell centres.
//!
//! A* in which a generated cell may take its parent's parent as its own
//! parent when the two see each other ([`super::line_of_sight`]), so paths
//! are not confined to grid edges. The heuristic is the Euclidean distance
//! (admissible for any-angle paths). Paths are usually shorter than the
//! octile optimum but not guaranteed to be the shortest any-angle path.

use super::los::los_padded;
use super::search::{key, key_node, no_path, GridSearch};
use super::{
    dir_count, move_ok, polyline_length, Cell, GridPath, GridSettings, OccupancyGrid, DIRS,
};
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
    /// use armplan::grid::{GridSearch, GridSettings, OccupancyGrid};
    ///
    /// let grid = OccupancyGrid::new(30, 30)?;
    /// let p = GridSearch::new().theta_star(&grid, (0, 0), (29, 10), &GridSettings::default())?;
    /// assert_eq!(p.cells, vec![(0, 0), (29, 10)]);
    /// assert!((p.length - (29f64 * 29.0 + 100.0).sqrt()).abs() < 1e-9);
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub fn theta_star(
        &mut self,
        grid: &OccupancyGrid,
        start: Cell,
        goal: Cell,
        settings: &GridSettings,
    ) -> Result<GridPath> {
        let (s, t) = self.start_query(grid, start, goal)?;
        let gen = self.gen;
        let pw = grid.pw();
        let pass = &grid.pass[..];
        self.node[s].g = 0.0;
        self.node[s].parent = u32::MAX;
        self.node[s].stamp = gen;
        self.open.push(key(euclid(pw, s, t), 0.0, s));
        let mut expansions = 0;
        while let Some(k) = self.open.pop() {
            let u = key_node(k);
            if self.node[u].stamp == gen + 1 {
                continue;
            }
            self.node[u].stamp = gen + 1;
            if u == t {
                let cells = self.trace(grid, t);
                let length = polyline_length(&cells);
                return Ok(GridPath {
                    cells,
                    length,
                    expansions,
                });
            }
            expansions += 1;
            let pu = self.node[u].parent;
            for &(dx, dy, c) in DIRS.iter().take(dir_count(settings.connectivity)) {
                let v = (u as isize + dx as isize + dy as isize * pw as isize) as usize;
                if self.node[v].stamp == gen + 1
                    || !move_ok(pass, pw, u, dx, dy, settings.corner_cutting)
                {
                    continue;
                }
                let (ng, par) = if pu != u32::MAX && los_padded(pass, pw, pu as usize, v) {
                    (self.node[pu as usize].g + euclid(pw, pu as usize, v), pu)
                } else {
                    (self.node[u].g + c, u as u32)
                };
                if self.node[v].stamp < gen || ng < self.node[v].g {
                    self.node[v].stamp = gen;
                    self.node[v].g = ng;
                    self.node[v].parent = par;
                    self.open.push(key(ng + euclid(pw, v, t), ng, v));
                }
            }
        }
        Err(no_path(start, goal))
    }
}
