//! Conservative Douglas–Peucker simplification of obstacle rings.
//!
//! A map converted cell-exactly from a grid ([`PolygonMap::from_grid`]) has
//! a corner at every step of a staircase: tens of thousands on a Moving AI
//! map, which the visibility graph's `O(n²·e)` build cannot afford.
//! [`PolygonMap::simplified`] drops corners the way Douglas & Peucker do
//! (D. H. Douglas & T. K. Peucker, "Algorithms for the reduction of the
//! number of points required to represent a digitized line or its
//! caricature", *The Canadian Cartographer* 10(2), 1973): a run of a ring
//! from vertex `a` to vertex `b` is replaced by the chord `a b` when every
//! vertex between lies within the tolerance of it; otherwise the run splits
//! at its farthest vertex and each half is tried again.
//!
//! # Conservative
//!
//! Plain Douglas–Peucker moves the boundary both ways, so a path that avoids
//! the simplified obstacles could cut through the real ones. Here a chord is
//! only accepted when the region between it and the run it replaces (its
//! *pocket*) lies on the free side of the run, so the simplified obstacle
//! **contains** the original one and reaches at most the tolerance beyond
//! it. With the obstacle on the left of every ring edge, the chord `a → b`
//! is accepted when
//!
//! 1. every vertex `v` of the run is on its left or on it
//!    (`orient(a, b, v) ≥ 0`) and within the tolerance of the line;
//! 2. the run advances along the chord (the projections of `a, v₁, …, b`
//!    onto it never go back), so the pocket is the region between the chord
//!    and a graph over it: convex strips, one per run edge, that become
//!    pieces of the obstacle (the pieces still cover it exactly, so growing
//!    by a radius stays exact);
//! 3. `a` and `b` are not pinch points (a corner a ring passes twice, or two
//!    rings share);
//! 4. no other edge of the obstacle, original or an accepted chord, meets the
//!    chord, except the edges that end at `a` or start at `b` touching only
//!    there; and no other vertex of the obstacle lies inside the pocket.
//!
//! Conditions 3 and 4 keep every ring simple and the pockets disjoint from
//! each other and from the obstacle, so the even–odd rule the predicates use
//! still holds. A hole whose two halves both collapse to their chord is
//! filled (its pockets cover it) and its ring is dropped. Outer corners
//! (convex ones) are never cut: their run lies on the chord's right.
//!
//! Each chord test looks up only the edges and vertices near the pocket in
//! a bucket grid, so simplifying costs about `O(n log n)` chord tests of
//! `O(run + nearby edges)` each.

use std::collections::HashMap;

use super::geometry::{dist, orient, segments_meet};
use super::{Obstacle, Point, PolygonMap};
use crate::{Error, Result};

impl PolygonMap {
    /// The map with every obstacle ring simplified conservatively (see the
    /// module notes of this file): each simplified obstacle contains the
    /// original and reaches at most `tolerance` (map units; cells for a
    /// grid map) beyond it, so a path free on the simplified map is free on
    /// this one. `tolerance` 0 gives the map back; it must be finite and
    /// ≥ 0. The box is unchanged.
    ///
    /// ```
    /// use armplan::grid::OccupancyGrid;
    /// use armplan::polygon::PolygonMap;
    ///
    /// // A 4 × 2 block with a one-cell notch in its top side.
    /// let grid = OccupancyGrid::from_ascii_str("......\n.#.##.\n.####.\n......\n", "<string>")?;
    /// let map = PolygonMap::from_grid(&grid);
    /// assert_eq!(map.obstacles()[0].rings()[0].len(), 8);
    /// // The notch is 1 deep: a tolerance of 1 fills it, 0.5 does not.
    /// assert_eq!(map.simplified(1.0)?.obstacles()[0].rings()[0].len(), 4);
    /// assert_eq!(map.simplified(0.5)?.obstacles()[0].rings()[0].len(), 8);
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub fn simplified(&self, tolerance: f64) -> Result<PolygonMap> {
        if !(tolerance.is_finite() && tolerance >= 0.0) {
            return Err(Error::InvalidArgument {
                what: "simplification tolerance".into(),
                value: tolerance.to_string(),
                reason: "must be a finite number ≥ 0".into(),
            });
        }
        if tolerance == 0.0 {
            return Ok(self.clone());
        }
        let obstacles = self
            .obstacles
            .iter()
            .map(|o| simplify_obstacle(o, tolerance))
            .collect();
        let mut map = PolygonMap::from_parts(self.bounds, obstacles);
        map.radius = self.radius;
        Ok(map)
    }

    /// The number of ring corners of all obstacles.
    pub fn corner_count(&self) -> usize {
        self.obstacles
            .iter()
            .flat_map(|o| o.rings())
            .map(Vec::len)
            .sum()
    }
}

/// A uniform bucket grid over an obstacle's edges and vertices.
struct Buckets {
    origin: Point,
    size: f64,
    cols: usize,
    rows: usize,
    /// Per bucket: indices into `Simplifier::edges`.
    edges: Vec<Vec<usize>>,
    /// Per bucket: (ring, vertex index).
    vertices: Vec<Vec<(usize, usize)>>,
}

impl Buckets {
    fn new(bbox: [f64; 4], size: f64) -> Self {
        let cols = (((bbox[2] - bbox[0]) / size).floor() as usize + 1).min(4096);
        let rows = (((bbox[3] - bbox[1]) / size).floor() as usize + 1).min(4096);
        let size = size
            .max((bbox[2] - bbox[0]) / cols as f64)
            .max((bbox[3] - bbox[1]) / rows as f64)
            * (1.0 + 1e-9);
        Buckets {
            origin: (bbox[0], bbox[1]),
            size,
            cols,
            rows,
            edges: vec![Vec::new(); cols * rows],
            vertices: vec![Vec::new(); cols * rows],
        }
    }

    /// The bucket range `(c0, r0, c1, r1)` (inclusive) covering a box.
    fn range(&self, lo: Point, hi: Point) -> (usize, usize, usize, usize) {
        let c =
            |v: f64, o: f64, n: usize| (((v - o) / self.size).floor().max(0.0) as usize).min(n - 1);
        (
            c(lo.0, self.origin.0, self.cols),
            c(lo.1, self.origin.1, self.rows),
            c(hi.0, self.origin.0, self.cols),
            c(hi.1, self.origin.1, self.rows),
        )
    }

    fn insert_edge(&mut self, id: usize, a: Point, b: Point) {
        let (c0, r0, c1, r1) =
            self.range((a.0.min(b.0), a.1.min(b.1)), (a.0.max(b.0), a.1.max(b.1)));
        for r in r0..=r1 {
            for c in c0..=c1 {
                let k = r * self.cols + c;
                if segment_near_box(a, b, self.bucket_box(c, r)) {
                    self.edges[k].push(id);
                }
            }
        }
    }

    fn bucket_box(&self, c: usize, r: usize) -> [f64; 4] {
        let x = self.origin.0 + c as f64 * self.size;
        let y = self.origin.1 + r as f64 * self.size;
        [x, y, x + self.size, y + self.size]
    }
}

/// Whether segment `a b` may meet the closed box (a cheap, conservative
/// test: the box's centre within half its diagonal of the segment).
fn segment_near_box(a: Point, b: Point, bx: [f64; 4]) -> bool {
    let c = (0.5 * (bx[0] + bx[2]), 0.5 * (bx[1] + bx[3]));
    let half = 0.5 * (bx[2] - bx[0]).hypot(bx[3] - bx[1]);
    point_segment_distance(c, a, b) <= half * (1.0 + 1e-9) + 1e-12
}

fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let l2 = dx * dx + dy * dy;
    if l2 == 0.0 {
        return dist(p, a);
    }
    let t = (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / l2).clamp(0.0, 1.0);
    dist(p, (a.0 + t * dx, a.1 + t * dy))
}

/// One edge of the obstacle: an original ring edge or an accepted chord.
#[derive(Clone, Copy)]
struct Edge {
    a: Point,
    b: Point,
    /// `Some((ring, i))` for the original edge from vertex `i` to `i + 1`.
    original: Option<(usize, usize)>,
}

struct Simplifier<'a> {
    rings: &'a [Vec<Point>],
    tol: f64,
    edges: Vec<Edge>,
    buckets: Buckets,
    /// Corners that occur more than once in the obstacle's rings.
    pinch: HashMap<(u64, u64), usize>,
    /// Per-edge stamp of the last query that looked at it.
    seen: Vec<u32>,
    stamp: u32,
    /// The pockets' convex strips.
    pieces: Vec<Vec<Point>>,
}

fn key(p: Point) -> (u64, u64) {
    // +0.0 and −0.0 are one corner.
    ((p.0 + 0.0).to_bits(), (p.1 + 0.0).to_bits())
}

fn simplify_obstacle(o: &Obstacle, tol: f64) -> Obstacle {
    let rings = o.rings();
    let total: usize = rings.iter().map(Vec::len).sum();
    let [x0, y0, x1, y1] = o.bbox;
    let area = ((x1 - x0) * (y1 - y0)).max(1e-300);
    // About four corners per bucket, and buckets no smaller than the
    // tolerance (a pocket is at most that thick).
    let size = (area / (total.max(1) as f64 / 4.0))
        .sqrt()
        .max(tol)
        .max(1e-9);
    let mut s = Simplifier {
        rings,
        tol,
        edges: Vec::with_capacity(total * 2),
        buckets: Buckets::new(o.bbox, size),
        pinch: HashMap::new(),
        seen: Vec::new(),
        stamp: 0,
        pieces: Vec::new(),
    };
    for (r, ring) in rings.iter().enumerate() {
        let n = ring.len();
        for i in 0..n {
            *s.pinch.entry(key(ring[i])).or_insert(0) += 1;
            s.add_edge(ring[i], ring[(i + 1) % n], Some((r, i)));
            let (c, rr, _, _) = s.buckets.range(ring[i], ring[i]);
            let k = rr * s.buckets.cols + c;
            s.buckets.vertices[k].push((r, i));
        }
    }
    let mut out_rings = Vec::with_capacity(rings.len());
    for (r, ring) in rings.iter().enumerate() {
        let n = ring.len();
        if n <= 3 {
            out_rings.push(ring.clone());
            continue;
        }
        let i0 = (0..n)
            .min_by(|&i, &j| {
                ring[i]
                    .0
                    .total_cmp(&ring[j].0)
                    .then(ring[i].1.total_cmp(&ring[j].1))
            })
            .unwrap_or(0);
        let i1 = (0..n)
            .max_by(|&i, &j| dist(ring[i0], ring[i]).total_cmp(&dist(ring[i0], ring[j])))
            .unwrap_or(0);
        let mut keep = vec![false; n];
        keep[i0] = true;
        keep[i1] = true;
        s.run(r, i0, i1, &mut keep);
        s.run(r, i1, i0, &mut keep);
        let kept: Vec<Point> = (0..n).filter(|&i| keep[i]).map(|i| ring[i]).collect();
        if kept.len() >= 3 {
            out_rings.push(kept);
        } else if signed_area(ring) > 0.0 {
            // Only a hole (negative area: obstacle on the left, outside)
            // can collapse; anything else keeps its ring as it was.
            out_rings.push(ring.clone());
        }
    }
    let mut pieces = o.pieces().to_vec();
    pieces.append(&mut s.pieces);
    Obstacle::new(o.name.clone(), out_rings, pieces)
}

/// Twice the signed area in the [`orient`] sense (positive when the ring
/// has its inside on the left).
fn signed_area(ring: &[Point]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum()
}

impl Simplifier<'_> {
    fn add_edge(&mut self, a: Point, b: Point, original: Option<(usize, usize)>) {
        let id = self.edges.len();
        self.edges.push(Edge { a, b, original });
        self.seen.push(0);
        self.buckets.insert_edge(id, a, b);
    }

    /// Simplifies the run of ring `r` from vertex `a` to vertex `b`
    /// (cyclically), marking the vertices it keeps. Depth first, first half
    /// first, with an explicit stack (a run can be as long as the ring).
    fn run(&mut self, r: usize, a: usize, b: usize, keep: &mut [bool]) {
        let rings = self.rings;
        let ring = &rings[r];
        let n = ring.len();
        let mut stack = vec![(a, b)];
        while let Some((a, b)) = stack.pop() {
            let len = (b + n - a) % n;
            if len <= 1 {
                continue;
            }
            if self.chord_ok(r, a, b) {
                self.accept(r, a, b);
                continue;
            }
            // Split where the run pokes out right of the chord (the vertex
            // farthest right, a corner every conservative chord keeps), or
            // else at the vertex farthest from it (first of ties).
            let (pa, pb) = (ring[a], ring[b]);
            let mut right = (0.0, None);
            let mut far = (-1.0, (a + 1) % n);
            for k in 1..len {
                let i = (a + k) % n;
                let o = orient(pa, pb, ring[i]);
                if o < right.0 {
                    right = (o, Some(i));
                }
                let d = point_segment_distance(ring[i], pa, pb);
                if d > far.0 {
                    far = (d, i);
                }
            }
            let m = right.1.unwrap_or(far.1);
            keep[m] = true;
            stack.push((m, b));
            stack.push((a, m));
        }
    }

    /// The run's points `a, v₁, …, b`.
    fn run_points(&self, r: usize, a: usize, b: usize) -> Vec<Point> {
        let rings = self.rings;
        let ring = &rings[r];
        let n = ring.len();
        let len = (b + n - a) % n;
        (0..=len).map(|k| ring[(a + k) % n]).collect()
    }

    /// Conditions 1–4 of the module notes for the chord from vertex `a` to
    /// vertex `b` of ring `r`.
    fn chord_ok(&mut self, r: usize, a: usize, b: usize) -> bool {
        let rings = self.rings;
        let ring = &rings[r];
        let n = ring.len();
        let (pa, pb) = (ring[a], ring[b]);
        let l = dist(pa, pb);
        if l == 0.0 {
            return false;
        }
        let pts = self.run_points(r, a, b);
        let u = ((pb.0 - pa.0) / l, (pb.1 - pa.1) / l);
        // 1 and 2: left of the chord, within the tolerance, advancing.
        for w in pts.windows(2) {
            if (w[1].0 - w[0].0) * (pb.0 - pa.0) + (w[1].1 - w[0].1) * (pb.1 - pa.1) < 0.0 {
                return false;
            }
        }
        for &v in &pts[1..pts.len() - 1] {
            if orient(pa, pb, v) < 0.0 {
                return false;
            }
            let s = u.0 * (v.1 - pa.1) - u.1 * (v.0 - pa.0);
            if s > self.tol {
                return false;
            }
        }
        // 3: no pinch ends.
        if self.pinch.get(&key(pa)).copied().unwrap_or(0) > 1
            || self.pinch.get(&key(pb)).copied().unwrap_or(0) > 1
        {
            return false;
        }
        // 4: other edges and vertices near the pocket.
        let (mut lo, mut hi) = (pa, pa);
        for &p in &pts {
            lo = (lo.0.min(p.0), lo.1.min(p.1));
            hi = (hi.0.max(p.0), hi.1.max(p.1));
        }
        let (c0, r0, c1, r1) = self.buckets.range(lo, hi);
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.seen.iter_mut().for_each(|s| *s = 0);
            self.stamp = 1;
        }
        let in_run = |ring_id: usize, i: usize, last_inclusive: bool| {
            let k = (i + n - a) % n;
            let len = (b + n - a) % n;
            ring_id == r && if last_inclusive { k <= len } else { k < len }
        };
        let reach = self.tol + 0.5 * self.buckets.size * std::f64::consts::SQRT_2;
        for row in r0..=r1 {
            for col in c0..=c1 {
                let bx = self.buckets.bucket_box(col, row);
                let centre = (0.5 * (bx[0] + bx[2]), 0.5 * (bx[1] + bx[3]));
                if point_segment_distance(centre, pa, pb) > reach * (1.0 + 1e-9) {
                    continue;
                }
                let k = row * self.buckets.cols + col;
                for j in 0..self.buckets.edges[k].len() {
                    let id = self.buckets.edges[k][j];
                    if self.seen[id] == self.stamp {
                        continue;
                    }
                    self.seen[id] = self.stamp;
                    let e = self.edges[id];
                    if let Some((er, ei)) = e.original {
                        if in_run(er, ei, false) {
                            continue;
                        }
                    }
                    if !segments_meet(pa, pb, e.a, e.b) {
                        continue;
                    }
                    if !touches_only_at_end(pa, pb, e.a, e.b) {
                        return false;
                    }
                }
                for &(vr, vi) in &self.buckets.vertices[k] {
                    if in_run(vr, vi, true) {
                        continue;
                    }
                    if in_pocket(&pts, self.rings[vr][vi]) {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// Records the chord and its pocket's strips.
    fn accept(&mut self, r: usize, a: usize, b: usize) {
        let pts = self.run_points(r, a, b);
        let (pa, pb) = (pts[0], pts[pts.len() - 1]);
        let l2 = (pb.0 - pa.0).powi(2) + (pb.1 - pa.1).powi(2);
        let proj = |p: Point| {
            let t = ((p.0 - pa.0) * (pb.0 - pa.0) + (p.1 - pa.1) * (pb.1 - pa.1)) / l2;
            (pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1))
        };
        for w in pts.windows(2) {
            let (p, q) = (w[0], w[1]);
            // Along the chord, up the far side, back along the run edge:
            // counter-clockwise for orient (the run is on the left).
            let mut strip: Vec<Point> = Vec::with_capacity(4);
            for c in [proj(p), proj(q), q, p] {
                if strip.last() != Some(&c) && strip.first() != Some(&c) {
                    strip.push(c);
                }
            }
            if strip.len() >= 3 && signed_area(&strip) > 0.0 {
                self.pieces.push(strip);
            }
        }
        self.add_edge(pa, pb, None);
    }
}

/// Whether segment `c d`, which meets the chord `a b`, only touches it at a
/// shared end (`c` or `d` equal to `a` or `b`) without running along it.
fn touches_only_at_end(a: Point, b: Point, c: Point, d: Point) -> bool {
    // The reversed chord itself (a hole whose other half collapsed).
    if (c, d) == (b, a) {
        return true;
    }
    let shared = [a, b].into_iter().find(|&e| e == c || e == d);
    let Some(e) = shared else {
        return false;
    };
    let other = if c == e { d } else { c };
    if other == a || other == b {
        // The same chord again, or a run of two points.
        return false;
    }
    // Collinear and pointing along the chord: it overlaps.
    !(orient(a, b, other) == 0.0
        && ((other.0 - e.0) * ((a.0 + b.0) - 2.0 * e.0)
            + (other.1 - e.1) * ((a.1 + b.1) - 2.0 * e.1))
            > 0.0)
}

/// Whether `p` lies strictly inside the pocket between the chord
/// `pts[0] → pts[last]` and the run `pts` (which advances along the chord
/// and lies on its left).
fn in_pocket(pts: &[Point], p: Point) -> bool {
    let (a, b) = (pts[0], pts[pts.len() - 1]);
    let l = dist(a, b);
    let u = ((b.0 - a.0) / l, (b.1 - a.1) / l);
    let frame = |q: Point| {
        let (dx, dy) = (q.0 - a.0, q.1 - a.1);
        (dx * u.0 + dy * u.1, u.0 * dy - u.1 * dx)
    };
    let (t, s) = frame(p);
    if t <= 0.0 || t >= l || s <= 0.0 {
        return false;
    }
    let mut height = f64::INFINITY;
    let mut covered = false;
    for w in pts.windows(2) {
        let ((t0, s0), (t1, s1)) = (frame(w[0]), frame(w[1]));
        if t1 <= t0 || t < t0 || t > t1 {
            continue;
        }
        covered = true;
        let h = s0 + (s1 - s0) * (t - t0) / (t1 - t0);
        height = height.min(h);
    }
    covered && s < height
}
