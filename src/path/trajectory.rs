//! Time parameterization and the trajectory file (docs/design.md's JSON, or CSV).
//!
//! [`time_parameterize`] moves rest to rest along each segment with a
//! trapezoidal speed profile of the path parameter `s ∈ [0, 1]`: peak
//! `ṡ = minᵢ vᵢ/|Δᵢ|` and `s̈ = minᵢ aᵢ/|Δᵢ|`, so every joint respects its
//! velocity limit (URDF) and acceleration limit (given). Points are written
//! at every profile breakpoint; consecutive points lie on the same straight
//! segment, so linear interpolation between them stays on the path.

use serde::Serialize;

/// One trajectory sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrajectoryPoint {
    /// Time from the start (s).
    pub t: f64,
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub qd: Vec<f64>,
    /// Joint accelerations (for the rest-to-rest trapezoids: the constant
    /// acceleration of the phase that starts at the point; 0 at the end).
    pub qdd: Vec<f64>,
}

/// A timed path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trajectory {
    /// Samples; the first at the start (t = 0), the last at the goal.
    pub points: Vec<TrajectoryPoint>,
}

impl Trajectory {
    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.points.last().map(|p| p.t).unwrap_or(0.0)
    }

    /// CSV: `t,q0..,qd0..,qdd0..` with a header naming the joints.
    pub fn to_csv(&self, joint_names: &[String]) -> String {
        let mut s = String::from("t");
        for n in joint_names {
            s.push_str(&format!(",{n}"));
        }
        for n in joint_names {
            s.push_str(&format!(",{n}_vel"));
        }
        for n in joint_names {
            s.push_str(&format!(",{n}_acc"));
        }
        s.push('\n');
        for p in &self.points {
            s.push_str(&format!("{}", p.t));
            for v in p.q.iter().chain(&p.qd).chain(&p.qdd) {
                s.push_str(&format!(",{v}"));
            }
            s.push('\n');
        }
        s
    }

    /// The trajectory at every `dt` seconds from 0 (and its last point),
    /// reading it as constant acceleration between consecutive points:
    /// `q(t) = qⱼ + q̇ⱼτ + ½q̈ⱼτ²` (exact for [`time_parameterize`]'s trapezoids).
    pub fn resample(&self, dt: f64) -> crate::Result<Trajectory> {
        let total = self.duration();
        if !(dt.is_finite() && dt > 0.0) || total / dt > 5e7 {
            return Err(crate::Error::InvalidArgument {
                what: "sample period".into(),
                value: dt.to_string(),
                reason: format!("must be positive seconds, at most 5e7 points over {total} s"),
            });
        }
        let Some(last) = self.points.last() else {
            return Ok(self.clone());
        };
        let mut points = Vec::new();
        let mut j = 0;
        let count = (total / dt).floor() as usize;
        for k in 0..=count {
            let t = k as f64 * dt;
            while j + 1 < self.points.len() && self.points[j + 1].t <= t {
                j += 1;
            }
            let p = &self.points[j];
            let tau = t - p.t;
            if j + 1 == self.points.len() {
                points.push(TrajectoryPoint { t, ..p.clone() });
                continue;
            }
            points.push(TrajectoryPoint {
                t,
                q: (0..p.q.len())
                    .map(|i| p.q[i] + p.qd[i] * tau + 0.5 * p.qdd[i] * tau * tau)
                    .collect(),
                qd: (0..p.q.len()).map(|i| p.qd[i] + p.qdd[i] * tau).collect(),
                qdd: p.qdd.clone(),
            });
        }
        if total - points.last().map(|p| p.t).unwrap_or(0.0) > 1e-9 {
            points.push(last.clone());
        }
        Ok(Trajectory { points })
    }
}

/// Per-joint limits `lim` (`what`: "velocity limit", …) for a path of `n`
/// joints: one value per joint ([`crate::Error::InvalidArgument`] otherwise),
/// each positive and finite ([`crate::Error::NotPositive`] naming the joint's
/// index). The one check of every time parameterization.
pub(crate) fn check_joint_limits(what: &str, lim: &[f64], n: usize) -> crate::Result<()> {
    if lim.len() != n {
        return Err(crate::Error::InvalidArgument {
            what: what.into(),
            value: format!("{} values", lim.len()),
            reason: format!("the path has {n} joints"),
        });
    }
    for (i, &v) in lim.iter().enumerate() {
        crate::Error::positive(format!("{what} of joint {i}"), v, "")?;
    }
    Ok(())
}

/// Times `path` with per-joint velocity limits `vmax` and acceleration limits `amax`.
///
/// Every limit must be a positive finite number: a URDF joint without a
/// velocity limit gives [`crate::Error::InvalidArgument`] naming its index,
/// as do mismatched lengths.
pub fn time_parameterize(
    path: &[Vec<f64>],
    vmax: &[f64],
    amax: &[f64],
) -> crate::Result<Trajectory> {
    let n = path.first().map(|q| q.len()).unwrap_or(0);
    check_joint_limits("velocity limit", vmax, n)?;
    check_joint_limits("acceleration limit", amax, n)?;
    if path.iter().any(|q| q.len() != n) {
        return Err(crate::Error::InvalidArgument {
            what: "path".into(),
            value: "waypoints of different lengths".into(),
            reason: "every waypoint needs one value per joint".into(),
        });
    }
    let mut points = Vec::new();
    let mut t0 = 0.0;
    if let Some(q) = path.first() {
        points.push(TrajectoryPoint {
            t: 0.0,
            q: q.clone(),
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        });
    }
    for w in path.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let delta: Vec<f64> = a.iter().zip(b).map(|(x, y)| y - x).collect();
        let mut sd_max = f64::INFINITY;
        let mut sdd_max = f64::INFINITY;
        for i in 0..n {
            let d = delta[i].abs();
            if d > 0.0 {
                sd_max = sd_max.min(vmax[i] / d);
                sdd_max = sdd_max.min(amax[i] / d);
            }
        }
        if !sd_max.is_finite() {
            continue; // zero-length segment
        }
        // Trapezoid (or triangle) for s from 0 to 1.
        let (t_acc, t_flat, sd_peak) = if sd_max * sd_max / sdd_max >= 1.0 {
            let t = (1.0 / sdd_max).sqrt();
            (t, 0.0, sdd_max * t)
        } else {
            let t = sd_max / sdd_max;
            (t, 1.0 / sd_max - t, sd_max)
        };
        let s_acc = 0.5 * sdd_max * t_acc * t_acc;
        let at = |s: f64| {
            a.iter()
                .zip(&delta)
                .map(|(x, d)| x + s * d)
                .collect::<Vec<f64>>()
        };
        let vel = |sd: f64| delta.iter().map(|d| d * sd).collect::<Vec<f64>>();
        points.push(TrajectoryPoint {
            t: t0 + t_acc,
            q: at(s_acc),
            qd: vel(sd_peak),
            qdd: vec![0.0; n],
        });
        if t_flat > 0.0 {
            points.push(TrajectoryPoint {
                t: t0 + t_acc + t_flat,
                q: at(1.0 - s_acc),
                qd: vel(sd_peak),
                qdd: vec![0.0; n],
            });
        }
        let t_end = t0 + 2.0 * t_acc + t_flat;
        points.push(TrajectoryPoint {
            t: t_end,
            q: b.clone(),
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        });
        t0 = t_end;
    }
    // Each phase has a constant acceleration: the velocity change over it.
    for j in 0..points.len().saturating_sub(1) {
        let dt = points[j + 1].t - points[j].t;
        points[j].qdd = (0..n)
            .map(|i| (points[j + 1].qd[i] - points[j].qd[i]) / dt)
            .collect();
    }
    Ok(Trajectory { points })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_known_answer() {
        // 2 rad at v = 1, a = 1: accelerate 1 s (0.5 rad), cruise 1 s, decelerate 1 s: 3 s.
        let tr = time_parameterize(&[vec![0.0], vec![2.0]], &[1.0], &[1.0]).unwrap();
        assert!((tr.duration() - 3.0).abs() < 1e-12);
        assert_eq!(tr.points.len(), 4);
        assert!(
            (tr.points[1].q[0] - 0.5).abs() < 1e-12 && (tr.points[1].qd[0] - 1.0).abs() < 1e-12
        );
        // Triangle: 0.5 rad at v = 1, a = 1: 2·sqrt(0.5) s.
        let tr = time_parameterize(&[vec![0.0], vec![0.5]], &[1.0], &[1.0]).unwrap();
        assert!((tr.duration() - 2.0 * 0.5f64.sqrt()).abs() < 1e-12);
        assert_eq!(tr.points.last().unwrap().q, vec![0.5]);
    }

    #[test]
    fn limits_hold_for_every_joint() {
        let path = vec![
            vec![0.0, 0.0, 0.0],
            vec![1.0, -2.0, 0.1],
            vec![1.0, -2.0, 0.1],
            vec![0.5, 0.0, 3.0],
        ];
        let v = [1.0, 0.5, 2.0];
        let a = [2.0, 1.0, 4.0];
        let tr = time_parameterize(&path, &v, &a).unwrap();
        assert!(time_parameterize(&path, &[1.0, f64::INFINITY, 1.0], &a).is_err());
        assert!(time_parameterize(&path, &v, &[1.0, 0.0, 1.0]).is_err());
        assert!(time_parameterize(&path, &v[..2], &a).is_err());
        assert_eq!(tr.points.first().unwrap().q, path[0]);
        assert_eq!(tr.points.last().unwrap().q, path[3]);
        for w in tr.points.windows(2) {
            let dt = w[1].t - w[0].t;
            assert!(dt > 0.0);
            for i in 0..3 {
                assert!(w[1].qd[i].abs() <= v[i] + 1e-9);
                assert!(((w[1].qd[i] - w[0].qd[i]) / dt).abs() <= a[i] + 1e-9);
            }
        }
    }
}
