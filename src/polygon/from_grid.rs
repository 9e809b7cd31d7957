//! Exact conversion of an occupancy grid into a polygon map.
//!
//! Cell `(x, y)` is the square `[x, x+1] × [y, y+1]`. The blocked cells
//! (occupied or unknown) fall into 4-connected components, one obstacle
//! each. Its rings are traced from the unit cell sides that separate it from
//! free cells or the outside (each directed with the cell on its left), and
//! runs of collinear sides are merged, so every ring vertex is a corner on
//! the cell boundaries. Where two blocked cells of a component meet only at
//! a corner, tracing turns left, round the cell it is following, so every
//! ring keeps to one component (a ring may pass the same corner twice). Its
//! convex pieces are rectangles of cells (greedy: widest run of a row, grown
//! down while the rows below match).

use super::{Obstacle, Point, PolygonMap};
use crate::grid::{CellState, OccupancyGrid};

impl PolygonMap {
    /// The polygon map of `grid` (see the module notes of
    /// [`crate::polygon`]): box `[0, 0, width, height]`, one obstacle per
    /// 4-connected component of blocked cells.
    ///
    /// ```
    /// use armplan::grid::OccupancyGrid;
    /// use armplan::polygon::PolygonMap;
    ///
    /// let grid = OccupancyGrid::from_ascii_str("....\n.##.\n.#..\n", "<string>")?;
    /// let map = PolygonMap::from_grid(&grid);
    /// assert_eq!(map.bounds(), [0.0, 0.0, 4.0, 3.0]);
    /// assert_eq!(map.obstacles().len(), 1);
    /// // An L of three cells: six corners.
    /// assert_eq!(map.obstacles()[0].rings()[0].len(), 6);
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub fn from_grid(grid: &OccupancyGrid) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let blocked = |x: i64, y: i64| {
            x >= 0
                && y >= 0
                && (x as usize) < w
                && (y as usize) < h
                && grid.state(x as usize, y as usize) != Some(CellState::Free)
        };
        let label = components(grid, &blocked);
        let ncomp = label.iter().filter_map(|&l| l).max().map_or(0, |m| m + 1);
        let rings = trace_rings(w, h, &blocked);
        let mut by_comp: Vec<Vec<Vec<Point>>> = vec![Vec::new(); ncomp];
        for (cell, ring) in rings {
            if let Some(c) = label[cell.1 * w + cell.0] {
                by_comp[c].push(ring);
            }
        }
        let mut pieces: Vec<Vec<Vec<Point>>> = vec![Vec::new(); ncomp];
        for (x0, y0, x1, y1) in rectangles(w, h, &blocked) {
            if let Some(c) = label[y0 * w + x0] {
                let (a, b, c2, d) = (x0 as f64, y0 as f64, x1 as f64, y1 as f64);
                // Counter-clockwise in the sense of orient (orient > 0 at
                // every corner, as grow_convex needs): (x0,y0) → (x1,y0) →
                // (x1,y1) → (x0,y1).
                pieces[c].push(vec![(a, b), (c2, b), (c2, d), (a, d)]);
            }
        }
        let mut first = vec![None; ncomp];
        for y in 0..h {
            for x in 0..w {
                if let Some(c) = label[y * w + x] {
                    first[c].get_or_insert((x, y));
                }
            }
        }
        let obstacles = by_comp
            .into_iter()
            .zip(pieces)
            .zip(first)
            .map(|((rings, pieces), f)| {
                let (x, y) = f.unwrap_or((0, 0));
                Obstacle::new(format!("cells at ({x}, {y})"), rings, pieces)
            })
            .collect();
        PolygonMap::from_parts([0.0, 0.0, w as f64, h as f64], obstacles)
    }
}

/// 4-connected component label of every blocked cell.
fn components(grid: &OccupancyGrid, blocked: &dyn Fn(i64, i64) -> bool) -> Vec<Option<usize>> {
    let (w, h) = (grid.width(), grid.height());
    let mut label = vec![None; w * h];
    let mut next = 0;
    let mut stack = Vec::new();
    for y in 0..h {
        for x in 0..w {
            if label[y * w + x].is_some() || !blocked(x as i64, y as i64) {
                continue;
            }
            label[y * w + x] = Some(next);
            stack.push((x as i64, y as i64));
            while let Some((cx, cy)) = stack.pop() {
                for (nx, ny) in [(cx + 1, cy), (cx - 1, cy), (cx, cy + 1), (cx, cy - 1)] {
                    if blocked(nx, ny) && label[ny as usize * w + nx as usize].is_none() {
                        label[ny as usize * w + nx as usize] = Some(next);
                        stack.push((nx, ny));
                    }
                }
            }
            next += 1;
        }
    }
    label
}

/// Unit directions: +x, +y, −x, −y. A left turn (orient > 0) from
/// direction `d` is `(d + 1) % 4`.
const DIR: [(i64, i64); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];

/// Traces every boundary ring: `(a cell on its left, corners)`.
fn trace_rings(
    w: usize,
    h: usize,
    blocked: &dyn Fn(i64, i64) -> bool,
) -> Vec<((usize, usize), Vec<Point>)> {
    // Boundary sides as directed unit edges from a lattice vertex, with the
    // blocked cell on the left. Vertex index: vy * (w + 1) + vx.
    let vw = w + 1;
    let vid = |x: i64, y: i64| y as usize * vw + x as usize;
    // Per vertex, the directions of the out-edges not yet traced (bit mask).
    let mut out = vec![0u8; vw * (h + 1)];
    for y in 0..h as i64 {
        for x in 0..w as i64 {
            if !blocked(x, y) {
                continue;
            }
            if !blocked(x, y - 1) {
                out[vid(x, y)] |= 1 << 0; // top side: (x, y) → (x+1, y)
            }
            if !blocked(x + 1, y) {
                out[vid(x + 1, y)] |= 1 << 1; // right side: (x+1, y) → (x+1, y+1)
            }
            if !blocked(x, y + 1) {
                out[vid(x + 1, y + 1)] |= 1 << 2; // bottom: (x+1, y+1) → (x, y+1)
            }
            if !blocked(x - 1, y) {
                out[vid(x, y + 1)] |= 1 << 3; // left: (x, y+1) → (x, y)
            }
        }
    }
    let mut rings = Vec::new();
    for v0 in 0..out.len() {
        while out[v0] != 0 {
            let d0 = out[v0].trailing_zeros() as usize;
            let (sx, sy) = ((v0 % vw) as i64, (v0 / vw) as i64);
            // The cell on the left of the first edge.
            let cell = match d0 {
                0 => (sx, sy),
                1 => (sx - 1, sy),
                2 => (sx - 1, sy - 1),
                _ => (sx, sy - 1),
            };
            let mut points: Vec<Point> = vec![(sx as f64, sy as f64)];
            let (mut x, mut y, mut d) = (sx, sy, d0);
            loop {
                out[vid(x, y)] &= !(1 << d);
                x += DIR[d].0;
                y += DIR[d].1;
                let home = (x, y) == (sx, sy);
                let m = out[vid(x, y)] | if home { 1 << d0 } else { 0 };
                // Left turn first (round the cell being followed), then
                // straight, then right.
                let nd = [(d + 1) % 4, d, (d + 3) % 4]
                    .into_iter()
                    .find(|&k| m & (1 << k) != 0)
                    .expect("a boundary vertex has an out-edge for every in-edge");
                if home && nd == d0 {
                    break;
                }
                points.push((x as f64, y as f64));
                d = nd;
            }
            rings.push(((cell.0 as usize, cell.1 as usize), dedup_collinear(points)));
        }
    }
    rings
}

/// Drops points where the ring goes straight on.
fn dedup_collinear(mut pts: Vec<Point>) -> Vec<Point> {
    loop {
        let n = pts.len();
        if n < 3 {
            return pts;
        }
        let k = (0..n).find(|&i| {
            let (a, b, c) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
            super::geometry::orient(a, b, c) == 0.0
                && (b.0 - a.0) * (c.0 - b.0) + (b.1 - a.1) * (c.1 - b.1) > 0.0
        });
        match k {
            Some(i) => {
                pts.remove(i);
            }
            None => return pts,
        }
    }
}

/// Greedy rectangles `(x0, y0, x1, y1)` (cells `x0..x1 × y0..y1`) covering
/// the blocked cells exactly, without overlap.
fn rectangles(
    w: usize,
    h: usize,
    blocked: &dyn Fn(i64, i64) -> bool,
) -> Vec<(usize, usize, usize, usize)> {
    let mut used = vec![false; w * h];
    let mut out = Vec::new();
    let free_run = |used: &[bool], y: usize, x0: usize, x1: usize| {
        (x0..x1).all(|x| blocked(x as i64, y as i64) && !used[y * w + x])
    };
    for y in 0..h {
        for x in 0..w {
            if used[y * w + x] || !blocked(x as i64, y as i64) {
                continue;
            }
            let mut x1 = x + 1;
            while x1 < w && blocked(x1 as i64, y as i64) && !used[y * w + x1] {
                x1 += 1;
            }
            let mut y1 = y + 1;
            while y1 < h && free_run(&used, y1, x, x1) {
                y1 += 1;
            }
            for yy in y..y1 {
                for xx in x..x1 {
                    used[yy * w + xx] = true;
                }
            }
            out.push((x, y, x1, y1));
        }
    }
    out
}
