//! RTAA*, Real-Time Adaptive A* (S. Koenig & M. Likhachev, "Real-Time
//! Adaptive A*", AAMAS 2006).
//!
//! After a lookahead that ended with `s̄` (the goal, or the best open
//! state), every expanded state `s` learns
//!
//! `h(s) ← g(s̄) + h(s̄) − g(s)`,
//!
//! that is `f(s̄) − g(s)`: the cheapest way on from `s` through the
//! frontier is at least that. The update costs one subtraction per expanded
//! state (LRTA*'s needs a Dijkstra pass) and keeps `h` consistent; its
//! values are no larger than LSS-LRTA*'s. The shared loop is in
//! [`super::realtime`].

use super::local::{LocalRun, LocalSettings};
use super::realtime::Learner;
use super::{Cell, GridSettings, OccupancyGrid};
use crate::Result;

pub(crate) fn update(l: &mut Learner<'_>, bar: usize) {
    let f = l.la.g[bar] + l.h[bar];
    for &s in &l.la.closed {
        l.h[s] = f - l.la.g[s];
    }
}

/// RTAA* from `start` to `goal`: `ls.trials` trials of lookahead
/// `ls.lookahead`, learning kept between trials.
///
/// ```
/// use armplan::grid::{rtaa_star, GridSettings, LocalSettings, OccupancyGrid};
///
/// let grid = OccupancyGrid::from_ascii_str(".....\n.###.\n.....\n", "<string>")?;
/// let ls = LocalSettings { lookahead: 4, trials: 20, ..LocalSettings::default() };
/// let run = rtaa_star(&grid, (0, 1), (4, 1), &GridSettings::default(), &ls)?;
/// // The last trial takes an optimal path: no corner cutting (the default),
/// // so up, four cells along the top row and down: 6.
/// assert!((run.path.length - 6.0).abs() < 1e-9);
/// # Ok::<(), armplan::Error>(())
/// ```
pub fn rtaa_star(
    grid: &OccupancyGrid,
    start: Cell,
    goal: Cell,
    s: &GridSettings,
    ls: &LocalSettings,
) -> Result<LocalRun> {
    super::realtime::run(grid, start, goal, s, ls, super::realtime::Rule::Rtaa)
}
