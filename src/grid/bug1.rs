//! Bug1 (V. J. Lumelsky & A. A. Stepanov, "Path-planning strategies for a
//! point mobile automaton moving amidst unknown obstacles of arbitrary
//! shape", Algorithmica 2, 1987).
//!
//! Head for the goal (greedy 4-neighbour steps, [`super::boundary`]). On
//! hitting an obstacle at H, follow its whole boundary (left hand) back to
//! H, remembering the boundary cell L nearest the goal; go to L the shorter
//! way round and head for the goal again. If the step toward the goal from
//! L enters the obstacle just circled, the goal is **unreachable** (Bug1's
//! own rule): L is the nearest the robot can get to the goal round this
//! obstacle. (On a grid, L may instead face another obstacle across a
//! corridor one cell wide: that is a new hit, at L. Obstacles are the
//! 8-connected components of blocked cells, the grid's edge with those
//! touching it counting as one.)

use std::collections::HashMap;

use super::boundary::{dist, toward, Follower, Hand, Walk, Walls};
use super::local::{LocalRun, LocalSettings, Outcome};
use super::{Cell, OccupancyGrid};
use crate::Result;

/// Bug1 from `start` to `goal`; moves are 4-connected, one cell a step.
pub fn bug1(grid: &OccupancyGrid, start: Cell, goal: Cell, ls: &LocalSettings) -> Result<LocalRun> {
    let mut w = Walk::open(grid, start, goal, ls)?;
    let walls = Walls::new(grid);
    // A hit without motion: at L the way to the goal ran into another obstacle.
    let mut pending: Option<usize> = None;
    loop {
        // Motion to goal.
        let blocked = if let Some(d) = pending.take() {
            d
        } else {
            loop {
                if w.at() == goal {
                    return Ok(w.finish(Outcome::Reached));
                }
                match toward(grid, w.at(), goal) {
                    (_, Some(n)) => {
                        if !w.push(n) {
                            return Ok(w.limit());
                        }
                    }
                    (d, None) => break d,
                }
            }
        };
        let hit = w.at();
        let followed = walls.of(grid, hit, blocked);
        w.hits.push(hit);
        // Circumnavigate until the follower's state repeats: `round[i]` is
        // the cell after step i.
        let mut f = Follower::new(hit, blocked, Hand::Left);
        let mut seen = HashMap::new();
        let mut round = vec![hit];
        let j = loop {
            if !f.step(grid) {
                return Ok(w.finish(Outcome::Unreachable { at: hit }));
            }
            if let Some(&j) = seen.get(&f) {
                break j;
            }
            seen.insert(f, round.len());
            round.push(f.at);
            if !w.push(f.at) {
                return Ok(w.limit());
            }
            if f.at == goal {
                return Ok(w.finish(Outcome::Reached)); // met the goal on the way round
            }
        };
        // The cycle is round[j..]; the robot is at its last cell, whose next
        // step leads to round[j]. L: the cycle's cell nearest the goal.
        let n = round.len();
        let il = (j..n).fold(j, |b, i| {
            if dist(round[i], goal) < dist(round[b], goal) {
                i
            } else {
                b
            }
        });
        let forward = il - j + 1;
        let backward = n - 1 - il;
        let leg: Vec<Cell> = if backward < forward {
            round[il..n - 1].iter().rev().copied().collect()
        } else {
            round[j..=il].to_vec()
        };
        for c in leg {
            if !w.push(c) {
                return Ok(w.limit());
            }
        }
        let leave = w.at();
        match toward(grid, leave, goal) {
            // The step toward the goal from L enters the obstacle just circled.
            (d, None) if walls.of(grid, leave, d) == followed => {
                return Ok(w.finish(Outcome::Unreachable { at: leave }));
            }
            // It enters another one: a new hit, right here.
            (d, None) => pending = Some(d),
            _ => w.leaves.push(leave),
        }
    }
}
