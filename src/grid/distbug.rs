//! DistBug (I. Kamon & E. Rivlin, "Sensory-based motion planning with
//! global proofs", IEEE Trans. Robotics and Automation 13(6), 1997).
//!
//! Head for the goal along the 4-connected digital line to it (the cells
//! its straight segment crosses, which the sensor's ray crosses too). On
//! hitting an obstacle at
//! H, follow its boundary (left hand), keeping `d_min`, the least distance to
//! the goal T seen since H, and reading the range sensor's free distance `F`
//! toward T ([`RangeSensor::toward`](super::RangeSensor::toward)). Leave as soon as the step toward T is
//! free and either T is in sight (`d(x, T) ≤ F`) or
//!
//! `d(x, T) − F ≤ d_min − Step`  (Step = 1 cell),
//!
//! which guarantees the next hit is nearer than `d_min` (by at least
//! `1 − √2/2` cells: the robot walks the ray's cells, whose centres lie
//! within `√2/2` of the ray), so the run ends.
//! (Where the step toward T enters another obstacle — a corridor one cell
//! wide — the robot hits that one at once; obstacles as in [`super::bug1`].)
//! If the follower comes back to a state it has been in (round the whole
//! boundary), the goal is **unreachable** (DistBug's own rule).

use std::collections::HashSet;

use super::boundary::{dist, line4, Follower, Hand, Walk, Walls, DIR4};
use super::local::{LocalRun, LocalSettings, Outcome};
use super::sensor::free;
use super::{Cell, OccupancyGrid};
use crate::Result;

/// DistBug from `start` to `goal` with the sensor of `ls`; moves are
/// 4-connected, one cell a step.
pub fn distbug(
    grid: &OccupancyGrid,
    start: Cell,
    goal: Cell,
    ls: &LocalSettings,
) -> Result<LocalRun> {
    let mut w = Walk::open(grid, start, goal, ls)?;
    let sensor = ls.sensor();
    let walls = Walls::new(grid);
    let mut pending: Option<usize> = None;
    loop {
        let blocked = match pending.take() {
            Some(d) => d,
            None => {
                // Along the digital line to the goal: the cells the sensor's
                // ray toward it crosses.
                let line = line4(w.at(), goal);
                let mut k = 0;
                while k + 1 < line.len() && free(grid, line[k + 1].0 as i64, line[k + 1].1 as i64) {
                    k += 1;
                    if !w.push(line[k]) {
                        return Ok(w.limit());
                    }
                }
                if k + 1 == line.len() {
                    return Ok(w.finish(Outcome::Reached));
                }
                heading(line[k], line[k + 1])
            }
        };
        let followed = walls.of(grid, w.at(), blocked);
        let hit = w.at();
        w.hits.push(hit);
        let mut d_min = dist(hit, goal);
        let mut f = Follower::new(hit, blocked, Hand::Left);
        let mut seen = HashSet::new();
        loop {
            if let Some(end) = w.follow(grid, &mut f, goal, |f| seen.insert(*f)) {
                return Ok(end);
            }
            let x = f.at;
            let d = dist(x, goal);
            d_min = d_min.min(d);
            let free_range = sensor.toward(grid, x, goal);
            let in_sight = d <= free_range;
            if in_sight || d - free_range <= d_min - 1.0 {
                let next = line4(x, goal)[1];
                let dn = heading(x, next);
                if free(grid, next.0 as i64, next.1 as i64) {
                    w.leaves.push(x);
                    break;
                }
                if walls.of(grid, x, dn) != followed {
                    // The step toward the goal enters another obstacle: hit it.
                    w.leaves.push(x);
                    pending = Some(dn);
                    break;
                }
            }
        }
    }
}

/// The heading of the 4-neighbour step `a → b`.
fn heading(a: Cell, b: Cell) -> usize {
    let d = (b.0 as i64 - a.0 as i64, b.1 as i64 - a.1 as i64);
    DIR4.iter()
        .position(|&x| x == d)
        .expect("digital lines are 4-connected")
}
