//! The boustrophedon decomposition and its coverage path: cell counts
//! worked out by hand (against the trapezoidal decomposition's), the
//! coverage length of an empty box, and on random grid maps and hand maps
//! the properties the path promises: every free point the start reaches
//! lies within `spacing / 2` of it, every segment is free, and the cells'
//! areas add up to the free area.

use armplan::grid::OccupancyGrid;
use armplan::polygon::{Boustrophedon, CellDecomposition, PolygonMap};
use armplan::Error;
use rand::RngExt;

use crate::common;
use crate::polygon::{centre, random_free, random_grid};

type P = (f64, f64);

fn map(text: &str) -> PolygonMap {
    PolygonMap::from_toml_str(text, "<test>").unwrap()
}

fn obstacle(points: &str) -> String {
    format!("[[obstacle]]\npoints = {points}\n")
}

const BOX: &str = "bounds = [0, 0, 10, 10]\n";

fn square() -> PolygonMap {
    map(&format!(
        "{BOX}{}",
        obstacle("[[4, 4], [6, 4], [6, 6], [4, 6]]")
    ))
}

fn diamond() -> PolygonMap {
    map(&format!(
        "{BOX}{}",
        obstacle("[[3, 5], [5, 3], [7, 5], [5, 7]]")
    ))
}

fn triangle() -> PolygonMap {
    map(&format!("{BOX}{}", obstacle("[[2, 2], [8, 2], [5, 6]]")))
}

fn seg_dist(p: P, a: P, b: P) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let l2 = dx * dx + dy * dy;
    let t = if l2 == 0.0 {
        0.0
    } else {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0)
    };
    (p.0 - a.0 - t * dx).hypot(p.1 - a.1 - t * dy)
}

fn path_dist(p: P, path: &[P]) -> f64 {
    if path.len() == 1 {
        return seg_dist(p, path[0], path[0]);
    }
    path.windows(2)
        .map(|w| seg_dist(p, w[0], w[1]))
        .fold(f64::INFINITY, f64::min)
}

/// Lattice points (step `h`, offset off every whole and half coordinate)
/// reachable from `start` by free lattice steps, seeded by the points near
/// the start that it sees.
fn reachable_lattice(m: &PolygonMap, start: P, h: f64) -> Vec<P> {
    let [x0, y0, x1, y1] = m.bounds();
    let off = 0.0137 * h / 0.25;
    let nx = ((x1 - x0 - off) / h).floor() as usize + 1;
    let ny = ((y1 - y0 - off) / h).floor() as usize + 1;
    let at = |i: usize, j: usize| (x0 + off + i as f64 * h, y0 + off + j as f64 * h);
    let mut seen = vec![false; nx * ny];
    let mut stack = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let p = at(i, j);
            if (p.0 - start.0).abs() <= h
                && (p.1 - start.1).abs() <= h
                && m.is_free(p)
                && m.segment_free(start, p)
            {
                seen[j * nx + i] = true;
                stack.push((i, j));
            }
        }
    }
    let mut out = Vec::new();
    while let Some((i, j)) = stack.pop() {
        let p = at(i, j);
        out.push(p);
        let mut next = Vec::new();
        if i > 0 {
            next.push((i - 1, j));
        }
        if j > 0 {
            next.push((i, j - 1));
        }
        if i + 1 < nx {
            next.push((i + 1, j));
        }
        if j + 1 < ny {
            next.push((i, j + 1));
        }
        for (a, b) in next {
            let q = at(a, b);
            if !seen[b * nx + a] && m.is_free(q) && m.segment_free(p, q) {
                seen[b * nx + a] = true;
                stack.push((a, b));
            }
        }
    }
    out
}

/// ε of the coverage bound: lane ends sit up to 1e-9 × the map's size
/// inside slanted edges.
const EPS: f64 = 1e-6;

/// The coverage properties on `m` from `start` with `spacing`: segments
/// free, every reachable lattice point within `spacing / 2 + EPS`, cells
/// visited once each. Returns the visited cells' area.
fn check_coverage(m: &PolygonMap, b: &Boustrophedon, start: P, spacing: f64) -> f64 {
    let c = b.coverage(m, start, spacing).unwrap();
    assert_eq!(c.points[0], start);
    for w in c.points.windows(2) {
        assert!(
            m.segment_free(w[0], w[1]),
            "{:?} not free (reversed: {})",
            w,
            m.segment_free(w[1], w[0])
        );
    }
    let len: f64 = c
        .points
        .windows(2)
        .map(|w| (w[0].0 - w[1].0).hypot(w[0].1 - w[1].1))
        .sum();
    assert!((len - c.length).abs() <= 1e-9 * len.max(1.0));
    let mut order = c.order.clone();
    order.sort_unstable();
    order.dedup();
    assert_eq!(order.len(), c.order.len(), "a cell visited twice");
    for p in reachable_lattice(m, start, 0.25) {
        let d = path_dist(p, &c.points);
        assert!(
            d <= 0.5 * spacing + EPS,
            "{p:?} is {d} from the path (spacing {spacing})"
        );
    }
    let areas = b.areas();
    c.order.iter().map(|&k| areas[k]).sum()
}

#[test]
fn boustrophedon_empty_box_is_one_cell_of_known_length() {
    // A 10 × 4 box, spacing 3: ⌈10/3⌉ = 4 gaps of 2.5, lanes at 0, 2.5, 5,
    // 7.5, 10. Round the box (2·10 + 2·4 = 28), then the inner lanes 2.5,
    // 5, 7.5, each a join of 2.5 and a lane of 4: 28 + 3·6.5 = 47.5.
    let m = map("bounds = [0, 0, 10, 4]\n");
    let b = Boustrophedon::build(&m);
    assert_eq!(b.cell_count(), 1);
    assert_eq!(b.areas(), vec![40.0]);
    let c = b.coverage(&m, (0.0, 0.0), 3.0).unwrap();
    assert_eq!(c.length, 47.5);
    assert_eq!(c.lanes, 5);
    assert_eq!(c.order, vec![0]);
    // Spacing 2.5 gives the same 4 gaps; spacing 10 (or more) one gap: the
    // round alone, 28.
    assert_eq!(b.coverage(&m, (0.0, 0.0), 2.5).unwrap().length, 47.5);
    assert_eq!(b.coverage(&m, (0.0, 0.0), 10.0).unwrap().length, 28.0);
    assert_eq!(b.coverage(&m, (0.0, 0.0), 50.0).unwrap().lanes, 2);
    // From (1, 1): the transit to the corner (0, 0) first, √2.
    let c = b.coverage(&m, (1.0, 1.0), 3.0).unwrap();
    assert!(
        (c.length - (47.5 + 2f64.sqrt())).abs() < 1e-12,
        "{}",
        c.length
    );
    // Spacing 1: 10 gaps, 28 + 9·(1 + 4) = 73.
    assert_eq!(b.coverage(&m, (0.0, 0.0), 1.0).unwrap().length, 73.0);
}

#[test]
fn boustrophedon_cell_counts_by_hand() {
    // Square [4, 6]² in [0, 10]²: left, below, above, right — 4 cells, and
    // the trapezoidal decomposition gives the same 4 (its lines at x = 4
    // and 6 are the square's sides).
    let m = square();
    let b = Boustrophedon::build(&m);
    assert_eq!(b.cell_count(), 4);
    assert_eq!(CellDecomposition::build(&m).cell_count(), 4);
    let mut areas = b.areas();
    areas.sort_by(f64::total_cmp);
    assert_eq!(areas, vec![8.0, 8.0, 40.0, 40.0]);
    // The left cell touches below and above; so does the right one.
    let left = b.cell_at((1.0, 5.0)).unwrap();
    let right = b.cell_at((9.0, 5.0)).unwrap();
    let below = b.cell_at((5.0, 1.0)).unwrap();
    let above = b.cell_at((5.0, 9.0)).unwrap();
    let mut lr = vec![below, above];
    lr.sort_unstable();
    assert_eq!(b.adjacency()[left], lr);
    assert_eq!(b.adjacency()[right], lr);
    assert!(b.adjacency()[below].len() == 2 && b.adjacency()[above].len() == 2);

    // Diamond (3, 5), (5, 3), (7, 5), (5, 7): slabs at x = 3, 5, 7. The
    // trapezoidal decomposition cuts below and above the diamond at x = 5
    // (the floor / ceiling edge changes there): 1 + 2 + 2 + 1 = 6 cells.
    // Boustrophedon: x = 5 changes no connectivity, so below and above
    // each stay one cell: left, below, above, right = 4. Areas: 30 each
    // side; below, the floor's height falls from 5 to 3 and rises back
    // over [3, 7]: 2·(5 + 3)/2 twice = 16, and 16 above likewise.
    let m = diamond();
    let b = Boustrophedon::build(&m);
    assert_eq!(CellDecomposition::build(&m).cell_count(), 6);
    assert_eq!(b.cell_count(), 4);
    let mut areas = b.areas();
    areas.sort_by(f64::total_cmp);
    assert_eq!(areas, vec![16.0, 16.0, 30.0, 30.0]);
    assert_eq!(areas.iter().sum::<f64>(), 100.0 - 8.0);
    // The cell above is one polygon: (3, 5) up the edge to the apex (5, 7),
    // down to (7, 5), then the box top back through (5, 10), where its two
    // trapezoids meet: 6 points.
    let above = b.cell_at((5.0, 9.0)).unwrap();
    assert_eq!(
        b.outlines()[above],
        vec![
            (3.0, 5.0),
            (5.0, 7.0),
            (7.0, 5.0),
            (7.0, 10.0),
            (5.0, 10.0),
            (3.0, 10.0)
        ]
    );

    // Triangle (2, 2), (8, 2), (5, 6): the trapezoidal cells below it merge
    // (both between the box bottom and the base), those above do not (the
    // left and right sides differ): left, below, above-left, above-right,
    // right = 5. Boustrophedon: the apex x = 5 is no event, 4 cells.
    let m = triangle();
    assert_eq!(CellDecomposition::build(&m).cell_count(), 5);
    assert_eq!(Boustrophedon::build(&m).cell_count(), 4);

    // The empty box: one cell either way.
    let m = map(BOX);
    assert_eq!(Boustrophedon::build(&m).cell_count(), 1);
    assert_eq!(CellDecomposition::build(&m).cell_count(), 1);
}

#[test]
fn boustrophedon_bad_spacing_is_a_typed_error() {
    let m = square();
    let b = Boustrophedon::build(&m);
    for s in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        match b.coverage(&m, (1.0, 1.0), s) {
            Err(Error::NotPositive { what, .. }) => assert_eq!(what, "spacing"),
            other => panic!("{s}: {other:?}"),
        }
    }
    // Far too fine: refused rather than a billion lanes.
    match b.coverage(&m, (1.0, 1.0), 1e-9) {
        Err(Error::InvalidArgument { what, .. }) => assert_eq!(what, "spacing"),
        other => panic!("{other:?}"),
    }
    // A start inside the square, or outside the box.
    assert!(matches!(
        b.coverage(&m, (5.0, 5.0), 1.0),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        b.coverage(&m, (11.0, 5.0), 1.0),
        Err(Error::InvalidArgument { .. })
    ));
}

#[test]
fn boustrophedon_covers_hand_maps() {
    let rooms = PolygonMap::from_file(std::path::Path::new(&format!(
        "{}/scenes/polygons/rooms.toml",
        common::ROOT
    )))
    .unwrap();
    let maps = [
        square(),
        diamond(),
        triangle(),
        rooms.clone(),
        rooms.grown(0.3, 16).unwrap(),
        // Overlapping squares.
        map(&format!(
            "{BOX}{}{}",
            obstacle("[[2, 2], [6, 2], [6, 6], [2, 6]]"),
            obstacle("[[4, 4], [8, 4], [8, 8], [4, 8]]")
        )),
        // Two squares sharing the side x = 4 (the side stays free).
        map(&format!(
            "{BOX}{}{}",
            obstacle("[[2, 2], [4, 2], [4, 4], [2, 4]]"),
            obstacle("[[4, 2], [6, 2], [6, 4], [4, 4]]")
        )),
        // Two squares touching at the corner (4, 4), and a non-convex U.
        map(&format!(
            "{BOX}{}{}{}",
            obstacle("[[1, 1], [4, 1], [4, 4], [1, 4]]"),
            obstacle("[[4, 4], [6, 4], [6, 6], [4, 6]]"),
            obstacle(
                "[[6.5, 1], [9, 1], [9, 3], [8.5, 3], [8.5, 1.5], [7, 1.5], [7, 3], [6.5, 3]]"
            )
        )),
    ];
    let mut rng = common::rng(1997);
    for m in &maps {
        let b = Boustrophedon::build(m);
        let trap = CellDecomposition::build(m).cell_count();
        assert!(b.cell_count() <= trap, "{} > {trap}", b.cell_count());
        let [x0, y0, x1, y1] = m.bounds();
        let mut done = 0;
        while done < 3 {
            let s = (rng.random_range(x0..x1), rng.random_range(y0..y1));
            if !m.is_free(s) {
                continue;
            }
            done += 1;
            let spacing = rng.random_range(0.3..1.5);
            let area = check_coverage(m, &b, s, spacing);
            assert!(area > 0.0);
        }
    }
    // Connected hand maps: the start's component is all the free space.
    for m in [square(), diamond(), triangle()] {
        let b = Boustrophedon::build(&m);
        let c = b.coverage(&m, (0.5, 0.5), 0.7).unwrap();
        assert_eq!(c.order.len(), b.cell_count());
    }
    // A start on the shared side of two touching squares: free, but in no
    // cell (zero area) — the path is the start alone.
    let m = &maps[6];
    let c = Boustrophedon::build(m)
        .coverage(m, (4.0, 3.0), 1.0)
        .unwrap();
    assert_eq!((c.points.len(), c.length, c.lanes), (1, 0.0, 0));
}

/// The cells of the 4-connected free component of `s` (the decomposition's
/// cells meet along segments, not at corners).
fn component(g: &OccupancyGrid, s: (usize, usize)) -> usize {
    let (w, h) = (g.width(), g.height());
    let mut seen = vec![false; w * h];
    let mut stack = vec![s];
    seen[s.1 * w + s.0] = true;
    let mut n = 0;
    while let Some((x, y)) = stack.pop() {
        n += 1;
        let mut next = Vec::new();
        if x > 0 {
            next.push((x - 1, y));
        }
        if y > 0 {
            next.push((x, y - 1));
        }
        if x + 1 < w {
            next.push((x + 1, y));
        }
        if y + 1 < h {
            next.push((x, y + 1));
        }
        for (a, b) in next {
            if !seen[b * w + a] && g.is_free(a, b) {
                seen[b * w + a] = true;
                stack.push((a, b));
            }
        }
    }
    n
}

#[test]
fn boustrophedon_covers_random_grid_maps() {
    let mut rng = common::rng(2000);
    for round in 0..30 {
        let g = random_grid(&mut rng, 12, 9, 0.3);
        let free = g.free_count();
        if free == 0 {
            continue;
        }
        let radius = if round % 3 == 2 { 0.25 } else { 0.0 };
        let m = PolygonMap::from_grid(&g).grown(radius, 16).unwrap();
        let b = Boustrophedon::build(&m);
        assert!(b.cell_count() <= CellDecomposition::build(&m).cell_count());
        if radius == 0.0 {
            // Every free cell is in exactly one decomposition cell.
            let total: f64 = b.areas().iter().sum();
            assert!((total - free as f64).abs() < 1e-9, "{total} vs {free}");
        }
        for _ in 0..2 {
            let s = random_free(&mut rng, &g);
            if !m.is_free(centre(s)) {
                continue;
            }
            let spacing = rng.random_range(0.3..2.0);
            let area = check_coverage(&m, &b, centre(s), spacing);
            if radius == 0.0 {
                // The visited cells make up the start's 4-connected component.
                let want = component(&g, s) as f64;
                assert!((area - want).abs() < 1e-9, "{area} vs {want}");
            }
        }
    }
}
