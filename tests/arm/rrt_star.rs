//! RRT*: anytime cost history, deadline, determinism, valid paths.

use std::time::{Duration, Instant};

use armplan::path::{first_invalid_segment, path_length};
use armplan::planners::{NearSet, Planner, Problem, RrtStar, RrtStarSettings, Stop, Termination};
use armplan::scene::{Setup, SetupOptions};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The tests of this file run one at a time: the deadline test measures
/// milliseconds, which the others would steal on a small machine.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

fn narrow() -> (Setup, Problem) {
    let s = Setup::load(
        format!("{ROOT}/scenes/panda_narrow.toml"),
        &SetupOptions::default(),
    )
    .unwrap();
    let q = s.scene.queries[0].clone();
    let p = Problem::new(s.checker.clone(), q.start, q.goal);
    (s, p)
}

#[test]
fn cost_never_increases_and_the_path_is_the_best() {
    let _one = serial();
    let (s, problem) = narrow();
    for near in [NearSet::KNearest, NearSet::Radius] {
        let planner = RrtStar::new(RrtStarSettings {
            near,
            seed: 3,
            ..Default::default()
        });
        let sol = planner
            .solve(&problem, &Stop::after(Duration::from_millis(1500)))
            .unwrap();
        let path = sol.path.as_ref().expect("solved");
        assert_eq!(sol.termination, Termination::Exact);
        assert_eq!(path.first(), Some(&problem.start));
        assert_eq!(path.last(), Some(&problem.goal));
        assert_eq!(first_invalid_segment(&s.checker, path), None);
        let h = &sol.cost_history;
        assert!(h.len() >= 2, "{near:?}: refined at least once: {h:?}");
        for w in h.windows(2) {
            assert!(w[1].0 >= w[0].0, "time order");
            assert!(w[1].1 <= w[0].1, "{near:?}: cost went up: {h:?}");
        }
        let len = path_length(&problem.space, path);
        let last = h.last().unwrap().1;
        assert!((len - last).abs() < 1e-3 * last.max(1.0), "{len} vs {last}");
        assert!(last < h[0].1, "{near:?}: improved");
    }
}

#[test]
fn stops_at_the_deadline() {
    let _one = serial();
    let (_, problem) = narrow();
    for limit_ms in [50u64, 300] {
        let limit = Duration::from_millis(limit_ms);
        let t = Instant::now();
        let sol = RrtStar::default()
            .solve(&problem, &Stop::after(limit))
            .unwrap();
        // Loose on purpose: "stops at the deadline", not a timing figure
        // (CI machines are shared).
        let late = t.elapsed().as_secs_f64() - limit.as_secs_f64();
        assert!(
            (-0.005..=0.05).contains(&late),
            "{limit_ms} ms: {late} s off"
        );
        if sol.path.is_some() {
            assert_eq!(sol.termination, Termination::Exact);
        }
    }
}

#[test]
fn same_seed_same_path() {
    let _one = serial();
    let (_, problem) = narrow();
    let run = |seed| {
        RrtStar::new(RrtStarSettings {
            seed,
            ..Default::default()
        })
        .solve(&problem, &Stop::iterations(2500))
        .unwrap()
    };
    let (a, b) = (run(11), run(11));
    assert!(a.path.is_some());
    assert_eq!(a.path, b.path);
    assert_eq!(a.stats.iterations, 2500);
    assert_ne!(a.path, run(12).path);
}
