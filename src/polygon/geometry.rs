//! The predicates the polygon planners share: orientation, points on
//! segments, points strictly inside an obstacle, and whether a segment
//! stays in the free space.
//!
//! Free space is closed: the bounding box minus the *open* interiors of the
//! obstacles, so a path may touch obstacle corners and run along edges.
//! Orientation signs are computed in plain `f64`; on maps whose coordinates
//! are integers or halves (every map converted from a grid, with cell-centre
//! endpoints) every product is exact, so the predicates are exact there.

use super::{Obstacle, Point};

/// Twice the signed area of the triangle `a, b, c`: positive when `c` lies
/// to the left of the directed line `a → b`.
#[inline]
pub fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

/// Euclidean distance.
#[inline]
pub fn dist(a: Point, b: Point) -> f64 {
    (a.0 - b.0).hypot(a.1 - b.1)
}

/// Whether `p`, known to be collinear with `a` and `b`, lies on the closed
/// segment `a b`.
#[inline]
fn within(a: Point, b: Point, p: Point) -> bool {
    p.0 >= a.0.min(b.0) && p.0 <= a.0.max(b.0) && p.1 >= a.1.min(b.1) && p.1 <= a.1.max(b.1)
}

/// Whether `p` lies on the closed segment `a b`.
#[inline]
pub fn on_segment(a: Point, b: Point, p: Point) -> bool {
    orient(a, b, p) == 0.0 && within(a, b, p)
}

/// Whether the closed segments `a b` and `c d` share a point.
pub fn segments_meet(a: Point, b: Point, c: Point, d: Point) -> bool {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return true;
    }
    (o1 == 0.0 && within(a, b, c))
        || (o2 == 0.0 && within(a, b, d))
        || (o3 == 0.0 && within(c, d, a))
        || (o4 == 0.0 && within(c, d, b))
}

/// Whether `p` is on the boundary of `obstacle` (on one of its ring edges).
pub fn on_boundary(obstacle: &Obstacle, p: Point) -> bool {
    obstacle.edges().any(|(a, b)| on_segment(a, b, p))
}

/// Whether `p` lies in the open interior of `obstacle` (even–odd rule over
/// its rings, boundary excluded).
pub fn strictly_inside(obstacle: &Obstacle, p: Point) -> bool {
    let [x0, y0, x1, y1] = obstacle.bbox;
    if p.0 <= x0 || p.0 >= x1 || p.1 <= y0 || p.1 >= y1 {
        return false;
    }
    let mut inside = false;
    for (a, b) in obstacle.edges() {
        if on_segment(a, b, p) {
            return false;
        }
        // Half-open rule on y: an edge counts when it straddles the
        // horizontal line through p, and its crossing lies right of p.
        if (a.1 > p.1) != (b.1 > p.1) {
            let t = (p.1 - a.1) / (b.1 - a.1);
            let x = a.0 + t * (b.0 - a.0);
            if x > p.0 {
                inside = !inside;
            }
        }
    }
    inside
}

/// Whether the segment `p q` avoids the open interior of `obstacle`.
///
/// A proper crossing of a ring edge enters the interior (the obstacle lies
/// on one side of every edge). Otherwise the segment only touches the
/// boundary, at parameters `t` where a ring vertex lies on it or it ends on
/// an edge; between two consecutive touches it lies wholly inside or wholly
/// outside, and its midpoint there decides. A piece that runs along an edge
/// is on the boundary, which is free.
pub fn segment_clear(obstacle: &Obstacle, p: Point, q: Point) -> bool {
    let [x0, y0, x1, y1] = obstacle.bbox;
    if p.0.max(q.0) <= x0 || p.0.min(q.0) >= x1 || p.1.max(q.1) <= y0 || p.1.min(q.1) >= y1 {
        return true;
    }
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let len2 = dx * dx + dy * dy;
    if len2 == 0.0 {
        return !strictly_inside(obstacle, p);
    }
    let param = |c: Point| ((c.0 - p.0) * dx + (c.1 - p.1) * dy) / len2;
    let mut ts: Vec<f64> = vec![0.0, 1.0];
    // Pieces lying along an edge: (t0, t1) ranges that are boundary.
    let mut along: Vec<(f64, f64)> = Vec::new();
    for (a, b) in obstacle.edges() {
        let (o1, o2) = (orient(p, q, a), orient(p, q, b));
        if o1 * o2 > 0.0 {
            continue;
        }
        let (o3, o4) = (orient(a, b, p), orient(a, b, q));
        if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
            return false;
        }
        if o1 == 0.0 && o2 == 0.0 {
            let (ta, tb) = (param(a), param(b));
            let (lo, hi) = (ta.min(tb).max(0.0), ta.max(tb).min(1.0));
            if lo < hi {
                along.push((lo, hi));
            }
        }
        for (o, c) in [(o1, a), (o2, b)] {
            if o == 0.0 && within(p, q, c) {
                ts.push(param(c));
            }
        }
    }
    ts.sort_by(f64::total_cmp);
    ts.dedup();
    for w in ts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        if t1 <= t0 {
            continue;
        }
        if along.iter().any(|&(lo, hi)| lo <= t0 && t1 <= hi) {
            continue;
        }
        let t = 0.5 * (t0 + t1);
        if strictly_inside(obstacle, (p.0 + t * dx, p.1 + t * dy)) {
            return false;
        }
    }
    true
}
