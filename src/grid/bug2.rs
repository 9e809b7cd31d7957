//! Bug2 (V. J. Lumelsky & A. A. Stepanov, Algorithmica 2, 1987).
//!
//! The robot keeps to the **m-line**, the 4-connected digital line from
//! start to goal ([`super::boundary`]). On hitting an obstacle at H it
//! follows the boundary (left hand) until it is back on the m-line at a cell
//! nearer the goal than H whose next m-line cell is free (or in another
//! obstacle, which is then hit at once), and leaves there along the m-line. If the follower comes back to a state it has been in
//! (it went all the way round to H without such a cell), the goal is
//! **unreachable** (Bug2's own rule).

use std::collections::{HashMap, HashSet};

use super::boundary::{line4, Follower, Hand, Walk, Walls, DIR4};
use super::local::{LocalRun, LocalSettings, Outcome};
use super::sensor::free;
use super::{Cell, OccupancyGrid};
use crate::Result;

/// Bug2 from `start` to `goal`; moves are 4-connected, one cell a step.
pub fn bug2(grid: &OccupancyGrid, start: Cell, goal: Cell, ls: &LocalSettings) -> Result<LocalRun> {
    let mut w = Walk::open(grid, start, goal, ls)?;
    let m = line4(start, goal);
    let mut index = HashMap::new();
    for (i, &c) in m.iter().enumerate() {
        index.entry(c).or_insert(i);
    }
    let walls = Walls::new(grid);
    let heading = |a: Cell, b: Cell| {
        let d = (b.0 as i64 - a.0 as i64, b.1 as i64 - a.1 as i64);
        DIR4.iter()
            .position(|&x| x == d)
            .expect("the m-line is 4-connected")
    };
    let mut i = 0;
    loop {
        // Along the m-line.
        while i + 1 < m.len() && free(grid, m[i + 1].0 as i64, m[i + 1].1 as i64) {
            i += 1;
            if !w.push(m[i]) {
                return Ok(w.limit());
            }
        }
        if i + 1 == m.len() {
            return Ok(w.finish(Outcome::Reached));
        }
        let hit = w.at();
        w.hits.push(hit);
        let blocked = heading(hit, m[i + 1]);
        let followed = walls.of(grid, hit, blocked);
        let mut f = Follower::new(hit, blocked, Hand::Left);
        let mut seen = HashSet::new();
        loop {
            if let Some(end) = w.follow(grid, &mut f, goal, |f| seen.insert(*f)) {
                return Ok(end);
            }
            if let Some(&j) = index.get(&f.at) {
                // Leave where the m-line goes on free, or into another
                // obstacle (a new hit at once).
                let go = j > i
                    && (j + 1 == m.len()
                        || free(grid, m[j + 1].0 as i64, m[j + 1].1 as i64)
                        || walls.of(grid, f.at, heading(f.at, m[j + 1])) != followed);
                if go {
                    w.leaves.push(f.at);
                    i = j;
                    break;
                }
            }
        }
    }
}
