//! A simulated range sensor on an occupancy grid: rays cast from a cell's
//! centre until they enter a blocked cell (occupied, unknown or outside the
//! grid) or reach the range.

use super::{Cell, OccupancyGrid};

/// A range sensor: `range` in cells, one ray every `resolution_deg` degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeSensor {
    /// Largest distance measured, in cells.
    pub range: f64,
    /// Angle between neighbouring rays, in degrees.
    pub resolution_deg: f64,
}

impl RangeSensor {
    /// The free distance from the centre of `from` along the direction
    /// `angle` (radians, in grid coordinates: x along columns, y down the
    /// rows), capped at the range: the ray is marched exactly cell by cell
    /// (Amanatides & Woo 1987) and stops where it enters a blocked cell.
    pub fn cast(&self, grid: &OccupancyGrid, from: Cell, angle: f64) -> f64 {
        cast_ray(grid, from, angle.cos(), angle.sin(), self.range)
    }

    /// The free distance from the centre of `from` toward the centre of
    /// `to`, capped at the range and at their distance.
    pub fn toward(&self, grid: &OccupancyGrid, from: Cell, to: Cell) -> f64 {
        let (dx, dy) = (to.0 as f64 - from.0 as f64, to.1 as f64 - from.1 as f64);
        let d = dx.hypot(dy);
        if d == 0.0 {
            return 0.0;
        }
        cast_ray(grid, from, dx / d, dy / d, self.range.min(d))
    }

    /// One full scan: `(angle, distance)` for rays at `0, resolution, …`
    /// (radians).
    pub fn scan(&self, grid: &OccupancyGrid, from: Cell) -> Vec<(f64, f64)> {
        let n = (360.0 / self.resolution_deg).round().max(1.0) as usize;
        (0..n)
            .map(|k| {
                let a = (k as f64 * self.resolution_deg).to_radians();
                (a, self.cast(grid, from, a))
            })
            .collect()
    }
}

/// Amanatides–Woo traversal from the centre of `from` along the unit
/// direction `(ux, uy)`, up to `limit`.
fn cast_ray(grid: &OccupancyGrid, from: Cell, ux: f64, uy: f64, limit: f64) -> f64 {
    let (mut cx, mut cy) = (from.0 as i64, from.1 as i64);
    let (ox, oy) = (from.0 as f64 + 0.5, from.1 as f64 + 0.5);
    let step_x = if ux > 0.0 { 1 } else { -1 };
    let step_y = if uy > 0.0 { 1 } else { -1 };
    let next = |o: f64, c: i64, u: f64, s: i64| {
        if u == 0.0 {
            f64::INFINITY
        } else {
            let edge = if s > 0 { (c + 1) as f64 } else { c as f64 };
            (edge - o) / u
        }
    };
    let (dtx, dty) = (
        if ux == 0.0 {
            f64::INFINITY
        } else {
            1.0 / ux.abs()
        },
        if uy == 0.0 {
            f64::INFINITY
        } else {
            1.0 / uy.abs()
        },
    );
    let (mut tx, mut ty) = (next(ox, cx, ux, step_x), next(oy, cy, uy, step_y));
    loop {
        let t = tx.min(ty);
        if t >= limit {
            return limit;
        }
        if tx < ty {
            cx += step_x;
            tx += dtx;
        } else if ty < tx {
            cy += step_y;
            ty += dty;
        } else {
            // Through a corner: blocked when either side cell is.
            let side_x = !free(grid, cx + step_x, cy);
            let side_y = !free(grid, cx, cy + step_y);
            if side_x || side_y {
                return t;
            }
            cx += step_x;
            cy += step_y;
            tx += dtx;
            ty += dty;
        }
        if !free(grid, cx, cy) {
            return t;
        }
    }
}

pub(crate) fn free(grid: &OccupancyGrid, x: i64, y: i64) -> bool {
    grid.contains(x, y) && grid.is_free(x as usize, y as usize)
}
