//! Time-optimal trajectories along a blended path, with velocity and
//! acceleration limits.
//!
//! **The path** is Kunz & Stilman's ("Time-Optimal Trajectory Generation
//! for Path Following with Bounded Acceleration and Velocity", RSS 2012,
//! §III): straight segments between the waypoints, and at each interior
//! waypoint `qᵢ` a circular arc tangent to both segments, so the path is
//! differentiable and the robot need not stop. With unit directions `y₁`
//! (in) and `y₂` (out) and the turn angle `α = ∠(y₁, y₂)`, the arc starts
//! `ℓ = min(|qᵢ − qᵢ₋₁|/2, |qᵢ₊₁ − qᵢ|/2, δ·sin(α/2)/(1 − cos(α/2)))` before
//! the corner, its radius is `r = ℓ / tan(α/2)`, and its midpoint lies
//! `δ' = ℓ(1 − cos(α/2))/sin(α/2) ≤ δ` from `qᵢ`: the path never leaves the
//! waypoints by more than the maximum deviation `δ` (Euclidean joint-space
//! distance, per waypoint: see [`BlendedPath::new`]). A waypoint with
//! `δ = 0`, or where the path turns back (`α ≈ π`), gets no arc and the
//! robot stops there.
//!
//! **The timing** follows the path parameter `s` (arc length) in the phase
//! plane: joint velocity `q̇ = f′(s)ṡ`, acceleration `q̈ = f′(s)s̈ + f″(s)ṡ²`,
//! so `|q̇ᵢ| ≤ vᵢ` and `|q̈ᵢ| ≤ aᵢ` are bounds on `ṡ` and on `s̈` given `ṡ`
//! (the paper's §IV). Rather than integrating the limit curves forwards and
//! backwards between switching points (the paper's §V–VI, whose search for
//! switching points on the acceleration limit curve is where
//! implementations go wrong), the profile is computed on a grid of `s`
//! with a node at every segment boundary, by the controllable-set sweep of
//! Pham & Pham ("A New Approach to Time-Optimal Path Parameterization Based
//! on Reachability Analysis", IEEE T-RO 2018): with `x = ṡ²` and `s̈`
//! constant on each grid interval, the limits are linear constraints on the
//! pair `(xₖ, xₖ₊₁)`, imposed at both ends of the interval; a backward pass
//! finds the largest `xₖ` from which the end can still be reached at rest,
//! a forward pass takes the largest reachable `xₖ₊₁` within it. The result
//! is feasible by construction at every node, exact on straight segments
//! (constant `f′`, `f″ = 0`), and on arcs the limits are imposed at steps of
//! 0.01 rad of arc angle, with a rigorous bound on `|f′ᵢ|` between nodes for
//! the velocity limit. It is the same optimum the paper's integration
//! finds, up to the grid (the switching instants fall on nodes).

use crate::error::{Error, Result};
use crate::path::{Trajectory, TrajectoryPoint};

/// Path and grid settings of [`Totg`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TotgSettings {
    /// Largest distance of the blended path from an interior waypoint
    /// (joint-space Euclidean, rad or m); 0: no blends (stop at every waypoint).
    pub max_deviation: f64,
    /// Grid step along straight segments (rad or m of path length).
    pub line_step: f64,
    /// Grid step along arcs (rad of arc angle).
    pub arc_step: f64,
}

impl Default for TotgSettings {
    fn default() -> Self {
        TotgSettings {
            max_deviation: 0.1,
            line_step: 1e-3,
            arc_step: 0.01,
        }
    }
}

#[derive(Debug, Clone)]
enum Segment {
    /// `start + s·dir`, `s ∈ [0, len]`.
    Line {
        start: Vec<f64>,
        dir: Vec<f64>,
        len: f64,
    },
    /// `center + r(x·cos(s/r) + y·sin(s/r))`, `s ∈ [0, r·angle]`.
    Arc {
        center: Vec<f64>,
        x: Vec<f64>,
        y: Vec<f64>,
        radius: f64,
        angle: f64,
    },
}

impl Segment {
    fn len(&self) -> f64 {
        match self {
            Segment::Line { len, .. } => *len,
            Segment::Arc { radius, angle, .. } => radius * angle,
        }
    }

    /// Position, first and second derivative in `s` at local `s`.
    fn eval(&self, s: f64, q: &mut [f64], d1: &mut [f64], d2: &mut [f64]) {
        match self {
            Segment::Line { start, dir, .. } => {
                for i in 0..q.len() {
                    q[i] = start[i] + s * dir[i];
                    d1[i] = dir[i];
                    d2[i] = 0.0;
                }
            }
            Segment::Arc {
                center,
                x,
                y,
                radius,
                ..
            } => {
                let (sn, cs) = (s / radius).sin_cos();
                for i in 0..q.len() {
                    q[i] = center[i] + radius * (x[i] * cs + y[i] * sn);
                    d1[i] = -x[i] * sn + y[i] * cs;
                    d2[i] = -(x[i] * cs + y[i] * sn) / radius;
                }
            }
        }
    }
}

fn sub(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x - y).collect()
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// Waypoints joined by straight segments and circular blends (see the module docs).
#[derive(Debug, Clone)]
pub struct BlendedPath {
    segments: Vec<Segment>,
    /// Interior waypoints (after dropping repeats) where the path stops: no arc.
    stops: Vec<f64>,
    /// Arc lengths at which each segment starts.
    offsets: Vec<f64>,
    length: f64,
    dim: usize,
    /// The waypoints kept (repeats dropped).
    waypoints: Vec<Vec<f64>>,
    /// Per kept interior waypoint: the segment index of its arc, if any.
    arcs: Vec<Option<usize>>,
}

impl BlendedPath {
    /// The path through `waypoints` (consecutive repeats dropped), with at
    /// interior waypoint `i` (counting the kept ones, from 1) an arc no
    /// farther than `deviation(i)` from it.
    pub fn new(waypoints: &[Vec<f64>], deviation: impl Fn(usize) -> f64) -> Result<BlendedPath> {
        let dim = waypoints.first().map(|q| q.len()).unwrap_or(0);
        if waypoints
            .iter()
            .any(|q| q.len() != dim || q.iter().any(|v| !v.is_finite()))
        {
            return Err(Error::InvalidArgument {
                what: "path".into(),
                value: "waypoints of different lengths or with non-finite values".into(),
                reason: "every waypoint needs one finite value per joint".into(),
            });
        }
        let mut pts: Vec<Vec<f64>> = Vec::new();
        for q in waypoints {
            if pts.last().is_none_or(|p| norm(&sub(q, p)) > 1e-12) {
                pts.push(q.clone());
            }
        }
        let mut path = BlendedPath {
            segments: Vec::new(),
            stops: Vec::new(),
            offsets: Vec::new(),
            length: 0.0,
            dim,
            arcs: vec![None; pts.len()],
            waypoints: Vec::new(),
        };
        if pts.len() < 2 {
            path.waypoints = pts;
            return Ok(path);
        }
        let mut cursor = pts[0].clone();
        for i in 1..pts.len() {
            let q = &pts[i];
            let last = i + 1 == pts.len();
            let mut arc = None;
            let mut end = q.clone();
            if !last {
                let (a, b) = (sub(q, &pts[i - 1]), sub(&pts[i + 1], q));
                let (la, lb) = (norm(&a), norm(&b));
                let y1: Vec<f64> = a.iter().map(|v| v / la).collect();
                let y2: Vec<f64> = b.iter().map(|v| v / lb).collect();
                let cos = y1
                    .iter()
                    .zip(&y2)
                    .map(|(u, v)| u * v)
                    .sum::<f64>()
                    .clamp(-1.0, 1.0);
                let alpha = cos.acos();
                let dev = deviation(i);
                if alpha > 1e-9 && alpha < std::f64::consts::PI - 1e-6 && dev > 0.0 {
                    let half = 0.5 * alpha;
                    let l = (0.5 * la)
                        .min(0.5 * lb)
                        .min(dev * half.sin() / (1.0 - half.cos()));
                    let r = l / half.tan();
                    let bis = sub(&y2, &y1);
                    let nb = norm(&bis);
                    let c: Vec<f64> = (0..dim)
                        .map(|k| q[k] + bis[k] / nb * r / half.cos())
                        .collect();
                    let p0: Vec<f64> = (0..dim).map(|k| q[k] - l * y1[k]).collect();
                    let x: Vec<f64> = (0..dim).map(|k| (p0[k] - c[k]) / r).collect();
                    end = p0;
                    arc = Some(Segment::Arc {
                        center: c,
                        x,
                        y: y1.clone(),
                        radius: r,
                        angle: alpha,
                    });
                } else if alpha > 1e-9 {
                    path.stops.push(f64::NAN); // filled below
                }
            }
            let d = sub(&end, &cursor);
            let len = norm(&d);
            if len > 1e-12 {
                path.push(Segment::Line {
                    dir: d.iter().map(|v| v / len).collect(),
                    start: cursor.clone(),
                    len,
                });
            }
            if path.stops.last().is_some_and(|s| s.is_nan()) {
                *path.stops.last_mut().unwrap() = path.length;
            }
            match arc {
                Some(a) => {
                    path.arcs[i] = Some(path.segments.len());
                    path.push(a);
                    let n = path.segments.len() - 1;
                    let mut qe = vec![0.0; dim];
                    let (mut d1, mut d2) = (vec![0.0; dim], vec![0.0; dim]);
                    let seg = &path.segments[n];
                    seg.eval(seg.len(), &mut qe, &mut d1, &mut d2);
                    cursor = qe;
                }
                None => cursor = end,
            }
        }
        path.waypoints = pts;
        Ok(path)
    }

    fn push(&mut self, seg: Segment) {
        self.offsets.push(self.length);
        self.length += seg.len();
        self.segments.push(seg);
    }

    /// Total arc length (rad or m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Number of joints.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The waypoints the path was built from (consecutive repeats dropped).
    pub fn waypoints(&self) -> &[Vec<f64>] {
        &self.waypoints
    }

    /// The configuration at arc length `s` (clamped to the path).
    pub fn position(&self, s: f64) -> Vec<f64> {
        let mut q = vec![0.0; self.dim];
        if self.segments.is_empty() {
            if let Some(w) = self.waypoints.first() {
                q.clone_from(w);
            }
            return q;
        }
        let s = s.clamp(0.0, self.length);
        let k = self.offsets.partition_point(|&o| o <= s).saturating_sub(1);
        let (mut d1, mut d2) = (vec![0.0; self.dim], vec![0.0; self.dim]);
        self.segments[k].eval(s - self.offsets[k], &mut q, &mut d1, &mut d2);
        q
    }

    /// Points along the arc of kept interior waypoint `i` (none if it has no
    /// arc), at most `step` rad of arc angle apart, both ends included.
    pub fn blend_points(&self, i: usize, step: f64) -> Vec<Vec<f64>> {
        let Some(Some(k)) = self.arcs.get(i) else {
            return Vec::new();
        };
        let Segment::Arc { radius, angle, .. } = &self.segments[*k] else {
            return Vec::new();
        };
        let m = (angle / step).ceil().max(1.0) as usize;
        let (mut d1, mut d2) = (vec![0.0; self.dim], vec![0.0; self.dim]);
        (0..=m)
            .map(|j| {
                let mut q = vec![0.0; self.dim];
                let s = radius * angle * j as f64 / m as f64;
                self.segments[*k].eval(s, &mut q, &mut d1, &mut d2);
                q
            })
            .collect()
    }
}

/// One grid interval: derivatives at its two ends (same segment), length, speed bound.
#[derive(Debug, Clone)]
struct Interval {
    seg: usize,
    /// Local `s` of the start within the segment.
    s0: f64,
    ds: f64,
    d1a: Vec<f64>,
    d2a: Vec<f64>,
    d1b: Vec<f64>,
    d2b: Vec<f64>,
    /// Bound on `x = ṡ²` over the interval from the velocity limits.
    x_vel: f64,
}

/// A time-optimal trajectory along a [`BlendedPath`].
#[derive(Debug, Clone)]
pub struct Totg {
    path: BlendedPath,
    intervals: Vec<Interval>,
    /// `ṡ²` at the nodes (one more than intervals).
    x: Vec<f64>,
    /// Time at the nodes.
    t: Vec<f64>,
}

/// Largest value of `|Aᵢ cos(θ + φ)|` over an interval of angle `h` whose
/// end values are `a` and `b`: at most the larger end plus `A(1 − cos(h/2))`.
fn sinusoid_bound(a: f64, b: f64, amp: f64, h: f64) -> f64 {
    a.abs().max(b.abs()) + amp * (1.0 - (0.5 * h).cos())
}

impl Interval {
    /// The constraints `lo ≤ cx·x + cy·y ≤ hi` of this interval, for joint `i`
    /// at end `a` (0) or `b` (1).
    fn coefficients(&self, i: usize, end: usize) -> (f64, f64) {
        let inv = 0.5 / self.ds;
        if end == 0 {
            (-self.d1a[i] * inv + self.d2a[i], self.d1a[i] * inv)
        } else {
            (-self.d1b[i] * inv, self.d1b[i] * inv + self.d2b[i])
        }
    }

    /// The `y` interval reachable from `x` (within `[0, y_max]`), or `None`.
    fn next_range(&self, x: f64, y_max: f64, amax: &[f64]) -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (0.0f64, y_max.min(self.x_vel));
        for (i, &a) in amax.iter().enumerate() {
            for end in 0..2 {
                let (cx, cy) = self.coefficients(i, end);
                let rest = cx * x;
                if cy.abs() < 1e-300 {
                    if rest.abs() > a * (1.0 + 1e-12) {
                        return None;
                    }
                    continue;
                }
                let (b1, b2) = ((-a - rest) / cy, (a - rest) / cy);
                lo = lo.max(b1.min(b2));
                hi = hi.min(b1.max(b2));
            }
        }
        (lo <= hi).then_some((lo, hi))
    }
}

impl Totg {
    /// The faster of [`Totg::new`] on the path blended with
    /// `deviation(i)` and on the unblended path (stop at every corner).
    ///
    /// Blends do not always pay: at a sharp corner the arc's radius is
    /// small, the speed on it (`ṡ ≤ √(a·r)` roughly) too, and crossing it
    /// can take longer than stopping at the corner and starting again
    /// (seen on random paths with δ = 0.01 rad and turns of 130°). Both
    /// candidates are time-optimal for their path and within the deviation
    /// bound; the unblended one is the planned path itself.
    pub fn best(
        waypoints: &[Vec<f64>],
        deviation: impl Fn(usize) -> f64,
        vmax: &[f64],
        amax: &[f64],
        settings: &TotgSettings,
    ) -> Result<Totg> {
        let blended = Totg::new(
            BlendedPath::new(waypoints, &deviation)?,
            vmax,
            amax,
            settings,
        )?;
        if blended
            .path
            .segments
            .iter()
            .all(|s| matches!(s, Segment::Line { .. }))
        {
            return Ok(blended);
        }
        let plain = Totg::new(BlendedPath::new(waypoints, |_| 0.0)?, vmax, amax, settings)?;
        Ok(if plain.duration() < blended.duration() {
            plain
        } else {
            blended
        })
    }

    /// Times `path` with joint velocity limits `vmax` and acceleration limits
    /// `amax` (positive, finite), from rest to rest.
    pub fn new(
        path: BlendedPath,
        vmax: &[f64],
        amax: &[f64],
        settings: &TotgSettings,
    ) -> Result<Totg> {
        let n = path.dim;
        super::trajectory::check_joint_limits("velocity limit", vmax, n)?;
        super::trajectory::check_joint_limits("acceleration limit", amax, n)?;
        for (what, v) in [
            ("line_step", settings.line_step),
            ("arc_step", settings.arc_step),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidArgument {
                    what: format!("TOTG {what}"),
                    value: v.to_string(),
                    reason: "must be a positive finite number".into(),
                });
            }
        }
        // The grid: every segment in at least 2 intervals.
        let mut intervals = Vec::new();
        let mut node_cap = vec![f64::INFINITY];
        let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (k, seg) in path.segments.iter().enumerate() {
            let (len, step, amp_h) = match seg {
                Segment::Line { len, .. } => (*len, settings.line_step, None),
                Segment::Arc {
                    radius,
                    angle,
                    x,
                    y,
                    ..
                } => {
                    let amp: Vec<f64> = x.iter().zip(y).map(|(a, b)| a.hypot(*b)).collect();
                    (
                        radius * angle,
                        settings.arc_step * radius,
                        Some((amp, *radius)),
                    )
                }
            };
            let m = ((len / step).ceil() as usize).max(2);
            let ds = len / m as f64;
            for j in 0..m {
                let s0 = j as f64 * ds;
                seg.eval(s0, &mut q, &mut d1, &mut d2);
                let (d1a, d2a) = (d1.clone(), d2.clone());
                seg.eval(s0 + ds, &mut q, &mut d1, &mut d2);
                let mut x_vel = f64::INFINITY;
                for i in 0..n {
                    let bound = match &amp_h {
                        None => d1a[i].abs(),
                        Some((amp, r)) => sinusoid_bound(d1a[i], d1[i], amp[i], ds / r),
                    };
                    if bound > 0.0 {
                        x_vel = x_vel.min((vmax[i] / bound).powi(2));
                    }
                }
                intervals.push(Interval {
                    seg: k,
                    s0,
                    ds,
                    d1a,
                    d2a,
                    d1b: d1.clone(),
                    d2b: d2.clone(),
                    x_vel,
                });
                node_cap.push(f64::INFINITY);
            }
        }
        // Rest at both ends and at the waypoints without an arc.
        let nn = node_cap.len();
        node_cap[0] = 0.0;
        node_cap[nn - 1] = 0.0;
        let mut s_node = 0.0;
        let mut stops = path.stops.iter().peekable();
        for (k, iv) in intervals.iter().enumerate() {
            s_node += iv.ds;
            while let Some(&&st) = stops.peek() {
                if st <= s_node + 1e-9 {
                    if (st - s_node).abs() <= 1e-9 {
                        node_cap[k + 1] = 0.0;
                    }
                    stops.next();
                } else {
                    break;
                }
            }
        }
        // Backward pass: the controllable sets [0, X_k].
        let mut big_x = vec![0.0; nn];
        for k in (0..intervals.len()).rev() {
            let iv = &intervals[k];
            let y_max = big_x[k + 1];
            let hi = node_cap[k].min(iv.x_vel);
            let top = if hi.is_finite() { hi } else { 1e12 };
            big_x[k] = if iv.next_range(top, y_max, amax).is_some() {
                top
            } else {
                let (mut lo, mut up) = (0.0, top);
                for _ in 0..80 {
                    let mid = 0.5 * (lo + up);
                    if iv.next_range(mid, y_max, amax).is_some() {
                        lo = mid;
                    } else {
                        up = mid;
                    }
                    if up - lo <= 1e-15 * up.max(1e-300) {
                        break;
                    }
                }
                lo
            };
        }
        // Forward pass: the largest reachable x within the controllable sets.
        let mut x = vec![0.0; nn];
        for k in 0..intervals.len() {
            let (lo, hi) = intervals[k]
                .next_range(x[k], big_x[k + 1], amax)
                .unwrap_or((0.0, 0.0));
            x[k + 1] = hi.max(lo).max(0.0);
        }
        x[nn - 1] = 0.0;
        let mut t = vec![0.0; nn];
        for k in 0..intervals.len() {
            let v = x[k].sqrt() + x[k + 1].sqrt();
            let dt = if v > 0.0 {
                2.0 * intervals[k].ds / v
            } else {
                0.0
            };
            t[k + 1] = t[k] + dt;
        }
        Ok(Totg {
            path,
            intervals,
            x,
            t,
        })
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }

    /// The path it follows.
    pub fn path(&self) -> &BlendedPath {
        &self.path
    }

    /// The state at time `t` (clamped): (q, qd, qdd).
    pub fn state(&self, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = self.path.dim;
        if self.intervals.is_empty() {
            return (self.path.position(0.0), vec![0.0; n], vec![0.0; n]);
        }
        let t = t.clamp(0.0, self.duration());
        let k =
            (self.t.partition_point(|&tk| tk <= t).saturating_sub(1)).min(self.intervals.len() - 1);
        self.state_in(k, t)
    }

    fn state_in(&self, k: usize, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = self.path.dim;
        let iv = &self.intervals[k];
        let u = (self.x[k + 1] - self.x[k]) / (2.0 * iv.ds);
        let sd0 = self.x[k].sqrt();
        let tau = (t - self.t[k]).max(0.0);
        let ds = (sd0 * tau + 0.5 * u * tau * tau).clamp(0.0, iv.ds);
        let sd = (self.x[k] + 2.0 * u * ds).max(0.0).sqrt();
        let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        self.path.segments[iv.seg].eval(iv.s0 + ds, &mut q, &mut d1, &mut d2);
        let qd = d1.iter().map(|d| d * sd).collect();
        let qdd = d1
            .iter()
            .zip(&d2)
            .map(|(a, b)| a * u + b * sd * sd)
            .collect();
        (q, qd, qdd)
    }

    /// Samples every `dt` seconds from 0, and the end (at rest, the last waypoint).
    pub fn sample(&self, dt: f64) -> Result<Trajectory> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::InvalidArgument {
                what: "sample period".into(),
                value: dt.to_string(),
                reason: "must be positive seconds".into(),
            });
        }
        let total = self.duration();
        let count = (total / dt).floor() as usize;
        if count > 50_000_000 {
            return Err(Error::InvalidArgument {
                what: "sample period".into(),
                value: dt.to_string(),
                reason: format!("gives {count} points for a {total} s trajectory"),
            });
        }
        let mut points = Vec::with_capacity(count + 2);
        for j in 0..=count {
            let t = j as f64 * dt;
            let (q, qd, qdd) = self.state(t);
            points.push(TrajectoryPoint { t, q, qd, qdd });
        }
        let n = self.path.dim;
        let end = self.path.waypoints.last().cloned().unwrap_or_default();
        if points.last().is_some_and(|p| total - p.t > 1e-9) || points.is_empty() {
            points.push(TrajectoryPoint {
                t: total,
                q: end.clone(),
                qd: vec![0.0; n],
                qdd: vec![0.0; n],
            });
        } else if let Some(p) = points.last_mut() {
            p.q = end;
            p.qd = vec![0.0; n];
        }
        Ok(Trajectory { points })
    }
}

/// Arc-angle step of the blend re-check (rad): the chords between
/// consecutive checked points leave the arc by at most `r(1 − cos(0.005))
/// ≈ 1.25e-5·r`.
pub const BLEND_CHECK_STEP: f64 = 0.01;

/// Halvings of a blend's deviation before the waypoint gets none.
pub const BLEND_SHRINKS: usize = 6;

/// Per kept waypoint of `waypoints` (repeats dropped, as in
/// [`BlendedPath::new`]), the largest deviation `max_deviation / 2ᵏ`
/// (`k ≤` [`BLEND_SHRINKS`], else 0: no blend) whose arc `checker` finds
/// free: each arc is checked as the chain of straight motions between its
/// points [`BLEND_CHECK_STEP`] rad of arc angle apart (with a certified
/// checker, each chord is proved free; the arc itself lies within
/// `1.25e-5·r` of them). The segments between blends are pieces of the
/// planned path's own segments. Returns the deviations and the number of
/// blends shrunk.
pub fn collision_free_deviations(
    checker: &dyn crate::collision::MotionChecker,
    waypoints: &[Vec<f64>],
    max_deviation: f64,
) -> Result<(Vec<f64>, usize)> {
    let mut dev = vec![max_deviation.max(0.0); waypoints.len()];
    let mut shrunk = vec![0usize; waypoints.len()];
    loop {
        let path = BlendedPath::new(waypoints, |i| dev[i])?;
        let mut changed = false;
        for i in 1..path.waypoints().len().saturating_sub(1) {
            let pts = path.blend_points(i, BLEND_CHECK_STEP);
            if pts
                .windows(2)
                .all(|w| checker.is_motion_valid(&w[0], &w[1]))
            {
                continue;
            }
            shrunk[i] += 1;
            dev[i] = if shrunk[i] > BLEND_SHRINKS {
                0.0
            } else {
                0.5 * dev[i]
            };
            changed = true;
        }
        if !changed {
            let count = shrunk.iter().filter(|&&k| k > 0).count();
            return Ok((dev, count));
        }
    }
}
