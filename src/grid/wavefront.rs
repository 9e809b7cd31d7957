//! Distance-transform (wavefront) path planning (R. A. Jarvis, "Collision-free
//! trajectory planning using distance transforms", Mechanical Engineering
//! Transactions, IE Aust. ME10(3), 1985; A. Zelinsky, "A mobile robot
//! exploration algorithm", IEEE Trans. Robotics and Automation 8(6), 1992).
//!
//! A wave spreads from the goal over the free cells and labels each with its
//! cost-to-goal — the *navigation function*. Here the wave is a FIFO
//! label-correcting propagation (a cell re-enters the wave whenever its label
//! drops), which ends with the exact cheapest cost under the grid's move set.
//! From any start, steepest descent — always stepping to the neighbour that
//! minimises step cost + label — follows a cheapest path to the goal, and one
//! wave serves every start.
//!
//! An optional per-cell extra cost (for example a
//! [`super::DistanceMap::clearance_cost`]) makes the step `u → v` cost
//! `c · (1 + (extra[u] + extra[v]) / 2)`, Zelinsky's "path transform" that
//! keeps paths away from obstacles.

use std::collections::VecDeque;

use super::search::no_path;
use super::{dir_count, move_ok, moves, Cell, GridPath, GridSettings, OccupancyGrid, DIRS};
use crate::{Error, Result};

/// The cost-to-goal of every cell, from one wavefront propagation.
#[derive(Debug, Clone)]
pub struct NavigationFunction {
    width: usize,
    height: usize,
    goal: Cell,
    settings: GridSettings,
    dist: Vec<f64>,
    extra: Option<Vec<f64>>,
    expansions: usize,
}

impl NavigationFunction {
    /// Propagates the wave from `goal` with the moves of `settings`.
    ///
    /// ```
    /// use armplan::grid::{GridSettings, NavigationFunction, OccupancyGrid};
    ///
    /// let grid = OccupancyGrid::from_ascii_str("....\n.##.\n....\n", "<string>")?;
    /// let nav = NavigationFunction::compute(&grid, (3, 1), &GridSettings::default())?;
    /// // Up, along the top row and down: no corner cutting past the wall.
    /// assert_eq!(nav.cost(0, 1), 5.0);
    /// let p = nav.descend(&grid, (0, 1))?;
    /// assert_eq!((p.cells[0], *p.cells.last().unwrap()), ((0, 1), (3, 1)));
    /// assert_eq!(p.length, 5.0);
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub fn compute(grid: &OccupancyGrid, goal: Cell, settings: &GridSettings) -> Result<Self> {
        Self::compute_with_costs(grid, goal, settings, None)
    }

    /// Like [`NavigationFunction::compute`] with a non-negative extra cost per
    /// cell (row-major, `width·height` values).
    pub fn compute_with_costs(
        grid: &OccupancyGrid,
        goal: Cell,
        settings: &GridSettings,
        extra: Option<&[f64]>,
    ) -> Result<Self> {
        grid.check_free("goal", goal)?;
        let (w, h) = (grid.width(), grid.height());
        let extra_p = match extra {
            None => None,
            Some(e) => {
                if e.len() != w * h || e.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
                    return Err(Error::InvalidArgument {
                        what: "extra cell costs".into(),
                        value: format!("{} values", e.len()),
                        reason: format!("need {} finite values >= 0", w * h),
                    });
                }
                let mut p = vec![0.0; grid.pass.len()];
                for y in 0..h {
                    for x in 0..w {
                        p[grid.pidx(x, y)] = e[y * w + x];
                    }
                }
                Some(p)
            }
        };
        let pass = &grid.pass[..];
        let mut dist = vec![f64::INFINITY; pass.len()];
        let mut queued = vec![false; pass.len()];
        let t = grid.pidx(goal.0, goal.1);
        dist[t] = 0.0;
        let mut wave = VecDeque::from([t]);
        queued[t] = true;
        let mut expansions = 0;
        while let Some(u) = wave.pop_front() {
            queued[u] = false;
            expansions += 1;
            let du = dist[u];
            // Moves are symmetric, so the wave may walk them backwards.
            for (v, c) in moves(grid, settings, u) {
                let step = match &extra_p {
                    None => c,
                    Some(e) => c * (1.0 + 0.5 * (e[u] + e[v])),
                };
                let nd = du + step;
                if nd < dist[v] {
                    dist[v] = nd;
                    if !queued[v] {
                        queued[v] = true;
                        wave.push_back(v);
                    }
                }
            }
        }
        let mut out = vec![f64::INFINITY; w * h];
        for y in 0..h {
            for x in 0..w {
                out[y * w + x] = dist[grid.pidx(x, y)];
            }
        }
        Ok(NavigationFunction {
            width: w,
            height: h,
            goal,
            settings: *settings,
            dist: out,
            extra: extra.map(|e| e.to_vec()),
            expansions,
        })
    }

    /// The goal the wave started from.
    pub fn goal(&self) -> Cell {
        self.goal
    }

    /// Cost-to-goal of a cell (infinite if unreachable, blocked or outside).
    pub fn cost(&self, x: usize, y: usize) -> f64 {
        if x < self.width && y < self.height {
            self.dist[y * self.width + x]
        } else {
            f64::INFINITY
        }
    }

    /// Cost-to-goal of every cell, row-major.
    pub fn costs(&self) -> &[f64] {
        &self.dist
    }

    /// Cells taken off the wave (a cell can be taken more than once).
    pub fn expansions(&self) -> usize {
        self.expansions
    }

    /// Steepest descent from `start` to the goal on `grid` (the grid the
    /// function was computed on).
    pub fn descend(&self, grid: &OccupancyGrid, start: Cell) -> Result<GridPath> {
        if grid.width() != self.width || grid.height() != self.height {
            return Err(Error::InvalidArgument {
                what: "grid".into(),
                value: format!("{}x{}", grid.width(), grid.height()),
                reason: format!("the navigation function is {}x{}", self.width, self.height),
            });
        }
        grid.check_free("start", start)?;
        let (sx, sy) = start;
        if !self.cost(sx, sy).is_finite() {
            return Err(no_path(start, self.goal));
        }
        let pw = grid.pw();
        let ndir = dir_count(self.settings.connectivity);
        let mut cells = vec![start];
        let (mut x, mut y) = start;
        let mut length = 0.0;
        while (x, y) != self.goal {
            let u = grid.pidx(x, y);
            let here = self.cost(x, y);
            let mut best: Option<(f64, f64, Cell)> = None;
            for &(dx, dy, c) in DIRS.iter().take(ndir) {
                if !move_ok(&grid.pass, pw, u, dx, dy, self.settings.corner_cutting) {
                    continue;
                }
                let (nx, ny) = (
                    (x as i64 + dx as i64) as usize,
                    (y as i64 + dy as i64) as usize,
                );
                let there = self.cost(nx, ny);
                if there >= here {
                    continue;
                }
                let step = match &self.extra {
                    None => c,
                    Some(e) => c * (1.0 + 0.5 * (e[y * self.width + x] + e[ny * self.width + nx])),
                };
                if best.is_none_or(|b| step + there < b.0) {
                    best = Some((step + there, c, (nx, ny)));
                }
            }
            let Some((_, c, next)) = best else {
                return Err(no_path(start, self.goal));
            };
            length += c;
            (x, y) = next;
            cells.push(next);
        }
        Ok(GridPath {
            cells,
            length,
            expansions: self.expansions,
        })
    }
}
