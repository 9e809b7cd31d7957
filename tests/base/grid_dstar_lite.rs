//! D* Lite property test: a robot walks along its plan, senses random
//! batches of cell changes, and replans incrementally; after every batch the
//! D* Lite cost equals a fresh A* search on the current grid (seeded, both
//! connectivities). Also checks that replanning does less work than the
//! first plan on average.

use armplan::grid::{
    CellState, Connectivity, DStarLite, GridAlgorithm, GridSearch, GridSettings, OccupancyGrid,
};
use armplan::Error;

struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> u64 {
        // splitmix64: advance the state, mix it.
        self.0 = self.0.wrapping_add(armplan::util::mix::GOLDEN_GAMMA);
        armplan::util::mix64(self.0)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

const TRIALS: usize = 150;

fn fresh(
    grid: &OccupancyGrid,
    s: (usize, usize),
    t: (usize, usize),
    st: &GridSettings,
) -> Option<f64> {
    match GridSearch::new().search(GridAlgorithm::Astar, grid, s, t, st) {
        Ok(p) => Some(p.length),
        Err(Error::NoPath { .. }) => None,
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn dstar_lite_matches_fresh_astar_after_every_change() {
    let mut rng = SplitMix(2002);
    let (mut checks, mut first_work, mut replan_work, mut replans) = (0, 0usize, 0usize, 0usize);
    for trial in 0..TRIALS {
        let conn = if trial % 2 == 0 {
            Connectivity::Eight
        } else {
            Connectivity::Four
        };
        let st = GridSettings::with_connectivity(conn);
        let (w, h) = (10 + rng.below(30), 10 + rng.below(30));
        let density = rng.below(30);
        let cells = (0..w * h)
            .map(|_| {
                if rng.below(100) < density {
                    CellState::Occupied
                } else {
                    CellState::Free
                }
            })
            .collect();
        let mut grid = OccupancyGrid::from_cells(w, h, cells).unwrap();
        let pick = |rng: &mut SplitMix, g: &mut OccupancyGrid| {
            let c = (rng.below(w), rng.below(h));
            g.set(c.0, c.1, CellState::Free).unwrap();
            c
        };
        let mut start = pick(&mut rng, &mut grid);
        let goal = pick(&mut rng, &mut grid);
        let mut d = DStarLite::new(&grid, start, goal, &st).unwrap();
        for step in 0..25 {
            let want = fresh(&grid, start, goal, &st);
            let got = d.plan();
            match (&got, want) {
                (Ok(p), Some(l)) => {
                    assert!(
                        (p.length - l).abs() < 1e-9,
                        "trial {trial} step {step}: D* Lite {} vs A* {l}",
                        p.length
                    );
                    assert!((d.cost() - l).abs() < 1e-9);
                    assert_eq!((p.cells[0], *p.cells.last().unwrap()), (start, goal));
                    for c in &p.cells {
                        assert!(grid.is_free(c.0, c.1), "path through a blocked cell");
                    }
                }
                (Err(Error::NoPath { .. }), None) => {}
                (got, want) => panic!("trial {trial} step {step}: D* Lite {got:?} vs A* {want:?}"),
            }
            checks += 1;
            if step == 0 {
                first_work += d.expansions();
            } else {
                replan_work += d.expansions();
                replans += 1;
            }
            // Move 1-3 cells along the plan (if there is one).
            if let Ok(p) = got {
                let k = (1 + rng.below(3)).min(p.cells.len() - 1);
                start = p.cells[k];
                d.move_start(start).unwrap();
            }
            // Sense a batch of changes near and far, never at start or goal.
            let n = 1 + rng.below(12);
            let mut changes = Vec::new();
            for _ in 0..n {
                let c = if rng.below(2) == 0 {
                    // Near the robot.
                    let x =
                        (start.0 as i64 + rng.below(7) as i64 - 3).clamp(0, w as i64 - 1) as usize;
                    let y =
                        (start.1 as i64 + rng.below(7) as i64 - 3).clamp(0, h as i64 - 1) as usize;
                    (x, y)
                } else {
                    (rng.below(w), rng.below(h))
                };
                if c == start || c == goal {
                    continue;
                }
                let s = if grid.is_free(c.0, c.1) {
                    CellState::Occupied
                } else {
                    CellState::Free
                };
                grid.set(c.0, c.1, s).unwrap();
                changes.push((c, s));
            }
            d.update_cells(&changes).unwrap();
        }
    }
    assert_eq!(checks, TRIALS * 25);
    // Incremental repair is cheaper than the initial search on average.
    let first = first_work as f64 / TRIALS as f64;
    let re = replan_work as f64 / replans as f64;
    assert!(
        re < first,
        "replanning {re} vs first plan {first} expansions"
    );
}

#[test]
fn dstar_lite_rejects_bad_cells() {
    let grid = OccupancyGrid::from_ascii_str("..#\n...\n", "<d>").unwrap();
    let st = GridSettings::default();
    assert!(matches!(
        DStarLite::new(&grid, (2, 0), (0, 0), &st),
        Err(Error::BlockedCell { what: "start", .. })
    ));
    assert!(matches!(
        DStarLite::new(&grid, (0, 0), (5, 0), &st),
        Err(Error::OutOfGrid { what: "goal", .. })
    ));
    let mut d = DStarLite::new(&grid, (0, 0), (2, 1), &st).unwrap();
    assert!(matches!(
        d.update_cells(&[((2, 1), CellState::Occupied)]),
        Err(Error::BlockedCell { what: "goal", .. })
    ));
    assert!(matches!(
        d.update_cells(&[((9, 9), CellState::Occupied)]),
        Err(Error::OutOfGrid { .. })
    ));
    assert!(matches!(d.move_start((3, 0)), Err(Error::OutOfGrid { .. })));
    // Walling the goal off gives "no path", and opening it again a path.
    d.update_cells(&[((1, 1), CellState::Occupied), ((1, 0), CellState::Occupied)])
        .unwrap();
    assert!(matches!(d.plan(), Err(Error::NoPath { .. })));
    d.update_cells(&[((1, 0), CellState::Free)]).unwrap();
    assert!(matches!(d.plan(), Err(Error::NoPath { .. }))); // (2,0) is still a wall
    d.update_cells(&[((1, 1), CellState::Free)]).unwrap();
    assert_eq!(d.plan().unwrap().length, 1.0 + std::f64::consts::SQRT_2);
}

/// Regression: on open floors many vertices tie with the start's key up to
/// rounding; the search must still repair them (office map, a cell of the
/// corridor the plan uses becomes blocked after the robot has moved).
#[test]
fn dstar_lite_repairs_paths_whose_keys_tie_with_the_start() {
    let mut grid = OccupancyGrid::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/maps/office.yaml"
    ))
    .unwrap();
    let st = GridSettings::default();
    let (start, goal) = ((2, 2), (37, 15));
    let mut d = DStarLite::new(&grid, start, goal, &st).unwrap();
    let p = d.plan().unwrap();
    d.move_start(p.cells[5]).unwrap();
    grid.set(20, 12, CellState::Occupied).unwrap();
    d.update_cells(&[((20, 12), CellState::Occupied)]).unwrap();
    let want = fresh(&grid, p.cells[5], goal, &st).unwrap();
    let got = d.plan().unwrap();
    assert!((got.length - want).abs() < 1e-9, "{} vs {want}", got.length);
}
