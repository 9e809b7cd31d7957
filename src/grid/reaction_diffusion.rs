//! Reaction–diffusion planning with the FitzHugh–Nagumo autowave
//! (A. Vázquez-Otero, J. Faigl & A. P. Muñuzuri, "Path planning based on
//! reaction-diffusion process", IEEE/RSJ IROS 2012, and the exploration
//! model of Vázquez-Otero et al., 2014).
//!
//! The excitable medium lives on the free cells:
//!
//! ```text
//! ∂u/∂t = D ∇²u + u (1 − u)(u − a) − v
//! ∂v/∂t = ε (u − γ v)
//! ```
//!
//! with `u` the fast activator, `v` the slow inhibitor, threshold `a`,
//! recovery rate `ε` and `γ` ([`RdSettings`]). Blocked cells and the grid's
//! edge are no-flux walls (a blocked neighbour counts with the centre's
//! value). ∇² is the isotropic 9-point stencil
//! `(4·Σ orthogonal + Σ diagonal − 20 u) / 6`, which keeps the front round.
//! Integration is explicit Euler with `dt = 0.1`: the stencil's largest
//! eigenvalue is `−16/3`, so diffusion is stable for `dt ≤ 3 / (8 D)`
//! (0.375 for `D = 1`), and the reaction's slope is below 1.
//!
//! A disc round the start is excited (`u = 1`); a pulse spreads from
//! them at a nearly constant speed (about `√(2D) (½ − a)` = 0.64 cells per
//! unit time), around obstacles, and the refractory `v` behind it keeps it
//! from coming back. (With a = 0.1 and ε = 0.01, common textbook values,
//! the pulse died out after about 15 cells on an open 30 × 20 map: the
//! inhibitor caught up with the slow front. The defaults are a = 0.05,
//! ε = 0.002.) The time `T(c)` at which `u` first exceeds ½ in a cell is
//! then, up to that speed, its distance from the start through free space,
//! and the path is traced back from the goal by steepest descent of `T`
//! (legal moves of [`super::GridSettings`]).
//!
//! Limits: each unit of time costs a sweep over every cell, so a path of L
//! cells costs about `L / (0.64 · 0.1)` sweeps — cheap on small maps, slow
//! on 512 × 512 ones; corridors narrower than the front (about 3 cells) can
//! stop the pulse (the goal is then reported unreachable, [`crate::Error::NoPath`],
//! although a search would find a path); the path is no shorter than the
//! optimum, within 10 % of it on open maps (tested).

use super::search::no_path;
use super::{move_ok, Cell, GridPath, GridSettings, OccupancyGrid, DIRS};
use crate::Result;

/// The parameters of the FitzHugh–Nagumo medium.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RdSettings {
    /// Diffusion coefficient D of u (cells²/time; default 1).
    pub diffusion: f64,
    /// Excitation threshold a (default 0.05).
    pub threshold: f64,
    /// Recovery rate ε (default 0.002).
    pub epsilon: f64,
    /// Inhibitor decay γ (default 0.5).
    pub gamma: f64,
    /// Time step (default 0.1).
    pub dt: f64,
    /// Radius (cells) of the excited disc round the start (default 3: a
    /// disc smaller than about `D / c` ≈ 1.8 cells collapses instead of
    /// spreading).
    pub seed_radius: f64,
}

impl Default for RdSettings {
    fn default() -> Self {
        RdSettings {
            diffusion: 1.0,
            threshold: 0.05,
            epsilon: 0.002,
            gamma: 0.5,
            dt: 0.1,
            seed_radius: 3.0,
        }
    }
}

/// What [`reaction_diffusion`] returns.
#[derive(Debug, Clone)]
pub struct RdRun {
    /// The path (every cell), its length, and as `expansions` the number of
    /// cells the wave reached.
    pub path: GridPath,
    /// Arrival time of the front per cell (row-major; infinite where it
    /// never arrived).
    pub arrival: Vec<f64>,
    /// Euler steps simulated.
    pub steps: usize,
}

/// Lets the FitzHugh–Nagumo wave spread from `start` until it reaches
/// `goal`, then traces the path back along its arrival times.
///
/// ```
/// use armplan::grid::{reaction_diffusion, GridSettings, OccupancyGrid, RdSettings};
///
/// let grid = OccupancyGrid::new(20, 20)?;
/// let run = reaction_diffusion(&grid, (2, 2), (17, 12), &GridSettings::default(), &RdSettings::default())?;
/// let optimal = 5.0 + 10.0 * 2f64.sqrt();
/// assert!(run.path.length >= optimal - 1e-9 && run.path.length <= 1.1 * optimal);
/// # Ok::<(), armplan::Error>(())
/// ```
pub fn reaction_diffusion(
    grid: &OccupancyGrid,
    start: Cell,
    goal: Cell,
    s: &GridSettings,
    rd: &RdSettings,
) -> Result<RdRun> {
    grid.check_free("start", start)?;
    grid.check_free("goal", goal)?;
    let (w, h) = (grid.width(), grid.height());
    let n = w * h;
    let free: Vec<bool> = grid
        .cells()
        .iter()
        .map(|&c| c == super::CellState::Free)
        .collect();
    let mut u = vec![0.0f64; n];
    let mut v = vec![0.0f64; n];
    let mut arrival = vec![f64::INFINITY; n];
    let r = rd.seed_radius.max(0.0);
    let ri = r.ceil() as i64;
    for dy in -ri..=ri {
        for dx in -ri..=ri {
            let (x, y) = (start.0 as i64 + dx, start.1 as i64 + dy);
            let inside = ((dx * dx + dy * dy) as f64).sqrt() <= r;
            if inside && grid.contains(x, y) && free[y as usize * w + x as usize] {
                u[y as usize * w + x as usize] = 1.0;
                arrival[y as usize * w + x as usize] = 0.0;
            }
        }
    }
    let gi = goal.1 * w + goal.0;
    let mut next = u.clone();
    let mut steps = 0usize;
    let mut quiet = 0usize;
    // A front that reaches no new cell for this long has died out.
    let patience = (20.0 / rd.dt) as usize;
    while !arrival[gi].is_finite() {
        steps += 1;
        let t = steps as f64 * rd.dt;
        let mut fresh = false;
        for y in 0..h {
            for x in 0..w {
                let i = y * w + x;
                if !free[i] {
                    continue;
                }
                let c = u[i];
                let at = |dx: i64, dy: i64| {
                    let (nx, ny) = (x as i64 + dx, y as i64 + dy);
                    if nx >= 0 && ny >= 0 && (nx as usize) < w && (ny as usize) < h {
                        let j = ny as usize * w + nx as usize;
                        if free[j] {
                            return u[j];
                        }
                    }
                    c
                };
                let orth = at(1, 0) + at(-1, 0) + at(0, 1) + at(0, -1);
                let diag = at(1, 1) + at(-1, 1) + at(1, -1) + at(-1, -1);
                let lap = (4.0 * orth + diag - 20.0 * c) / 6.0;
                let react = c * (1.0 - c) * (c - rd.threshold) - v[i];
                next[i] = c + rd.dt * (rd.diffusion * lap + react);
                v[i] += rd.dt * rd.epsilon * (c - rd.gamma * v[i]);
                if next[i] > 0.5 && !arrival[i].is_finite() {
                    arrival[i] = t;
                    fresh = true;
                }
            }
        }
        std::mem::swap(&mut u, &mut next);
        quiet = if fresh { 0 } else { quiet + 1 };
        if quiet > patience {
            return Err(no_path(start, goal));
        }
    }
    // Steepest descent of the arrival time from the goal; inside the
    // excited disc (arrival 0), straight toward the start.
    let pw = grid.pw();
    let ndir = super::dir_count(s.connectivity);
    let mut cells = vec![goal];
    let mut at = goal;
    let d_start = |c: Cell| (c.0 as f64 - start.0 as f64).hypot(c.1 as f64 - start.1 as f64);
    while at != start {
        let here = arrival[at.1 * w + at.0];
        let p = grid.pidx(at.0, at.1);
        let mut best: Option<(f64, Cell)> = None;
        for &(dx, dy, _) in DIRS.iter().take(ndir) {
            if !move_ok(&grid.pass, pw, p, dx, dy, s.corner_cutting) {
                continue;
            }
            let nb = (
                (at.0 as i64 + dx as i64) as usize,
                (at.1 as i64 + dy as i64) as usize,
            );
            let tn = arrival[nb.1 * w + nb.0];
            let key = if here == 0.0 {
                // In the disc: nearer the start, through disc cells.
                if tn != 0.0 || d_start(nb) >= d_start(at) {
                    continue;
                }
                d_start(nb)
            } else {
                if tn >= here {
                    continue;
                }
                tn
            };
            if best.is_none_or(|b| key < b.0) {
                best = Some((key, nb));
            }
        }
        let Some((_, nb)) = best else {
            return Err(no_path(start, goal)); // the moves cannot follow the wave back
        };
        at = nb;
        cells.push(nb);
    }
    cells.reverse();
    let reached = arrival.iter().filter(|a| a.is_finite()).count();
    Ok(RdRun {
        path: GridPath {
            length: super::polyline_length(&cells),
            cells,
            expansions: reached,
        },
        arrival,
        steps,
    })
}
