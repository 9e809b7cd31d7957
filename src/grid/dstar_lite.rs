//! D* Lite (S. Koenig & M. Likhachev, "D* Lite", AAAI 2002), the basic
//! version of the paper's Figure 3, on an occupancy grid.
//!
//! The search runs from the goal toward the robot, so when the robot moves
//! only the key modifier `k_m` grows, and when cells change only the
//! vertices whose edges changed are updated; `ComputeShortestPath` then
//! repairs the previous solution instead of searching from scratch.
//!
//! Edge costs follow [`GridSettings`]: 1 or √2 between free cells, a
//! diagonal only when the corner rule allows it, infinite otherwise. A cell
//! change can alter the diagonal edges that pass beside it, so every vertex
//! of the 3×3 block around a changed cell is updated.

use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

use super::search::no_path;
use super::{
    dir_count, move_ok, octile, Cell, CellState, Connectivity, GridPath, GridSettings,
    OccupancyGrid, DIRS,
};
use crate::{Error, Result};

#[derive(Debug, Clone, Copy, PartialEq)]
struct Key(f64, f64);

impl Key {
    /// `self < o`, treating first components within a relative 1e-9 as
    /// equal. Path costs are sums of 1 and √2 computed in different orders,
    /// so a vertex on the optimal path can get a first key one rounding
    /// error above the start's; an exact test would then stop the search
    /// before that vertex is repaired.
    fn less(self, o: Key) -> bool {
        if !(self.0.is_finite() && o.0.is_finite()) {
            return self.cmp_key(o) == Ordering::Less;
        }
        let eps = 1e-9 * (1.0 + self.0.abs().max(o.0.abs()));
        if self.0 < o.0 - eps {
            true
        } else if self.0 > o.0 + eps {
            false
        } else {
            self.1 < o.1 - eps
        }
    }
    fn cmp_key(self, o: Key) -> Ordering {
        self.0.total_cmp(&o.0).then(self.1.total_cmp(&o.1))
    }
}

#[derive(Debug, Clone, Copy)]
struct Item(Key, u32);
impl PartialEq for Item {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Item {}
impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Item {
    fn cmp(&self, o: &Self) -> Ordering {
        self.0.cmp_key(o.0).then(self.1.cmp(&o.1))
    }
}

/// An incremental planner that keeps its search between queries.
///
/// ```
/// use armplan::grid::{CellState, DStarLite, GridSettings, OccupancyGrid};
///
/// let grid = OccupancyGrid::new(10, 5)?;
/// let mut d = DStarLite::new(&grid, (0, 2), (9, 2), &GridSettings::default())?;
/// assert_eq!(d.plan()?.length, 9.0);
/// // The robot senses a wall in its way and replans.
/// d.update_cells(&[((5, 1), CellState::Occupied), ((5, 2), CellState::Occupied), ((5, 3), CellState::Occupied)])?;
/// let p = d.plan()?;
/// // Around the wall's top end: 5 + 4·√2 (no corner cutting).
/// assert!((p.length - (5.0 + 4.0 * 2f64.sqrt())).abs() < 1e-9);
/// // It moves along and plans again from where it is.
/// d.move_start(p.cells[3])?;
/// assert!(d.plan()?.length < p.length);
/// # Ok::<(), armplan::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct DStarLite {
    width: usize,
    height: usize,
    pw: usize,
    pass: Vec<u8>,
    settings: GridSettings,
    g: Vec<f64>,
    rhs: Vec<f64>,
    open: BinaryHeap<Reverse<Item>>,
    open_key: Vec<Option<Key>>,
    km: f64,
    start: usize,
    last: usize,
    goal: usize,
    expansions: usize,
}

impl DStarLite {
    /// Sets up a search on a copy of `grid`; start and goal must be free.
    pub fn new(
        grid: &OccupancyGrid,
        start: Cell,
        goal: Cell,
        settings: &GridSettings,
    ) -> Result<Self> {
        grid.check_free("start", start)?;
        grid.check_free("goal", goal)?;
        let n = grid.pass.len();
        let s = grid.pidx(start.0, start.1);
        let t = grid.pidx(goal.0, goal.1);
        let mut d = DStarLite {
            width: grid.width(),
            height: grid.height(),
            pw: grid.pw(),
            pass: grid.pass.clone(),
            settings: *settings,
            g: vec![f64::INFINITY; n],
            rhs: vec![f64::INFINITY; n],
            open: BinaryHeap::new(),
            open_key: vec![None; n],
            km: 0.0,
            start: s,
            last: s,
            goal: t,
            expansions: 0,
        };
        d.rhs[t] = 0.0;
        let k = Key(d.h(s, t), 0.0);
        d.push(t, k);
        Ok(d)
    }

    fn cell(&self, i: usize) -> Cell {
        (i % self.pw - 1, i / self.pw - 1)
    }

    fn idx(&self, c: Cell) -> usize {
        (c.1 + 1) * self.pw + c.0 + 1
    }

    fn inside(&self, i: usize) -> bool {
        let (x, y) = (i % self.pw, i / self.pw);
        x >= 1 && x <= self.width && y >= 1 && y <= self.height
    }

    fn h(&self, a: usize, b: usize) -> f64 {
        let dx = (a % self.pw) as f64 - (b % self.pw) as f64;
        let dy = (a / self.pw) as f64 - (b / self.pw) as f64;
        match self.settings.connectivity {
            Connectivity::Four => dx.abs() + dy.abs(),
            Connectivity::Eight => octile(dx, dy),
        }
    }

    fn key(&self, s: usize) -> Key {
        let m = self.g[s].min(self.rhs[s]);
        Key(m + self.h(self.start, s) + self.km, m)
    }

    fn push(&mut self, s: usize, k: Key) {
        self.open_key[s] = Some(k);
        self.open.push(Reverse(Item(k, s as u32)));
    }

    /// Drops stale heap entries; returns the smallest live key.
    fn top(&mut self) -> Option<(Key, usize)> {
        while let Some(Reverse(Item(k, s))) = self.open.peek().copied() {
            let s = s as usize;
            if self.open_key[s] == Some(k) {
                return Some((k, s));
            }
            self.open.pop();
        }
        None
    }

    /// `(neighbour, cost)` over the legal moves out of `u` (infinite cost
    /// when `u` itself is blocked).
    fn for_each_edge(&self, u: usize, mut f: impl FnMut(usize, f64)) {
        let ndir = dir_count(self.settings.connectivity);
        for &(dx, dy, c) in DIRS.iter().take(ndir) {
            let v = (u as isize + dx as isize + dy as isize * self.pw as isize) as usize;
            if !self.inside(v) {
                continue;
            }
            let ok = self.pass[u] != 0
                && move_ok(&self.pass, self.pw, u, dx, dy, self.settings.corner_cutting);
            f(v, if ok { c } else { f64::INFINITY });
        }
    }

    fn update_vertex(&mut self, u: usize) {
        if u != self.goal {
            let mut best = f64::INFINITY;
            self.for_each_edge(u, |v, c| best = best.min(c + self.g[v]));
            self.rhs[u] = best;
        }
        self.open_key[u] = None;
        if self.g[u] != self.rhs[u] {
            let k = self.key(u);
            self.push(u, k);
        }
    }

    fn neighbours(&self, u: usize) -> ([usize; 8], usize) {
        let mut out = [0usize; 8];
        let mut n = 0;
        for &(dx, dy, _) in DIRS.iter().take(dir_count(self.settings.connectivity)) {
            let v = (u as isize + dx as isize + dy as isize * self.pw as isize) as usize;
            if self.inside(v) {
                out[n] = v;
                n += 1;
            }
        }
        (out, n)
    }

    fn compute_shortest_path(&mut self) -> usize {
        let mut expanded = 0;
        while let Some((k_old, u)) = self.top() {
            let ks = self.key(self.start);
            if !(k_old.less(ks) || self.rhs[self.start] != self.g[self.start]) {
                break;
            }
            self.open.pop();
            self.open_key[u] = None;
            expanded += 1;
            let k_new = self.key(u);
            if k_old.less(k_new) {
                self.push(u, k_new);
            } else if self.g[u] > self.rhs[u] {
                self.g[u] = self.rhs[u];
                let (nb, n) = self.neighbours(u);
                for &v in &nb[..n] {
                    self.update_vertex(v);
                }
            } else {
                self.g[u] = f64::INFINITY;
                let (nb, n) = self.neighbours(u);
                for &v in &nb[..n] {
                    self.update_vertex(v);
                }
                self.update_vertex(u);
            }
        }
        expanded
    }

    /// Brings the search up to date and returns the cheapest path from the
    /// current start to the goal ([`Error::NoPath`] if there is none,
    /// [`Error::BlockedCell`] if the start itself has become blocked).
    pub fn plan(&mut self) -> Result<GridPath> {
        let (sc, gc) = (self.cell(self.start), self.cell(self.goal));
        if self.pass[self.start] == 0 {
            return Err(Error::BlockedCell {
                what: "start",
                x: sc.0,
                y: sc.1,
            });
        }
        self.expansions = self.compute_shortest_path();
        if !self.g[self.start].is_finite() {
            return Err(no_path(sc, gc));
        }
        let mut cells = vec![sc];
        let mut u = self.start;
        let mut length = 0.0;
        let limit = self.width * self.height;
        while u != self.goal {
            let mut best = (f64::INFINITY, 0.0, usize::MAX);
            self.for_each_edge(u, |v, c| {
                if c + self.g[v] < best.0 {
                    best = (c + self.g[v], c, v);
                }
            });
            if !best.0.is_finite() || cells.len() > limit {
                return Err(no_path(sc, gc));
            }
            length += best.1;
            u = best.2;
            cells.push(self.cell(u));
        }
        Ok(GridPath {
            cells,
            length,
            expansions: self.expansions,
        })
    }

    /// The cost of the current solution from the start (valid after
    /// [`DStarLite::plan`]; infinite when there is no path).
    pub fn cost(&self) -> f64 {
        self.g[self.start]
    }

    /// Vertices expanded by the last [`DStarLite::plan`].
    pub fn expansions(&self) -> usize {
        self.expansions
    }

    /// The current start cell.
    pub fn start(&self) -> Cell {
        self.cell(self.start)
    }

    /// The state the planner believes a cell has (`None` outside the grid).
    pub fn is_free(&self, cell: Cell) -> Option<bool> {
        (cell.0 < self.width && cell.1 < self.height).then(|| self.pass[self.idx(cell)] != 0)
    }

    /// Moves the robot to `start` (any cell inside the grid).
    pub fn move_start(&mut self, start: Cell) -> Result<()> {
        if start.0 >= self.width || start.1 >= self.height {
            return Err(Error::OutOfGrid {
                what: "start",
                x: start.0 as i64,
                y: start.1 as i64,
                width: self.width,
                height: self.height,
            });
        }
        self.start = self.idx(start);
        self.km += self.h(self.last, self.start);
        self.last = self.start;
        Ok(())
    }

    /// Applies sensed cell changes (unknown counts as blocked) and updates
    /// the affected vertices; the next [`DStarLite::plan`] repairs the path.
    /// The goal may not be blocked.
    pub fn update_cells(&mut self, changes: &[(Cell, CellState)]) -> Result<()> {
        for &((x, y), _) in changes {
            if x >= self.width || y >= self.height {
                return Err(Error::OutOfGrid {
                    what: "updated",
                    x: x as i64,
                    y: y as i64,
                    width: self.width,
                    height: self.height,
                });
            }
            if self.idx((x, y)) == self.goal
                && changes
                    .iter()
                    .any(|c| c.0 == (x, y) && c.1 != CellState::Free)
            {
                return Err(Error::BlockedCell { what: "goal", x, y });
            }
        }
        let mut touched = Vec::new();
        for &(c, state) in changes {
            let i = self.idx(c);
            let p = u8::from(state == CellState::Free);
            if self.pass[i] == p {
                continue;
            }
            self.pass[i] = p;
            for dy in -1isize..=1 {
                for dx in -1isize..=1 {
                    let v = (i as isize + dx + dy * self.pw as isize) as usize;
                    if self.inside(v) {
                        touched.push(v);
                    }
                }
            }
        }
        touched.sort_unstable();
        touched.dedup();
        for v in touched {
            self.update_vertex(v);
        }
        Ok(())
    }
}
