//! The reusable workspace of the grid searches and their shared best-first
//! core.
//!
//! A [`GridSearch`] owns one record per cell — `g`, parent and a generation
//! stamp, 16 bytes together so that a neighbour costs one cache line — and
//! the open list. Each query takes a fresh even generation `gen`: a stamp
//! below `gen` means "not reached in this query", `gen` means "reached" and
//! `gen + 1` "expanded". Starting a query is O(1) instead of clearing the
//! arrays; one workspace answers any number of queries on grids of any size.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::{
    dir_count, polyline_length, Cell, GridAlgorithm, GridPath, GridSettings, OccupancyGrid, DIRS,
};
use crate::Result;

/// Reusable state of the grid searches ([`GridSearch::search`]: A*,
/// Dijkstra, BFS, JPS, Theta*, Lazy Theta*).
#[derive(Debug, Clone, Default)]
pub struct GridSearch {
    pub(crate) node: Vec<Node>,
    pub(crate) gen: u32,
    pub(crate) open: BinaryHeap<Reverse<u128>>,
    pub(crate) stack: Vec<(u32, f64)>,
    /// A* / Dijkstra: per query, a copy of the padded passability with
    /// expanded cells marked 2, so "blocked or expanded" is one byte load
    /// from an array 16 times smaller than the records.
    pub(crate) cell_state: Vec<u8>,
}

/// Per-cell search record.
#[derive(Debug, Clone, Copy)]
#[repr(C)]
pub(crate) struct Node {
    /// Cost from the start.
    pub g: f64,
    /// Padded index of the parent (`u32::MAX` for the start).
    pub parent: u32,
    /// Generation stamp (see the module notes).
    pub stamp: u32,
}

impl Default for Node {
    fn default() -> Self {
        Node {
            g: 0.0,
            parent: u32::MAX,
            stamp: 0,
        }
    }
}

/// Packs `(f, g, node)` into one heap key: smallest `f` first, then largest
/// `g` (the deeper node), then the node index. `f` keeps its full f64 order;
/// `g` is rounded to f32 for the tie-break only.
#[inline]
pub(crate) fn key(f: f64, g: f64, node: usize) -> Reverse<u128> {
    let fk = (f.max(0.0).to_bits() as u128) << 64;
    let gk = ((!(g as f32).to_bits()) as u128) << 32;
    Reverse(fk | gk | node as u128)
}

/// The node of a heap key.
#[inline]
pub(crate) fn key_node(k: Reverse<u128>) -> usize {
    (k.0 & 0xffff_ffff) as usize
}

/// One opened query ([`GridSearch::open`]): the grid, the padded indices
/// of its start `s` and goal `t` (both free) and the settings.
#[derive(Clone, Copy)]
pub(crate) struct Query<'a> {
    pub grid: &'a OccupancyGrid,
    pub start: Cell,
    pub goal: Cell,
    pub s: usize,
    pub t: usize,
    pub settings: &'a GridSettings,
}

impl Query<'_> {
    /// [`crate::Error::NoPath`] from this query's start to its goal.
    pub fn no_path(&self) -> crate::Error {
        no_path(self.start, self.goal)
    }
}

impl GridSearch {
    /// An empty workspace (arrays grow on first use).
    pub fn new() -> Self {
        Self::default()
    }

    /// A path from `start` to `goal` on `grid` by `algo`
    /// ([`GridAlgorithm::run`] in this workspace).
    ///
    /// ```
    /// use armplan::grid::{GridAlgorithm, GridSearch, GridSettings, OccupancyGrid};
    ///
    /// let grid = OccupancyGrid::from_ascii_str("...\n.#.\n...\n", "<string>")?;
    /// let mut ws = GridSearch::new();
    /// let p = ws.search(GridAlgorithm::Astar, &grid, (0, 1), (2, 1), &GridSettings::default())?;
    /// assert_eq!(p.length, 4.0); // around the block: no corner cutting
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub fn search(
        &mut self,
        algo: GridAlgorithm,
        grid: &OccupancyGrid,
        start: Cell,
        goal: Cell,
        settings: &GridSettings,
    ) -> Result<GridPath> {
        algo.run(self, grid, start, goal, settings, None)
    }

    /// Opens a query on `grid`: checks that `start` and `goal` are free
    /// cells, starts a new search (see [`Self::begin`]) and returns the
    /// query with their padded indices.
    pub(crate) fn open<'a>(
        &mut self,
        grid: &'a OccupancyGrid,
        start: Cell,
        goal: Cell,
        settings: &'a GridSettings,
    ) -> Result<Query<'a>> {
        grid.check_free("start", start)?;
        grid.check_free("goal", goal)?;
        self.begin(grid);
        Ok(Query {
            grid,
            start,
            goal,
            s: grid.pidx(start.0, start.1),
            t: grid.pidx(goal.0, goal.1),
            settings,
        })
    }

    pub(crate) fn begin(&mut self, grid: &OccupancyGrid) {
        let n = grid.pass.len();
        if self.node.len() < n {
            self.node.resize(n, Node::default());
        }
        if self.gen >= u32::MAX - 4 {
            self.node.iter_mut().for_each(|s| s.stamp = 0);
            self.gen = 0;
        }
        self.gen += 2;
        self.open.clear();
    }

    /// Whether the last query expanded (closed) this cell — for drawing the
    /// explored region. For JPS only jump points count.
    pub fn was_expanded(&self, grid: &OccupancyGrid, x: usize, y: usize) -> bool {
        if x >= grid.width() || y >= grid.height() {
            return false;
        }
        let i = grid.pidx(x, y);
        self.gen != 0 && self.node.get(i).is_some_and(|n| n.stamp == self.gen + 1)
    }

    /// Whether the last query reached (generated) this cell.
    pub fn was_generated(&self, grid: &OccupancyGrid, x: usize, y: usize) -> bool {
        if x >= grid.width() || y >= grid.height() {
            return false;
        }
        let i = grid.pidx(x, y);
        self.gen != 0 && self.node.get(i).is_some_and(|n| n.stamp >= self.gen)
    }

    /// Follows parents from padded index `t` back to the start.
    pub(crate) fn trace(&self, grid: &OccupancyGrid, t: usize) -> Vec<Cell> {
        let mut out = vec![grid.pcell(t)];
        let mut k = t;
        while self.node[k].parent != u32::MAX {
            k = self.node[k].parent as usize;
            out.push(grid.pcell(k));
        }
        out.reverse();
        out
    }

    /// The path to the goal `t` once it is expanded: the traced cells, with
    /// its `g` as the length.
    pub(crate) fn path_by_cost(
        &self,
        grid: &OccupancyGrid,
        t: usize,
        expansions: usize,
    ) -> GridPath {
        GridPath {
            cells: self.trace(grid, t),
            length: self.node[t].g,
            expansions,
        }
    }

    /// The path to the goal `t` once it is expanded: the traced cells, with
    /// the Euclidean length of the polyline through them (BFS, whose `g` is a
    /// move count, and the any-angle searches).
    pub(crate) fn path_by_polyline(
        &self,
        grid: &OccupancyGrid,
        t: usize,
        expansions: usize,
    ) -> GridPath {
        let cells = self.trace(grid, t);
        GridPath {
            length: polyline_length(&cells),
            cells,
            expansions,
        }
    }

    /// Marks padded index `s` as the start of this query: cost 0, no parent,
    /// reached.
    pub(crate) fn reach_start(&mut self, s: usize) {
        self.node[s] = Node {
            g: 0.0,
            parent: u32::MAX,
            stamp: self.gen,
        };
    }

    /// [`Self::reach_start`], and puts `s` on the open list with key `f`.
    pub(crate) fn seed(&mut self, s: usize, f: f64) {
        self.reach_start(s);
        self.open.push(key(f, 0.0, s));
    }

    /// Pops the open list until a cell this query has not expanded yet comes
    /// up, marks it expanded and returns it; `None` when the list runs dry.
    pub(crate) fn pop_unexpanded(&mut self) -> Option<usize> {
        while let Some(k) = self.open.pop() {
            let u = key_node(k);
            if self.node[u].stamp != self.gen + 1 {
                self.node[u].stamp = self.gen + 1;
                return Some(u);
            }
        }
        None
    }

    /// Records `parent → v` at cost `g` when `v` is new to this query or `g`
    /// beats its cost; returns whether it did. `v` must not be expanded.
    #[inline]
    pub(crate) fn improve(&mut self, v: usize, g: f64, parent: u32) -> bool {
        let gen = self.gen;
        let n = &mut self.node[v];
        if n.stamp < gen || g < n.g {
            *n = Node {
                g,
                parent,
                stamp: gen,
            };
            true
        } else {
            false
        }
    }

    /// Best-first search with heuristic `h(|dx|, |dy|)` already weighted.
    /// Closed cells are never reopened. `tie_stack` may be set only when `h`
    /// is consistent (weight 1).
    pub(crate) fn best_first<H: Fn(f64, f64) -> f64>(
        &mut self,
        q: &Query<'_>,
        tie_stack: bool,
        h: H,
    ) -> Result<GridPath> {
        let (grid, s, t, settings) = (q.grid, q.s, q.t, q.settings);
        let pw = grid.pw();
        let pass = &grid.pass[..];
        let (tx, ty) = ((t % pw) as f64, (t / pw) as f64);
        let gen = self.gen;
        let ndir = dir_count(settings.connectivity);
        let cc = settings.corner_cutting;
        // Neighbour offsets in the padded array.
        let mut off = [0isize; 8];
        for (k, o) in off.iter_mut().enumerate() {
            *o = DIRS[k].0 as isize + DIRS[k].1 as isize * pw as isize;
        }
        let (sx, sy) = ((s % pw) as f64, (s / pw) as f64);
        self.seed(s, h((sx - tx).abs(), (sy - ty).abs()));
        let mut expansions = 0usize;
        // Cells whose f equals the f of the cell that generated them go on a
        // LIFO stack that is served before the heap: they are minimal too
        // (the heuristic is consistent, so f never drops below the current
        // minimum), and on open maps most cells take this path, which saves
        // most heap operations and breaks ties toward the deepest cell.
        let exact_ties = tie_stack;
        self.stack.clear();
        let mut state = std::mem::take(&mut self.cell_state);
        state.clear();
        state.extend_from_slice(pass);
        loop {
            let (u, fk) = if let Some((u, f)) = self.stack.pop() {
                (u as usize, f)
            } else if let Some(k) = self.open.pop() {
                (key_node(k), f64::from_bits((k.0 >> 64) as u64))
            } else {
                break;
            };
            if state[u] == 2 {
                continue;
            }
            state[u] = 2;
            self.node[u].stamp = gen + 1;
            if u == t {
                self.cell_state = state;
                return Ok(self.path_by_cost(grid, t, expansions));
            }
            expansions += 1;
            let gu = self.node[u].g;
            let (ux, uy) = ((u as u32 % pw as u32) as f64, (u as u32 / pw as u32) as f64);
            let fu = fk + 1e-9 * (1.0 + gu);
            for (d, &o) in off.iter().enumerate().take(ndir) {
                let v = (u as isize + o) as usize;
                if state[v] != 1 {
                    continue; // blocked or expanded
                }
                let (dx, dy, c) = DIRS[d];
                if d >= 4 {
                    let a = state[(u as isize + dx as isize) as usize] != 0;
                    let b = state[(u as isize + dy as isize * pw as isize) as usize] != 0;
                    if !(if cc { a || b } else { a && b }) {
                        continue;
                    }
                }
                let ng = gu + c;
                if self.improve(v, ng, u as u32) {
                    let hv = h((ux + dx as f64 - tx).abs(), (uy + dy as f64 - ty).abs());
                    let fv = ng + hv;
                    if exact_ties && fv <= fu {
                        self.stack.push((v as u32, fv));
                    } else {
                        self.open.push(key(fv, ng, v));
                    }
                }
            }
        }
        self.cell_state = state;
        Err(q.no_path())
    }
}

pub(crate) fn no_path(start: Cell, goal: Cell) -> crate::Error {
    crate::Error::NoPath {
        from: format!("cell ({}, {})", start.0, start.1),
        to: format!("cell ({}, {})", goal.0, goal.1),
    }
}
