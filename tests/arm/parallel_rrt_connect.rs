//! Parallel RRT-Connect: the same answer on any number of threads, and
//! RRT-Connect's own answer with one search.

use std::time::Duration;

use armplan::path::first_invalid_segment;
use armplan::planners::{
    ParallelRrtConnect, ParallelRrtConnectSettings, Planner, Problem, RrtConnect,
    RrtConnectSettings, Stop, Termination,
};
use armplan::scene::{Setup, SetupOptions};

fn narrow() -> (Setup, Problem) {
    let s = Setup::load(
        format!("{}/scenes/panda_narrow.toml", env!("CARGO_MANIFEST_DIR")),
        &SetupOptions::default(),
    )
    .unwrap();
    let q = s.scene.queries[0].clone();
    let p = Problem::new(s.checker.clone(), q.start, q.goal);
    (s, p)
}

#[cfg(feature = "parallel")]
#[test]
fn same_answer_whatever_the_thread_count() {
    let (s, problem) = narrow();
    for seed in 0..10 {
        let planner = ParallelRrtConnect::new(ParallelRrtConnectSettings {
            instances: Some(3),
            seed,
            solo: 0,
            round: 8,
            ..Default::default()
        });
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| {
                    planner
                        .solve(&problem, &Stop::after(Duration::from_secs(10)))
                        .unwrap()
                })
        };
        let (a, b) = (run(1), run(2));
        assert_eq!(a.termination, Termination::Exact);
        assert_eq!(a.path, b.path, "seed {seed}");
        let path = a.path.unwrap();
        assert_eq!(path.first(), Some(&problem.start));
        assert_eq!(path.last(), Some(&problem.goal));
        assert_eq!(first_invalid_segment(&s.checker, &path), None);
    }
}

#[test]
fn one_search_is_rrt_connect() {
    let (_, problem) = narrow();
    for seed in 0..5 {
        let stop = || Stop::after(Duration::from_secs(10));
        let single = RrtConnect::new(RrtConnectSettings {
            seed,
            ..Default::default()
        })
        .solve(&problem, &stop())
        .unwrap();
        let parallel = ParallelRrtConnect::new(ParallelRrtConnectSettings {
            instances: Some(1),
            seed,
            ..Default::default()
        })
        .solve(&problem, &stop())
        .unwrap();
        assert!(single.path.is_some());
        assert_eq!(single.path, parallel.path, "seed {seed}");
        assert_eq!(single.stats.iterations, parallel.stats.iterations);
    }
}
