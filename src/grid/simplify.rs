//! Ray-shooting path simplification: from each kept waypoint, shoot rays to
//! the following waypoints of the grid path while [`line_of_sight`] holds and
//! keep the last one visible (the greedy "string pulling" used, e.g., as the
//! post-smoothing step of A* in Botea, Müller & Schaeffer, "Near optimal
//! hierarchical path-finding", J. Game Development 1(1), 2004). The result
//! turns only where it must and is never longer than the input.

use super::los::los_padded;
use super::{polyline_length, GridPath, OccupancyGrid};

/// Replaces a cell path by the turning points of straight, collision-free
/// segments (same start and goal, `length` recomputed, `expansions` kept).
///
/// ```
/// use armplan::grid::{simplify_path, GridAlgorithm, GridSearch, GridSettings, OccupancyGrid};
///
/// let grid = OccupancyGrid::new(20, 20)?;
/// let p = GridSearch::new().search(GridAlgorithm::Astar, &grid, (0, 0), (19, 7), &GridSettings::default())?;
/// let s = simplify_path(&grid, &p);
/// assert_eq!(s.cells, vec![(0, 0), (19, 7)]);
/// assert!(s.length < p.length);
/// # Ok::<(), armplan::Error>(())
/// ```
pub fn simplify_path(grid: &OccupancyGrid, path: &GridPath) -> GridPath {
    let c = &path.cells;
    if c.len() <= 2 {
        return path.clone();
    }
    let idx = |k: usize| grid.pidx(c[k].0, c[k].1);
    let mut out = vec![c[0]];
    let mut anchor = 0;
    while anchor < c.len() - 1 {
        let mut best = anchor + 1;
        let mut j = anchor + 2;
        while j < c.len() && los_padded(&grid.pass, grid.pw(), idx(anchor), idx(j)) {
            best = j;
            j += 1;
        }
        out.push(c[best]);
        anchor = best;
    }
    let length = polyline_length(&out);
    GridPath {
        cells: out,
        length,
        expansions: path.expansions,
    }
}
