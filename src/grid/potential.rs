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
//!
//! With an [`Escape`] ([`LocalSettings::escape`]) the descent does not stop
//! at a minimum: a seeded random walk leaves it and the descent resumes
//! (Barraquand & Latombe's randomized path planner), or the robot finishes
//! on the navigation function; [`LocalRun::escapes`] lists the minima left.

use rand::{RngExt, SeedableRng};

use super::local::{Escape, LocalRun, LocalSettings, Outcome};
use super::{moves, Cell, DistanceMap, GridSettings, NavigationFunction, OccupancyGrid};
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
    // The legal neighbours of a cell, in the grid's move order.
    let neighbours = |at: Cell| moves(grid, s, grid.pidx(at.0, at.1)).map(|(v, _)| grid.pcell(v));
    let limit = ls.step_limit(grid.width() * grid.height());
    let mut cells = vec![start];
    let mut escapes = Vec::new();
    let mut walks = 0;
    let mut rng = match ls.escape {
        Escape::RandomWalk { seed, .. } => {
            Some(rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed))
        }
        _ => None,
    };
    let end = |outcome, cells, escapes| {
        let mut run = LocalRun::walk(outcome, cells, 0);
        run.escapes = escapes;
        Ok(run)
    };
    let mut at = start;
    while at != goal {
        if cells.len() > limit {
            return end(Outcome::StepLimit { at }, cells, escapes);
        }
        let here = u[at.1 * w + at.0];
        let best = neighbours(at).map(|n| (u[n.1 * w + n.0], n)).fold(
            None,
            |b: Option<(f64, Cell)>, c| match b {
                Some(b) if b.0 <= c.0 => Some(b),
                _ => Some(c),
            },
        );
        if let Some((_, n)) = best.filter(|b| b.0 < here) {
            at = n;
            cells.push(n);
            continue;
        }
        // A local minimum.
        match ls.escape {
            Escape::None => return end(Outcome::Stuck { at }, cells, escapes),
            Escape::Navigation => {
                escapes.push(at);
                let nav = NavigationFunction::compute(grid, goal, s)?;
                return match nav.descend(grid, at) {
                    Ok(p) => {
                        cells.extend_from_slice(&p.cells[1..]);
                        end(Outcome::Reached, cells, escapes)
                    }
                    Err(_) => end(Outcome::Unreachable { at }, cells, escapes),
                };
            }
            Escape::RandomWalk { steps, tries, .. } => {
                if walks == tries {
                    return end(Outcome::Stuck { at }, cells, escapes);
                }
                walks += 1;
                escapes.push(at);
                let rng = rng.as_mut().expect("seeded for the walk");
                for _ in 0..steps {
                    let options: Vec<Cell> = neighbours(at).collect();
                    if options.is_empty() {
                        break;
                    }
                    at = options[rng.random_range(0..options.len())];
                    cells.push(at);
                    if at == goal {
                        break;
                    }
                }
            }
        }
    }
    end(Outcome::Reached, cells, escapes)
}
