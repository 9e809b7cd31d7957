//! A kd-tree over flat `f32` configurations whose dimension is known only at
//! run time (Bentley, "Multidimensional binary search trees used for
//! associative searching", CACM 1975; queries after Friedman, Bentley &
//! Finkel, ACM TOMS 1977).
//!
//! The tree is implicit: a permutation of the point indices where the middle
//! element of every range is that node's splitting point, split on the
//! coordinate of largest weighted spread. Ranges of at most [`LEAF`] points
//! are scanned linearly. Queries use the weighted squared Euclidean distance
//! of [`super::distance2`]; ties are broken by the smaller point index, so
//! answers equal [`super::knn_linear`] exactly, whatever the tree's shape.
//!
//! [`DynamicKdTree`] adds insertion for planners that grow their node set one
//! node at a time (RRT*): a kd-tree over a prefix plus a linearly scanned tail,
//! rebuilt when the tail outgrows a quarter of the tree (the "logarithmic
//! method" in its simplest form; amortized O(log n) per insert).

use super::{distance2, Neighbours};

/// Ranges of at most this many points are leaves, scanned linearly.
pub const LEAF: usize = 8;

/// A static kd-tree over `n` points of dimension `dof`, stored flat.
#[derive(Debug, Clone, Default)]
pub struct KdTree {
    dof: usize,
    weights: Vec<f32>,
    points: Vec<f32>,
    /// Point indices; the middle of every non-leaf range is its split point.
    order: Vec<u32>,
    /// Splitting coordinate of the node whose split point sits at `order[i]`.
    split: Vec<u16>,
}

impl KdTree {
    /// Builds a tree over `points` (flat, stride `dof`) under the metric
    /// weights `weights` (one per coordinate). Points beyond the last whole
    /// stride are ignored; `dof == 0` gives an empty tree.
    pub fn build(points: &[f32], dof: usize, weights: &[f32]) -> KdTree {
        let never = || false;
        KdTree::build_until(points, dof, weights, &never).unwrap_or_default()
    }

    /// [`KdTree::build`] that polls `abort` at every node over more than 2048
    /// points and gives up (`None`) when it returns `true`: a planner
    /// rebuilding a large tree can still meet its deadline.
    pub fn build_until(
        points: &[f32],
        dof: usize,
        weights: &[f32],
        abort: &dyn Fn() -> bool,
    ) -> Option<KdTree> {
        let n = points.len().checked_div(dof).unwrap_or(0);
        let mut t = KdTree {
            dof,
            weights: weights.to_vec(),
            points: points[..n * dof].to_vec(),
            order: (0..n as u32).collect(),
            split: vec![0; n],
        };
        if t.weights.len() < dof {
            t.weights.resize(dof, 1.0);
        }
        t.build_range(0, n, abort).then_some(t)
    }

    /// Builds `order[lo..hi]`; `false` when aborted.
    fn build_range(&mut self, lo: usize, hi: usize, abort: &dyn Fn() -> bool) -> bool {
        if hi - lo <= LEAF {
            return true;
        }
        if hi - lo > 2048 && abort() {
            return false;
        }
        let dof = self.dof;
        // Coordinate of largest weighted spread.
        let mut best = (0usize, -1.0f32);
        // Large ranges estimate the spread from about 256 of their points.
        let stride = ((hi - lo) / 256).max(1);
        for k in 0..dof {
            let (mut mn, mut mx) = (f32::INFINITY, f32::NEG_INFINITY);
            for &i in self.order[lo..hi].iter().step_by(stride) {
                let v = self.points[i as usize * dof + k];
                mn = mn.min(v);
                mx = mx.max(v);
            }
            let s = (mx - mn) * self.weights[k].sqrt();
            if s > best.1 {
                best = (k, s);
            }
        }
        let k = best.0;
        let mid = lo + (hi - lo) / 2;
        let pts = &self.points;
        self.order[lo..hi].select_nth_unstable_by(mid - lo, |&a, &b| {
            let (va, vb) = (pts[a as usize * dof + k], pts[b as usize * dof + k]);
            va.total_cmp(&vb).then(a.cmp(&b))
        });
        self.split[mid] = k as u16;
        self.build_range(lo, mid, abort) && self.build_range(mid + 1, hi, abort)
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// `true` without points.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// Coordinates per point.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Point `i` (in the order given to [`KdTree::build`]).
    pub fn point(&self, i: usize) -> &[f32] {
        &self.points[i * self.dof..(i + 1) * self.dof]
    }

    /// Index of the point nearest to `q`; `None` when empty.
    pub fn nearest(&self, q: &[f32]) -> Option<usize> {
        let mut nb = Neighbours::new(1);
        self.knn_into(q, &mut nb);
        nb.items().first().map(|&(_, i)| i as usize)
    }

    /// The `k` points nearest to `q`, nearest first, as `(d², index)`.
    pub fn knn(&self, q: &[f32], k: usize) -> Vec<(f32, u32)> {
        let mut nb = Neighbours::new(k);
        self.knn_into(q, &mut nb);
        nb.into_items()
    }

    /// Offers every point that can enter `nb` (k-nearest or radius bound).
    pub fn knn_into(&self, q: &[f32], nb: &mut Neighbours) {
        if self.dof == 0 || q.len() < self.dof || nb.capacity() == 0 {
            return;
        }
        self.search(q, 0, self.order.len(), nb);
    }

    /// Every point within squared distance `r2` of `q`, nearest first.
    pub fn within(&self, q: &[f32], r2: f32) -> Vec<(f32, u32)> {
        let mut nb = Neighbours::within(r2);
        self.knn_into(q, &mut nb);
        nb.into_items()
    }

    fn search(&self, q: &[f32], lo: usize, hi: usize, nb: &mut Neighbours) {
        if hi - lo <= LEAF {
            for &i in &self.order[lo..hi] {
                nb.offer(distance2(self.point(i as usize), q, &self.weights), i);
            }
            return;
        }
        let mid = lo + (hi - lo) / 2;
        let i = self.order[mid];
        let k = self.split[mid] as usize;
        let p = self.point(i as usize);
        nb.offer(distance2(p, q, &self.weights), i);
        let diff = q[k] - p[k];
        let plane = self.weights[k] * diff * diff;
        let (near, far) = if diff < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.search(q, near.0, near.1, nb);
        // `<=`: a point on the far side at exactly the bound may still win a
        // tie by index.
        if plane <= nb.bound() {
            self.search(q, far.0, far.1, nb);
        }
    }
}

/// A kd-tree that accepts insertions: a [`KdTree`] over the first nodes and
/// a linearly scanned tail, rebuilt when the tail exceeds a quarter of the
/// tree (at least 32 nodes).
#[derive(Debug, Clone, Default)]
pub struct DynamicKdTree {
    dof: usize,
    weights: Vec<f32>,
    all: Vec<f32>,
    tree: KdTree,
}

impl DynamicKdTree {
    /// An empty structure for points of dimension `dof`.
    pub fn new(dof: usize, weights: &[f32]) -> DynamicKdTree {
        DynamicKdTree {
            dof,
            weights: weights.to_vec(),
            all: Vec::new(),
            tree: KdTree::build(&[], dof, weights),
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.all.len().checked_div(self.dof).unwrap_or(0)
    }

    /// `true` without points.
    pub fn is_empty(&self) -> bool {
        self.all.is_empty()
    }

    /// Adds `q` (the next index); ignores a `q` of the wrong length.
    pub fn push(&mut self, q: &[f32]) {
        if q.len() != self.dof || self.dof == 0 {
            return;
        }
        self.all.extend_from_slice(q);
        let tail = self.len() - self.tree.len();
        if tail > 32.max(self.tree.len() / 4) {
            self.tree = KdTree::build(&self.all, self.dof, &self.weights);
        }
    }

    /// Offers every point that can enter `nb`.
    pub fn knn_into(&self, q: &[f32], nb: &mut Neighbours) {
        if self.dof == 0 || q.len() < self.dof {
            return;
        }
        self.tree.knn_into(q, nb);
        let start = self.tree.len();
        for (j, p) in self.all[start * self.dof..]
            .chunks_exact(self.dof)
            .enumerate()
        {
            nb.offer(distance2(p, q, &self.weights), (start + j) as u32);
        }
    }

    /// The `k` points nearest to `q`, nearest first, as `(d², index)`.
    pub fn knn(&self, q: &[f32], k: usize) -> Vec<(f32, u32)> {
        let mut nb = Neighbours::new(k);
        self.knn_into(q, &mut nb);
        nb.into_items()
    }

    /// Every point within squared distance `r2` of `q`, nearest first.
    pub fn within(&self, q: &[f32], r2: f32) -> Vec<(f32, u32)> {
        let mut nb = Neighbours::within(r2);
        self.knn_into(q, &mut nb);
        nb.into_items()
    }

    /// Index of the point nearest to `q`.
    pub fn nearest(&self, q: &[f32]) -> Option<usize> {
        self.knn(q, 1).first().map(|&(_, i)| i as usize)
    }
}
