//! The wandering standpoint algorithm (E. von Puttkamer, 2000, as taught in
//! T. Bräunl, *Embedded Robotics*, 3rd ed., 2008, §14.3).
//!
//! Head for the goal (greedy 4-neighbour steps). On hitting an obstacle,
//! measure with the range sensor the avoidance angle on each side — the
//! smallest turn from the goal direction to a ray that sees at least 1.5
//! cells of free space — turn to the smaller one and follow the boundary
//! (wall on the other hand) until the way to the goal is clear again (the
//! step toward it is free and the sensor sees free space toward the goal
//! up to its range or the goal), then head for the goal again.
//!
//! It has no termination rule of its own and may circle forever (the
//! lecture's own warning). Its state — cell, heading, hand and mode — is
//! finite, so a repeated state proves it would loop: that run is reported
//! **unreachable**, meaning "this algorithm will not reach it", not that no
//! path exists.

use std::collections::HashSet;

use super::boundary::{dist, toward, Follower, Hand, Walk};
use super::local::{LocalRun, LocalSettings, Outcome};
use super::{Cell, OccupancyGrid};
use crate::Result;

/// The wandering standpoint algorithm from `start` to `goal` with the
/// sensor of `ls`; moves are 4-connected, one cell a step.
pub fn wander(
    grid: &OccupancyGrid,
    start: Cell,
    goal: Cell,
    ls: &LocalSettings,
) -> Result<LocalRun> {
    let mut w = Walk::open(grid, start, goal, ls)?;
    let sensor = ls.sensor();
    // (cell, heading, hand) while following; (cell, 4, _) while heading for the goal.
    let mut seen: HashSet<(Cell, usize, Hand)> = HashSet::new();
    loop {
        let blocked = loop {
            if w.at() == goal {
                return Ok(w.finish(Outcome::Reached));
            }
            if !seen.insert((w.at(), 4, Hand::Left)) {
                let at = w.at();
                return Ok(w.finish(Outcome::Unreachable { at }));
            }
            match toward(grid, w.at(), goal) {
                (_, Some(n)) => {
                    if !w.push(n) {
                        return Ok(w.limit());
                    }
                }
                (d, None) => break d,
            }
        };
        let hit = w.at();
        w.hits.push(hit);
        // Avoidance angles: the smallest turn left and right to a clear ray.
        // (Angles grow clockwise on screen: y runs down the rows.)
        let (gx, gy) = (goal.0 as f64 - hit.0 as f64, goal.1 as f64 - hit.1 as f64);
        let goal_angle = gy.atan2(gx);
        let step = sensor.resolution_deg.to_radians();
        let clear = 1.5f64.min(sensor.range);
        let n = (std::f64::consts::PI / step).ceil() as usize;
        let turn = |sign: f64| {
            (1..=n)
                .find(|&k| sensor.cast(grid, hit, goal_angle + sign * k as f64 * step) >= clear)
                .unwrap_or(usize::MAX)
        };
        // A turn to the screen's left (angle decreasing) keeps the wall on
        // the right hand.
        let hand = if turn(-1.0) <= turn(1.0) {
            Hand::Right
        } else {
            Hand::Left
        };
        let mut f = Follower::new(hit, blocked, hand);
        loop {
            if let Some(end) = w.follow(grid, &mut f, goal, |f| {
                seen.insert((f.at, f.heading, f.hand))
            }) {
                return Ok(end);
            }
            let x = f.at;
            let d = dist(x, goal);
            let clear_to = sensor.range.min(d);
            if toward(grid, x, goal).1.is_some() && sensor.toward(grid, x, goal) >= clear_to {
                w.leaves.push(x);
                break;
            }
        }
    }
}
