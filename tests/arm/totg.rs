//! Time-optimal trajectories (`armplan::path::Totg`): at every 1 ms sample
//! the velocity and (finite-difference) acceleration limits hold, the path
//! stays within the deviation bound of the waypoints' polyline, the ends are
//! at rest at the first and last waypoint, and it is never slower than the
//! rest-to-rest trapezoids.

use armplan::path::{time_parameterize, BlendedPath, Totg, TotgSettings, Trajectory};
use rand::RngExt;

use crate::common::rng;

/// Distance from `p` to the polyline through `pts`.
fn polyline_distance(pts: &[Vec<f64>], p: &[f64]) -> f64 {
    let mut best = f64::INFINITY;
    for w in pts.windows(2) {
        let d: Vec<f64> = w[1].iter().zip(&w[0]).map(|(b, a)| b - a).collect();
        let dd: f64 = d.iter().map(|v| v * v).sum();
        let t = if dd > 0.0 {
            (p.iter()
                .zip(&w[0])
                .zip(&d)
                .map(|((x, a), e)| (x - a) * e)
                .sum::<f64>()
                / dd)
                .clamp(0.0, 1.0)
        } else {
            0.0
        };
        let dist: f64 = p
            .iter()
            .zip(&w[0])
            .zip(&d)
            .map(|((x, a), e)| (x - a - t * e).powi(2))
            .sum::<f64>()
            .sqrt();
        best = best.min(dist);
    }
    best
}

/// Every property of the module docs on one sampled trajectory.
#[allow(clippy::needless_range_loop)] // joint i of several vectors at once
fn check(traj: &Trajectory, path: &[Vec<f64>], v: &[f64], a: &[f64], dev: f64, dt: f64) {
    let pts = &traj.points;
    let n = v.len();
    assert_eq!(pts[0].q, path[0]);
    assert_eq!(pts.last().unwrap().q, *path.last().unwrap());
    assert!(pts[0]
        .qd
        .iter()
        .chain(&pts.last().unwrap().qd)
        .all(|x| x.abs() < 1e-9));
    for (j, p) in pts.iter().enumerate() {
        for i in 0..n {
            assert!(
                p.qd[i].abs() <= v[i] * (1.0 + 1e-6),
                "qd[{i}] = {} at {j}",
                p.qd[i]
            );
            assert!(
                p.qdd[i].abs() <= a[i] * (1.0 + 1e-3),
                "qdd[{i}] = {} at {j}",
                p.qdd[i]
            );
        }
        let d = polyline_distance(path, &p.q);
        assert!(d <= dev + 1e-9, "deviation {d} at sample {j}");
    }
    for w in pts.windows(2) {
        let h = w[1].t - w[0].t;
        assert!(h > 0.0 && h <= dt * (1.0 + 1e-9));
        for i in 0..n {
            let vel = (w[1].q[i] - w[0].q[i]) / h;
            assert!(
                vel.abs() <= v[i] * (1.0 + 1e-6),
                "finite-difference velocity {vel} of joint {i}"
            );
            let acc = (w[1].qd[i] - w[0].qd[i]) / h;
            assert!(
                acc.abs() <= a[i] * (1.0 + 1e-3),
                "finite-difference acceleration {acc} of joint {i} at t = {}",
                w[0].t
            );
        }
    }
    for w in pts.windows(3) {
        let h = w[1].t - w[0].t;
        if (w[2].t - w[1].t - h).abs() > 1e-12 {
            continue; // the last, shorter step
        }
        for i in 0..n {
            let acc = (w[2].q[i] - 2.0 * w[1].q[i] + w[0].q[i]) / (h * h);
            assert!(
                acc.abs() <= a[i] * (1.0 + 1e-3),
                "second difference {acc} of joint {i}"
            );
        }
    }
}

#[test]
fn random_paths_respect_limits_deviation_and_beat_the_trapezoids() {
    let mut r = rng(16);
    let (mut blended_faster, mut blended_cases) = (0, 0);
    for case in 0..40 {
        let n = r.random_range(2..8usize);
        let m = r.random_range(2..9usize);
        let path: Vec<Vec<f64>> = (0..m)
            .map(|_| (0..n).map(|_| r.random_range(-2.0..2.0)).collect())
            .collect();
        let v: Vec<f64> = (0..n).map(|_| r.random_range(0.5..3.0)).collect();
        let a: Vec<f64> = (0..n).map(|_| r.random_range(0.5..10.0)).collect();
        let dev = [0.0, 0.01, 0.1, 0.5][case % 4];
        let settings = TotgSettings {
            max_deviation: dev,
            ..Default::default()
        };
        let totg = Totg::best(&path, |_| dev, &v, &a, &settings).unwrap();
        let traj = totg.sample(1e-3).unwrap();
        check(&traj, &path, &v, &a, dev, 1e-3);
        let trap = time_parameterize(&path, &v, &a).unwrap().duration();
        // The grid puts switching instants on nodes: up to ~1e-6 slower
        // than the exact bang-bang profile on an unblended path.
        assert!(
            totg.duration() <= trap * (1.0 + 1e-5),
            "case {case}: TOTG {} s > trapezoids {trap} s",
            totg.duration()
        );
        if dev > 0.0 && m > 2 {
            blended_faster += (totg.duration() < trap * (1.0 - 1e-3)) as usize;
            blended_cases += 1;
        }
    }
    // Blends pay on most paths (not on every one: see `Totg::best`).
    assert!(
        blended_faster * 2 > blended_cases,
        "{blended_faster}/{blended_cases}"
    );
}

#[test]
fn one_straight_segment_is_the_trapezoid() {
    // 2 rad at v = 1, a = 1: 3 s; a triangle for 0.5 rad: 2·sqrt(0.5) s.
    for (len, want) in [(2.0, 3.0), (0.5, 2.0 * 0.5f64.sqrt())] {
        let path = vec![vec![0.0, 0.0], vec![len, 0.5 * len]];
        let totg = Totg::new(
            BlendedPath::new(&path, |_| 0.1).unwrap(),
            &[1.0, 1.0],
            &[1.0, 1.0],
            &TotgSettings::default(),
        )
        .unwrap();
        assert!(
            (totg.duration() - want).abs() < 1e-3 * want,
            "{} vs {want}",
            totg.duration()
        );
        let mid = totg.state(0.5 * want);
        assert!((mid.0[0] - 0.5 * len).abs() < 1e-3);
    }
}

#[test]
fn without_blends_the_robot_stops_at_each_corner() {
    let path = vec![vec![0.0, 0.0], vec![1.0, 0.0], vec![1.0, 1.0]];
    let totg = Totg::new(
        BlendedPath::new(&path, |_| 0.0).unwrap(),
        &[1.0, 1.0],
        &[1.0, 1.0],
        &TotgSettings::default(),
    )
    .unwrap();
    // Two rest-to-rest triangles of 1 rad: 2 s each.
    assert!((totg.duration() - 4.0).abs() < 1e-3, "{}", totg.duration());
    let (q, qd, _) = totg.state(2.0);
    assert!((q[0] - 1.0).abs() < 1e-4 && q[1].abs() < 1e-4, "{q:?}");
    assert!(qd.iter().all(|v| v.abs() < 1e-2), "{qd:?}");
    // Turning back: no arc either, even with a deviation allowed.
    let back = vec![vec![0.0], vec![1.0], vec![0.5]];
    let totg = Totg::new(
        BlendedPath::new(&back, |_| 0.3).unwrap(),
        &[1.0],
        &[1.0],
        &TotgSettings::default(),
    )
    .unwrap();
    let traj = totg.sample(1e-3).unwrap();
    check(&traj, &back, &[1.0], &[1.0], 0.0, 1e-3);
    assert!(traj.points.iter().any(|p| (p.q[0] - 1.0).abs() < 1e-6));
}

#[test]
fn bad_limits_and_periods_are_errors() {
    let path = vec![vec![0.0, 0.0], vec![1.0, 1.0]];
    let p = || BlendedPath::new(&path, |_| 0.1).unwrap();
    let s = TotgSettings::default();
    assert!(Totg::new(p(), &[1.0], &[1.0, 1.0], &s).is_err());
    assert!(Totg::new(p(), &[1.0, f64::INFINITY], &[1.0, 1.0], &s).is_err());
    assert!(Totg::new(p(), &[1.0, 1.0], &[1.0, 0.0], &s).is_err());
    assert!(Totg::new(
        p(),
        &[1.0, 1.0],
        &[1.0, 1.0],
        &TotgSettings {
            line_step: 0.0,
            ..s
        }
    )
    .is_err());
    assert!(BlendedPath::new(&[vec![0.0], vec![f64::NAN]], |_| 0.1).is_err());
    assert!(BlendedPath::new(&[vec![0.0], vec![1.0, 2.0]], |_| 0.1).is_err());
    let t = Totg::new(p(), &[1.0, 1.0], &[1.0, 1.0], &s).unwrap();
    assert!(t.sample(0.0).is_err() && t.sample(f64::NAN).is_err());
    // A single waypoint: a trajectory of one point at rest.
    let one = Totg::new(
        BlendedPath::new(&[vec![0.3, 0.1]], |_| 0.1).unwrap(),
        &[1.0, 1.0],
        &[1.0, 1.0],
        &s,
    )
    .unwrap();
    assert_eq!(one.duration(), 0.0);
    assert_eq!(one.sample(0.01).unwrap().points.len(), 1);
}

#[test]
fn resampled_trapezoids_keep_their_limits() {
    let path = vec![
        vec![0.0, 0.0, 0.0],
        vec![1.0, -2.0, 0.1],
        vec![0.5, 0.0, 3.0],
    ];
    let (v, a) = ([1.0, 0.5, 2.0], [2.0, 1.0, 4.0]);
    let trap = time_parameterize(&path, &v, &a).unwrap();
    let tr = trap.resample(1e-3).unwrap();
    assert!((tr.duration() - trap.duration()).abs() < 1e-12);
    check(&tr, &path, &v, &a, 0.0, 1e-3);
}

#[test]
#[allow(clippy::needless_range_loop)] // joint i of several vectors at once
fn jerk_limited_profiles_respect_all_three_limits() {
    use armplan::path::JerkLimited;
    let mut r = rng(17);
    for case in 0..30 {
        let n = r.random_range(1..7usize);
        let m = r.random_range(2..6usize);
        let mut path: Vec<Vec<f64>> = (0..m)
            .map(|_| (0..n).map(|_| r.random_range(-2.0..2.0)).collect())
            .collect();
        if case % 5 == 0 {
            // Short segments: no cruise, no constant acceleration.
            path = vec![vec![0.0; n], vec![1e-3; n], vec![0.05; n]];
        }
        let v: Vec<f64> = (0..n).map(|_| r.random_range(0.5..3.0)).collect();
        let a: Vec<f64> = (0..n).map(|_| r.random_range(0.5..10.0)).collect();
        let j: Vec<f64> = (0..n).map(|_| r.random_range(1.0..100.0)).collect();
        let jl = JerkLimited::new(&path, &v, &a, &j).unwrap();
        let dt = 1e-3;
        let traj = jl.sample(dt).unwrap();
        check(&traj, &path, &v, &a, 0.0, dt);
        // Exact jerk at every sample, and by differences of the accelerations.
        let mut t = 0.0;
        while t <= jl.duration() {
            let [_, _, _, jerk] = jl.state(t);
            for i in 0..n {
                assert!(
                    jerk[i].abs() <= j[i] * (1.0 + 1e-9),
                    "jerk {} > {}",
                    jerk[i],
                    j[i]
                );
            }
            t += dt;
        }
        for w in traj.points.windows(2) {
            let h = w[1].t - w[0].t;
            for i in 0..n {
                let fd = (w[1].qdd[i] - w[0].qdd[i]) / h;
                assert!(
                    fd.abs() <= j[i] * (1.0 + 1e-3),
                    "case {case}: finite-difference jerk {fd} > {}",
                    j[i]
                );
            }
        }
        // Slower than the trapezoids (jerk costs time), never faster.
        let trap = time_parameterize(&path, &v, &a).unwrap().duration();
        assert!(jl.duration() >= trap * (1.0 - 1e-9), "case {case}");
    }
    // Known answer: 1 rad, v = a = j = 1: T_j = 1, T_a = 2, T_v = 1 - 2 < 0, so no cruise;
    // L = 1 < 2a³/j² = 2: T_j = (1/2)^(1/3), duration 4·T_j.
    let jl = JerkLimited::new(&[vec![0.0], vec![1.0]], &[1.0], &[1.0], &[1.0]).unwrap();
    assert!((jl.duration() - 4.0 * 0.5f64.cbrt()).abs() < 1e-12);
    assert!((jl.state(jl.duration() / 2.0)[0][0] - 0.5).abs() < 1e-12);
    // Long: 10 rad, v = 1, a = 1, j = 1: T_j = 1, T_a = 2, T_v = 8: 12 s.
    let jl = JerkLimited::new(&[vec![0.0], vec![10.0]], &[1.0], &[1.0], &[1.0]).unwrap();
    assert!((jl.duration() - 12.0).abs() < 1e-12);
    assert!(JerkLimited::new(&[vec![0.0], vec![1.0]], &[1.0], &[1.0], &[0.0]).is_err());
}
