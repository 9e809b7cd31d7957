//! Obstacles grown by a disc robot's radius, and the convex pieces that make
//! growing simple.
//!
//! The configuration-space obstacle of a disc of radius `r` is the Minkowski
//! sum of the obstacle and the disc (Lozano-Pérez & Wesley 1979). Every
//! obstacle keeps convex pieces that cover it; the sum of a union is the
//! union of the sums, and the sum of a convex polygon with a disc is the
//! polygon's edges pushed out by `r` joined by circular arcs at the
//! vertices. Each arc is replaced by the polygon **circumscribed** about it
//! (its vertices at `r / cos(δ/2)` from the corner, `δ ≤ 2π / segments`),
//! so the grown piece contains the exact sum: a path that avoids it keeps at
//! least `r` from the obstacle, and is longer than the exact shortest path by
//! at most the factor `1 / cos(δ/2)` along the arcs (1.0048 with the default
//! 32 segments per full turn). The grown pieces overlap one another, which
//! the free-space rule of [`super::PolygonMap`] allows. The box shrinks by
//! `r` on every side.
//!
//! No polygon-offsetting crate is used: growing convex pieces needs none of
//! the general offsetting and boolean machinery, and the union is never
//! formed.

use super::geometry::orient;
use super::{Obstacle, Point, PolygonMap};
use crate::{Error, Result};

/// The default number of segments per full turn of a grown corner's arc.
pub const ARC_SEGMENTS: usize = 32;

impl PolygonMap {
    /// The map a disc robot of `radius` sees: every convex piece grown by
    /// `radius` (arcs as circumscribed polygons of `segments` per full turn,
    /// at least 4) and the box shrunk by it. `radius` 0 gives the map back.
    ///
    /// ```
    /// use armplan::polygon::PolygonMap;
    ///
    /// let map = PolygonMap::from_toml_str(
    ///     "bounds = [0, 0, 10, 10]\n[[obstacle]]\npoints = [[4, 4], [6, 4], [6, 6], [4, 6]]\n",
    ///     "<string>",
    /// )?;
    /// let grown = map.grown(1.0, 32)?;
    /// assert_eq!(grown.bounds(), [1.0, 1.0, 9.0, 9.0]);
    /// assert!(!grown.is_free((3.5, 5.0)));
    /// assert!(grown.is_free((2.9, 5.0)));
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub fn grown(&self, radius: f64, segments: usize) -> Result<PolygonMap> {
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(Error::InvalidArgument {
                what: "radius".into(),
                value: radius.to_string(),
                reason: "must be a finite number ≥ 0".into(),
            });
        }
        if segments < 4 {
            return Err(Error::InvalidArgument {
                what: "arc segments".into(),
                value: segments.to_string(),
                reason: "must be at least 4 per full turn".into(),
            });
        }
        if radius == 0.0 {
            return Ok(self.clone());
        }
        let [x0, y0, x1, y1] = self.bounds;
        let b = [x0 + radius, y0 + radius, x1 - radius, y1 - radius];
        if b[0] > b[2] || b[1] > b[3] {
            return Err(Error::InvalidArgument {
                what: "radius".into(),
                value: radius.to_string(),
                reason: format!(
                    "the robot does not fit in the map's box [{x0}, {y0}] – [{x1}, {y1}]"
                ),
            });
        }
        let mut obstacles = Vec::new();
        for o in &self.obstacles {
            for piece in &o.pieces {
                let g = grow_convex(piece, radius, segments);
                obstacles.push(Obstacle::new(o.name.clone(), vec![g.clone()], vec![g]));
            }
        }
        let mut map = PolygonMap::from_parts(b, obstacles);
        map.radius = self.radius + radius;
        Ok(map)
    }
}

/// The convex polygon `p` (counter-clockwise for [`orient`], no repeated
/// points) grown by `r`, arcs circumscribed with `segments` per full turn.
pub(crate) fn grow_convex(p: &[Point], r: f64, segments: usize) -> Vec<Point> {
    // A piece given the other way round would grow inwards: turn it.
    let area: f64 = (0..p.len())
        .map(|i| orient((0.0, 0.0), p[i], p[(i + 1) % p.len()]))
        .sum();
    let reversed: Vec<Point>;
    let p = if area < 0.0 {
        reversed = p.iter().rev().copied().collect();
        &reversed[..]
    } else {
        p
    };
    let n = p.len();
    let step = std::f64::consts::TAU / segments as f64;
    let mut out = Vec::new();
    for i in 0..n {
        let (a, v, b) = (p[(i + n - 1) % n], p[i], p[(i + 1) % n]);
        // Outward normals of the edges a→v and v→b: the obstacle is on the
        // left, so outward is the right-hand normal (dy, −dx), at the angle
        // atan2(−dx, dy). Round a convex corner it turns by the exterior
        // angle, positively in the orient sense.
        let (t1, mut t2) = (
            (-(v.0 - a.0)).atan2(v.1 - a.1),
            (-(b.0 - v.0)).atan2(b.1 - v.1),
        );
        while t2 < t1 {
            t2 += std::f64::consts::TAU;
        }
        let turn = t2 - t1;
        let m = ((turn / step).ceil() as usize).max(1);
        let delta = turn / m as f64;
        let far = r / (0.5 * delta).cos();
        for k in 0..m {
            let t = t1 + (k as f64 + 0.5) * delta;
            out.push((v.0 + far * t.cos(), v.1 + far * t.sin()));
        }
    }
    out
}

/// Ear-clipping triangulation of a simple polygon given counter-clockwise
/// for [`orient`] (collinear points allowed): triangles, each
/// counter-clockwise, covering it exactly.
pub(crate) fn triangulate(ring: &[Point]) -> Vec<Vec<Point>> {
    let mut idx: Vec<usize> = (0..ring.len()).collect();
    let mut out = Vec::new();
    // Drop collinear points first (they change nothing of the shape).
    let mut changed = true;
    while changed && idx.len() > 3 {
        changed = false;
        for k in 0..idx.len() {
            let n = idx.len();
            let (a, b, c) = (
                ring[idx[(k + n - 1) % n]],
                ring[idx[k]],
                ring[idx[(k + 1) % n]],
            );
            if orient(a, b, c) == 0.0 {
                idx.remove(k);
                changed = true;
                break;
            }
        }
    }
    while idx.len() > 3 {
        let n = idx.len();
        let ear = (0..n).find(|&k| {
            let (ia, ib, ic) = (idx[(k + n - 1) % n], idx[k], idx[(k + 1) % n]);
            let (a, b, c) = (ring[ia], ring[ib], ring[ic]);
            if orient(a, b, c) <= 0.0 {
                return false;
            }
            idx.iter().all(|&j| {
                let p = ring[j];
                j == ia
                    || j == ib
                    || j == ic
                    || p == a
                    || p == b
                    || p == c
                    || !(orient(a, b, p) >= 0.0 && orient(b, c, p) >= 0.0 && orient(c, a, p) >= 0.0)
            })
        });
        // A simple polygon always has an ear; if rounding hides it, clip the
        // most convex corner rather than loop forever.
        let k = ear.unwrap_or_else(|| {
            (0..n)
                .max_by(|&i, &j| {
                    let o = |k: usize| {
                        orient(
                            ring[idx[(k + n - 1) % n]],
                            ring[idx[k]],
                            ring[idx[(k + 1) % n]],
                        )
                    };
                    o(i).total_cmp(&o(j))
                })
                .unwrap_or(0)
        });
        out.push(vec![
            ring[idx[(k + n - 1) % n]],
            ring[idx[k]],
            ring[idx[(k + 1) % n]],
        ]);
        idx.remove(k);
    }
    if idx.len() == 3 {
        out.push(idx.iter().map(|&i| ring[i]).collect());
    }
    out
}
