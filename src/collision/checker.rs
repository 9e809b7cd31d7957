//! The sphere-model collision checker: robot vs world and robot vs itself.
//!
//! `is_valid(q)` runs FK (f32), moves each link's spheres into the world, and
//! tests each link coarse-to-fine: the link's bounding sphere against the
//! world first, its spheres only when that hits. Self-collision tests the link
//! pairs the allowed-collision matrix does not exclude, bounding spheres
//! first. Every stage exits at the first contact. Scratch buffers are owned
//! by the caller ([`CheckScratch`]) or kept per thread, so a check allocates
//! nothing.

use std::cell::RefCell;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use crate::collision::acm::AllowedCollisionMatrix;
use crate::collision::kernels::sphere_sphere::sphere_vs_batch;
use crate::collision::kernels::SphereBatch;
use crate::collision::world::World;
use crate::collision::{MotionChecker, StateChecker};
use crate::error::{Error, Result};
use crate::robot::kinematics::Pose32;
use crate::robot::{JointKind, Robot, SphereModel};

/// One contact found by [`CollisionChecker::contacts`].
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub enum Contact {
    /// A robot link touches an obstacle.
    World {
        /// The link.
        link: String,
        /// The obstacle.
        obstacle: String,
    },
    /// Two robot links touch.
    SelfCollision {
        /// First link (earlier in the link order).
        a: String,
        /// Second link.
        b: String,
    },
}

impl std::fmt::Display for Contact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Contact::World { link, obstacle } => write!(f, "{link} <-> {obstacle}"),
            Contact::SelfCollision { a, b } => write!(f, "{a} <-> {b}"),
        }
    }
}

/// Buffers one thread needs for checks: link frames, world sphere centres,
/// link bounding spheres, the configuration in f32.
#[derive(Debug, Clone, Default)]
pub struct CheckScratch {
    frames: Vec<Pose32>,
    wx: Vec<f32>,
    wy: Vec<f32>,
    wz: Vec<f32>,
    bounds: Vec<[f32; 4]>,
    /// World-frame sphere batches, one per chunk of ≤ 8 spheres of a link.
    batches: Vec<SphereBatch>,
    q32: Vec<f32>,
    q64: Vec<f64>,
}

thread_local! {
    static SCRATCH: RefCell<CheckScratch> = RefCell::new(CheckScratch::default());
}

/// Robot (sphere model) vs world and self. `Send + Sync`; counts its checks.
#[derive(Debug)]
pub struct CollisionChecker {
    robot: Arc<Robot>,
    spheres: SphereModel,
    world: Arc<World>,
    acm: AllowedCollisionMatrix,
    env_links: Vec<usize>,
    self_pairs: Vec<(usize, usize)>,
    /// Link-frame sphere batches (chunks of ≤ 8 spheres per link).
    local_batches: Vec<SphereBatch>,
    /// Per link, its range of chunks in `local_batches`.
    chunk_ranges: Vec<std::ops::Range<usize>>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    lower32: Vec<f32>,
    upper32: Vec<f32>,
    bounded: Vec<bool>,
    resolution: f64,
    validity: AtomicU64,
    motions: AtomicU64,
}

impl Clone for CollisionChecker {
    fn clone(&self) -> Self {
        CollisionChecker {
            robot: self.robot.clone(),
            spheres: self.spheres.clone(),
            world: self.world.clone(),
            acm: self.acm.clone(),
            env_links: self.env_links.clone(),
            self_pairs: self.self_pairs.clone(),
            local_batches: self.local_batches.clone(),
            chunk_ranges: self.chunk_ranges.clone(),
            lower: self.lower.clone(),
            upper: self.upper.clone(),
            lower32: self.lower32.clone(),
            upper32: self.upper32.clone(),
            bounded: self.bounded.clone(),
            resolution: self.resolution,
            validity: AtomicU64::new(0),
            motions: AtomicU64::new(0),
        }
    }
}

/// Default edge resolution: largest joint change between checked states (rad).
pub const DEFAULT_RESOLUTION: f64 = 0.02;

impl CollisionChecker {
    /// A checker for `robot` with `spheres` in `world`; `acm` pairs are never
    /// checked (start from [`AllowedCollisionMatrix::adjacent`]).
    pub fn new(
        robot: Arc<Robot>,
        spheres: SphereModel,
        world: Arc<World>,
        acm: AllowedCollisionMatrix,
    ) -> Result<CollisionChecker> {
        let n = robot.links().len();
        if spheres.ranges.len() != n || acm.len() != n {
            return Err(Error::InvalidArgument {
                what: "sphere model / allowed-collision matrix".into(),
                value: format!("{} / {} links", spheres.ranges.len(), acm.len()),
                reason: format!("robot '{}' has {n} links", robot.name()),
            });
        }
        let env_links: Vec<usize> = spheres.links_with_spheres().collect();
        let mut self_pairs = Vec::new();
        for (i, &a) in env_links.iter().enumerate() {
            for &b in &env_links[i + 1..] {
                if !acm.is_allowed(a, b) {
                    self_pairs.push((a, b));
                }
            }
        }
        let mut local_batches = Vec::new();
        let mut chunk_ranges = Vec::with_capacity(n);
        for l in 0..n {
            let r = spheres.ranges[l].clone();
            let first = local_batches.len();
            let (x, y, z, rr) = (
                &spheres.x[r.clone()],
                &spheres.y[r.clone()],
                &spheres.z[r.clone()],
                &spheres.r[r],
            );
            let mut start = 0;
            while start < x.len() {
                local_batches.push(SphereBatch::load(x, y, z, rr, start));
                start += 8;
            }
            chunk_ranges.push(first..local_batches.len());
        }
        let limits = robot.position_limits();
        let bounded: Vec<bool> = robot
            .active_joints()
            .map(|j| j.kind != JointKind::Continuous)
            .collect();
        Ok(CollisionChecker {
            lower: limits.iter().map(|l| l.0).collect(),
            upper: limits.iter().map(|l| l.1).collect(),
            lower32: limits.iter().map(|l| l.0 as f32).collect(),
            upper32: limits.iter().map(|l| l.1 as f32).collect(),
            bounded,
            robot,
            spheres,
            world,
            acm,
            env_links,
            self_pairs,
            local_batches,
            chunk_ranges,
            resolution: DEFAULT_RESOLUTION,
            validity: AtomicU64::new(0),
            motions: AtomicU64::new(0),
        })
    }

    /// Same checker with another edge resolution (largest joint step, rad).
    pub fn with_resolution(mut self, resolution: f64) -> Result<Self> {
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(Error::InvalidArgument {
                what: "resolution".into(),
                value: resolution.to_string(),
                reason: "must be a positive number of radians".into(),
            });
        }
        self.resolution = resolution;
        Ok(self)
    }

    /// The robot.
    pub fn robot(&self) -> &Arc<Robot> {
        &self.robot
    }

    /// The world.
    pub fn world(&self) -> &Arc<World> {
        &self.world
    }

    /// The sphere model.
    pub fn spheres(&self) -> &SphereModel {
        &self.spheres
    }

    /// The allowed-collision matrix.
    pub fn acm(&self) -> &AllowedCollisionMatrix {
        &self.acm
    }

    /// Link pairs checked for self-collision.
    pub fn self_pairs(&self) -> &[(usize, usize)] {
        &self.self_pairs
    }

    /// Edge resolution (rad).
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// A scratch sized for this checker.
    pub fn scratch(&self) -> CheckScratch {
        let mut s = CheckScratch::default();
        self.fit(&mut s);
        s
    }

    fn fit(&self, s: &mut CheckScratch) {
        let nl = self.robot.links().len();
        let ns = self.spheres.len();
        if s.frames.len() != nl {
            s.frames = vec![Pose32::IDENTITY; nl];
            s.bounds = vec![[0.0; 4]; nl];
        }
        if s.batches.len() != self.local_batches.len() {
            s.batches = self.local_batches.clone();
        }
        if s.wx.len() != ns {
            s.wx = vec![0.0; ns];
            s.wy = vec![0.0; ns];
            s.wz = vec![0.0; ns];
        }
        let d = self.robot.dof();
        if s.q32.len() != d {
            s.q32 = vec![0.0; d];
            s.q64 = vec![0.0; d];
        }
    }

    /// `true` when `q` (f32, one value per active joint) is inside the limits
    /// (continuous joints unbounded) and collision-free. The fast path: no
    /// allocation, early exit. `q.len()` must equal the dof (else `false`).
    pub fn is_valid32(&self, q: &[f32], s: &mut CheckScratch) -> bool {
        self.validity.fetch_add(1, Ordering::Relaxed);
        if q.len() != self.lower32.len() {
            return false;
        }
        for (i, &v) in q.iter().enumerate() {
            // NaN fails both comparisons, so it is invalid too.
            if !v.is_finite()
                || (self.bounded[i] && !(v >= self.lower32[i] && v <= self.upper32[i]))
            {
                return false;
            }
        }
        self.fit(s);
        self.robot.fk32(q, &mut s.frames);
        self.collision_free(s)
    }

    /// Sphere positions and bounds from `s.frames`, then world and self tests.
    fn collision_free(&self, s: &mut CheckScratch) -> bool {
        use wide::f32x8;
        let m = &self.spheres;
        for &l in &self.env_links {
            let t = &s.frames[l];
            let b = &m.bounds[l];
            let bc =
                t.transform_point([b.center[0] as f32, b.center[1] as f32, b.center[2] as f32]);
            let bound = [bc[0], bc[1], bc[2], b.radius as f32];
            s.bounds[l] = bound;
            let c = &t.m;
            let col = |j: usize, k: usize| f32x8::splat(c[j][k]);
            let range = self.chunk_ranges[l].clone();
            for k in range.clone() {
                let lb = &self.local_batches[k];
                s.batches[k] = SphereBatch {
                    x: col(0, 0) * lb.x + col(1, 0) * lb.y + col(2, 0) * lb.z + col(3, 0),
                    y: col(0, 1) * lb.x + col(1, 1) * lb.y + col(2, 1) * lb.z + col(3, 1),
                    z: col(0, 2) * lb.x + col(1, 2) * lb.y + col(2, 2) * lb.z + col(3, 2),
                    r: lb.r,
                };
            }
            if self.world.link_hits_batches(bound, &s.batches[range]) {
                return false;
            }
        }
        for &(a, b) in &self.self_pairs {
            let (ba, bb) = (s.bounds[a], s.bounds[b]);
            let d = [ba[0] - bb[0], ba[1] - bb[1], ba[2] - bb[2]];
            let rr = ba[3] + bb[3];
            if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > rr * rr {
                continue;
            }
            if self.batch_pair_hits(s, a, b) {
                return false;
            }
        }
        true
    }

    /// Self-collision of links `a` and `b` from the world batches: `a`'s
    /// spheres against `b`'s bounding sphere first (one 8-lane test), then
    /// only the spheres of `a` near `b` against `b`'s batches.
    fn batch_pair_hits(&self, s: &CheckScratch, a: usize, b: usize) -> bool {
        use crate::collision::kernels::sphere_sphere::sphere_mask_vs_batch;
        let bb = s.bounds[b];
        for ka in self.chunk_ranges[a].clone() {
            let ba = &s.batches[ka];
            let mut near = sphere_mask_vs_batch([bb[0], bb[1], bb[2]], bb[3], ba);
            if near == 0 {
                continue;
            }
            let (x, y, z, r) = (
                ba.x.to_array(),
                ba.y.to_array(),
                ba.z.to_array(),
                ba.r.to_array(),
            );
            while near != 0 {
                let i = near.trailing_zeros() as usize;
                near &= near - 1;
                for kb in self.chunk_ranges[b].clone() {
                    if sphere_vs_batch([x[i], y[i], z[i]], r[i], &s.batches[kb]) {
                        return true;
                    }
                }
            }
        }
        false
    }

    fn link_pair_hits(&self, s: &CheckScratch, a: usize, b: usize) -> bool {
        let m = &self.spheres;
        let (ra, rb) = (m.ranges[a].clone(), m.ranges[b].clone());
        let (bx, by, bz, br) = (
            &s.wx[rb.clone()],
            &s.wy[rb.clone()],
            &s.wz[rb.clone()],
            &m.r[rb],
        );
        let (ax, ay, az, ar) = (
            &s.wx[ra.clone()],
            &s.wy[ra.clone()],
            &s.wz[ra.clone()],
            &m.r[ra],
        );
        for i in 0..ax.len() {
            let (x, y, z, r) = (ax[i], ay[i], az[i], ar[i]);
            let mut hit = false;
            for j in 0..bx.len() {
                let (dx, dy, dz) = (bx[j] - x, by[j] - y, bz[j] - z);
                let rr = br[j] + r;
                hit |= dx * dx + dy * dy + dz * dz <= rr * rr;
            }
            if hit {
                return true;
            }
        }
        false
    }

    /// [`Self::is_valid32`] from an f64 configuration, with a per-thread scratch.
    pub fn is_valid_f64(&self, q: &[f64]) -> bool {
        if q.len() != self.lower.len() {
            self.validity.fetch_add(1, Ordering::Relaxed);
            return false;
        }
        let mut stack = [0f32; 64];
        let mut heap = Vec::new();
        let q32: &mut [f32] = if q.len() <= stack.len() {
            &mut stack[..q.len()]
        } else {
            heap.resize(q.len(), 0.0);
            &mut heap
        };
        for (d, v) in q32.iter_mut().zip(q) {
            *d = *v as f32;
        }
        SCRATCH.with(|cell| self.is_valid32(q32, &mut cell.borrow_mut()))
    }

    /// Checked validity: wrong length or NaN is an error, not `false`.
    pub fn check(&self, q: &[f64]) -> Result<bool> {
        self.robot.check_configuration(q)?;
        Ok(self.is_valid_f64(q))
    }

    /// Joints of `q` outside their limits: `(joint, value, lower, upper)`.
    pub fn limit_violations(&self, q: &[f64]) -> Result<Vec<(String, f64, f64, f64)>> {
        self.robot.check_configuration(q)?;
        Ok(self
            .robot
            .active_joints()
            .enumerate()
            .filter(|(i, _)| {
                self.bounded[*i] && !(q[*i] >= self.lower[*i] && q[*i] <= self.upper[*i])
            })
            .map(|(i, j)| (j.name.clone(), q[i], self.lower[i], self.upper[i]))
            .collect())
    }

    /// Every contact at `q` (all colliding link–obstacle and link–link pairs,
    /// sorted), ignoring joint limits. The slow, complete form for reports.
    pub fn contacts(&self, q: &[f64]) -> Result<Vec<Contact>> {
        self.robot.check_configuration(q)?;
        let mut s = self.scratch();
        let q32: Vec<f32> = q.iter().map(|&v| v as f32).collect();
        self.robot.fk32(&q32, &mut s.frames);
        // Fill world spheres and bounds (ignore the verdict).
        let _ = self.collision_free_all(&mut s);
        let m = &self.spheres;
        let links = self.robot.links();
        let mut out = std::collections::BTreeSet::new();
        for &l in &self.env_links {
            for i in m.ranges[l].clone() {
                for o in self.world.all_hits([s.wx[i], s.wy[i], s.wz[i]], m.r[i]) {
                    out.insert(Contact::World {
                        link: links[l].name.clone(),
                        obstacle: self.world.obstacles()[o].name.clone(),
                    });
                }
            }
        }
        for &(a, b) in &self.self_pairs {
            if self.link_pair_hits(&s, a, b) {
                out.insert(Contact::SelfCollision {
                    a: links[a].name.clone(),
                    b: links[b].name.clone(),
                });
            }
        }
        Ok(out.into_iter().collect())
    }

    /// Fills sphere positions for every link without early exit.
    fn collision_free_all(&self, s: &mut CheckScratch) -> bool {
        let m = &self.spheres;
        for &l in &self.env_links {
            let t = s.frames[l];
            let b = &m.bounds[l];
            let bc =
                t.transform_point([b.center[0] as f32, b.center[1] as f32, b.center[2] as f32]);
            s.bounds[l] = [bc[0], bc[1], bc[2], b.radius as f32];
            for i in m.ranges[l].clone() {
                let p = t.transform_point([m.x[i], m.y[i], m.z[i]]);
                s.wx[i] = p[0];
                s.wy[i] = p[1];
                s.wz[i] = p[2];
            }
        }
        true
    }

    /// World positions of every sphere at `q` (centre, radius), for drawing and tests.
    pub fn world_spheres(&self, q: &[f64]) -> Result<Vec<(usize, [f32; 3], f32)>> {
        self.robot.check_configuration(q)?;
        let mut s = self.scratch();
        let q32: Vec<f32> = q.iter().map(|&v| v as f32).collect();
        self.robot.fk32(&q32, &mut s.frames);
        self.collision_free_all(&mut s);
        let m = &self.spheres;
        Ok((0..m.len())
            .map(|i| (m.link_of[i] as usize, [s.wx[i], s.wy[i], s.wz[i]], m.r[i]))
            .collect())
    }

    /// Edge check in f32: `b` first, then the interior states at the
    /// resolution, coarse to fine (states whose index has the most factors of
    /// two first, a bisection order without a queue). `a` is assumed valid.
    pub fn is_motion_valid32(
        &self,
        a: &[f32],
        b: &[f32],
        s: &mut CheckScratch,
        q: &mut [f32],
    ) -> bool {
        self.motions.fetch_add(1, Ordering::Relaxed);
        if !self.is_valid32(b, s) {
            return false;
        }
        let n = motion_steps(a, b, self.resolution);
        let mut step = if n > 1 {
            1usize << (usize::BITS - 1 - (n - 1).leading_zeros())
        } else {
            1
        };
        while step >= 1 {
            let mut k = step;
            while k < n {
                let t = k as f32 / n as f32;
                for j in 0..q.len() {
                    q[j] = a[j] + t * (b[j] - a[j]);
                }
                if !self.is_valid32(q, s) {
                    return false;
                }
                k += 2 * step;
            }
            step /= 2;
        }
        true
    }

    /// Edge check from f64 states with a per-thread scratch.
    pub fn is_motion_valid_f64(&self, a: &[f64], b: &[f64]) -> bool {
        if a.len() != self.lower.len() || b.len() != self.lower.len() {
            self.motions.fetch_add(1, Ordering::Relaxed);
            return false;
        }
        let a32: Vec<f32> = a.iter().map(|&v| v as f32).collect();
        let b32: Vec<f32> = b.iter().map(|&v| v as f32).collect();
        let mut q = a32.clone();
        SCRATCH.with(|cell| {
            let mut s = cell.borrow_mut();
            self.is_motion_valid32(&a32, &b32, &mut s, &mut q)
        })
    }

    /// Link pairs in collision at configuration `q` (MoveIt's "Default"
    /// reason when `q` is the robot's default pose).
    pub fn colliding_pairs(&self, q: &[f64]) -> Result<Vec<(usize, usize)>> {
        self.robot.check_configuration(q)?;
        let mut s = self.scratch();
        let q32: Vec<f32> = q.iter().map(|&v| v as f32).collect();
        self.robot.fk32(&q32, &mut s.frames);
        self.collision_free_all(&mut s);
        Ok(self
            .self_pairs
            .iter()
            .copied()
            .filter(|&(a, b)| self.link_pair_hits(&s, a, b))
            .collect())
    }

    /// Finds never- and always-colliding link pairs by sampling `samples`
    /// uniform configurations (the method of MoveIt's setup assistant):
    /// returns `(a, b, colliding samples)` for pairs colliding in none or all.
    pub fn sample_acm(&self, samples: usize, seed: u64) -> Vec<(usize, usize, usize)> {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut counts = vec![0usize; self.self_pairs.len()];
        let mut s = self.scratch();
        let mut q = vec![0f32; self.lower.len()];
        for _ in 0..samples {
            for (i, v) in q.iter_mut().enumerate() {
                *v = rng.random_range(self.lower32[i]..=self.upper32[i]);
            }
            self.robot.fk32(&q, &mut s.frames);
            self.collision_free_all(&mut s);
            for (k, &(a, b)) in self.self_pairs.iter().enumerate() {
                if self.link_pair_hits(&s, a, b) {
                    counts[k] += 1;
                }
            }
        }
        self.self_pairs
            .iter()
            .zip(counts)
            .filter(|(_, c)| *c == 0 || *c == samples)
            .map(|(&(a, b), c)| (a, b, c))
            .collect()
    }
}

/// Number of segments an edge `a → b` is cut into so that no joint moves more
/// than `resolution` per segment (at least 1).
pub fn motion_steps(a: &[f32], b: &[f32], resolution: f64) -> usize {
    let mut m = 0.0f32;
    for (x, y) in a.iter().zip(b) {
        m = m.max((y - x).abs());
    }
    ((m as f64 / resolution).ceil() as usize).max(1)
}

impl StateChecker for CollisionChecker {
    fn is_valid(&self, q: &[f64]) -> bool {
        self.is_valid_f64(q)
    }
    fn validity_checks(&self) -> u64 {
        self.validity.load(Ordering::Relaxed)
    }
}

impl MotionChecker for CollisionChecker {
    fn is_motion_valid(&self, a: &[f64], b: &[f64]) -> bool {
        self.is_motion_valid_f64(a, b)
    }
    fn motion_checks(&self) -> u64 {
        self.motions.load(Ordering::Relaxed)
    }
}
