//! Paths: length, simplification (vertex reduction, randomized shortcuts),
//! dense re-validation, time parameterization and the trajectory file.
//!
//! Every edge a simplifier adds is checked by the [`CollisionChecker`] it is
//! given: pass a certified one ([`certified_checker`]) and every edge of the
//! result is proved collision-free at every configuration along it; pass
//! one with the dense resolution (0.005 rad) and it passes that sampling.

pub mod jerk;
pub mod output;
pub mod totg;
pub mod trajectory;

use rand::{RngExt, SeedableRng};

use crate::collision::{CollisionChecker, MotionChecker};
use crate::space::{ConfigSpace, JointSpace};

pub use jerk::JerkLimited;
pub use totg::{collision_free_deviations, BlendedPath, Totg, TotgSettings};
pub use trajectory::{time_parameterize, Trajectory, TrajectoryPoint};

/// Resolution of the dense re-check of output paths (rad, largest joint step).
pub const DENSE_RESOLUTION: f64 = 0.005;

/// Sum of segment lengths in the space's metric.
pub fn path_length(space: &JointSpace, path: &[Vec<f64>]) -> f64 {
    path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum()
}

/// Greedy vertex reduction: from each kept waypoint jump to the farthest
/// later waypoint reachable by a valid straight edge.
pub fn reduce_vertices(checker: &CollisionChecker, path: &[Vec<f64>]) -> Vec<Vec<f64>> {
    reduce_vertices_within(checker, path, usize::MAX)
}

/// [`reduce_vertices`] with at most `checks` edge checks (it takes up to
/// n²/2 on a path of n waypoints): once they are spent, the rest of the
/// path is kept as it is.
pub fn reduce_vertices_within(
    checker: &CollisionChecker,
    path: &[Vec<f64>],
    mut checks: usize,
) -> Vec<Vec<f64>> {
    if path.len() <= 2 {
        return path.to_vec();
    }
    let mut out = vec![path[0].clone()];
    let mut i = 0;
    while i < path.len() - 1 {
        let mut j = path.len() - 1;
        while j > i + 1 {
            if checks == 0 {
                out.extend_from_slice(&path[i + 1..]);
                return out;
            }
            checks -= 1;
            if checker.is_motion_valid(&path[i], &path[j]) {
                break;
            }
            j -= 1;
        }
        out.push(path[j].clone());
        i = j;
    }
    out
}

/// Least gain of a shortcut, as a share of the path's length: a pair of
/// points whose straight edge would save less is not checked. Late in a
/// run most attempts shave a corner by a hair at the cost of a full edge
/// check; on the 700 MotionBenchMaker problems 0.2 % cut the simplification
/// median by 37 % for output paths 0.26 % longer on average, the median
/// length unchanged (0.1 %: −28 % and +0.1 %; 1 %: −44 % and +0.9 %;
/// docs/benchmarks.md).
pub const SHORTCUT_MIN_GAIN: f64 = 0.002;

/// Randomized shortcutting (Geraerts & Overmars, "Creating high-quality
/// paths for motion planning", IJRR 2007): `attempts` times, pick two points
/// at random arc lengths, and splice in the straight edge between them when
/// it is valid and shorter by at least [`SHORTCUT_MIN_GAIN`] of the path's
/// length. Deterministic for a seed.
pub fn shortcut(
    checker: &CollisionChecker,
    space: &JointSpace,
    path: &[Vec<f64>],
    attempts: usize,
    seed: u64,
) -> Vec<Vec<f64>> {
    let mut p = path.to_vec();
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
    let dim = space.dim();
    // Arc length at each waypoint, recomputed only when the path changes.
    let mut cum: Vec<f64> = Vec::with_capacity(p.len() + 2);
    let mut stale = true;
    // The two new points of an attempt (copied into the path only when kept).
    let (mut a, mut b) = (vec![0.0; dim], vec![0.0; dim]);
    for _ in 0..attempts {
        if p.len() < 3 {
            break;
        }
        if stale {
            cum.clear();
            cum.push(0.0);
            let mut acc = 0.0;
            for w in p.windows(2) {
                acc += space.distance(&w[0], &w[1]);
                cum.push(acc);
            }
            stale = false;
        }
        let total = *cum.last().unwrap_or(&0.0);
        if total <= 0.0 {
            break;
        }
        let mut s1 = rng.random_range(0.0..total);
        let mut s2 = rng.random_range(0.0..total);
        if s1 > s2 {
            std::mem::swap(&mut s1, &mut s2);
        }
        let seg = |s: f64| {
            cum.windows(2)
                .position(|w| s >= w[0] && s <= w[1])
                .unwrap_or(cum.len() - 2)
        };
        let (ia, ib) = (seg(s1), seg(s2));
        if ia == ib {
            continue;
        }
        let at = |i: usize, s: f64, q: &mut [f64]| {
            let len = cum[i + 1] - cum[i];
            let t = if len > 0.0 { (s - cum[i]) / len } else { 0.0 };
            space.interpolate(&p[i], &p[i + 1], t, q);
        };
        at(ia, s1, &mut a);
        at(ib, s2, &mut b);
        // Too little gain for an edge check: see SHORTCUT_MIN_GAIN.
        if space.distance(&a, &b) + 1e-9 + SHORTCUT_MIN_GAIN * total >= s2 - s1 {
            continue;
        }
        // `a` is a new state: the edge check tests it with the far end.
        if checker.is_segment_valid_f64(&a, &b) {
            // p[..=ia], a, b, p[ib + 1..]: the waypoints between are cut.
            p.splice(ia + 1..=ib, [a.clone(), b.clone()]);
            p.dedup_by(|x, y| space.distance(x, y) < 1e-12);
            stale = true;
        }
    }
    reduce_vertices(checker, &p)
}

/// The checker of output paths: `checker` with certified edges
/// ([`crate::collision::EdgeCheck::Certified`]).
pub fn certified_checker(checker: &CollisionChecker) -> CollisionChecker {
    checker.clone().with_certified_edges()
}

/// `true` when every waypoint of `path` is valid and every segment is
/// certified free for `checker`'s sphere model (whatever its edge mode).
pub fn path_certified(checker: &CollisionChecker, path: &[Vec<f64>]) -> bool {
    use crate::collision::StateChecker;
    match path {
        [] => false,
        [q] => checker.is_valid(q),
        _ => path.windows(2).all(|w| {
            checker
                .certify_motion(&w[0], &w[1])
                .is_ok_and(|c| c.is_free())
        }),
    }
}

/// Index of the first segment of `path` that fails `checker`'s edge check
/// (or whose waypoint is invalid), `None` when the whole path is valid.
pub fn first_invalid_segment(checker: &CollisionChecker, path: &[Vec<f64>]) -> Option<usize> {
    use crate::collision::StateChecker;
    if let Some(q) = path.first() {
        if !checker.is_valid(q) {
            return Some(0);
        }
    }
    path.windows(2)
        .position(|w| !checker.is_motion_valid(&w[0], &w[1]))
}

/// Iterations the first re-planning of a failing segment gets in
/// [`repair_dense`]; each widening of the re-planned window gets 4× more.
pub const REPAIR_ITERATIONS: u64 = 2000;

/// Makes `path` pass `dense`'s edge checks (certified ones for a checker
/// from [`certified_checker`]): each failing segment is replaced by an
/// RRT-Connect path planned between its ends with `dense` itself, until
/// every segment passes or `stop` fires (then the failing segment's index is
/// returned as the error). Start and goal are kept; interior waypoints are
/// not sacred: when a segment cannot be re-planned within
/// [`REPAIR_ITERATIONS`] (a waypoint of the planner's tree may sit so close
/// to an obstacle — micrometres — that no edge from it can be certified),
/// the window grows by one waypoint on each side, with 4× the iterations,
/// until it spans the whole path, which then has the rest of `stop`.
pub fn repair_dense(
    dense: &std::sync::Arc<CollisionChecker>,
    path: &[Vec<f64>],
    seed: u64,
    stop: &crate::planners::Stop,
) -> std::result::Result<Vec<Vec<f64>>, usize> {
    use crate::planners::{Planner, Problem, RrtConnect, RrtConnectSettings};
    let mut p = path.to_vec();
    let mut guard = 0;
    // Segments before `from` passed already and are kept as they are: the
    // search resumes at the replaced window (its new pieces are checked anew).
    let mut from = 0;
    while let Some(i) = first_invalid_segment(dense, &p[from..]).map(|i| from + i) {
        if i + 1 >= p.len() {
            return Err(i);
        }
        let (mut lo, mut hi, mut cap) = (i, i + 1, REPAIR_ITERATIONS);
        let sub = loop {
            guard += 1;
            if guard > 64 {
                return Err(i);
            }
            let whole = lo == 0 && hi + 1 == p.len();
            let problem = Problem::new(dense.clone(), p[lo].clone(), p[hi].clone());
            let planner = RrtConnect::new(RrtConnectSettings {
                seed: seed + guard as u64,
                try_direct: false,
                ..Default::default()
            });
            let share = stop.capped(if whole { u64::MAX } else { cap });
            match planner.solve(&problem, &share) {
                Ok(sol) if sol.path.is_some() => break sol.path.unwrap_or_default(),
                // Out of time, cancelled, or nothing left to widen.
                _ if whole || stop.reason(0).is_some() => return Err(i),
                _ => {
                    lo = lo.saturating_sub(1);
                    hi = (hi + 1).min(p.len() - 1);
                    cap = cap.saturating_mul(4);
                }
            }
        };
        p.splice(lo..=hi, sub);
        from = lo;
    }
    Ok(p)
}

/// Clearances (m) the shortcuts of [`postprocess`] keep, largest first:
/// they are checked by the planning checker grown by the first of these
/// that the path's start and goal have ([`CollisionChecker::with_clearance`];
/// a shortcut from an end with less could never be valid), by the planning
/// checker itself when they have none of them. A shortcut that grazes an
/// obstacle is valid but takes hundreds of pieces to certify, and often
/// fails certification and is re-planned; 3 mm cuts the post-processing
/// work on the MotionBenchMaker problems by a fifth and gives shorter
/// output paths (docs/benchmarks.md).
pub const SHORTCUT_CLEARANCE: [f64; 3] = [0.003, 0.001, 0.0003];

/// The checker [`postprocess`]'s shortcuts of `path` use: `coarse` grown by
/// the first of [`SHORTCUT_CLEARANCE`] that the path's ends are valid
/// with, else `coarse` itself.
pub fn shortcut_checker(coarse: &CollisionChecker, path: &[Vec<f64>]) -> CollisionChecker {
    let (Some(first), Some(last)) = (path.first(), path.last()) else {
        return coarse.clone();
    };
    for margin in SHORTCUT_CLEARANCE {
        // Building a padded model cannot fail for a checker that exists;
        // if it did, the next margin (or `coarse`) would do.
        if let Ok(c) = coarse.with_clearance(margin) {
            if c.is_valid_f64(first) && c.is_valid_f64(last) {
                return c;
            }
        }
    }
    coarse.clone()
}

/// The output pipeline: vertex reduction ([`reduce_vertices`]) and
/// shortcuts (`attempts`, unless 0: [`shortcut`]) with the planning
/// checker `coarse` demanding a clearance ([`shortcut_checker`]; segments of
/// `raw` they do not replace are kept as they are), then [`repair_dense`]
/// with `dense`, so the result passes `dense` edge by edge (segments that
/// fail it are re-planned with it). With `dense` from [`certified_checker`]
/// the result is certified.
pub fn postprocess(
    coarse: &CollisionChecker,
    dense: &std::sync::Arc<CollisionChecker>,
    space: &JointSpace,
    raw: &[Vec<f64>],
    attempts: usize,
    seed: u64,
    stop: &crate::planners::Stop,
) -> std::result::Result<Vec<Vec<f64>>, usize> {
    let p = if attempts > 0 {
        // Greedy vertex reduction first: it drops most of a tree path's
        // waypoints in a few checks, so the random shortcuts work on the
        // few corners left (MBM: output paths 2.2 % shorter on average,
        // 1.8 % less work; docs/benchmarks.md).
        let checker = shortcut_checker(coarse, raw);
        // Linear work at most: a tree path of hundreds of waypoints would
        // take tens of thousands of checks to reduce fully.
        let reduced = reduce_vertices_within(&checker, raw, 8 * raw.len());
        shortcut(&checker, space, &reduced, attempts, seed)
    } else {
        raw.to_vec()
    };
    repair_dense(dense, &p, seed, stop)
}

/// Corner-cutting smoothing (Chaikin, "An algorithm for high-speed curve
/// generation", 1974): each pass replaces every interior waypoint by the two
/// points ¼ and ¾ of the way along its neighbouring segments; repeated, the
/// path tends to the quadratic B-spline of the original waypoints. A cut is
/// kept only when its new edges pass `checker` (every state at the checker's
/// resolution), so the result stays valid. Start and goal are unchanged.
pub fn smooth_chaikin(
    checker: &CollisionChecker,
    space: &JointSpace,
    path: &[Vec<f64>],
    passes: usize,
) -> Vec<Vec<f64>> {
    let mut p = path.to_vec();
    let dim = space.dim();
    for _ in 0..passes {
        if p.len() < 3 {
            break;
        }
        let mut out = vec![p[0].clone()];
        for i in 1..p.len() - 1 {
            let mut a = vec![0.0; dim];
            let mut b = vec![0.0; dim];
            space.interpolate(&p[i], &p[i - 1], 0.25, &mut a);
            space.interpolate(&p[i], &p[i + 1], 0.25, &mut b);
            let prev = out.last().cloned().unwrap_or_else(|| p[i - 1].clone());
            // The cut replaces prev → p[i] → … by prev → a → b → …; b → p[i+1]
            // is part of the old segment, so only these two edges are new.
            if checker.is_valid_f64(&a)
                && checker.is_motion_valid(&prev, &a)
                && checker.is_motion_valid(&a, &b)
            {
                out.push(a);
                out.push(b);
            } else {
                out.push(p[i].clone());
            }
        }
        out.push(p[p.len() - 1].clone());
        // Re-check the joins to the next waypoint kept from the old path.
        if out
            .windows(2)
            .all(|w| checker.is_motion_valid(&w[0], &w[1]))
        {
            p = out;
        } else {
            break;
        }
    }
    p
}

/// Largest turning angle (rad) between consecutive segments of `path`, in
/// joint space; 0 for paths with fewer than three waypoints.
pub fn max_turn(path: &[Vec<f64>]) -> f64 {
    path.windows(3)
        .map(|w| {
            let u: Vec<f64> = w[1].iter().zip(&w[0]).map(|(a, b)| a - b).collect();
            let v: Vec<f64> = w[2].iter().zip(&w[1]).map(|(a, b)| a - b).collect();
            let dot: f64 = u.iter().zip(&v).map(|(a, b)| a * b).sum();
            let nu = u.iter().map(|x| x * x).sum::<f64>().sqrt();
            let nv = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if nu < 1e-12 || nv < 1e-12 {
                0.0
            } else {
                (dot / (nu * nv)).clamp(-1.0, 1.0).acos()
            }
        })
        .fold(0.0, f64::max)
}
