//! Jump Point Search (D. Harabor & A. Grastien, "Online Graph Pruning for
//! Pathfinding on Grid Maps", AAAI 2011), in the variant for 8-connected
//! grids **without corner cutting** (a diagonal step needs both orthogonal
//! neighbours free; Harabor & Grastien, "Improving Jump Point Search", ICAPS
//! 2014, use the same move rule).
//!
//! Under this rule diagonal moves have no forced neighbours. Travelling
//! straight, say east, a cell `n` has a forced neighbour on side `s` (north or
//! south) when the side cell `n + s` is free but the cell behind it,
//! `n − east + s`, is blocked: then the canonical (diagonal-first) paths to
//! `n + s` and `n + east + s` run through `n`, so both directions are
//! successors of `n`. Straight jumps stop at such cells (or the goal);
//! diagonal jumps stop where a straight jump from the current cell would find
//! a jump point. Costs between jump points are octile distances, so the
//! lengths equal A*'s.

use super::search::{key, GridSearch, Query};
use super::{octile, Connectivity, GridPath, OccupancyGrid};
use crate::{Error, Result};

/// Signed padded-grid geometry used by the jumps.
struct Jumper<'a> {
    pass: &'a [u8],
    pw: isize,
    goal: isize,
}

impl Jumper<'_> {
    #[inline(always)]
    fn free(&self, i: isize) -> bool {
        // SAFETY-free: indices stay inside the padded array because the
        // border is blocked and every walk stops at the first blocked cell.
        self.pass[i as usize] != 0
    }

    /// Jump straight from `u` along `step` (±1 or ±pw); `side` is the
    /// perpendicular offset (pw or 1).
    #[inline]
    fn straight(&self, u: isize, step: isize, side: isize) -> Option<isize> {
        let mut v = u;
        loop {
            v += step;
            if !self.free(v) {
                return None;
            }
            if v == self.goal {
                return Some(v);
            }
            if (self.free(v + side) && !self.free(v - step + side))
                || (self.free(v - side) && !self.free(v - step - side))
            {
                return Some(v);
            }
        }
    }

    /// Jump diagonally from `u` by `(sx, sy)` with `sx = ±1`, `sy = ±pw`.
    #[inline]
    fn diagonal(&self, u: isize, sx: isize, sy: isize) -> Option<isize> {
        let mut v = u;
        loop {
            if !(self.free(v + sx) && self.free(v + sy) && self.free(v + sx + sy)) {
                return None;
            }
            v += sx + sy;
            if v == self.goal
                || self.straight(v, sx, self.pw).is_some()
                || self.straight(v, sy, 1).is_some()
            {
                return Some(v);
            }
        }
    }

    /// Jump from `u` in direction `(dx, dy)` (each −1, 0 or 1).
    #[inline]
    fn jump(&self, u: isize, dx: isize, dy: isize) -> Option<isize> {
        match (dx, dy) {
            (0, 0) => None,
            (dx, 0) => self.straight(u, dx, self.pw),
            (0, dy) => self.straight(u, dy * self.pw, 1),
            (dx, dy) => self.diagonal(u, dx, dy * self.pw),
        }
    }
}

impl GridSearch {
    /// Jump Point Search from `start` to `goal`: the same optimal lengths as
    /// A* with far fewer expansions on open maps. Needs 8-connectivity
    /// without corner cutting ([`Error::InvalidArgument`] otherwise).
    /// `cells` lists every cell of the path; `expansions` counts jump points.
    ///
    /// ```
    /// use armplan::grid::{GridAlgorithm, GridSearch, GridSettings, OccupancyGrid};
    ///
    /// let grid = OccupancyGrid::from_ascii_str(
    ///     "........\n\
    ///      ..####..\n\
    ///      ........\n",
    ///     "<string>",
    /// )?;
    /// let mut s = GridSearch::new();
    /// let a = s.search(GridAlgorithm::Astar, &grid, (0, 1), (7, 1), &GridSettings::default())?;
    /// let j = s.search(GridAlgorithm::Jps, &grid, (0, 1), (7, 1), &GridSettings::default())?;
    /// assert!((a.length - j.length).abs() < 1e-9);
    /// assert_eq!(j.cells.len(), a.cells.len());
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub(crate) fn jps(&mut self, q: &Query<'_>) -> Result<GridPath> {
        let (grid, s, t, settings) = (q.grid, q.s, q.t, q.settings);
        if settings.connectivity != Connectivity::Eight || settings.corner_cutting {
            return Err(Error::InvalidArgument {
                what: "JPS settings".into(),
                value: format!(
                    "{:?}, corner_cutting = {}",
                    settings.connectivity, settings.corner_cutting
                ),
                reason: "Jump Point Search here needs 8-connectivity without corner cutting".into(),
            });
        }
        let gen = self.gen;
        let pwu = grid.pw();
        let pw = pwu as isize;
        let j = Jumper {
            pass: &grid.pass,
            pw,
            goal: t as isize,
        };
        let (tx, ty) = ((t % pwu) as f64, (t / pwu) as f64);
        let h = |v: usize| octile((v % pwu) as f64 - tx, (v / pwu) as f64 - ty);
        self.seed(s, h(s));
        let mut expansions = 0;
        let mut dirs: Vec<(isize, isize)> = Vec::with_capacity(8);
        while let Some(u) = self.pop_unexpanded() {
            if u == t {
                return Ok(self.fill(grid, t, expansions));
            }
            expansions += 1;
            let ui = u as isize;
            let (ux, uy) = ((u % pwu) as isize, (u / pwu) as isize);
            dirs.clear();
            if self.node[u].parent == u32::MAX {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        if (dx, dy) != (0, 0) {
                            dirs.push((dx, dy));
                        }
                    }
                }
            } else {
                let p = self.node[u].parent as usize;
                let dx = (ux - (p % pwu) as isize).signum();
                let dy = (uy - (p / pwu) as isize).signum();
                if dx != 0 && dy != 0 {
                    dirs.extend([(dx, 0), (0, dy), (dx, dy)]);
                } else if dx != 0 {
                    dirs.push((dx, 0));
                    for sy in [-1isize, 1] {
                        if j.free(ui + sy * pw) && !j.free(ui - dx + sy * pw) {
                            dirs.extend([(0, sy), (dx, sy)]);
                        }
                    }
                } else {
                    dirs.push((0, dy));
                    for sx in [-1isize, 1] {
                        if j.free(ui + sx) && !j.free(ui + sx - dy * pw) {
                            dirs.extend([(sx, 0), (sx, dy)]);
                        }
                    }
                }
            }
            let gu = self.node[u].g;
            for &(dx, dy) in &dirs {
                let Some(v) = j.jump(ui, dx, dy) else {
                    continue;
                };
                let v = v as usize;
                if self.node[v].stamp == gen + 1 {
                    continue;
                }
                let (vx, vy) = ((v % pwu) as isize, (v / pwu) as isize);
                let ng = gu + octile((vx - ux) as f64, (vy - uy) as f64);
                if self.improve(v, ng, u as u32) {
                    self.open.push(key(ng + h(v), ng, v));
                }
            }
        }
        Err(q.no_path())
    }

    /// Path of jump points ending at `t`, with the straight and diagonal runs
    /// between them filled in cell by cell.
    fn fill(&self, grid: &OccupancyGrid, t: usize, expansions: usize) -> GridPath {
        let jumps = self.trace(grid, t);
        let mut cells = vec![jumps[0]];
        for w in jumps.windows(2) {
            let (mut x, mut y) = (w[0].0 as i64, w[0].1 as i64);
            let (bx, by) = (w[1].0 as i64, w[1].1 as i64);
            while (x, y) != (bx, by) {
                x += (bx - x).signum();
                y += (by - y).signum();
                cells.push((x as usize, y as usize));
            }
        }
        GridPath {
            cells,
            length: self.node[t].g,
            expansions,
        }
    }
}
