//! Artificial potential field (O. Khatib, "Real-time obstacle avoidance for
//! manipulators and mobile robots", IJRR 5(1), 1986; the quadratic/conic
//! attraction of H. Choset et al., *Principles of Robot Motion*, 2005, §4.1).
//!
//! `U = U_att + U_rep` on cell centres, with `d` the Euclidean distance to
//! the goal (cells) and `D` the exact distance to the nearest occupied cell
//! ([`DistanceMap`]):
//!
//! * `U_att = ½ ζ d²` for `d ≤ d*`, else `d* ζ d − ½ ζ d*²` (conic far away,
//!   so the pull does not grow without bound);
//! * `U_rep = ½ η (1/D − 1/Q*)²` for `D ≤ Q*`, else 0.
//!
//! The robot descends: each step goes to the legal neighbour
//! ([`super::GridSettings`] moves) with the lowest `U`, and stops at the goal
//! or, when no neighbour is lower than its cell, at a **local minimum**,
//! which is reported ([`Outcome::Stuck`]), not hidden. `U` falls with every
//! step, so a run ends within the number of free cells. The navigation
//! function ([`super::NavigationFunction`], the wavefront) has no local
//! minimum other than the goal: `--algo nav` is the comparison.

use super::local::{LocalRun, LocalSettings, Outcome};
use super::{move_ok, Cell, DistanceMap, GridSettings, OccupancyGrid, DIRS};
use crate::Result;

/// The potential of every cell (row-major; infinite on blocked cells).
pub fn potential_field(grid: &OccupancyGrid, goal: Cell, ls: &LocalSettings) -> Result<Vec<f64>> {
    ls.validate()?;
    grid.check_free("goal", goal)?;
    let dm = DistanceMap::from_grid(grid);
    let (w, h) = (grid.width(), grid.height());
    let (zeta, dstar, eta, q) = (
        ls.attractive_gain,
        ls.conic_distance,
        ls.repulsive_gain,
        ls.influence,
    );
    let mut u = vec![f64::INFINITY; w * h];
    for y in 0..h {
        for x in 0..w {
            if !grid.is_free(x, y) {
                continue;
            }
            let d = (x as f64 - goal.0 as f64).hypot(y as f64 - goal.1 as f64);
            let att = if d <= dstar {
                0.5 * zeta * d * d
            } else {
                dstar * zeta * d - 0.5 * zeta * dstar * dstar
            };
            let dd = dm.cells(x, y);
            let rep = if dd <= q && dd > 0.0 {
                0.5 * eta * (1.0 / dd - 1.0 / q).powi(2)
            } else {
                0.0
            };
            u[y * w + x] = att + rep;
        }
    }
    Ok(u)
}

/// Steepest descent of [`potential_field`] from `start` toward `goal`.
///
/// ```
/// use armplan::grid::{potential_descent, GridSettings, LocalSettings, OccupancyGrid, Outcome};
///
/// // A wall in the way, open above: the field pulls straight into it.
/// let grid = OccupancyGrid::from_ascii_str("......\n...#..\n...#..\n", "<string>")?;
/// let run = potential_descent(&grid, (0, 2), (5, 2), &GridSettings::default(), &LocalSettings::default())?;
/// assert!(matches!(run.outcome, Outcome::Stuck { .. }));
/// # Ok::<(), armplan::Error>(())
/// ```
pub fn potential_descent(
    grid: &OccupancyGrid,
    start: Cell,
    goal: Cell,
    s: &GridSettings,
    ls: &LocalSettings,
) -> Result<LocalRun> {
    grid.check_free("start", start)?;
    let u = potential_field(grid, goal, ls)?;
    let w = grid.width();
    let pw = grid.pw();
    let ndir = super::dir_count(s.connectivity);
    let mut cells = vec![start];
    let mut at = start;
    while at != goal {
        let here = u[at.1 * w + at.0];
        let p = grid.pidx(at.0, at.1);
        let mut best: Option<(f64, Cell)> = None;
        for &(dx, dy, _) in DIRS.iter().take(ndir) {
            if !move_ok(&grid.pass, pw, p, dx, dy, s.corner_cutting) {
                continue;
            }
            let n = (
                (at.0 as i64 + dx as i64) as usize,
                (at.1 as i64 + dy as i64) as usize,
            );
            let un = u[n.1 * w + n.0];
            if best.is_none_or(|b| un < b.0) {
                best = Some((un, n));
            }
        }
        match best {
            Some((un, n)) if un < here => {
                at = n;
                cells.push(n);
            }
            _ => return Ok(LocalRun::walk(Outcome::Stuck { at }, cells, 0)),
        }
    }
    Ok(LocalRun::walk(Outcome::Reached, cells, 0))
}
