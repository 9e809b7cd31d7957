//! The moves the Bug family shares: a robot on a grid steps one cell at a
//! time to a 4-neighbour (cost 1), heads for the goal greedily or along a
//! digital line, and follows an obstacle's boundary keeping it on one hand.

use super::sensor::free;
use super::{Cell, OccupancyGrid};

/// The four headings, each a quarter turn left of the one before when the
/// rows are drawn downward: east, north (row − 1), west, south.
pub(crate) const DIR4: [(i64, i64); 4] = [(1, 0), (0, -1), (-1, 0), (0, 1)];

/// Distance between cell centres.
pub(crate) fn dist(a: Cell, b: Cell) -> f64 {
    (a.0 as f64 - b.0 as f64).hypot(a.1 as f64 - b.1 as f64)
}

fn offset(c: Cell, d: usize) -> (i64, i64) {
    (c.0 as i64 + DIR4[d].0, c.1 as i64 + DIR4[d].1)
}

/// The greedy step toward `goal`: to the free 4-neighbour nearest the goal
/// among those nearer than `at` (first in [`DIR4`] order on ties). When
/// none is free the robot has hit an obstacle: `(heading of the nearest
/// neighbour, which is blocked, None)`.
pub(crate) fn toward(grid: &OccupancyGrid, at: Cell, goal: Cell) -> (usize, Option<Cell>) {
    let here = dist(at, goal);
    let mut nearest = (f64::INFINITY, 0usize);
    let mut best: Option<(f64, Cell)> = None;
    for d in 0..4 {
        let (x, y) = offset(at, d);
        let dd = (x as f64 - goal.0 as f64).hypot(y as f64 - goal.1 as f64);
        if dd < nearest.0 {
            nearest = (dd, d);
        }
        if dd < here && free(grid, x, y) && best.is_none_or(|b| dd < b.0) {
            best = Some((dd, (x as usize, y as usize)));
        }
    }
    (nearest.1, best.map(|b| b.1))
}

/// Which hand keeps the wall.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Hand {
    Left,
    Right,
}

/// A boundary follower: the robot's cell, its heading and the hand on the
/// wall. Left hand: try a left turn, straight on, a right turn, back, in
/// that order (the right hand mirrors it), so the wall stays on that side
/// and the robot goes round the obstacle (and the grid's edge, which is a
/// wall too) and comes back to where it started.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) struct Follower {
    pub at: Cell,
    pub heading: usize,
    pub hand: Hand,
}

impl Follower {
    /// Starts following at `at`, where the move in heading `blocked` is
    /// blocked: the robot turns so that the wall is on `hand`.
    pub fn new(at: Cell, blocked: usize, hand: Hand) -> Self {
        let heading = match hand {
            Hand::Left => (blocked + 3) % 4,
            Hand::Right => (blocked + 1) % 4,
        };
        Follower { at, heading, hand }
    }

    /// One move; `false` when the robot is walled in on all four sides.
    pub fn step(&mut self, grid: &OccupancyGrid) -> bool {
        let turns: [usize; 4] = match self.hand {
            Hand::Left => [1, 0, 3, 2],
            Hand::Right => [3, 0, 1, 2],
        };
        for t in turns {
            let d = (self.heading + t) % 4;
            let (x, y) = offset(self.at, d);
            if free(grid, x, y) {
                self.at = (x as usize, y as usize);
                self.heading = d;
                return true;
            }
        }
        false
    }
}

/// The cells of the 4-connected digital line between the centres of `a` and
/// `b`: every cell the segment passes through, a step in x first where it
/// passes exactly through a corner.
pub(crate) fn line4(a: Cell, b: Cell) -> Vec<Cell> {
    let (x0, y0) = (a.0 as i64, a.1 as i64);
    let (x1, y1) = (b.0 as i64, b.1 as i64);
    let (dx, dy) = ((x1 - x0).abs(), (y1 - y0).abs());
    let (sx, sy) = ((x1 - x0).signum(), (y1 - y0).signum());
    let (mut x, mut y) = (x0, y0);
    let mut out = vec![a];
    let (mut ix, mut iy) = (0i64, 0i64);
    while ix < dx || iy < dy {
        // Next vertical side after (2ix+1)·dy, horizontal after (2iy+1)·dx.
        if iy >= dy || (ix < dx && (2 * ix + 1) * dy <= (2 * iy + 1) * dx) {
            x += sx;
            ix += 1;
        } else {
            y += sy;
            iy += 1;
        }
        out.push((x as usize, y as usize));
    }
    out
}

/// The walk of a Bug run so far: cells, hit and leave points, the step limit.
pub(crate) struct Walk {
    pub cells: Vec<Cell>,
    pub hits: Vec<Cell>,
    pub leaves: Vec<Cell>,
    limit: usize,
}

impl Walk {
    /// The walk of a sensor-based planner from `start` to `goal`: checks
    /// the settings and both cells, and takes the step limit of `ls` for
    /// this grid. The one preamble of the Bug family and the wanderer.
    pub fn open(
        grid: &OccupancyGrid,
        start: Cell,
        goal: Cell,
        ls: &super::LocalSettings,
    ) -> crate::Result<Self> {
        ls.validate()?;
        grid.check_free("start", start)?;
        grid.check_free("goal", goal)?;
        Ok(Walk::new(
            start,
            ls.step_limit(grid.width() * grid.height()),
        ))
    }

    pub fn new(start: Cell, limit: usize) -> Self {
        Walk {
            cells: vec![start],
            hits: Vec::new(),
            leaves: Vec::new(),
            limit,
        }
    }

    pub fn at(&self) -> Cell {
        *self.cells.last().expect("a walk has its start")
    }

    /// Moves to `c`; `false` once the step limit is spent.
    pub fn push(&mut self, c: Cell) -> bool {
        self.cells.push(c);
        self.cells.len() <= self.limit
    }

    pub fn finish(&mut self, outcome: super::Outcome) -> super::LocalRun {
        let mut run = super::LocalRun::walk(outcome, std::mem::take(&mut self.cells), 0);
        run.hits = std::mem::take(&mut self.hits);
        run.leaves = std::mem::take(&mut self.leaves);
        run
    }

    /// Ends at the step limit.
    pub fn limit(&mut self) -> super::LocalRun {
        let at = self.at();
        self.finish(super::Outcome::StepLimit { at })
    }

    /// One boundary-following step of `f`, taken on the walk. `fresh`
    /// says whether the follower's new state was not seen before on this
    /// boundary. `Some(run)` when the walk ends here: the follower cannot
    /// move or repeats a state (it went round the whole boundary:
    /// unreachable), the step limit, or the goal (reached).
    pub fn follow(
        &mut self,
        grid: &OccupancyGrid,
        f: &mut Follower,
        goal: Cell,
        fresh: impl FnOnce(&Follower) -> bool,
    ) -> Option<super::LocalRun> {
        if !f.step(grid) || !fresh(f) {
            let at = self.at();
            return Some(self.finish(super::Outcome::Unreachable { at }));
        }
        if !self.push(f.at) {
            return Some(self.limit());
        }
        (f.at == goal).then(|| self.finish(super::Outcome::Reached))
    }
}

/// Which obstacle a blocked cell belongs to: 8-connected components of the
/// blocked cells (a 4-connected robot cannot pass between two cells that
/// touch at a corner, so to it they are one wall), with the area outside
/// the grid and every component touching the grid's edge as obstacle 0.
pub(crate) struct Walls {
    width: usize,
    label: Vec<usize>,
}

impl Walls {
    pub fn new(grid: &OccupancyGrid) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let mut label = vec![usize::MAX; w * h];
        let mut next = 1;
        let mut stack = Vec::new();
        // Edge components first (label 0), then the rest.
        let mut seeds: Vec<Cell> = Vec::new();
        for y in 0..h {
            for x in 0..w {
                if x == 0 || y == 0 || x + 1 == w || y + 1 == h {
                    seeds.push((x, y));
                }
            }
        }
        for y in 0..h {
            for x in 0..w {
                seeds.push((x, y));
            }
        }
        for (k, &(x, y)) in seeds.iter().enumerate() {
            if grid.is_free(x, y) || label[y * w + x] != usize::MAX {
                continue;
            }
            let on_edge = k < seeds.len() - w * h;
            let l = if on_edge { 0 } else { next };
            if !on_edge {
                next += 1;
            }
            label[y * w + x] = l;
            stack.push((x as i64, y as i64));
            while let Some((cx, cy)) = stack.pop() {
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let (nx, ny) = (cx + dx, cy + dy);
                        if grid.contains(nx, ny)
                            && !grid.is_free(nx as usize, ny as usize)
                            && label[ny as usize * w + nx as usize] == usize::MAX
                        {
                            label[ny as usize * w + nx as usize] = l;
                            stack.push((nx, ny));
                        }
                    }
                }
            }
        }
        Walls { width: w, label }
    }

    /// The obstacle of the blocked cell in heading `d` from `at`.
    pub fn of(&self, grid: &OccupancyGrid, at: Cell, d: usize) -> usize {
        let (x, y) = offset(at, d);
        if grid.contains(x, y) {
            self.label[y as usize * self.width + x as usize]
        } else {
            0
        }
    }
}
