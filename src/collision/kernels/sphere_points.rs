//! Sphere–point-cloud overlap: is any point within `r + point_radius` of the
//! sphere centre?
//!
//! Two structures answer it fast for clouds of 10⁵ points:
//! - a **distance grid**: voxels of edge `h` over the cloud's bounds padded by
//!   `pad`, each holding the exact distance `D` from its centre to the nearest
//!   point. Distance is 1-Lipschitz, so for a centre `c` in voxel `v` the true
//!   distance lies in `D(v) ± h√3/2`; most queries end there;
//! - a **k-d tree** (Bentley 1975; implicit, median splits on the widest axis)
//!   answers the queries that fall in that band exactly, stopping at the first
//!   point found within range.
//!
//! Centres outside the padded grid are at least `pad` from every point.

use std::cmp::Ordering;

/// A point-cloud obstacle with its acceleration structures.
#[derive(Debug, Clone)]
pub struct PointCloud {
    /// Points, in k-d tree order.
    points: Vec<[f32; 3]>,
    /// Split axis of the node stored at each index.
    axis: Vec<u8>,
    /// Radius of every point (m).
    pub radius: f32,
    grid: DistanceGrid,
}

#[derive(Debug, Clone, Default)]
struct DistanceGrid {
    origin: [f32; 3],
    h: f32,
    dims: [usize; 3],
    dist: Vec<f32>,
    pad: f32,
}

impl PointCloud {
    /// Most voxels a distance grid may hold (16 MiB of f32).
    pub const MAX_VOXELS: usize = 4 << 20;

    /// Builds the structures. `pad` (m) is the largest query radius the grid
    /// must answer for (robot sphere radius + point radius); larger queries
    /// fall back to the tree.
    pub fn new(points: Vec<[f32; 3]>, radius: f32, pad: f32) -> PointCloud {
        let mut pc = PointCloud {
            axis: vec![0; points.len()],
            points,
            radius,
            grid: DistanceGrid::default(),
        };
        let n = pc.points.len();
        pc.build(0, n);
        pc.grid = pc.build_grid(pad.max(0.0));
        pc
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// `true` for an empty cloud.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The points (in tree order).
    pub fn points(&self) -> &[[f32; 3]] {
        &self.points
    }

    fn build(&mut self, lo: usize, hi: usize) {
        if hi - lo <= 1 {
            return;
        }
        let slice = &self.points[lo..hi];
        let mut mn = [f32::INFINITY; 3];
        let mut mx = [f32::NEG_INFINITY; 3];
        for p in slice {
            for k in 0..3 {
                mn[k] = mn[k].min(p[k]);
                mx[k] = mx[k].max(p[k]);
            }
        }
        let ax = (0..3)
            .max_by(|&a, &b| (mx[a] - mn[a]).total_cmp(&(mx[b] - mn[b])))
            .unwrap_or(0);
        let mid = (hi - lo) / 2;
        self.points[lo..hi].select_nth_unstable_by(mid, |a, b| {
            a[ax].partial_cmp(&b[ax]).unwrap_or(Ordering::Equal)
        });
        self.axis[lo + mid] = ax as u8;
        self.build(lo, lo + mid);
        self.build(lo + mid + 1, hi);
    }

    /// Squared distance from `c` to the nearest point (∞ for an empty cloud).
    pub fn nearest_distance2(&self, c: [f32; 3]) -> f32 {
        let mut best = f32::INFINITY;
        self.nearest(0, self.points.len(), c, &mut best);
        best
    }

    fn nearest(&self, lo: usize, hi: usize, c: [f32; 3], best: &mut f32) {
        if lo >= hi {
            return;
        }
        let mid = lo + (hi - lo) / 2;
        let p = self.points[mid];
        let d2 = dist2(p, c);
        if d2 < *best {
            *best = d2;
        }
        if hi - lo == 1 {
            return;
        }
        let ax = self.axis[mid] as usize;
        let diff = c[ax] - p[ax];
        let (near, far) = if diff < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.nearest(near.0, near.1, c, best);
        if diff * diff < *best {
            self.nearest(far.0, far.1, c, best);
        }
    }

    /// `true` when some point lies within `range` of `c` (tree only).
    pub fn any_within_tree(&self, c: [f32; 3], range: f32) -> bool {
        self.within(0, self.points.len(), c, range * range)
    }

    fn within(&self, lo: usize, hi: usize, c: [f32; 3], r2: f32) -> bool {
        if lo >= hi {
            return false;
        }
        let mid = lo + (hi - lo) / 2;
        let p = self.points[mid];
        if dist2(p, c) <= r2 {
            return true;
        }
        if hi - lo == 1 {
            return false;
        }
        let ax = self.axis[mid] as usize;
        let diff = c[ax] - p[ax];
        let (near, far) = if diff < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.within(near.0, near.1, c, r2)
            || (diff * diff <= r2 && self.within(far.0, far.1, c, r2))
    }

    /// Calls `f` with every point within `range` of `c` (tree search).
    pub fn for_each_within(&self, c: [f32; 3], range: f32, f: &mut dyn FnMut([f32; 3])) {
        self.visit(0, self.points.len(), c, range * range, f);
    }

    fn visit(&self, lo: usize, hi: usize, c: [f32; 3], r2: f32, f: &mut dyn FnMut([f32; 3])) {
        if lo >= hi {
            return;
        }
        let mid = lo + (hi - lo) / 2;
        let p = self.points[mid];
        if dist2(p, c) <= r2 {
            f(p);
        }
        if hi - lo == 1 {
            return;
        }
        let ax = self.axis[mid] as usize;
        let diff = c[ax] - p[ax];
        if diff <= 0.0 || diff * diff <= r2 {
            self.visit(lo, mid, c, r2, f);
        }
        if diff >= 0.0 || diff * diff <= r2 {
            self.visit(mid + 1, hi, c, r2, f);
        }
    }

    fn build_grid(&self, pad: f32) -> DistanceGrid {
        if self.points.is_empty() {
            return DistanceGrid::default();
        }
        let mut mn = [f32::INFINITY; 3];
        let mut mx = [f32::NEG_INFINITY; 3];
        for p in &self.points {
            for k in 0..3 {
                mn[k] = mn[k].min(p[k]);
                mx[k] = mx[k].max(p[k]);
            }
        }
        let ext: [f32; 3] = std::array::from_fn(|k| mx[k] - mn[k] + 2.0 * pad);
        let volume = ext.iter().product::<f32>().max(1e-9);
        let h = (volume / Self::MAX_VOXELS as f32).cbrt().max(0.02);
        let dims: [usize; 3] = std::array::from_fn(|k| ((ext[k] / h).ceil() as usize).max(1));
        let origin: [f32; 3] = std::array::from_fn(|k| mn[k] - pad);
        let total = dims[0] * dims[1] * dims[2];
        let at = |i: usize| {
            let x = i % dims[0];
            let y = (i / dims[0]) % dims[1];
            let z = i / (dims[0] * dims[1]);
            [
                origin[0] + (x as f32 + 0.5) * h,
                origin[1] + (y as f32 + 0.5) * h,
                origin[2] + (z as f32 + 0.5) * h,
            ]
        };
        #[cfg(feature = "parallel")]
        let dist: Vec<f32> = {
            use rayon::prelude::*;
            (0..total)
                .into_par_iter()
                .map(|i| self.nearest_distance2(at(i)).sqrt())
                .collect()
        };
        #[cfg(not(feature = "parallel"))]
        let dist: Vec<f32> = (0..total)
            .map(|i| self.nearest_distance2(at(i)).sqrt())
            .collect();
        DistanceGrid {
            origin,
            h,
            dims,
            dist,
            pad,
        }
    }

    /// A conservative quick test from the distance grid alone: `false` only
    /// when the sphere `(c, r)` surely touches no point. Used as the coarse
    /// pass for a link's bounding sphere.
    #[inline]
    pub fn may_touch(&self, c: [f32; 3], r: f32) -> bool {
        let Some(range) = self.reach(r) else {
            return false;
        };
        match self.grid_distance(c) {
            Some(d) => d - self.grid.h * 0.866_025_4 <= range,
            None => self.grid.pad < range,
        }
    }

    /// How near a point's centre must be for a sphere of radius `r` to
    /// touch it (`r` + the point radius); `None` for an empty cloud.
    #[inline]
    fn reach(&self, r: f32) -> Option<f32> {
        (!self.points.is_empty()).then_some(r + self.radius)
    }

    /// The distance grid's value at the cell holding `c` (the distance from
    /// that cell's centre to the nearest point), or `None` outside the grid
    /// (where every point is at least `pad` away).
    #[inline]
    fn grid_distance(&self, c: [f32; 3]) -> Option<f32> {
        let g = &self.grid;
        let mut idx = [0usize; 3];
        for k in 0..3 {
            let f = (c[k] - g.origin[k]) / g.h;
            if !(f >= 0.0 && (f as usize) < g.dims[k]) {
                return None;
            }
            idx[k] = f as usize;
        }
        Some(g.dist[idx[0] + g.dims[0] * (idx[1] + g.dims[1] * idx[2])])
    }

    /// `true` when a sphere `(c, r)` touches any point (with the cloud's point radius).
    #[inline]
    pub fn any(&self, c: [f32; 3], r: f32) -> bool {
        let Some(range) = self.reach(r) else {
            return false;
        };
        match self.grid_distance(c) {
            Some(d) => {
                let band = self.grid.h * 0.866_025_4;
                if d - band > range {
                    return false;
                }
                if d + band <= range {
                    return true;
                }
            }
            None if self.grid.pad >= range => return false,
            None => {}
        }
        self.any_within_tree(c, range)
    }
}

#[inline(always)]
fn dist2(a: [f32; 3], b: [f32; 3]) -> f32 {
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    fn cloud(n: usize, seed: u64) -> Vec<[f32; 3]> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        // A noisy table surface and a box of points above it.
        (0..n)
            .map(|i| {
                if i % 3 == 0 {
                    std::array::from_fn(|_| rng.random_range(0.2f32..0.5))
                } else {
                    [
                        rng.random_range(-0.5f32..0.5),
                        rng.random_range(-0.5f32..0.5),
                        rng.random_range(0.0f32..0.01),
                    ]
                }
            })
            .collect()
    }

    #[test]
    fn matches_brute_force() {
        let pts = cloud(5000, 7);
        let pc = PointCloud::new(pts.clone(), 0.005, 0.2);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(8);
        let mut hits = 0;
        for _ in 0..3000 {
            let c: [f32; 3] = std::array::from_fn(|_| rng.random_range(-0.8f32..0.8));
            let r = rng.random_range(0.01f32..0.3);
            let nearest = pts
                .iter()
                .map(|p| dist2(*p, c))
                .fold(f32::INFINITY, f32::min)
                .sqrt();
            assert!((pc.nearest_distance2(c).sqrt() - nearest).abs() < 1e-6);
            if (nearest - (r + 0.005)).abs() < 1e-5 {
                continue;
            }
            let want = nearest <= r + 0.005;
            hits += want as usize;
            assert_eq!(pc.any(c, r), want, "c {c:?} r {r} nearest {nearest}");
            assert_eq!(pc.any_within_tree(c, r + 0.005), want);
        }
        assert!(
            hits > 300 && hits < 2700,
            "cases should mix hits and misses: {hits}"
        );
    }

    #[test]
    fn matches_parry_balls() {
        use crate::collision::kernels::tests_support::{parry_intersects, ParryShape};
        let pts = cloud(300, 9);
        let pc = PointCloud::new(pts.clone(), 0.01, 0.2);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(10);
        for _ in 0..300 {
            let c: [f32; 3] = std::array::from_fn(|_| rng.random_range(-0.6f32..0.6));
            let r = rng.random_range(0.01f32..0.2);
            let mut want = Some(false);
            for p in &pts {
                match parry_intersects(c, r, &ParryShape::Ball(0.01), *p, [0.0, 0.0, 0.0, 1.0]) {
                    Some(true) => want = Some(true),
                    None if want == Some(false) => want = None,
                    _ => {}
                }
            }
            if let Some(w) = want {
                assert_eq!(pc.any(c, r), w);
            }
        }
    }

    #[test]
    fn empty_and_far() {
        let pc = PointCloud::new(Vec::new(), 0.01, 0.1);
        assert!(!pc.any([0.0; 3], 1.0));
        let pc = PointCloud::new(vec![[0.0; 3]], 0.0, 0.1);
        assert!(!pc.any([5.0, 0.0, 0.0], 0.05));
        assert!(pc.any([5.0, 0.0, 0.0], 5.0)); // outside the grid, beyond pad: tree answers
    }
}
