//! The potential field on polygon maps (`polygon::potential_descent`):
//! known answers worked out by hand (an empty box, a goal near a wall, a
//! cup that traps the plain field), the escapes, maps converted from grids
//! and grown, properties on random maps, and bad input.
//!
//! Default gains throughout: ζ = 1, d* = 5, η = 20, Q* = 3, so the base
//! step is h = min(d*, Q*) / 20 = 0.15.

use armplan::grid::{Escape, LocalSettings, OccupancyGrid};
use armplan::polygon::{
    potential_descent, PolygonAlgorithm, PolygonMap, PolygonOutcome, PotentialField,
    VisibilityGraph, ARC_SEGMENTS,
};
use armplan::Error;

use crate::common;
use crate::polygon::{random_free, random_grid};

/// A cup open towards −x: outer [10, 13] × [2, 8], walls 1 thick, inside
/// [10, 12] × [3, 7].
const CUP: &str = "bounds = [0, 0, 20, 10]\n[[obstacle]]\nname = \"cup\"\n\
                   points = [[10, 2], [13, 2], [13, 8], [10, 8], [10, 7], [12, 7], [12, 3], [10, 3]]\n";

fn map(text: &str) -> PolygonMap {
    PolygonMap::from_toml_str(text, "<test>").unwrap()
}

fn walk(steps: usize, tries: usize, seed: u64) -> LocalSettings {
    LocalSettings {
        escape: Escape::RandomWalk { steps, tries, seed },
        ..LocalSettings::default()
    }
}

fn stuck_at(o: PolygonOutcome) -> (f64, f64) {
    match o {
        PolygonOutcome::Stuck { at } => at,
        o => panic!("not stuck: {o:?}"),
    }
}

#[test]
fn empty_box_descends_straight_to_the_goal() {
    let m = map("bounds = [0, 0, 20, 20]\n");
    // Every wall ≥ 5 > Q* away along the line: attraction only, the descent
    // is the straight segment, in steps of h, and its length the distance.
    let (s, g) = ((5.0, 5.0), (15.0, 12.0));
    let plan = potential_descent(&m, s, g, &LocalSettings::default()).unwrap();
    assert_eq!(plan.outcome, PolygonOutcome::Reached);
    assert_eq!(plan.path.points.last(), Some(&g));
    let straight = 149f64.sqrt();
    assert!(
        (plan.path.length - straight).abs() < 1e-9 * straight,
        "{}",
        plan.path.length
    );
    for p in &plan.path.points {
        // On the line 7x − 10y + 15 = 0 through both ends.
        assert!((7.0 * p.0 - 10.0 * p.1 + 15.0).abs() < 1e-9, "{p:?}");
    }
    // Steps of h = 0.15, then the last leg to the goal: about 12.2066 / 0.15.
    assert_eq!(plan.path.expansions, plan.path.points.len() - 1);
    assert!((plan.path.expansions as f64 - straight / 0.15).abs() <= 2.0);
    assert!(plan.escapes.is_empty() && plan.nodes.is_empty() && plan.edges.is_empty());
    // Starting near the walls: pushed off them, then to the goal; within 2 %
    // of the straight line (measured: 0.9 % and 0.2 %).
    for (s, g) in [((1.0, 1.0), (10.0, 10.0)), ((1.0, 3.0), (15.0, 10.0))] {
        let plan = potential_descent(&m, s, g, &LocalSettings::default()).unwrap();
        assert_eq!(plan.outcome, PolygonOutcome::Reached);
        let straight = (g.0 - s.0).hypot(g.1 - s.1);
        assert!(plan.path.length <= 1.02 * straight, "{}", plan.path.length);
    }
    // Start at the goal: reached, nothing walked.
    let plan = potential_descent(&m, g, g, &LocalSettings::default()).unwrap();
    assert_eq!(plan.outcome, PolygonOutcome::Reached);
    assert_eq!(plan.path.points, vec![g]);
    assert_eq!(plan.path.length, 0.0);
}

#[test]
fn field_known_values() {
    let m = map("bounds = [0, 0, 40, 40]\n");
    let ls = LocalSettings::default();
    let f = PotentialField::new(&m, (20.0, 20.0), &ls).unwrap();
    assert_eq!(f.step(), 0.15);
    // Quadratic within d* = 5: ½·3² = 4.5, gradient (3, 0).
    assert_eq!(f.value((23.0, 20.0)), 4.5);
    assert_eq!(f.gradient((23.0, 20.0)), (3.0, 0.0));
    // Conic beyond: d = 8 → 5·8 − 12.5 = 27.5, gradient of norm d* ζ = 5.
    assert_eq!(f.value((20.0, 28.0)), 27.5);
    let g = f.gradient((20.0, 28.0));
    assert!(g.0.abs() < 1e-15 && (g.1 - 5.0).abs() < 1e-12, "{g:?}");
    // (20, 39): d = 19 (conic, 82.5) and 1 from the wall y = 40:
    // ½·20·(1 − ⅓)² = 40/9; gradient 5 + 20·⅔ = 5 + 40/3 in y (U rises
    // towards the wall).
    let u = f.value((20.0, 39.0));
    assert!((u - (82.5 + 40.0 / 9.0)).abs() < 1e-12, "{u}");
    let g = f.gradient((20.0, 39.0));
    assert!((g.1 - (5.0 + 40.0 / 3.0)).abs() < 1e-12, "{g:?}");
    // On the box's edge the repulsion is infinite, its gradient zeroed.
    assert_eq!(f.value((20.0, 40.0)), f64::INFINITY);
    assert_eq!(f.gradient((20.0, 40.0)), (0.0, 0.0));
    // One obstacle, one term from its closest point: 1 right of a square's
    // side, ½·20·(⅔)² = 40/9, at the goal (no attraction there).
    let sq =
        map("bounds = [0, 0, 20, 20]\n[[obstacle]]\npoints = [[4, 4], [6, 4], [6, 6], [4, 6]]\n");
    let f = PotentialField::new(&sq, (7.0, 5.0), &ls).unwrap();
    assert!((f.value((7.0, 5.0)) - 40.0 / 9.0).abs() < 1e-12);
    let g = f.gradient((7.0, 5.0));
    assert!((g.0 + 40.0 / 3.0).abs() < 1e-12 && g.1 == 0.0, "{g:?}");
}

#[test]
fn goal_near_a_wall_is_not_reached() {
    // Goal 1 from the wall x = 10 (inside Q* = 3): along y = 6 the pull
    // ζ (9 − x) meets the push η (1/D − 1/Q*) / D², D = 10 − x, where
    // D⁴ − D³ + 20 D / 3 − 20 = 0, D ≈ 1.9483: stuck at x ≈ 8.0517.
    let m = map("bounds = [0, 0, 10, 10]\n");
    let plan = potential_descent(&m, (5.0, 6.0), (9.0, 6.0), &LocalSettings::default()).unwrap();
    let at = stuck_at(plan.outcome);
    let d = 10.0 - at.0;
    assert!((d - 1.9483).abs() < 0.01, "{at:?}");
    assert!(
        (d.powi(4) - d.powi(3) + 20.0 * d / 3.0 - 20.0).abs() < 0.1,
        "{at:?}"
    );
    assert!((at.1 - 6.0).abs() < 1e-9, "{at:?}");
    assert_eq!(plan.path.points.last(), Some(&at));
    // Without repulsion the goal is reached.
    let ls = LocalSettings {
        repulsive_gain: 0.0,
        ..LocalSettings::default()
    };
    let plan = potential_descent(&m, (5.0, 6.0), (9.0, 6.0), &ls).unwrap();
    assert_eq!(plan.outcome, PolygonOutcome::Reached);
    assert!((plan.path.length - 4.0).abs() < 1e-9);
}

#[test]
fn cup_traps_the_plain_field_inside() {
    // From (2, 5) the pull (conic, 5) drives along y = 5 into the cup, to
    // where the back wall x = 12 (the closest point, D < 2 to the sides)
    // pushes as hard: 20 (1/D − 1/3) / D² = 5, i.e. D³ + 4D/3 − 4 = 0,
    // D ≈ 1.3108: the minimum (≈ 10.689, 5), inside [10, 12] × [3, 7].
    let m = map(CUP);
    let plan = potential_descent(&m, (2.0, 5.0), (16.5, 5.0), &LocalSettings::default()).unwrap();
    let at = stuck_at(plan.outcome);
    let d = 12.0 - at.0;
    assert!(
        at.0 > 10.0 && at.0 < 12.0 && at.1 > 3.0 && at.1 < 7.0,
        "{at:?}"
    );
    assert!((d - 1.3108).abs() < 0.01, "{at:?}");
    assert!((d.powi(3) + 4.0 * d / 3.0 - 4.0).abs() < 0.05, "{at:?}");
    assert!((at.1 - 5.0).abs() < 1e-3, "{at:?}");
    // Walked about the straight 8.69 (a little zig-zag between the mouth's
    // two corners, each the closest point in turn).
    assert!(plan.path.length >= at.0 - 2.0 && plan.path.length < at.0 - 2.0 + 0.5);
    assert_eq!(
        plan.outcome.to_string(),
        format!("stuck (local minimum at {},{})", at.0, at.1)
    );
    // PolygonAlgorithm::run is the same descent, Ok with the outcome.
    let run = PolygonAlgorithm::Potential
        .run(&m, (2.0, 5.0), (16.5, 5.0))
        .unwrap();
    assert_eq!(run.path.points, plan.path.points);
}

#[test]
fn cup_escapes_reach_or_report() {
    let m = map(CUP);
    let (s, g) = ((2.0, 5.0), (16.5, 5.0));
    let plain = potential_descent(&m, s, g, &LocalSettings::default()).unwrap();
    let minimum = stuck_at(plain.outcome);
    // Navigation: the visibility graph's shortest path from the minimum.
    let nav = LocalSettings {
        escape: Escape::Navigation,
        ..LocalSettings::default()
    };
    let plan = potential_descent(&m, s, g, &nav).unwrap();
    assert_eq!(plan.outcome, PolygonOutcome::Reached);
    assert_eq!(plan.escapes, vec![minimum]);
    assert_eq!(plan.path.points.last(), Some(&g));
    let rest = VisibilityGraph::build(&m, false).query(minimum, g).unwrap();
    assert!((plan.path.length - (plain.path.length + rest.length)).abs() < 1e-9);
    // Random walks of 40 steps of 5h = 0.75 (30 units walked, about 4.7
    // net), seed 5: out of the cup after 5 walks, each from the cup's
    // minimum; deterministic. (Measured over seeds 0–7: 7 of 8 reach within
    // 20 such walks, 4 of 8 within 50 walks of 20 steps.)
    let plan = potential_descent(&m, s, g, &walk(40, 20, 5)).unwrap();
    assert_eq!(plan.outcome, PolygonOutcome::Reached, "{:?}", plan.escapes);
    assert_eq!(plan.escapes.len(), 5);
    for e in &plan.escapes {
        assert!(
            (e.0 - minimum.0).abs() < 0.01 && (e.1 - 5.0).abs() < 0.01,
            "{e:?}"
        );
    }
    let again = potential_descent(&m, s, g, &walk(40, 20, 5)).unwrap();
    assert_eq!(again.path.points, plan.path.points);
    // Two short walks: still in the cup, stuck, both escapes reported.
    let plan = potential_descent(&m, s, g, &walk(20, 2, 1)).unwrap();
    let at = stuck_at(plan.outcome);
    assert!(at.0 > 10.0 && at.0 < 12.0, "{at:?}");
    assert_eq!(plan.escapes.len(), 2);
}

const GRID_CUP: &str = "...............\n\
                        ...............\n\
                        .......####....\n\
                        ..........#....\n\
                        ..........#....\n\
                        ..........#....\n\
                        .......####....\n\
                        ...............\n\
                        ...............\n";

#[test]
fn grid_cup_converted_and_grown() {
    // Cells → polygons: the cup's inside is [7, 10] × [3, 6] (cells); from
    // the centre of (1, 4) to that of (13, 4).
    let g = OccupancyGrid::from_ascii_str(GRID_CUP, "<cup>").unwrap();
    let m = PolygonMap::from_grid(&g);
    let (s, t) = ((1.5, 4.5), (13.5, 4.5));
    for (r, lo, hi) in [
        (0.0, (7.0, 3.0), (10.0, 6.0)),
        (0.4, (7.4, 3.4), (9.6, 5.6)),
    ] {
        let grown = m.grown(r, ARC_SEGMENTS).unwrap();
        let plan = potential_descent(&grown, s, t, &LocalSettings::default()).unwrap();
        let at = stuck_at(plan.outcome);
        assert!(
            at.0 > lo.0 && at.0 < hi.0 && at.1 > lo.1 && at.1 < hi.1,
            "{r}: {at:?}"
        );
        for w in plan.path.points.windows(2) {
            assert!(grown.segment_free(w[0], w[1]));
        }
        let nav = LocalSettings {
            escape: Escape::Navigation,
            ..LocalSettings::default()
        };
        let plan = potential_descent(&grown, s, t, &nav).unwrap();
        assert_eq!(plan.outcome, PolygonOutcome::Reached);
        let shortest = VisibilityGraph::build(&grown, false).query(s, t).unwrap();
        assert!(plan.path.length >= shortest.length - 1e-9);
    }
}

#[test]
fn descents_on_random_maps_are_free_decreasing_and_repeatable() {
    let mut rng = common::rng(18);
    let (mut reached, mut stuck) = (0, 0);
    for k in 0..24 {
        let g = random_grid(&mut rng, 16, 12, 0.15);
        let r = if k % 2 == 0 { 0.0 } else { 0.3 };
        let m = PolygonMap::from_grid(&g).grown(r, 16).unwrap();
        let c = |c: (usize, usize)| (c.0 as f64 + 0.5, c.1 as f64 + 0.5);
        let (s, t) = (c(random_free(&mut rng, &g)), c(random_free(&mut rng, &g)));
        if !(m.is_free(s) && m.is_free(t)) {
            continue;
        }
        // Default gains (goals within Q* = 3 of a cell are seldom reached),
        // or a short reach (Q* = 0.2 < 0.5: no push at a goal cell's centre).
        let ls = if k % 4 < 2 {
            LocalSettings::default()
        } else {
            LocalSettings {
                influence: 0.2,
                repulsive_gain: 1.0,
                ..LocalSettings::default()
            }
        };
        let Ok(plan) = potential_descent(&m, s, t, &ls) else {
            continue; // a start on a grown boundary: infinite repulsion
        };
        let pts = &plan.path.points;
        assert_eq!(pts[0], s);
        for w in pts.windows(2) {
            assert!(m.is_free(w[1]) && m.segment_free(w[0], w[1]), "{w:?}");
        }
        // U falls with every descent step (the last leg to the goal aside).
        let f = PotentialField::new(&m, t, &ls).unwrap();
        let descent = match plan.outcome {
            PolygonOutcome::Reached => {
                reached += 1;
                assert_eq!(pts.last(), Some(&t));
                &pts[..pts.len() - 1]
            }
            PolygonOutcome::Stuck { at } => {
                stuck += 1;
                assert_eq!(pts.last(), Some(&at));
                &pts[..]
            }
            o => panic!("{o:?}"),
        };
        for w in descent.windows(2) {
            assert!(f.value(w[1]) < f.value(w[0]), "{w:?}");
        }
        // Random walks: free, and the same seed walks the same path.
        let a = potential_descent(
            &m,
            s,
            t,
            &LocalSettings {
                escape: Escape::RandomWalk {
                    steps: 30,
                    tries: 3,
                    seed: k,
                },
                ..ls
            },
        )
        .unwrap();
        for w in a.path.points.windows(2) {
            assert!(m.is_free(w[1]) && m.segment_free(w[0], w[1]), "{w:?}");
        }
        let b = potential_descent(
            &m,
            s,
            t,
            &LocalSettings {
                escape: Escape::RandomWalk {
                    steps: 30,
                    tries: 3,
                    seed: k,
                },
                ..ls
            },
        )
        .unwrap();
        assert_eq!(a.path.points, b.path.points);
        assert_eq!(a.outcome, b.outcome);
    }
    assert!(reached > 0 && stuck > 0, "{reached} reached, {stuck} stuck");
}

#[test]
fn bad_input_is_a_typed_error() {
    let m = map(CUP);
    let ls = LocalSettings::default();
    let what = |r: armplan::Result<_>| match r {
        Err(Error::InvalidArgument { what, .. }) => what,
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("accepted"),
    };
    // Start or goal inside the cup's wall, outside the box, not finite.
    assert_eq!(
        what(potential_descent(&m, (12.5, 5.0), (16.5, 5.0), &ls)),
        "start"
    );
    assert_eq!(
        what(potential_descent(&m, (2.0, 5.0), (12.5, 5.0), &ls)),
        "goal"
    );
    assert_eq!(
        what(potential_descent(&m, (-1.0, 5.0), (16.5, 5.0), &ls)),
        "start"
    );
    assert_eq!(
        what(potential_descent(&m, (f64::NAN, 5.0), (16.5, 5.0), &ls)),
        "start"
    );
    // On the wall's edge: infinite repulsion.
    assert_eq!(
        what(potential_descent(&m, (10.0, 2.5), (16.5, 5.0), &ls)),
        "start"
    );
    // Gains: NaN, zero attraction, negative repulsion; a walk of no steps.
    for (bad, name) in [
        (
            LocalSettings {
                attractive_gain: f64::NAN,
                ..ls
            },
            "attractive gain",
        ),
        (
            LocalSettings {
                attractive_gain: 0.0,
                ..ls
            },
            "attractive gain",
        ),
        (
            LocalSettings {
                conic_distance: f64::INFINITY,
                ..ls
            },
            "conic distance",
        ),
        (
            LocalSettings {
                repulsive_gain: -1.0,
                ..ls
            },
            "repulsive gain",
        ),
        (
            LocalSettings {
                influence: f64::NAN,
                ..ls
            },
            "influence distance",
        ),
        (walk(0, 5, 1), "random-walk escape steps"),
    ] {
        assert_eq!(
            what(potential_descent(&m, (2.0, 5.0), (16.5, 5.0), &bad)),
            name
        );
    }
    // Huge gains and a huge map: no panic, an answer.
    let huge = LocalSettings {
        repulsive_gain: f64::MAX,
        attractive_gain: f64::MAX,
        ..ls
    };
    match potential_descent(&m, (2.0, 5.0), (16.5, 5.0), &huge) {
        Ok(_) | Err(Error::InvalidArgument { .. }) => {}
        Err(e) => panic!("{e}"),
    }
    let big = map("bounds = [0, 0, 10000, 10000]\n");
    let capped = LocalSettings {
        max_steps: 1000,
        ..ls
    };
    let plan = potential_descent(&big, (5.0, 5.0), (9995.0, 9995.0), &capped).unwrap();
    assert!(matches!(plan.outcome, PolygonOutcome::StepLimit { .. }));
    assert_eq!(plan.path.points.len(), 1001);
    // A goal walled in by four overlapping bars: the navigation escape
    // proves it unreachable.
    let bar = |x0, y0, x1, y1| {
        format!("[[obstacle]]\npoints = [[{x0}, {y0}], [{x1}, {y0}], [{x1}, {y1}], [{x0}, {y1}]]\n")
    };
    let walled = map(&format!(
        "bounds = [0, 0, 20, 10]\n{}{}{}{}",
        bar(16, 2, 20, 3),
        bar(16, 7, 20, 8),
        bar(16, 2, 17, 8),
        bar(19, 2, 20, 8)
    ));
    let nav = LocalSettings {
        escape: Escape::Navigation,
        ..ls
    };
    let plan = potential_descent(&walled, (2.0, 5.0), (18.0, 5.0), &nav).unwrap();
    assert!(
        matches!(plan.outcome, PolygonOutcome::Unreachable { .. }),
        "{:?}",
        plan.outcome
    );
}
