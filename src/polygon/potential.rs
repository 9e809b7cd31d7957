//! Artificial potential field on a polygon map, in the continuous plane
//! (O. Khatib, "Real-time obstacle avoidance for manipulators and mobile
//! robots", IJRR 5(1), 1986; the quadratic/conic attraction and the
//! per-obstacle repulsion of H. Choset et al., *Principles of Robot Motion*,
//! 2005, §4.1). The grid version is [`crate::grid::potential_descent`]; both
//! read the same [`LocalSettings`].
//!
//! `U = U_att + U_rep`, with `d` the distance to the goal:
//!
//! * `U_att = ½ ζ d²` for `d ≤ d*`, else `d* ζ d − ½ ζ d*²`;
//! * `U_rep = Σ_i ½ η (1/D_i − 1/Q*)²` over the terms with `D_i ≤ Q*`: one
//!   term per obstacle and one for the box, `D_i` the exact Euclidean
//!   distance from the point to that obstacle (to its nearest ring edge; 0
//!   inside) or to the box's nearest side. As in Choset et al., each
//!   obstacle pushes from its **one closest point**, so a non-convex
//!   obstacle counts once, not once per edge.
//!
//! The gradient is analytic: `∇U_att = ζ (p − g)` (quadratic) or
//! `d* ζ (p − g) / d` (conic); each repulsive term adds
//! `−η (1/D − 1/Q*) / D² · (p − c) / D`, `c` the closest point.
//!
//! **Descent** (normalized steepest descent with backtracking). The base
//! step is `h = min(d*, Q*) / 20` (`d* / 20` without repulsion), so the
//! field's own length scales set it. From `p`, the step goes along `−∇U`
//! with length `min(h, D/2)`, `D` the clearance of `p` (distance to the
//! nearest obstacle or box side), so it can never reach an obstacle; the
//! length is halved (up to 40 times) until the new point is free, the
//! segment is free ([`PolygonMap::segment_free`]) and `U` is strictly
//! lower. `U` therefore falls with every descent step. The run is
//! **reached** when `p` is within `h` of the goal and the segment to the
//! goal is free (that last leg is added). It is **stuck** at a local
//! minimum, reported ([`PolygonOutcome::Stuck`]), never hidden, when
//! `|∇U| ≤ 1e-12`, when no halved step lowers `U`, or when the last 50
//! steps moved less than `h` net (progress stalled). A step limit
//! ([`LocalSettings::max_steps`]; default `20 ×` the box diagonal over
//! `h`, clamped to 10 000 – 1 000 000, plus `steps × tries` of a random-walk
//! escape) ends every run.
//!
//! **Escapes** ([`LocalSettings::escape`]): [`Escape::RandomWalk`] walks
//! `steps` random steps of length `5 h` from the minimum (0.75 with the
//! default gains: about one grid move when lengths are cells, as the grid
//! version's walk; directions from the seeded RNG, each step's end and
//! segment checked free, up to 16 directions tried per step; a walk ends
//! early within `h` of the goal), then descends again, at most `tries`
//! walks (Barraquand & Latombe, IJRR 10(6), 1991). [`Escape::Navigation`]
//! finishes on the exact shortest path from the minimum, the visibility
//! graph's ([`super::VisibilityGraph`]): the polygon map's counterpart of
//! the grid's navigation function, with no minimum but the goal
//! ([`PolygonOutcome::Unreachable`] when no path exists).

use rand::{RngExt, SeedableRng};

use super::geometry::{dist, strictly_inside};
use super::{
    polyline_length, Obstacle, Point, PolygonMap, PolygonOutcome, PolygonPath, PolygonPlan,
    VisibilityGraph,
};
use crate::grid::{Escape, LocalSettings};
use crate::{Error, Result};

/// Steps over which progress is measured for the stall rule.
const STALL_WINDOW: usize = 50;
/// Halvings of a step before the point counts as a minimum.
const HALVINGS: usize = 40;
/// Gradient norm below which the point is a minimum.
const FLAT: f64 = 1e-12;
/// Directions tried for one random-walk step.
const WALK_DIRECTIONS: usize = 16;
/// A random-walk step, in descent steps `h`.
const WALK_STRIDE: f64 = 5.0;

/// The potential field of a polygon map toward one goal.
///
/// ```
/// use armplan::grid::LocalSettings;
/// use armplan::polygon::{PolygonMap, PotentialField};
///
/// let map = PolygonMap::from_toml_str("bounds = [0, 0, 20, 20]\n", "<string>")?;
/// let f = PotentialField::new(&map, (10.0, 10.0), &LocalSettings::default())?;
/// // 3 from the goal, 7 from every wall: quadratic attraction only, ½·1·3².
/// assert_eq!(f.value((13.0, 10.0)), 4.5);
/// assert_eq!(f.gradient((13.0, 10.0)), (3.0, 0.0));
/// # Ok::<(), armplan::Error>(())
/// ```
#[derive(Debug, Clone)]
pub struct PotentialField<'a> {
    map: &'a PolygonMap,
    goal: Point,
    zeta: f64,
    dstar: f64,
    eta: f64,
    q: f64,
}

/// The potential at a point, its gradient, and the point's clearance
/// (capped).
struct Eval {
    u: f64,
    grad: Point,
    clearance: f64,
}

impl<'a> PotentialField<'a> {
    /// The field of `map` (already grown for the robot) toward `goal`, with
    /// the gains of `ls`; [`Error::InvalidArgument`] for a bad gain (NaN,
    /// negative: [`LocalSettings::validate`]) or a goal that is not free.
    pub fn new(map: &'a PolygonMap, goal: Point, ls: &LocalSettings) -> Result<Self> {
        ls.validate()?;
        map.check_free("goal", goal)?;
        Ok(PotentialField {
            map,
            goal,
            zeta: ls.attractive_gain,
            dstar: ls.conic_distance,
            eta: ls.repulsive_gain,
            q: ls.influence,
        })
    }

    /// The base step `h`: `min(d*, Q*) / 20`, or `d* / 20` without repulsion.
    pub fn step(&self) -> f64 {
        if self.repulses() {
            self.dstar.min(self.q) / 20.0
        } else {
            self.dstar / 20.0
        }
    }

    fn repulses(&self) -> bool {
        self.eta > 0.0 && self.q > 0.0
    }

    /// `U` at `p` (infinite on an obstacle's boundary or inside it, when
    /// there is repulsion).
    pub fn value(&self, p: Point) -> f64 {
        self.eval(p, 0.0).u
    }

    /// `∇U` at `p` (zero where `U` is infinite).
    pub fn gradient(&self, p: Point) -> Point {
        self.eval(p, 0.0).grad
    }

    /// `U`, `∇U` and the clearance of `p`, the clearance capped at
    /// `max(cap, Q*)` (obstacles farther away are skipped).
    fn eval(&self, p: Point, cap: f64) -> Eval {
        let (dx, dy) = (p.0 - self.goal.0, p.1 - self.goal.1);
        let d = dx.hypot(dy);
        let (mut u, mut grad) = if d <= self.dstar {
            (0.5 * self.zeta * d * d, (self.zeta * dx, self.zeta * dy))
        } else {
            let k = self.dstar * self.zeta / d;
            (
                self.dstar * self.zeta * d - 0.5 * self.zeta * self.dstar * self.dstar,
                (k * dx, k * dy),
            )
        };
        let reach = if self.repulses() {
            cap.max(self.q)
        } else {
            cap
        };
        let mut clearance = reach;
        let sources = std::iter::once(box_closest(self.map.bounds(), p)).chain(
            self.map
                .obstacles()
                .iter()
                .filter_map(|o| obstacle_closest(o, p, reach)),
        );
        for (dd, c) in sources {
            clearance = clearance.min(dd);
            if !self.repulses() || dd > self.q {
                continue;
            }
            if dd <= 0.0 {
                u = f64::INFINITY;
                grad = (0.0, 0.0);
                continue;
            }
            let k = 1.0 / dd - 1.0 / self.q;
            u += 0.5 * self.eta * k * k;
            let s = self.eta * k / (dd * dd * dd);
            grad.0 -= s * (p.0 - c.0);
            grad.1 -= s * (p.1 - c.1);
        }
        if !u.is_finite() {
            grad = (0.0, 0.0);
        }
        Eval {
            u,
            grad,
            clearance: clearance.max(0.0),
        }
    }
}

/// The distance from `p` to the nearest side of the box and the closest
/// point on it (distance 0 outside the box).
fn box_closest([x0, y0, x1, y1]: [f64; 4], p: Point) -> (f64, Point) {
    let sides = [
        (p.0 - x0, (x0, p.1)),
        (x1 - p.0, (x1, p.1)),
        (p.1 - y0, (p.0, y0)),
        (y1 - p.1, (p.0, y1)),
    ];
    let (d, c) = sides
        .into_iter()
        .fold((f64::INFINITY, p), |b, s| if s.0 < b.0 { s } else { b });
    (d.max(0.0), c)
}

/// The distance from `p` to `o` and its closest point (0 and `p` inside),
/// or `None` when its bounding box is farther than `reach`.
fn obstacle_closest(o: &Obstacle, p: Point, reach: f64) -> Option<(f64, Point)> {
    let [x0, y0, x1, y1] = o.bbox;
    let bx = (x0 - p.0).max(p.0 - x1).max(0.0);
    let by = (y0 - p.1).max(p.1 - y1).max(0.0);
    if bx.hypot(by) > reach {
        return None;
    }
    if strictly_inside(o, p) {
        return Some((0.0, p));
    }
    o.edges()
        .map(|(a, b)| {
            let c = segment_closest(a, b, p);
            (dist(p, c), c)
        })
        .fold(None, |best: Option<(f64, Point)>, e| match best {
            Some(b) if b.0 <= e.0 => Some(b),
            _ => Some(e),
        })
}

/// The point of the segment `a b` closest to `p`.
fn segment_closest(a: Point, b: Point, p: Point) -> Point {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    if len2 == 0.0 {
        return a;
    }
    let t = (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0);
    (a.0 + t * dx, a.1 + t * dy)
}

/// Gradient descent of [`PotentialField`] from `start` toward `goal` on
/// `map` (already grown for the robot), with the settings' gains, step
/// limit and escape. A run that stops short of the goal is `Ok`, with the
/// outcome and the walk so far; errors are for bad input:
/// [`Error::InvalidArgument`] for a gain ([`LocalSettings::validate`]), a
/// start or goal outside the box or inside an obstacle, or a start where
/// `U` is not finite (on a boundary, with repulsion; gains that overflow).
///
/// ```
/// use armplan::grid::LocalSettings;
/// use armplan::polygon::{potential_descent, PolygonMap, PolygonOutcome};
///
/// let map = PolygonMap::from_toml_str("bounds = [0, 0, 20, 20]\n", "<string>")?;
/// let plan = potential_descent(&map, (5.0, 10.0), (15.0, 10.0), &LocalSettings::default())?;
/// assert_eq!(plan.outcome, PolygonOutcome::Reached);
/// assert!((plan.path.length - 10.0).abs() < 1e-9);
/// # Ok::<(), armplan::Error>(())
/// ```
pub fn potential_descent(
    map: &PolygonMap,
    start: Point,
    goal: Point,
    ls: &LocalSettings,
) -> Result<PolygonPlan> {
    map.check_free("start", start)?;
    let field = PotentialField::new(map, goal, ls)?;
    let at_start = field.eval(start, 0.0);
    if !at_start.u.is_finite() {
        let reason = if at_start.clearance <= 0.0 {
            "on the boundary of an obstacle or of the box, where the repulsion is infinite"
        } else {
            "the potential is not finite there (gains too large)"
        };
        return Err(Error::InvalidArgument {
            what: "start".into(),
            value: format!("({}, {})", start.0, start.1),
            reason: reason.into(),
        });
    }
    let h = field.step();
    let limit = if ls.max_steps > 0 {
        ls.max_steps
    } else {
        let [x0, y0, x1, y1] = map.bounds();
        let steps = 20.0 * (x1 - x0).hypot(y1 - y0) / h;
        let descents = if steps.is_finite() {
            steps.clamp(1e4, 1e6) as usize
        } else {
            1_000_000
        };
        let walks = match ls.escape {
            Escape::RandomWalk { steps, tries, .. } => steps.saturating_mul(tries),
            _ => 0,
        };
        descents.saturating_add(walks)
    };
    let mut rng = match ls.escape {
        Escape::RandomWalk { seed, .. } => {
            Some(rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed))
        }
        _ => None,
    };
    let mut points = vec![start];
    let mut escapes = Vec::new();
    let mut walks = 0;
    // Where the current descent began in `points` (after a walk, a new one).
    let mut since = 0;
    let mut p = start;
    let outcome = loop {
        if dist(p, goal) <= h && map.segment_free(p, goal) {
            if p != goal {
                points.push(goal);
            }
            break PolygonOutcome::Reached;
        }
        if points.len() > limit {
            break PolygonOutcome::StepLimit { at: p };
        }
        let stalled = points.len() - since > STALL_WINDOW
            && dist(p, points[points.len() - 1 - STALL_WINDOW]) < h;
        let next = if stalled { None } else { descend(&field, p, h) };
        if let Some(q) = next {
            p = q;
            points.push(q);
            continue;
        }
        // A local minimum.
        match ls.escape {
            Escape::None => break PolygonOutcome::Stuck { at: p },
            Escape::Navigation => {
                escapes.push(p);
                match VisibilityGraph::build(map, false).query(p, goal) {
                    Ok(path) => {
                        points.extend_from_slice(&path.points[1..]);
                        break PolygonOutcome::Reached;
                    }
                    Err(Error::NoPath { .. }) => break PolygonOutcome::Unreachable { at: p },
                    Err(e) => return Err(e),
                }
            }
            Escape::RandomWalk { steps, tries, .. } => {
                let Some(rng) = rng.as_mut().filter(|_| walks < tries) else {
                    break PolygonOutcome::Stuck { at: p };
                };
                walks += 1;
                escapes.push(p);
                for _ in 0..steps {
                    let Some(q) = random_step(map, &field, p, WALK_STRIDE * h, rng) else {
                        break;
                    };
                    p = q;
                    points.push(q);
                    if dist(p, goal) <= h || points.len() > limit {
                        break;
                    }
                }
                since = points.len() - 1;
            }
        }
    };
    let steps = points.len() - 1;
    Ok(PolygonPlan {
        path: PolygonPath {
            length: polyline_length(&points),
            points,
            expansions: steps,
        },
        nodes: Vec::new(),
        edges: Vec::new(),
        cells: Vec::new(),
        outcome,
        escapes,
    })
}

/// One descent step from `p`: along `−∇U`, at most `h` and half the
/// clearance, halved until it lands free, by a free segment, lower. `None`
/// at a minimum.
fn descend(field: &PotentialField, p: Point, h: f64) -> Option<Point> {
    let here = field.eval(p, 2.0 * h);
    let g = here.grad.0.hypot(here.grad.1);
    if !g.is_finite() || g <= FLAT {
        return None;
    }
    let dir = (-here.grad.0 / g, -here.grad.1 / g);
    let mut len = h.min(0.5 * here.clearance);
    for _ in 0..HALVINGS {
        let q = (p.0 + len * dir.0, p.1 + len * dir.1);
        if q != p && field.map.is_free(q) && field.map.segment_free(p, q) && field.value(q) < here.u
        {
            return Some(q);
        }
        len *= 0.5;
    }
    None
}

/// One random step of length `len` from `p`, to a free point by a free
/// segment where `U` is finite; `None` when no direction tried works.
fn random_step(
    map: &PolygonMap,
    field: &PotentialField,
    p: Point,
    len: f64,
    rng: &mut impl rand::Rng,
) -> Option<Point> {
    (0..WALK_DIRECTIONS).find_map(|_| {
        let a = rng.random_range(0.0..std::f64::consts::TAU);
        let q = (p.0 + len * a.cos(), p.1 + len * a.sin());
        (map.is_free(q) && map.segment_free(p, q) && field.value(q).is_finite()).then_some(q)
    })
}
