//! The PRM family: roadmaps identical across thread counts, one roadmap for
//! many queries, save/load, lazy PRM's edge removal, valid paths.

use std::time::Duration;

use armplan::collision::MotionChecker;
use armplan::path::first_invalid_segment;
use armplan::planners::prm::{star_k, Connection, EdgeState, Roadmap, RoadmapSettings};
use armplan::planners::{planner_by_name, Problem, Stop};
use armplan::scene::{Setup, SetupOptions};
use armplan::space::JointSpace;
use armplan::Error;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn setup(name: &str) -> Setup {
    Setup::load(
        format!("{ROOT}/scenes/{name}.toml"),
        &SetupOptions::default(),
    )
    .unwrap()
}

fn settings(nodes: usize, lazy: bool, seed: u64) -> RoadmapSettings {
    RoadmapSettings {
        nodes,
        connection: Connection::Nearest(10),
        lazy,
        seed,
    }
}

#[cfg(feature = "parallel")]
#[test]
fn roadmap_is_identical_whatever_the_thread_count() {
    let s = setup("panda_shelf");
    let space = JointSpace::of_robot(&s.robot);
    for (lazy, connection) in [
        (false, Connection::Nearest(10)),
        (false, Connection::Star),
        (true, Connection::Nearest(10)),
    ] {
        let st = RoadmapSettings {
            nodes: 400,
            connection,
            lazy,
            seed: 42,
        };
        let build = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| Roadmap::build_with(&space, &s.checker, &st).unwrap())
        };
        let one = build(1);
        let two = build(2);
        assert_eq!(one.len(), 400);
        assert!(one.edge_count() > 400, "{}", one.edge_count());
        assert_eq!(one.nodes(), two.nodes(), "{connection:?} lazy {lazy}");
        assert_eq!(one.edges(), two.edges(), "{connection:?} lazy {lazy}");
        assert_eq!(one.attempts(), two.attempts());
        // A different seed gives a different roadmap.
        let other =
            Roadmap::build_with(&space, &s.checker, &RoadmapSettings { seed: 43, ..st }).unwrap();
        assert_ne!(one.nodes(), other.nodes());
    }
}

#[test]
fn roadmap_edges_are_valid_and_k_nearest() {
    let s = setup("panda_narrow");
    let space = JointSpace::of_robot(&s.robot);
    let r = Roadmap::build(&space, &s.checker, 300, 3).unwrap();
    assert_eq!(r.len(), 300);
    for (a, b, st) in r.edges() {
        assert!(a < b);
        assert_eq!(st, EdgeState::Valid);
        let qa: Vec<f64> = r.node(a as usize).iter().map(|&v| v as f64).collect();
        let qb: Vec<f64> = r.node(b as usize).iter().map(|&v| v as f64).collect();
        assert!(s.checker.is_motion_valid(&qa, &qb));
    }
    // No node has more than k = 10 edges it chose, plus those that chose it;
    // on average at most 2k.
    assert!(r.edge_count() <= 300 * 10);
    assert_eq!(star_k(1000, 7), 22);
}

#[test]
fn one_roadmap_answers_many_queries() {
    let s = setup("panda_narrow");
    let space = JointSpace::of_robot(&s.robot);
    let mut r = Roadmap::build(&space, &s.checker, 800, 1).unwrap();
    let (nodes, edges) = (r.nodes().to_vec(), r.edges());
    let table = setup("panda_table");
    let mut queries: Vec<(Vec<f64>, Vec<f64>)> = s
        .scene
        .queries
        .iter()
        .map(|q| (q.start.clone(), q.goal.clone()))
        .collect();
    // Reversed queries, and between the two queries' starts and goals.
    let rev: Vec<_> = queries
        .iter()
        .map(|(a, b)| (b.clone(), a.clone()))
        .collect();
    queries.extend(rev);
    // Table queries in the narrow scene's robot (same Panda, other obstacles).
    for q in &table.scene.queries {
        if s.checker.is_valid_f64(&q.start) && s.checker.is_valid_f64(&q.goal) {
            queries.push((q.start.clone(), q.goal.clone()));
        }
    }
    let mut longest: Vec<Vec<f64>> = Vec::new();
    for (start, goal) in &queries {
        let path = r
            .query(&s.checker, start, goal)
            .unwrap()
            .expect("the roadmap connects the table queries");
        if path.len() > longest.len() {
            longest = path.clone();
        }
        assert_eq!(path.first(), Some(start));
        assert_eq!(path.last(), Some(goal));
        assert_eq!(first_invalid_segment(&s.checker, &path), None);
    }
    // Between two roadmap nodes on a found path: solved, no longer than the
    // stretch of that path between them (A* is optimal on the roadmap).
    let path = longest;
    assert!(path.len() >= 4, "{}", path.len());
    let (a, b) = (&path[1], &path[path.len() - 2]);
    let sub = r.query(&s.checker, a, b).unwrap().expect("connected");
    let along = armplan::path::path_length(&space, &path[1..path.len() - 1]);
    assert!(armplan::path::path_length(&space, &sub) <= along + 1e-4);
    // An eager roadmap is not changed by queries.
    assert_eq!(r.nodes(), &nodes[..]);
    assert_eq!(r.edges(), edges);
    // Bad queries are errors, not panics.
    let q0 = &table.scene.queries[0];
    assert!(matches!(
        r.query(&s.checker, &q0.start[..3], &q0.goal),
        Err(Error::WrongJointCount { .. })
    ));
    let mut nan = q0.start.clone();
    nan[0] = f64::NAN;
    assert!(r.query(&s.checker, &nan, &q0.goal).is_err());
}

#[test]
fn save_and_load_round_trip() {
    let s = setup("panda_table");
    let space = JointSpace::of_robot(&s.robot);
    let dir = std::env::temp_dir().join(format!("armplan-prm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for lazy in [false, true] {
        let mut r = Roadmap::build_with(&space, &s.checker, &settings(250, lazy, 9)).unwrap();
        let file = dir.join(format!("roadmap-{lazy}.json"));
        r.save(&file).unwrap();
        let mut back = Roadmap::load(&file).unwrap();
        assert_eq!(back.nodes(), r.nodes());
        assert_eq!(back.edges(), r.edges());
        assert_eq!(back.attempts(), r.attempts());
        assert_eq!(back.is_lazy(), lazy);
        let q = &s.scene.queries[0];
        let a = r.query(&s.checker, &q.start, &q.goal).unwrap();
        let b = back.query(&s.checker, &q.start, &q.goal).unwrap();
        assert!(a.is_some());
        assert_eq!(a, b);
        // A loaded roadmap grows like the original.
        let stop = Stop::never();
        r.grow(&s.checker, 50, &stop);
        back.grow(&s.checker, 50, &stop);
        assert_eq!(back.nodes(), r.nodes());
        assert_eq!(back.edges(), r.edges());
    }
    // Malformed files are format errors naming the file.
    let bad = dir.join("bad.json");
    for text in [
        "{",
        r#"{"format":"other","version":1}"#,
        &Roadmap::build(&space, &s.checker, 5, 1)
            .unwrap()
            .to_json()
            .replace("\"edges\":[", "\"edges\":[[3,99,true],"),
    ] {
        std::fs::write(&bad, text).unwrap();
        match Roadmap::load(&bad) {
            Err(Error::Format { file, .. }) => assert!(file.ends_with("bad.json")),
            other => panic!("{other:?}"),
        }
    }
    assert!(matches!(
        Roadmap::load(dir.join("missing.json")),
        Err(Error::Io { .. })
    ));
    // Saving follows the one rule for output files: a directory target is
    // refused and leaves nothing behind.
    let r = Roadmap::build(&space, &s.checker, 5, 1).unwrap();
    let before = std::fs::read_dir(&dir).unwrap().count();
    let err = r.save(&dir).unwrap_err().to_string();
    assert!(err.contains("is a directory"), "{err}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), before);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn lazy_prm_removes_invalid_edges() {
    let s = setup("panda_narrow");
    let space = JointSpace::of_robot(&s.robot);
    let q = &s.scene.queries[0];
    let mut total_removed = 0;
    for seed in 0..4 {
        let mut r = Roadmap::build_with(&space, &s.checker, &settings(500, true, seed)).unwrap();
        let before = r.edges();
        assert!(before.iter().all(|e| e.2 == EdgeState::Unchecked));
        let Some(path) = r.query(&s.checker, &q.start, &q.goal).unwrap() else {
            continue;
        };
        assert_eq!(first_invalid_segment(&s.checker, &path), None);
        let after = r.edges();
        let removed: Vec<_> = before
            .iter()
            .filter(|e| !after.iter().any(|f| (f.0, f.1) == (e.0, e.1)))
            .collect();
        total_removed += removed.len();
        let to64 = |i: u32| -> Vec<f64> { r.node(i as usize).iter().map(|&v| v as f64).collect() };
        for e in &removed {
            assert!(!s.checker.is_motion_valid(&to64(e.0), &to64(e.1)), "{e:?}");
        }
        let checked: Vec<_> = after.iter().filter(|e| e.2 == EdgeState::Valid).collect();
        assert!(!checked.is_empty());
        for e in &checked {
            assert!(s.checker.is_motion_valid(&to64(e.0), &to64(e.1)), "{e:?}");
        }
        // Only edges the searches used were checked.
        assert_eq!(removed.len() + after.len(), before.len());
        assert!(checked.len() < before.len() / 4);
        // A second query reuses what the first learned.
        let again = r.query(&s.checker, &q.start, &q.goal).unwrap();
        assert_eq!(again, Some(path));
    }
    assert!(
        total_removed > 0,
        "some shortest paths through the narrow scene are blocked"
    );
}

#[test]
fn prm_planners_give_valid_paths_on_every_scene() {
    for scene in [
        "panda_table",
        "panda_shelf",
        "panda_narrow",
        "ur5_table",
        "ur5_shelf",
        "ur5_narrow",
    ] {
        let s = setup(scene);
        for q in &s.scene.queries {
            for planner in ["prm", "prm-star", "lazy-prm"] {
                for seed in 0..3 {
                    let problem = Problem::new(s.checker.clone(), q.start.clone(), q.goal.clone());
                    let sol = planner_by_name(planner, seed)
                        .unwrap()
                        .solve(&problem, &Stop::after(Duration::from_secs(5)))
                        .unwrap();
                    assert!(sol.is_exact());
                    let path = sol.path.expect("solved");
                    assert_eq!(path.first(), Some(&q.start));
                    assert_eq!(path.last(), Some(&q.goal));
                    assert_eq!(
                        first_invalid_segment(&s.checker, &path),
                        None,
                        "{scene} {planner} {seed}"
                    );
                    assert!(sol.stats.nodes >= 2);
                    if sol.stats.nodes > 2 {
                        // A roadmap was grown: its workers' checks are counted.
                        assert!(sol.stats.iterations >= sol.stats.nodes - 2);
                        assert!(sol.stats.validity_checks >= sol.stats.nodes - 2);
                        assert!(sol.stats.motion_checks > 0);
                    }
                }
            }
        }
    }
}
