//! Conservative Douglas–Peucker simplification of polygon maps: known
//! answers worked out by hand (a notch, a staircase, a hole), and the
//! properties that make it safe — the simplified obstacles contain the
//! original ones, reach at most the tolerance beyond them, keep convex
//! pieces that cover them, and the paths planned on them are free on the
//! original grid.

use armplan::grid::OccupancyGrid;
use armplan::polygon::{PolygonMap, VisibilityGraph};
use armplan::Error;
use rand::RngExt;

use crate::common;
use crate::polygon::{brute_segment_free, interior, random_free, random_grid};

fn grid(text: &str) -> OccupancyGrid {
    OccupancyGrid::from_ascii_str(text, "<test>").unwrap()
}

fn corners(map: &PolygonMap) -> Vec<Vec<(f64, f64)>> {
    map.obstacles()
        .iter()
        .flat_map(|o| o.rings())
        .map(|r| {
            let mut r = r.clone();
            r.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
            r
        })
        .collect()
}

#[test]
fn notch_staircase_and_block_known_answers() {
    // A 4 × 2 block with a notch 1 deep in its top side.
    let map = PolygonMap::from_grid(&grid("......\n.#.##.\n.####.\n......\n"));
    assert_eq!(map.corner_count(), 8);
    let s = map.simplified(1.0).unwrap();
    assert_eq!(
        corners(&s),
        vec![vec![(1.0, 1.0), (1.0, 3.0), (5.0, 1.0), (5.0, 3.0)]]
    );
    // The notch cell is now blocked; the cells round it stay free.
    assert!(!s.is_free((2.5, 1.5)));
    assert!(s.is_free((2.5, 0.5)) && s.is_free((0.5, 1.5)));
    assert_eq!(map.simplified(0.5).unwrap().corner_count(), 8);

    // The staircase x ≤ y of a 4 × 4 grid: corners (0,0) (1,0) (1,1) (2,1)
    // (2,2) (3,2) (3,3) (4,3) (4,4) (0,4). The convex tips (1,0), (2,1),
    // (3,2), (4,3) lie on one line; the reflex corners between are 1/√2 to
    // its left (inside). With a tolerance of 0.75 the chord (1,0) → (4,3)
    // replaces the steps; (0,0), (4,4) and (0,4) are convex and stay.
    let stairs = PolygonMap::from_grid(&grid("#...\n##..\n###.\n####\n"));
    assert_eq!(stairs.corner_count(), 10);
    let s = stairs.simplified(0.75).unwrap();
    assert_eq!(
        corners(&s),
        vec![vec![
            (0.0, 0.0),
            (0.0, 4.0),
            (1.0, 0.0),
            (4.0, 3.0),
            (4.0, 4.0)
        ]]
    );
    assert_eq!(stairs.simplified(0.7).unwrap().corner_count(), 10);

    // A convex block keeps its four corners at any tolerance.
    let block = PolygonMap::from_grid(&grid(".....\n.###.\n.###.\n.....\n"));
    for tol in [0.5, 1.0, 5.0, 100.0] {
        assert_eq!(block.simplified(tol).unwrap(), {
            let mut b = block.clone();
            // Identical rings; no pocket pieces were added.
            b = b.simplified(0.0).unwrap();
            b
        });
    }
}

#[test]
fn a_thin_hole_is_filled_and_its_ring_dropped() {
    // A 3 × 3 ring of cells round one free cell: the hole is a unit square,
    // its corners 1/√2 from its diagonal.
    let ring = PolygonMap::from_grid(&grid("#####\n#...#\n#.#.#\n#...#\n#####\n"));
    let hollow = PolygonMap::from_grid(&grid(".....\n.###.\n.#.#.\n.###.\n.....\n"));
    assert_eq!(ring.obstacles().len(), 2);
    assert_eq!(hollow.obstacles()[0].rings().len(), 2);
    let kept = hollow.simplified(0.7).unwrap();
    assert_eq!(kept.obstacles()[0].rings().len(), 2);
    assert!(kept.is_free((2.5, 2.5)));
    let filled = hollow.simplified(0.75).unwrap();
    assert_eq!(filled.obstacles()[0].rings().len(), 1);
    assert!(!filled.is_free((2.5, 2.5)));
    // The pockets cover the hole, so growing still blocks its centre and
    // everything within the radius of the block.
    let grown = filled.grown(0.25, 32).unwrap();
    assert!(!grown.is_free((2.5, 2.5)) && !grown.is_free((0.8, 2.5)));
    assert!(grown.is_free((0.7, 2.5)));
    // A start in the filled hole is refused by name.
    let err = VisibilityGraph::build(&filled, true)
        .query((2.5, 2.5), (0.5, 0.5))
        .unwrap_err();
    assert!(err.to_string().contains("start"), "{err}");
}

#[test]
fn bad_tolerance_is_a_typed_error() {
    let map = PolygonMap::from_grid(&grid("..\n.#\n"));
    for tol in [-1.0, f64::NAN, f64::INFINITY] {
        match map.simplified(tol) {
            Err(Error::InvalidArgument { what, .. }) => {
                assert_eq!(what, "simplification tolerance")
            }
            other => panic!("{tol}: {other:?}"),
        }
    }
    assert_eq!(map.simplified(0.0).unwrap(), map);
}

/// Distance from `p` to the nearest blocked cell (or 0 inside one).
fn blocked_distance(g: &OccupancyGrid, p: (f64, f64)) -> f64 {
    let mut best = f64::INFINITY;
    for y in 0..g.height() {
        for x in 0..g.width() {
            if g.is_free(x, y) {
                continue;
            }
            let dx = (x as f64 - p.0).max(p.0 - (x as f64 + 1.0)).max(0.0);
            let dy = (y as f64 - p.1).max(p.1 - (y as f64 + 1.0)).max(0.0);
            best = best.min(dx.hypot(dy));
        }
    }
    best
}

#[test]
fn simplified_obstacles_contain_the_original_within_the_tolerance() {
    let mut rng = common::rng(1973);
    let mut removed = 0;
    for trial in 0..120 {
        let (w, h) = (rng.random_range(4..14), rng.random_range(4..12));
        let density = rng.random_range(0.2..0.6);
        let g = random_grid(&mut rng, w, h, density);
        let map = PolygonMap::from_grid(&g);
        let tol = [0.75, 1.0, 1.5, 2.5, 6.0][trial % 5];
        let s = map.simplified(tol).unwrap();
        assert!(s.corner_count() <= map.corner_count());
        removed += map.corner_count() - s.corner_count();
        let thin = s.grown(1e-3, 32).unwrap();
        for k in 0..400 {
            let p = if k < w * h {
                ((k % w) as f64 + 0.5, (k / w) as f64 + 0.5)
            } else {
                (
                    rng.random_range(0.0..w as f64),
                    rng.random_range(0.0..h as f64),
                )
            };
            // Contains the original ...
            if interior(&g, p) {
                assert!(!s.is_free(p), "trial {trial}: {p:?} was blocked");
            }
            // ... and reaches at most the tolerance beyond it.
            if !s.is_free(p) {
                let d = blocked_distance(&g, p);
                assert!(d <= tol + 1e-9, "trial {trial}: {p:?} at {d} > {tol}");
                // The convex pieces cover what the rings hold.
                assert!(!thin.is_free(p), "trial {trial}: {p:?} not in a piece");
            }
        }
    }
    assert!(removed > 500, "only {removed} corners removed");
}

#[test]
fn paths_on_simplified_maps_are_free_on_the_grid() {
    let mut rng = common::rng(2024);
    let mut compared = 0;
    for trial in 0..80 {
        let g = random_grid(&mut rng, 14, 10, 0.3);
        let (s, t) = (random_free(&mut rng, &g), random_free(&mut rng, &g));
        let (s, t) = (
            (s.0 as f64 + 0.5, s.1 as f64 + 0.5),
            (t.0 as f64 + 0.5, t.1 as f64 + 0.5),
        );
        let map = PolygonMap::from_grid(&g);
        let exact = VisibilityGraph::build(&map, true).query(s, t).ok();
        let simple = map.simplified([0.75, 1.5][trial % 2]).unwrap();
        let Ok(p) = VisibilityGraph::build(&simple, true).query(s, t) else {
            continue;
        };
        for w in p.points.windows(2) {
            assert!(brute_segment_free(&g, w[0], w[1]), "trial {trial}: {w:?}");
        }
        let exact = exact.expect("a path on the simplified map is a path on the original");
        assert!(p.length >= exact.length - 1e-9);
        compared += 1;
    }
    assert!(compared > 20, "{compared}");
}

#[test]
fn moving_ai_map_simplifies_and_keeps_its_shortest_path() {
    let Some(f) = common::data("benchmarks/movingai/arena2.map") else {
        return;
    };
    let g = OccupancyGrid::from_file(&f).unwrap();
    let map = PolygonMap::from_grid(&g);
    let (s, t) = ((5.5, 112.5), (275.5, 181.5));
    let exact = VisibilityGraph::build(&map, true).query(s, t).unwrap();
    let simple = map.simplified(2.0).unwrap();
    assert!(simple.corner_count() * 10 < map.corner_count() * 9);
    let p = VisibilityGraph::build(&simple, true).query(s, t).unwrap();
    for w in p.points.windows(2) {
        assert!(map.segment_free(w[0], w[1]), "{w:?}");
    }
    // Shortest paths bend round convex corners, which are never cut: on
    // this query the length is unchanged.
    assert!(
        (p.length - exact.length).abs() < 1e-9,
        "{} vs {}",
        p.length,
        exact.length
    );
}
