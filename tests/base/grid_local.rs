//! The local grid planners: potential field against the navigation
//! function, the Bug family on a simulated range sensor, real-time search
//! (LRTA*, RTAA*) and reaction–diffusion — known answers on hand-built maps
//! and their termination and convergence properties.

use armplan::grid::{
    potential_descent, Escape, GridAlgorithm, GridSearch, GridSettings, LocalSettings,
    OccupancyGrid, Outcome,
};
use armplan::Error;

/// A cup open toward the start (x = 1) with its back wall at x = 10; the
/// goal is behind it.
pub const CUP: &str = "...............\n\
                       ...............\n\
                       .......####....\n\
                       ..........#....\n\
                       ..........#....\n\
                       ..........#....\n\
                       .......####....\n\
                       ...............\n\
                       ...............\n";

/// A `w × h` grid whose cells are blocked with probability `p`, and its
/// free cells in row-major order.
fn random_map(
    rng: &mut impl rand::RngExt,
    w: usize,
    h: usize,
    p: f64,
) -> (OccupancyGrid, Vec<(usize, usize)>) {
    let cells = (0..w * h)
        .map(|_| {
            if rng.random_bool(p) {
                armplan::grid::CellState::Occupied
            } else {
                armplan::grid::CellState::Free
            }
        })
        .collect();
    let g = OccupancyGrid::from_cells(w, h, cells).unwrap();
    let free = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| g.is_free(x, y))
        .collect();
    (g, free)
}

fn grid(text: &str) -> OccupancyGrid {
    OccupancyGrid::from_ascii_str(text, "<test>").unwrap()
}

#[test]
fn potential_field_stuck_in_the_cup_navigation_function_not() {
    let g = grid(CUP);
    let s = GridSettings::default();
    // Attraction only: straight along row 4 to the cell before the back
    // wall, (9, 4); each neighbour there is farther from (13, 4) than its 4.
    let attract = LocalSettings {
        repulsive_gain: 0.0,
        ..LocalSettings::default()
    };
    let run = potential_descent(&g, (1, 4), (13, 4), &s, &attract).unwrap();
    assert_eq!(run.outcome, Outcome::Stuck { at: (9, 4) });
    assert_eq!(run.path.cells.len(), 9);
    assert_eq!(run.path.length, 8.0);
    assert_eq!(run.outcome.to_string(), "stuck (local minimum at 9,4)");
    // With the walls' repulsion it stops earlier, still inside the cup, on
    // the axis of symmetry.
    let run = potential_descent(&g, (1, 4), (13, 4), &s, &LocalSettings::default()).unwrap();
    match run.outcome {
        Outcome::Stuck { at } => assert!((7..=9).contains(&at.0) && at.1 == 4, "{at:?}"),
        o => panic!("{o:?}"),
    }
    // The navigation function reaches the goal, by an optimal path.
    let ls = LocalSettings::default();
    let nav = GridAlgorithm::Nav
        .run_local(&g, (1, 4), (13, 4), &s, &ls)
        .unwrap();
    assert_eq!(nav.outcome, Outcome::Reached);
    let opt = GridSearch::new()
        .search(GridAlgorithm::Astar, &g, (1, 4), (13, 4), &s)
        .unwrap();
    assert!((nav.path.length - opt.length).abs() < 1e-9);
    // Through `run`, the local minimum is an error naming the planner.
    let e = GridAlgorithm::Potential
        .run(&mut GridSearch::new(), &g, (1, 4), (13, 4), &s, None)
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::NotReached {
                algorithm: "potential",
                ..
            }
        ),
        "{e}"
    );
}

/// Every move of a walk is one legal 8-connected step between free cells.
fn legal_walk(g: &OccupancyGrid, cells: &[(usize, usize)]) {
    for w in cells.windows(2) {
        let (dx, dy) = (w[1].0.abs_diff(w[0].0), w[1].1.abs_diff(w[0].1));
        assert!(
            dx <= 1 && dy <= 1 && dx + dy > 0,
            "{:?} -> {:?}",
            w[0],
            w[1]
        );
        assert!(g.is_free(w[1].0, w[1].1), "{:?}", w[1]);
    }
}

#[test]
fn potential_field_escapes_the_cup() {
    let g = grid(CUP);
    let s = GridSettings::default();
    let attract = |escape| LocalSettings {
        repulsive_gain: 0.0,
        escape,
        ..LocalSettings::default()
    };
    // Finishing on the navigation function: from the minimum (9, 4), by
    // the wavefront, to the goal.
    let run = potential_descent(&g, (1, 4), (13, 4), &s, &attract(Escape::Navigation)).unwrap();
    assert_eq!(run.outcome, Outcome::Reached);
    assert_eq!(run.escapes, [(9, 4)]);
    assert_eq!(run.path.cells[8], (9, 4));
    assert_eq!(run.path.cells.last(), Some(&(13, 4)));
    legal_walk(&g, &run.path.cells);
    // Random walks: the same seed, the same walk; the goal reached after
    // at least one escape from the cup's minimum.
    let walk = Escape::RandomWalk {
        steps: 20,
        tries: 200,
        seed: 7,
    };
    let a = potential_descent(&g, (1, 4), (13, 4), &s, &attract(walk)).unwrap();
    let b = potential_descent(&g, (1, 4), (13, 4), &s, &attract(walk)).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.outcome, Outcome::Reached, "{:?}", a.escapes);
    assert_eq!(a.escapes[0], (9, 4));
    legal_walk(&g, &a.path.cells);
    // No tries left: stuck where the last walk ended up.
    let none = Escape::RandomWalk {
        steps: 1,
        tries: 0,
        seed: 7,
    };
    let run = potential_descent(&g, (1, 4), (13, 4), &s, &attract(none)).unwrap();
    assert_eq!(run.outcome, Outcome::Stuck { at: (9, 4) });
    // A walk of no moves is refused.
    let zero = Escape::RandomWalk {
        steps: 0,
        tries: 5,
        seed: 7,
    };
    assert!(matches!(
        potential_descent(&g, (1, 4), (13, 4), &s, &attract(zero)),
        Err(Error::InvalidArgument { .. })
    ));
    // An enclosed goal: the navigation function says unreachable.
    let boxed = grid(".......\n..###..\n..#.#..\n..###..\n.......\n");
    let run = potential_descent(&boxed, (0, 2), (3, 2), &s, &attract(Escape::Navigation));
    match run {
        Ok(r) => assert!(
            matches!(r.outcome, Outcome::Unreachable { .. }),
            "{:?}",
            r.outcome
        ),
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn potential_field_reaches_on_an_open_map() {
    // No obstacles: every step goes to the neighbour nearest the goal, a
    // diagonal while both offsets remain, so the walk is octile-optimal.
    let g = OccupancyGrid::new(10, 10).unwrap();
    let run = potential_descent(
        &g,
        (0, 0),
        (9, 5),
        &GridSettings::default(),
        &LocalSettings::default(),
    )
    .unwrap();
    assert_eq!(run.outcome, Outcome::Reached);
    assert!((run.path.length - (4.0 + 5.0 * 2f64.sqrt())).abs() < 1e-9);
    // Bad settings are refused.
    let bad = LocalSettings {
        influence: -1.0,
        ..LocalSettings::default()
    };
    let e = potential_descent(&g, (0, 0), (9, 5), &GridSettings::default(), &bad).unwrap_err();
    assert!(e.to_string().contains("influence"), "{e}");
}

/// A wall three cells high between start (0, 2) and goal (8, 2).
const WALL: &str = ".........\n\
                    ....#....\n\
                    ....#....\n\
                    ....#....\n\
                    .........\n";

/// A closed box whose inside is an E-shaped pocket; the goal (8, 4) is in it.
const E_BOX: &str = "...............\n\
                     .#########.....\n\
                     .#.......#.....\n\
                     .#.#######.....\n\
                     .#.......#.....\n\
                     .#.#######.....\n\
                     .#.......#.....\n\
                     .#########.....\n\
                     ...............\n";

const MAZE: &str = "...........\n\
                    .#####.###.\n\
                    .#...#...#.\n\
                    .#.#.###.#.\n\
                    ...#.....#.\n\
                    ####.#####.\n\
                    .....#.....\n\
                    .###.#.###.\n\
                    ...#...#...\n";

const BUGS: [GridAlgorithm; 4] = [
    GridAlgorithm::Bug1,
    GridAlgorithm::Bug2,
    GridAlgorithm::DistBug,
    GridAlgorithm::Wander,
];

fn local(
    a: GridAlgorithm,
    g: &OccupancyGrid,
    s: (usize, usize),
    t: (usize, usize),
) -> armplan::grid::LocalRun {
    a.run_local(g, s, t, &GridSettings::default(), &LocalSettings::default())
        .unwrap()
}

#[test]
fn bug_family_known_walks_round_one_wall() {
    // Worked by hand (4-connected moves, wall on the left hand, headings
    // tried left, straight, right, back):
    // * Bug1: 3 steps to the hit (3,2); once round the wall, 12; back the
    //   shorter way (a tie: forward) to (5,2), the nearest cell, 6; 3 on: 24.
    // * Bug2: 3 to (3,2); down and round the wall's foot to the m-line at
    //   (5,2): (3,3) (3,4) (4,4) (5,4) (5,3) (5,2), 6; 3 on: 12.
    // * DistBug: at (4,4) the sensor sees the goal 4.47 away (range 5):
    //   leave; greedy (5,4) (6,4) (7,4) (7,3) (8,3) (8,2): 3 + 3 + 6 = 12.
    // * Wander: both avoidance angles equal, turn left (up), leave at (4,0)
    //   where the way is clear: 3 + 3 + 6 = 12.
    let g = grid(WALL);
    let want: [(f64, (usize, usize)); 4] = [
        (24.0, (5, 2)),
        (12.0, (5, 2)),
        (12.0, (4, 4)),
        (12.0, (4, 0)),
    ];
    for (a, (len, leave)) in BUGS.into_iter().zip(want) {
        let r = local(a, &g, (0, 2), (8, 2));
        assert_eq!(r.outcome, Outcome::Reached, "{a:?}");
        assert_eq!(r.path.length, len, "{a:?}: {:?}", r.path.cells);
        assert_eq!(r.hits, vec![(3, 2)], "{a:?}");
        assert_eq!(r.leaves, vec![leave], "{a:?}");
        // Every move is one 4-neighbour step.
        for w in r.path.cells.windows(2) {
            assert_eq!(w[0].0.abs_diff(w[1].0) + w[0].1.abs_diff(w[1].1), 1);
        }
    }
}

#[test]
fn goal_inside_the_e_box_is_unreachable_maze_is_reached() {
    let g = grid(E_BOX);
    for a in BUGS {
        let r = local(a, &g, (12, 4), (8, 4));
        assert!(
            matches!(r.outcome, Outcome::Unreachable { .. }),
            "{a:?}: {:?}",
            r.outcome
        );
        assert_eq!(r.hits.first(), Some(&(10, 4)), "{a:?}");
        let e = a
            .run(
                &mut GridSearch::new(),
                &g,
                (12, 4),
                (8, 4),
                &GridSettings::default(),
                None,
            )
            .unwrap_err();
        assert!(
            e.to_string()
                .ends_with("did not reach the goal: unreachable"),
            "{e}"
        );
    }
    let g = grid(MAZE);
    for a in [
        GridAlgorithm::Bug1,
        GridAlgorithm::Bug2,
        GridAlgorithm::DistBug,
    ] {
        for (s, t) in [((0, 0), (10, 8)), ((2, 2), (8, 8)), ((10, 8), (0, 8))] {
            let r = local(a, &g, s, t);
            assert_eq!(r.outcome, Outcome::Reached, "{a:?} {s:?} {t:?}");
            assert_eq!(r.path.cells.last(), Some(&t));
        }
    }
}

/// Whether `t` is reachable from `s` by 4-neighbour moves.
fn reachable4(g: &OccupancyGrid, s: (usize, usize), t: (usize, usize)) -> bool {
    let settings = GridSettings::with_connectivity(armplan::grid::Connectivity::Four);
    GridSearch::new()
        .search(GridAlgorithm::Bfs, g, s, t, &settings)
        .is_ok()
}

#[test]
fn bug1_bug2_distbug_terminate_with_the_right_answer_on_random_maps() {
    let mut rng = crate::common::rng(1997);
    use rand::RngExt;
    let mut counts = [0usize; 2];
    for _ in 0..300 {
        let (w, h) = (rng.random_range(3..14), rng.random_range(3..14));
        let (g, free) = random_map(&mut rng, w, h, 0.3);
        if free.len() < 2 {
            continue;
        }
        let s = free[rng.random_range(0..free.len())];
        let t = free[rng.random_range(0..free.len())];
        let want = reachable4(&g, s, t);
        counts[usize::from(want)] += 1;
        for a in [
            GridAlgorithm::Bug1,
            GridAlgorithm::Bug2,
            GridAlgorithm::DistBug,
        ] {
            let r = local(a, &g, s, t);
            let got = match r.outcome {
                Outcome::Reached => true,
                Outcome::Unreachable { .. } => false,
                o => panic!("{a:?} {g:?} {s:?} {t:?}: {o:?}"),
            };
            assert_eq!(
                got, want,
                "{a:?} on {g:?} from {s:?} to {t:?}: {:?}",
                r.outcome
            );
        }
    }
    assert!(counts[0] > 30 && counts[1] > 100, "{counts:?}");
}

#[test]
fn range_sensor_known_distances() {
    use armplan::grid::RangeSensor;
    let g = grid(WALL);
    let s = RangeSensor {
        range: 5.0,
        resolution_deg: 90.0,
    };
    // From (0,2) east: the wall's face x = 4 is 3.5 from the centre.
    assert_eq!(s.cast(&g, (0, 2), 0.0), 3.5);
    // West: the grid's edge, 0.5 away. North (y down the rows: −π/2) from
    // (4,0)... is the edge too; south from (4,4): 0.5.
    assert_eq!(s.cast(&g, (0, 2), std::f64::consts::PI), 0.5);
    assert_eq!(s.cast(&g, (4, 4), std::f64::consts::FRAC_PI_2), 0.5);
    // Up from (4,4): the wall's foot, 0.5 away; capped at the range on row 0.
    assert_eq!(s.cast(&g, (4, 4), -std::f64::consts::FRAC_PI_2), 0.5);
    assert_eq!(s.cast(&g, (0, 0), 0.0), 5.0);
    assert_eq!(s.scan(&g, (0, 2)).len(), 4);
    assert_eq!(s.toward(&g, (0, 0), (2, 0)), 2.0);
}

fn realtime(
    a: GridAlgorithm,
    g: &OccupancyGrid,
    s: (usize, usize),
    t: (usize, usize),
    lookahead: usize,
    trials: usize,
) -> armplan::grid::LocalRun {
    let ls = LocalSettings {
        lookahead,
        trials,
        ..LocalSettings::default()
    };
    a.run_local(g, s, t, &GridSettings::default(), &ls).unwrap()
}

#[test]
fn real_time_search_known_answers() {
    // Open map: the octile heuristic is exact, so the first trial is
    // already optimal, 4 + 5·√2, one expansion per step with lookahead 1.
    let g = OccupancyGrid::new(10, 10).unwrap();
    for a in [GridAlgorithm::Lrta, GridAlgorithm::Rtaa] {
        let r = realtime(a, &g, (0, 0), (9, 5), 1, 3);
        assert_eq!(r.trials.len(), 3);
        for t in &r.trials {
            assert!(
                (t.length - (4.0 + 5.0 * 2f64.sqrt())).abs() < 1e-9,
                "{a:?} {t:?}"
            );
            assert_eq!(t.steps, 9);
            assert_eq!(t.expansions, 9);
        }
    }
    // The cup: with a short lookahead the first trial walks in and has to
    // learn its way out, so it is longer than optimal; with a lookahead
    // that reaches the goal (50 expansions), A* inside it is optimal at
    // once. The trials converge to the optimum.
    let g = grid(CUP);
    let opt = GridSearch::new()
        .search(
            GridAlgorithm::Astar,
            &g,
            (1, 4),
            (13, 4),
            &GridSettings::default(),
        )
        .unwrap()
        .length;
    for a in [GridAlgorithm::Lrta, GridAlgorithm::Rtaa] {
        for k in [1, 5, 50] {
            let r = realtime(a, &g, (1, 4), (13, 4), k, 60);
            let first = r.trials[0].length;
            if k == 50 {
                assert!((first - opt).abs() < 1e-9, "{a:?}: {first}");
            } else {
                assert!(first > opt + 1e-9, "{a:?} k={k}: {first}");
            }
            let last = r.trials.last().unwrap();
            assert!(
                (last.length - opt).abs() < 1e-9,
                "{a:?} k={k}: {last:?} vs {opt}"
            );
            assert_eq!(r.path.length, last.length);
            assert_eq!(r.path.cells.first(), Some(&(1, 4)));
            assert_eq!(r.path.cells.last(), Some(&(13, 4)));
        }
    }
    // No path: an error, not a walk forever.
    let g = grid("..#..\n..#..\n");
    let e = GridAlgorithm::Rtaa
        .run_local(
            &g,
            (0, 0),
            (4, 0),
            &GridSettings::default(),
            &LocalSettings::default(),
        )
        .unwrap_err();
    assert!(matches!(e, Error::NoPath { .. }), "{e}");
    let bad = LocalSettings {
        lookahead: 0,
        ..LocalSettings::default()
    };
    assert!(GridAlgorithm::Lrta
        .run_local(&g, (0, 0), (1, 0), &GridSettings::default(), &bad)
        .is_err());
}

#[test]
fn real_time_search_converges_to_the_optimum_on_random_maps() {
    use rand::RngExt;
    let mut rng = crate::common::rng(2006);
    for case in 0..40 {
        let (w, h) = (rng.random_range(4..12), rng.random_range(4..12));
        let (g, free) = random_map(&mut rng, w, h, 0.25);
        let s = free[rng.random_range(0..free.len())];
        let t = free[rng.random_range(0..free.len())];
        let Ok(opt) =
            GridSearch::new().search(GridAlgorithm::Dijkstra, &g, s, t, &GridSettings::default())
        else {
            continue;
        };
        let a = [GridAlgorithm::Lrta, GridAlgorithm::Rtaa][case % 2];
        let k = [1, 3, 10][case % 3];
        let r = realtime(a, &g, s, t, k, 300);
        // Admissible h: no trial is shorter than optimal; the last ones are optimal.
        for tr in &r.trials {
            assert!(tr.length >= opt.length - 1e-9);
        }
        let n = r.trials.len();
        for tr in &r.trials[n - 2..] {
            assert!(
                (tr.length - opt.length).abs() < 1e-9,
                "{a:?} k={k} {s:?}->{t:?}: {tr:?} vs {}",
                opt.length
            );
        }
    }
}

/// On maps revealed by the sensor (freespace assumption): every move of
/// every trial is legal on the true map, no trial is shorter than the
/// optimum, and the trials still converge to it; the same run twice gives
/// the same walk. A radius below 1.5 is refused.
#[test]
fn real_time_search_on_revealed_maps_converges_too() {
    use rand::RngExt;
    let mut rng = crate::common::rng(2007);
    let mut tested = 0;
    for case in 0..40 {
        let (w, h) = (rng.random_range(5..14), rng.random_range(5..14));
        let (g, free) = random_map(&mut rng, w, h, 0.3);
        let (s, t) = (
            free[rng.random_range(0..free.len())],
            free[rng.random_range(0..free.len())],
        );
        let settings = GridSettings::default();
        let Ok(opt) = GridSearch::new().search(GridAlgorithm::Dijkstra, &g, s, t, &settings) else {
            continue;
        };
        tested += 1;
        let a = [GridAlgorithm::Lrta, GridAlgorithm::Rtaa][case % 2];
        let ls = LocalSettings {
            lookahead: [1, 4, 16][case % 3],
            trials: 300,
            reveal: Some([1.5, 2.0, 4.0][case % 3]),
            ..LocalSettings::default()
        };
        let run = a.run_local(&g, s, t, &settings, &ls).unwrap();
        assert_eq!(run.outcome, Outcome::Reached);
        assert_eq!(run, a.run_local(&g, s, t, &settings, &ls).unwrap());
        legal_walk(&g, &run.path.cells);
        for tr in &run.trials {
            assert!(tr.length >= opt.length - 1e-9);
        }
        let n = run.trials.len();
        assert!(
            (run.trials[n - 1].length - opt.length).abs() < 1e-9,
            "{a:?} {s:?}->{t:?}: {:?} vs {}",
            run.trials[n - 1],
            opt.length
        );
    }
    assert!(tested > 20, "{tested}");
    let bad = LocalSettings {
        reveal: Some(1.0),
        ..LocalSettings::default()
    };
    assert!(GridAlgorithm::Rtaa
        .run_local(&grid(CUP), (1, 4), (13, 4), &GridSettings::default(), &bad)
        .is_err());
}

#[test]
fn real_time_search_converges_to_the_moving_ai_optimum() {
    let Some(d) = crate::common::need_shared() else {
        return;
    };
    let dir = d.join("benchmarks/movingai");
    let rows = armplan::grid::movingai::load_scenarios(dir.join("maze512-1-0.map.scen")).unwrap();
    let g = OccupancyGrid::from_file(rows[0].map_path_in(&dir)).unwrap();
    let rows: Vec<_> = rows
        .iter()
        .filter(|r| (10.0..=30.0).contains(&r.optimal_length))
        .take(8)
        .collect();
    assert_eq!(rows.len(), 8);
    let mut learned = 0;
    for (i, r) in rows.iter().enumerate() {
        let a = [GridAlgorithm::Lrta, GridAlgorithm::Rtaa][i % 2];
        let run = realtime(a, &g, r.start, r.goal, 1 + 3 * (i % 3), 500);
        let ok = |l: f64| (l - r.optimal_length).abs() <= 1e-5 * r.optimal_length;
        learned += usize::from(!ok(run.trials[0].length));
        let last = run.trials.last().unwrap().length;
        assert!(ok(last), "{a:?} row {i}: {last} vs {}", r.optimal_length);
    }
    // Several first trials were not optimal (3 of 8 when written): the
    // optimum was learned, not found at once.
    assert!(learned >= 2, "{learned}");
}

#[test]
fn reaction_diffusion_wave_finds_near_optimal_paths() {
    use armplan::grid::{reaction_diffusion, RdSettings};
    let s = GridSettings::default();
    let rd = RdSettings::default();
    let office =
        OccupancyGrid::from_file(format!("{}/scenes/maps/office.txt", crate::common::ROOT))
            .unwrap();
    let open = OccupancyGrid::new(30, 20).unwrap();
    for (g, a, b) in [
        (&open, (2, 2), (27, 15)),
        (&office, (2, 2), (37, 15)),
        (&grid(MAZE), (0, 0), (10, 8)),
        (&grid(CUP), (1, 4), (13, 4)),
    ] {
        let opt = GridSearch::new()
            .search(GridAlgorithm::Astar, g, a, b, &s)
            .unwrap()
            .length;
        let run = reaction_diffusion(g, a, b, &s, &rd).unwrap();
        let p = &run.path;
        assert_eq!((p.cells[0], *p.cells.last().unwrap()), (a, b));
        for w in p.cells.windows(2) {
            assert!(w[0].0.abs_diff(w[1].0) <= 1 && w[0].1.abs_diff(w[1].1) <= 1);
            assert!(g.is_free(w[1].0, w[1].1));
        }
        // The documented factor: within 10 % of the optimum.
        assert!(
            p.length >= opt - 1e-9 && p.length <= 1.1 * opt,
            "{} vs {opt}",
            p.length
        );
        // Arrival times grow along the path (the wave came that way).
        let t = |c: (usize, usize)| run.arrival[c.1 * g.width() + c.0];
        assert!(p.cells.windows(2).all(|w| t(w[1]) >= t(w[0])));
    }
    // A goal the wave cannot reach.
    let e = reaction_diffusion(&grid(E_BOX), (12, 4), (8, 4), &s, &rd).unwrap_err();
    assert!(matches!(e, Error::NoPath { .. }), "{e}");
}
