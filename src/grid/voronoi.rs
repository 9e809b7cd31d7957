//! Voronoi roadmap of an occupancy grid: the generalized Voronoi diagram
//! (GVD) of the free space, read off the exact Euclidean distance
//! transform, with start and goal retracted onto it (H. Choset et al.,
//! *Principles of Robot Motion*, 2005, §5.2, the GVD as a roadmap and the
//! retraction onto it; B. Lau, C. Sprunk & W. Burgard, "Efficient
//! grid-based spatial representations for robot navigation in dynamic
//! environments", Robotics and Autonomous Systems 61(10), 2013, the
//! grid GVD from a brushfire that carries each cell's nearest obstacle
//! cell, and its "closer to the bisector" marking rule).
//!
//! # The diagram
//!
//! Obstacles are the blocked cells (occupied or unknown) and the area
//! outside the grid (one blocked ring of cells all round). The exact
//! feature transform (the [`super::DistanceMap`] passes of Felzenszwalb &
//! Huttenlocher, keeping the argmin) gives every free cell its clearance
//! (exact distance in cells to the nearest blocked cell centre) and that
//! nearest blocked cell, its *site*. Blocked cells are grouped into
//! obstacles by 8-connectivity; the ring outside the grid is one obstacle
//! with every obstacle that touches the border.
//!
//! Two sites `a ≠ b` *belong to different sides* when they lie in
//! different obstacles, or — for one obstacle that bends round free space
//! (a U, a ring, a maze whose walls all touch the border) — when no
//! 8-connected path through blocked cells joins them in at most
//! `cheb(a, b) + 2` steps (`cheb` the Chebyshev distance, the length of the
//! straight way; `obstacle_path.rs`). The cells of one straight,
//! sloped or convex stretch of wall are joined almost straight, so a wall
//! grows no spurious branch in front of it (the digital artefact of plain
//! "sites not adjacent" rules); the two arms of a U are joined only round
//! its back. Near a concave corner of a thick obstacle the way through it
//! is short too, so the GVD's spur into such a corner, a dead end, is left
//! out.
//!
//! A free cell `s` is on the **skeleton** when, for one of its four
//! orthogonal neighbours `n`:
//!
//! * `n` is free, its site `b` and `s`'s site `a` belong to different
//!   sides, and `s` is at least as close to their bisector as `n`:
//!   `|s − b|² − |s − a|² ≤ |n − a|² − |n − b|²` (Lau et al.'s rule; on a
//!   tie both cells are marked, so the skeleton is one or two cells thick);
//! * or `n` is blocked and `n`, `a` belong to different sides: `s` lies in
//!   a passage one cell wide, between two blocked cells.
//!
//! Where two skeleton cells touch only at a corner, the clearer free one of
//! their two common neighbours joins the skeleton, so that 4-connected
//! moves can follow it too.
//!
//! # The path
//!
//! From the start, and from the goal, the *retraction* climbs the
//! clearance: each step goes to the legal neighbour with the greatest
//! clearance, while that is strictly greater than the current cell's, until
//! a skeleton cell is reached. Clearance strictly rises, so the climb ends
//! within the number of free cells; where it stops short of the skeleton
//! (a plateau or a local maximum off it), a breadth-first search to the
//! nearest skeleton cell finishes the retraction, first through cells at
//! least as clear as the climb's first cell, then, if none is reachable
//! that way, through any free cells.
//!
//! On the skeleton, a widest-path search (`widest.rs`) finds the
//! greatest bottleneck clearance `b` of a skeleton path between the two
//! retraction points, and A* (Euclidean heuristic, the shared
//! [`GridSearch`] records) the shortest skeleton path whose cells all have
//! clearance ≥ `b`. Moves follow the grid's rule ([`GridSettings`]); a
//! diagonal step between skeleton cells checks its side cells in the grid,
//! not in the skeleton. The path is start → retraction → skeleton path →
//! reversed retraction → goal, with any loop cut out (which keeps every
//! step legal and can only raise the smallest clearance); its length is
//! the polyline length in cells. When the retractions find no skeleton, or
//! the skeleton does not connect them, the answer is [`crate::Error::NoPath`].
//!
//! # Limits
//!
//! The skeleton is that of cell centres: in a corridor it lies on the
//! midline to within half a cell, and nothing proves that the clearance
//! along the path reaches the best any path has (the widest path of the
//! free space) or that the digital branches join wherever the continuous
//! GVD's do; a roadmap that does not connect the start's and the goal's
//! retraction points answers `NoPath`. `tests/base/grid_voronoi.rs`
//! checks both on ~1900 connected queries on random maps and maps with a
//! known corridor (4- and 8-connected, with and without corner cutting):
//! none misses, none falls below the widest path (the test allows one cell).
//! The one-side test searches through obstacles, bounded by the distance
//! between the two sites, once per pair of sites (memoised): maps with wide
//! open areas between long walls of one obstacle cost the most.

use std::collections::{HashMap, VecDeque};

use super::edt::nearest_blocked;
use super::obstacle_path::{blocked_path_within, chebyshev};
use super::search::{key, no_path, GridSearch, Query};
use super::widest::widest_bottleneck;
use super::{moves, polyline_length, Cell, GridPath, GridSettings, OccupancyGrid};
use crate::{Error, Result};

/// The Voronoi roadmap (skeleton and clearance) of one grid; answers any
/// number of queries on that grid.
///
/// ```
/// use armplan::grid::{GridSearch, GridSettings, OccupancyGrid, VoronoiRoadmap};
///
/// // A corridor three cells wide: the skeleton is its middle row.
/// let rows = ["#########", ".........", ".........", ".........", "#########"];
/// let grid = OccupancyGrid::from_ascii_str(&rows.join("\n"), "<string>")?;
/// let roadmap = VoronoiRoadmap::new(&grid);
/// assert!(roadmap.is_skeleton(4, 2) && !roadmap.is_skeleton(4, 1));
/// assert_eq!(roadmap.clearance(4, 2), 2.0);
/// let p = roadmap.plan(&mut GridSearch::new(), &grid, (0, 1), (8, 3), &GridSettings::default())?;
/// assert_eq!(roadmap.path_clearance(&p.cells), 1.0); // the start's own
/// # Ok::<(), armplan::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct VoronoiRoadmap {
    width: usize,
    height: usize,
    /// Squared clearance, cells², padded (0 on blocked cells).
    sq: Vec<f64>,
    /// Skeleton membership, padded.
    skeleton: Vec<bool>,
}

/// Squared distance between two padded indices.
fn d2(pw: usize, a: usize, b: usize) -> i64 {
    let dx = (a % pw) as i64 - (b % pw) as i64;
    let dy = (a / pw) as i64 - (b / pw) as i64;
    dx * dx + dy * dy
}

/// How many steps longer than the straight (Chebyshev) way a path through
/// an obstacle between two of its cells may be for them to count as one side.
const DETOUR: usize = 2;

/// The 8-connected obstacle of every blocked padded index (`u32::MAX` on
/// free ones); the ring round the grid is blocked and so one obstacle with
/// whatever touches it.
fn obstacles(pass: &[u8], pw: usize, ph: usize) -> Vec<u32> {
    let mut label = vec![u32::MAX; pass.len()];
    let mut next = 0u32;
    let mut stack = Vec::new();
    for i in 0..pass.len() {
        if pass[i] != 0 || label[i] != u32::MAX {
            continue;
        }
        label[i] = next;
        stack.push(i);
        while let Some(u) = stack.pop() {
            let (x, y) = ((u % pw) as i64, (u / pw) as i64);
            for dy in -1..=1i64 {
                for dx in -1..=1i64 {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx < 0 || ny < 0 || nx >= pw as i64 || ny >= ph as i64 {
                        continue;
                    }
                    let v = ny as usize * pw + nx as usize;
                    if pass[v] == 0 && label[v] == u32::MAX {
                        label[v] = next;
                        stack.push(v);
                    }
                }
            }
        }
        next += 1;
    }
    label
}

impl VoronoiRoadmap {
    /// The skeleton and clearance of `grid` (O(cells)).
    pub fn new(grid: &OccupancyGrid) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let (pw, ph) = (w + 2, h + 2);
        let pass = &grid.pass[..];
        let (mut sq, site) = nearest_blocked(pass, pw, ph);
        let label = obstacles(pass, pw, ph);
        let site = |i: usize| site[i] as usize;
        // Different sides: different obstacles, or two cells of one
        // obstacle with no short way between them through it.
        let mut seen = vec![false; pass.len()];
        let mut memo = HashMap::new();
        let mut apart = |a: usize, b: usize| {
            if a == b {
                return false;
            }
            if label[a] != label[b] {
                return true;
            }
            let limit = chebyshev(pw, a, b) + DETOUR;
            !*memo
                .entry((a.min(b), a.max(b)))
                .or_insert_with(|| blocked_path_within(pass, pw, ph, a, b, limit, &mut seen))
        };
        let mut skeleton = vec![false; pass.len()];
        for y in 1..=h {
            for x in 1..=w {
                let s = y * pw + x;
                if pass[s] == 0 {
                    continue;
                }
                let a = site(s);
                for n in [s + 1, s - 1, s + pw, s - pw] {
                    if pass[n] == 0 {
                        // Measured at s itself: the middle of (s, s).
                        if apart(a, n) {
                            skeleton[s] = true;
                        }
                        continue;
                    }
                    if n < s {
                        continue; // each free pair once
                    }
                    let b = site(n);
                    if a == b || !apart(a, b) {
                        continue;
                    }
                    let stab_s = d2(pw, s, b) - d2(pw, s, a);
                    let stab_n = d2(pw, n, a) - d2(pw, n, b);
                    if stab_s <= stab_n {
                        skeleton[s] = true;
                    }
                    if stab_n <= stab_s {
                        skeleton[n] = true;
                    }
                }
            }
        }
        // Bridge diagonal steps, so that 4-connected moves can follow it:
        // where two skeleton cells touch only at a corner, the clearer free
        // one of their two common neighbours joins.
        for y in 1..=h {
            for x in 1..=w {
                let s = y * pw + x;
                if !skeleton[s] {
                    continue;
                }
                for (side, down) in [(s + 1, s + pw + 1), (s - 1, s + pw - 1)] {
                    let (c1, c2) = (side, s + pw);
                    if !skeleton[down] || skeleton[c1] || skeleton[c2] {
                        continue;
                    }
                    let pick = match (pass[c1] != 0, pass[c2] != 0) {
                        (true, true) if sq[c2] > sq[c1] => c2,
                        (true, _) => c1,
                        (false, true) => c2,
                        (false, false) => continue,
                    };
                    skeleton[pick] = true;
                }
            }
        }
        for (v, &p) in sq.iter_mut().zip(pass) {
            if p == 0 {
                *v = 0.0;
            }
        }
        VoronoiRoadmap {
            width: w,
            height: h,
            sq,
            skeleton,
        }
    }

    /// Width in cells of the grid it was built on.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in cells of the grid it was built on.
    pub fn height(&self) -> usize {
        self.height
    }

    fn pidx(&self, x: usize, y: usize) -> Option<usize> {
        (x < self.width && y < self.height).then(|| (y + 1) * (self.width + 2) + x + 1)
    }

    /// Exact distance in cells from a cell centre to the nearest blocked
    /// cell centre or cell outside the grid (0 on blocked cells and outside).
    pub fn clearance(&self, x: usize, y: usize) -> f64 {
        self.pidx(x, y).map_or(0.0, |i| self.sq[i].sqrt())
    }

    /// Whether a cell is on the skeleton (`false` outside the grid).
    pub fn is_skeleton(&self, x: usize, y: usize) -> bool {
        self.pidx(x, y).is_some_and(|i| self.skeleton[i])
    }

    /// Skeleton membership of every cell, row-major (`y · width + x`).
    pub fn skeleton(&self) -> Vec<bool> {
        let mut out = Vec::with_capacity(self.width * self.height);
        for y in 0..self.height {
            for x in 0..self.width {
                out.push(self.is_skeleton(x, y));
            }
        }
        out
    }

    /// The smallest [`VoronoiRoadmap::clearance`] along `cells` (infinite
    /// for none).
    pub fn path_clearance(&self, cells: &[Cell]) -> f64 {
        cells
            .iter()
            .map(|&(x, y)| self.clearance(x, y))
            .fold(f64::INFINITY, f64::min)
    }

    /// A path from `start` to `goal` on `grid` (the grid the roadmap was
    /// built on) by the roadmap, in workspace `ws` (see the module notes).
    /// Errors: [`Error::InvalidArgument`] for another grid's size,
    /// [`Error::OutOfGrid`] / [`Error::BlockedCell`] for the cells,
    /// [`Error::NoPath`] when the roadmap does not join them.
    pub fn plan(
        &self,
        ws: &mut GridSearch,
        grid: &OccupancyGrid,
        start: Cell,
        goal: Cell,
        settings: &GridSettings,
    ) -> Result<GridPath> {
        if grid.width() != self.width || grid.height() != self.height {
            return Err(Error::InvalidArgument {
                what: "grid".into(),
                value: format!("{}x{}", grid.width(), grid.height()),
                reason: format!("the Voronoi roadmap is {}x{}", self.width, self.height),
            });
        }
        let q = ws.open(grid, start, goal, settings)?;
        self.plan_query(ws, &q)
    }

    /// [`VoronoiRoadmap::plan`] for an opened query.
    pub(crate) fn plan_query(&self, ws: &mut GridSearch, q: &Query<'_>) -> Result<GridPath> {
        let (grid, settings) = (q.grid, q.settings);
        if q.s == q.t {
            return Ok(GridPath {
                cells: vec![q.start],
                length: 0.0,
                expansions: 0,
            });
        }
        let up = self
            .retract(grid, settings, q.s)
            .ok_or_else(|| q.no_path())?;
        let down = self
            .retract(grid, settings, q.t)
            .ok_or_else(|| q.no_path())?;
        let (rs, rt) = (up[up.len() - 1], down[down.len() - 1]);
        let (b, widest) = widest_bottleneck(grid, settings, &self.sq, &self.skeleton, rs, rt);
        let b = b.ok_or_else(|| q.no_path())?;
        let (mid, expansions) = self.astar(ws, grid, settings, rs, rt, b)?;
        let mut cells: Vec<usize> = up;
        cells.extend_from_slice(&mid[1..]);
        cells.extend(down.iter().rev().skip(1));
        let cells: Vec<Cell> = cut_loops(&cells)
            .into_iter()
            .map(|i| grid.pcell(i))
            .collect();
        Ok(GridPath {
            length: polyline_length(&cells),
            cells,
            expansions: widest + expansions,
        })
    }

    /// A* from `rs` to `rt` over skeleton cells with squared clearance at
    /// least `b`: the padded indices of the path and the expansions.
    fn astar(
        &self,
        ws: &mut GridSearch,
        grid: &OccupancyGrid,
        settings: &GridSettings,
        rs: usize,
        rt: usize,
        b: f64,
    ) -> Result<(Vec<usize>, usize)> {
        let pw = grid.pw();
        let h = |i: usize| (d2(pw, i, rt) as f64).sqrt();
        ws.begin(grid);
        ws.seed(rs, h(rs));
        let mut expansions = 0;
        while let Some(u) = ws.pop_unexpanded() {
            if u == rt {
                let mut out = vec![rt];
                let mut k = rt;
                while ws.node[k].parent != u32::MAX {
                    k = ws.node[k].parent as usize;
                    out.push(k);
                }
                out.reverse();
                return Ok((out, expansions));
            }
            expansions += 1;
            let g = ws.node[u].g;
            for (v, c) in moves(grid, settings, u) {
                if !self.skeleton[v] || self.sq[v] < b || ws.node[v].stamp == ws.gen + 1 {
                    continue;
                }
                if ws.improve(v, g + c, u as u32) {
                    ws.open.push(key(g + c + h(v), g + c, v));
                }
            }
        }
        // The widest search reached rt through these very cells.
        Err(no_path(grid.pcell(rs), grid.pcell(rt)))
    }

    /// The retraction of padded index `from` onto the skeleton (padded
    /// indices, `from` first, a skeleton cell last); `None` when no skeleton
    /// cell is reachable.
    fn retract(
        &self,
        grid: &OccupancyGrid,
        settings: &GridSettings,
        from: usize,
    ) -> Option<Vec<usize>> {
        let mut out = vec![from];
        let mut u = from;
        while !self.skeleton[u] {
            // The clearest legal neighbour, the first in move order on ties.
            let best = moves(grid, settings, u).fold(None, |b: Option<usize>, (v, _)| match b {
                Some(b) if self.sq[b] >= self.sq[v] => Some(b),
                _ => Some(v),
            });
            match best {
                Some(v) if self.sq[v] > self.sq[u] => {
                    u = v;
                    out.push(v);
                }
                _ => {
                    let tail = self
                        .bfs_to_skeleton(grid, settings, u, self.sq[from])
                        .or_else(|| self.bfs_to_skeleton(grid, settings, u, 0.0))?;
                    out.extend_from_slice(&tail[1..]);
                    break;
                }
            }
        }
        Some(out)
    }

    /// Breadth-first from `u` through cells of squared clearance ≥ `floor`
    /// to the nearest skeleton cell: the cells, `u` first.
    fn bfs_to_skeleton(
        &self,
        grid: &OccupancyGrid,
        settings: &GridSettings,
        u: usize,
        floor: f64,
    ) -> Option<Vec<usize>> {
        let mut parent = vec![u32::MAX; grid.pass.len()];
        parent[u] = u as u32;
        let mut queue = VecDeque::from([u]);
        while let Some(c) = queue.pop_front() {
            if self.skeleton[c] {
                let mut out = vec![c];
                let mut k = c;
                while k != u {
                    k = parent[k] as usize;
                    out.push(k);
                }
                out.reverse();
                return Some(out);
            }
            for (v, _) in moves(grid, settings, c) {
                if parent[v] == u32::MAX && self.sq[v] >= floor {
                    parent[v] = c as u32;
                    queue.push_back(v);
                }
            }
        }
        None
    }
}

/// `cells` with every loop cut out: where a cell comes back, the walk
/// between its two visits goes.
fn cut_loops(cells: &[usize]) -> Vec<usize> {
    let mut at = std::collections::HashMap::new();
    let mut out: Vec<usize> = Vec::with_capacity(cells.len());
    for &c in cells {
        if let Some(&k) = at.get(&c) {
            for gone in out.drain(k + 1..) {
                at.remove(&gone);
            }
        } else {
            at.insert(c, out.len());
            out.push(c);
        }
    }
    out
}
