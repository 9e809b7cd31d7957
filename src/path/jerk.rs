//! Jerk-limited trajectories: a double-S (seven-phase S-curve) profile of
//! the path parameter on every straight segment, rest to rest (Biagiotti &
//! Melchiorri, *Trajectory Planning for Automatic Machines and Robots*,
//! 2008, §3.4).
//!
//! On the segment `a + s·d` (`|d| = 1`, length `L`) joint `i` moves by
//! `dᵢ·s`, so its velocity, acceleration and jerk are `dᵢ` times those of
//! `s`; the limits of `s` are `minᵢ vᵢ/|dᵢ|`, `minᵢ aᵢ/|dᵢ|`, `minᵢ jᵢ/|dᵢ|`,
//! and every joint respects all three exactly. The profile has a jerk phase
//! `T_j`, an acceleration phase `T_a ≥ 2T_j` and a cruise `T_v`:
//!
//! - `v·j ≥ a²`: `T_j = a/j`, `T_a = T_j + v/a`; otherwise `T_j = √(v/j)`, `T_a = 2T_j`;
//! - `T_v = L/v − T_a`; if negative, no cruise: `T_a = T_j/2 + √((T_j/2)² + L/a)`
//!   with `T_j = a/j` when `L ≥ 2a³/j²`, else `T_j = (L/2j)^{1/3}`, `T_a = 2T_j`;
//! - duration `2T_a + T_v`.
//!
//! Why per segment and not a jerk-limited time scaling of the TOTG profile:
//! TOTG's acceleration is bang-bang (it jumps at every switch), so bounding
//! its jerk means re-solving a third-order problem along the blended path,
//! which is not done here; the S-curves are exact and simple, at the price of
//! stopping at every waypoint (the `duration` line shows both durations).

use crate::error::{Error, Result};
use crate::path::{Trajectory, TrajectoryPoint};

/// The double-S profile of one segment's parameter `s ∈ [0, len]`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SCurve {
    len: f64,
    jerk: f64,
    /// Peak acceleration and speed reached.
    acc: f64,
    vel: f64,
    tj: f64,
    ta: f64,
    tv: f64,
}

impl SCurve {
    fn new(len: f64, v: f64, a: f64, j: f64) -> SCurve {
        let (mut tj, mut ta) = if v * j >= a * a {
            (a / j, a / j + v / a)
        } else {
            let t = (v / j).sqrt();
            (t, 2.0 * t)
        };
        let mut tv = len / v - ta;
        if tv < 0.0 {
            tv = 0.0;
            if len >= 2.0 * a * a * a / (j * j) {
                tj = a / j;
                ta = 0.5 * tj + ((0.5 * tj).powi(2) + len / a).sqrt();
            } else {
                tj = (len / (2.0 * j)).cbrt();
                ta = 2.0 * tj;
            }
        }
        let acc = j * tj;
        SCurve {
            len,
            jerk: j,
            acc,
            vel: acc * (ta - tj),
            tj,
            ta,
            tv,
        }
    }

    fn duration(&self) -> f64 {
        2.0 * self.ta + self.tv
    }

    /// `(s, ṡ, s̈, s⃛)` of the acceleration phase at `t ∈ [0, T_a]`.
    fn accelerating(&self, t: f64) -> [f64; 4] {
        let (j, tj, ta, a, v) = (self.jerk, self.tj, self.ta, self.acc, self.vel);
        if t <= tj {
            [j * t * t * t / 6.0, 0.5 * j * t * t, j * t, j]
        } else if t <= ta - tj {
            [
                a * (0.5 * t * t - 0.5 * tj * t + tj * tj / 6.0),
                a * (t - 0.5 * tj),
                a,
                0.0,
            ]
        } else {
            let r = (ta - t).max(0.0);
            [
                0.5 * v * ta - (v * r - j * r * r * r / 6.0),
                v - 0.5 * j * r * r,
                j * r,
                -j,
            ]
        }
    }

    /// `(s, ṡ, s̈, s⃛)` at `t ∈ [0, duration]`.
    fn at(&self, t: f64) -> [f64; 4] {
        let total = self.duration();
        let t = t.clamp(0.0, total);
        if t <= self.ta {
            self.accelerating(t)
        } else if t <= self.ta + self.tv {
            [
                0.5 * self.vel * self.ta + self.vel * (t - self.ta),
                self.vel,
                0.0,
                0.0,
            ]
        } else {
            let [s, sd, sdd, sddd] = self.accelerating(total - t);
            [self.len - s, sd, -sdd, sddd]
        }
    }
}

/// A jerk-limited rest-to-rest trajectory along the straight segments of a path.
#[derive(Debug, Clone)]
pub struct JerkLimited {
    /// Per segment: start, unit direction, profile, start time.
    segments: Vec<(Vec<f64>, Vec<f64>, SCurve, f64)>,
    end: Vec<f64>,
    duration: f64,
}

impl JerkLimited {
    /// S-curves along `path` with per-joint velocity, acceleration and jerk limits.
    pub fn new(path: &[Vec<f64>], vmax: &[f64], amax: &[f64], jmax: &[f64]) -> Result<JerkLimited> {
        let n = path.first().map(|q| q.len()).unwrap_or(0);
        super::trajectory::check_joint_limits("velocity limit", vmax, n)?;
        super::trajectory::check_joint_limits("acceleration limit", amax, n)?;
        super::trajectory::check_joint_limits("jerk limit", jmax, n)?;
        if path
            .iter()
            .any(|q| q.len() != n || q.iter().any(|v| !v.is_finite()))
        {
            return Err(Error::InvalidArgument {
                what: "path".into(),
                value: "waypoints of different lengths or with non-finite values".into(),
                reason: "every waypoint needs one finite value per joint".into(),
            });
        }
        let mut segments = Vec::new();
        let mut t0 = 0.0;
        for w in path.windows(2) {
            let d: Vec<f64> = w[1].iter().zip(&w[0]).map(|(b, a)| b - a).collect();
            let len = d.iter().map(|v| v * v).sum::<f64>().sqrt();
            if len <= 1e-12 {
                continue;
            }
            let dir: Vec<f64> = d.iter().map(|v| v / len).collect();
            let lim = |l: &[f64]| {
                dir.iter()
                    .zip(l)
                    .filter(|(d, _)| d.abs() > 0.0)
                    .map(|(d, l)| l / d.abs())
                    .fold(f64::INFINITY, f64::min)
            };
            let curve = SCurve::new(len, lim(vmax), lim(amax), lim(jmax));
            let dt = curve.duration();
            segments.push((w[0].clone(), dir, curve, t0));
            t0 += dt;
        }
        Ok(JerkLimited {
            segments,
            end: path.last().cloned().unwrap_or_default(),
            duration: t0,
        })
    }

    /// Duration (s).
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// `(q, q̇, q̈, q⃛)` at time `t` (clamped).
    pub fn state(&self, t: f64) -> [Vec<f64>; 4] {
        let n = self.end.len();
        let k = self
            .segments
            .partition_point(|s| s.3 <= t)
            .saturating_sub(1);
        let Some((start, dir, curve, t0)) = self.segments.get(k) else {
            return [self.end.clone(), vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        };
        let [s, sd, sdd, sddd] = curve.at(t - t0);
        [
            start.iter().zip(dir).map(|(a, d)| a + s * d).collect(),
            dir.iter().map(|d| d * sd).collect(),
            dir.iter().map(|d| d * sdd).collect(),
            dir.iter().map(|d| d * sddd).collect(),
        ]
    }

    /// Samples every `dt` seconds from 0, and the end (at rest, the last waypoint).
    pub fn sample(&self, dt: f64) -> Result<Trajectory> {
        if !(dt.is_finite() && dt > 0.0) || self.duration / dt > 5e7 {
            return Err(Error::InvalidArgument {
                what: "sample period".into(),
                value: dt.to_string(),
                reason: format!(
                    "must be positive seconds, at most 5e7 points over {} s",
                    self.duration
                ),
            });
        }
        let n = self.end.len();
        let count = (self.duration / dt).floor() as usize;
        let mut points: Vec<TrajectoryPoint> = (0..=count)
            .map(|j| {
                let t = j as f64 * dt;
                let [q, qd, qdd, _] = self.state(t);
                TrajectoryPoint { t, q, qd, qdd }
            })
            .collect();
        let rest = TrajectoryPoint {
            t: self.duration,
            q: self.end.clone(),
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        };
        match points.last_mut() {
            Some(p) if self.duration - p.t <= 1e-9 => *p = TrajectoryPoint { t: p.t, ..rest },
            _ => points.push(rest),
        }
        Ok(Trajectory { points })
    }
}
