//! The local grid planners: potential field against the navigation
//! function, the Bug family on a simulated range sensor, real-time search
//! (LRTA*, RTAA*) and reaction–diffusion — known answers on hand-built maps
//! and their termination and convergence properties.

use armplan::grid::{
    potential_descent, GridAlgorithm, GridSearch, GridSettings, LocalSettings, OccupancyGrid,
    Outcome,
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
    let opt = GridSearch::new().astar(&g, (1, 4), (13, 4), &s).unwrap();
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
