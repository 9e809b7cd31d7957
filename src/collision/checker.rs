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
use crate::robot::kinematics::{Pose32, Pose32x8};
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
    /// The 8-lane buffers of edge checks (made on the first edge).
    x8: Option<Box<CheckScratchX8>>,
}

/// Caller-owned buffers of the 8-configuration check
/// ([`CollisionChecker::valid_lanes_x8`]); reused, so a check allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct CheckScratchX8 {
    frames: Vec<Pose32x8>,
    /// Per link: its bounding sphere in the 8 configurations.
    bounds: Vec<SphereBatch>,
    /// Per sphere: its world position in the 8 configurations.
    spheres: Vec<SphereBatch>,
    /// Per link: spheres placed in this call.
    placed: Vec<bool>,
    /// Coarse-pass candidates `(primitive, lanes)`.
    cands: Vec<(u32, u32)>,
    /// One lane's configuration (fallback for clouds and meshes).
    q1: Vec<f32>,
    /// Lanes of an edge check.
    lanes: Vec<wide::f32x8>,
    /// The scalar scratch of the fallback.
    one: CheckScratch,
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
    /// Checked link pairs with at least one link that moves with an active joint.
    self_pairs: Vec<(usize, usize)>,
    /// Checked link pairs of which neither link moves: tested once, at construction.
    static_pairs: Vec<(usize, usize)>,
    /// Set when a static pair collides: then every configuration is in collision.
    static_blocked: bool,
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
            static_pairs: self.static_pairs.clone(),
            static_blocked: self.static_blocked,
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
        // Pairs of links that both stay put whatever q is (links of a tree
        // robot outside the planned group, held) cannot change: they are
        // tested once below, not in every check.
        let moves: Vec<bool> = (0..n).map(|l| robot.link_moves(l)).collect();
        let mut self_pairs = Vec::new();
        let mut static_pairs = Vec::new();
        for (i, &a) in env_links.iter().enumerate() {
            for &b in &env_links[i + 1..] {
                if !acm.is_allowed(a, b) {
                    if moves[a] || moves[b] {
                        self_pairs.push((a, b));
                    } else {
                        static_pairs.push((a, b));
                    }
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
        let mut checker = CollisionChecker {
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
            static_pairs,
            static_blocked: false,
            local_batches,
            chunk_ranges,
            resolution: DEFAULT_RESOLUTION,
            validity: AtomicU64::new(0),
            motions: AtomicU64::new(0),
        };
        if !checker.static_pairs.is_empty() {
            let mut s = checker.scratch();
            let q = vec![0f32; checker.lower.len()];
            checker.robot.fk32(&q, &mut s.frames);
            checker.collision_free_all(&mut s);
            checker.static_blocked = checker
                .static_pairs
                .iter()
                .any(|&(a, b)| checker.link_pair_hits(&s, a, b));
        }
        Ok(checker)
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

    /// Link pairs checked for self-collision in every check (at least one
    /// link of each moves with the planned joints).
    pub fn self_pairs(&self) -> &[(usize, usize)] {
        &self.self_pairs
    }

    /// Link pairs checked for self-collision once, at construction: neither
    /// link moves with the planned joints.
    pub fn static_pairs(&self) -> &[(usize, usize)] {
        &self.static_pairs
    }

    /// All self-collision pairs checked, moving and static.
    fn all_pairs(&self) -> impl Iterator<Item = &(usize, usize)> + '_ {
        self.self_pairs.iter().chain(&self.static_pairs)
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
        if self.static_blocked {
            return false;
        }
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

    /// Buffers for [`Self::valid_lanes_x8`].
    pub fn scratch_x8(&self) -> CheckScratchX8 {
        let mut s = CheckScratchX8::default();
        self.fit_x8(&mut s);
        s
    }

    fn fit_x8(&self, s: &mut CheckScratchX8) {
        let nl = self.robot.links().len();
        let far = SphereBatch {
            x: wide::f32x8::splat(1.0e6),
            y: wide::f32x8::splat(1.0e6),
            z: wide::f32x8::splat(1.0e6),
            r: wide::f32x8::splat(-1.0),
        };
        if s.frames.len() != nl {
            s.frames = vec![Pose32x8::IDENTITY; nl];
            s.bounds = vec![far; nl];
            s.placed = vec![false; nl];
        }
        if s.spheres.len() != self.spheres.len() {
            s.spheres = vec![far; self.spheres.len()];
        }
        let d = self.robot.dof();
        if s.q1.len() != d {
            s.q1 = vec![0.0; d];
            s.lanes = vec![wide::f32x8::ZERO; d];
        }
        self.fit(&mut s.one);
    }

    /// Validity of 8 configurations at once: `q[i]` holds joint `i` of
    /// configuration `k` in lane `k`; bit `k` of the result is set when
    /// configuration `k` is within the limits and collision-free. Each lane's
    /// verdict equals [`Self::is_valid32`]'s for that configuration (FK,
    /// sphere placement and kernels do the same arithmetic lane by lane).
    ///
    /// The layout of vectorized planners (Thomason et al., "Motions in
    /// Microseconds via Vectorized Sampling-Based Planning", ICRA 2024): FK
    /// and every sphere test run once for 8 configurations, so their cost is
    /// shared; lanes found in collision drop out, and the call returns as
    /// soon as none is left. Worlds with point clouds or meshes are checked
    /// lane by lane. Counts 8 validity checks.
    pub fn valid_lanes_x8(&self, q: &[wide::f32x8], s: &mut CheckScratchX8) -> u32 {
        self.validity.fetch_add(8, Ordering::Relaxed);
        self.lanes_valid(q, s)
    }

    /// [`Self::valid_lanes_x8`] without counting.
    fn lanes_valid(&self, q: &[wide::f32x8], s: &mut CheckScratchX8) -> u32 {
        use wide::f32x8;
        if q.len() != self.lower32.len() {
            return 0;
        }
        let mut alive = 0xffu32;
        for (i, &v) in q.iter().enumerate() {
            // NaN fails every comparison, so it is invalid too.
            alive &= v.abs().simd_lt(f32x8::splat(f32::INFINITY)).to_bitmask();
            if self.bounded[i] {
                alive &= (v.simd_ge(f32x8::splat(self.lower32[i]))
                    & v.simd_le(f32x8::splat(self.upper32[i])))
                .to_bitmask();
            }
        }
        if alive == 0 || self.static_blocked {
            return 0;
        }
        self.fit_x8(s);
        if self.world.has_clouds_or_meshes() {
            let mut valid = 0;
            for k in 0..8 {
                if alive & (1 << k) == 0 {
                    continue;
                }
                for (j, v) in q.iter().enumerate() {
                    s.q1[j] = v.to_array()[k];
                }
                self.robot.fk32(&s.q1, &mut s.one.frames);
                if self.collision_free(&mut s.one) {
                    valid |= 1 << k;
                }
            }
            return valid;
        }
        self.robot.fk32x8(q, &mut s.frames);
        s.placed.fill(false);
        let m = &self.spheres;
        for &l in &self.env_links {
            let b = &m.bounds[l];
            let c = s.frames[l].transform_point([
                b.center[0] as f32,
                b.center[1] as f32,
                b.center[2] as f32,
            ]);
            let bound = SphereBatch {
                x: c[0],
                y: c[1],
                z: c[2],
                r: f32x8::splat(b.radius as f32),
            };
            s.bounds[l] = bound;
            s.cands.clear();
            self.world.prim_candidates_x8(&bound, alive, &mut s.cands);
            if s.cands.is_empty() {
                continue;
            }
            self.place_x8(s, l);
            let mut hit = 0u32;
            for &(id, lanes) in &s.cands {
                let mut need = lanes & !hit;
                for k in m.ranges[l].clone() {
                    if need == 0 {
                        break;
                    }
                    let h = self.world.prim_mask_x8(id, &s.spheres[k]) & need;
                    hit |= h;
                    need &= !h;
                }
            }
            alive &= !hit;
            if alive == 0 {
                return 0;
            }
        }
        for &(a, b) in &self.self_pairs {
            let (ba, bb) = (s.bounds[a], s.bounds[b]);
            let (dx, dy, dz) = (ba.x - bb.x, ba.y - bb.y, ba.z - bb.z);
            let rr = ba.r + bb.r;
            let mut near = (dx * dx + dy * dy + dz * dz).simd_le(rr * rr).to_bitmask() & alive;
            if near == 0 {
                continue;
            }
            self.place_x8(s, a);
            self.place_x8(s, b);
            let mut hit = 0u32;
            'pair: for i in m.ranges[a].clone() {
                let sa = s.spheres[i];
                // Sphere i of a against b's bounding sphere first.
                let (dx, dy, dz) = (bb.x - sa.x, bb.y - sa.y, bb.z - sa.z);
                let rr = bb.r + sa.r;
                let mut want = (dx * dx + dy * dy + dz * dz).simd_le(rr * rr).to_bitmask() & near;
                for j in m.ranges[b].clone() {
                    if want == 0 {
                        break;
                    }
                    let sb = &s.spheres[j];
                    let (dx, dy, dz) = (sb.x - sa.x, sb.y - sa.y, sb.z - sa.z);
                    let rr = sb.r + sa.r;
                    let h = (dx * dx + dy * dy + dz * dz).simd_le(rr * rr).to_bitmask() & want;
                    hit |= h;
                    near &= !h;
                    want &= !h;
                }
                if near == 0 {
                    break 'pair;
                }
            }
            alive &= !hit;
            if alive == 0 {
                return 0;
            }
        }
        alive
    }

    /// World positions of link `l`'s spheres in the 8 configurations (once per call).
    #[inline]
    fn place_x8(&self, s: &mut CheckScratchX8, l: usize) {
        use wide::f32x8;
        if s.placed[l] {
            return;
        }
        s.placed[l] = true;
        let t = &s.frames[l].m;
        let m = &self.spheres;
        for k in m.ranges[l].clone() {
            let (lx, ly, lz) = (
                f32x8::splat(m.x[k]),
                f32x8::splat(m.y[k]),
                f32x8::splat(m.z[k]),
            );
            // The scalar batch formula, term for term.
            s.spheres[k] = SphereBatch {
                x: t[0][0] * lx + t[1][0] * ly + t[2][0] * lz + t[3][0],
                y: t[0][1] * lx + t[1][1] * ly + t[2][1] * lz + t[3][1],
                z: t[0][2] * lx + t[1][2] * ly + t[2][2] * lz + t[3][2],
                r: f32x8::splat(m.r[k]),
            };
        }
    }

    /// Validity of many configurations (`qs`: `n × dof` values, f32), 8 at a
    /// time through [`Self::valid_lanes_x8`]; `out[i]` for configuration `i`.
    /// Counts `n` validity checks.
    pub fn valid_batch32(&self, qs: &[f32], out: &mut [bool], s: &mut CheckScratchX8) {
        let d = self.lower32.len().max(1);
        let n = (qs.len() / d).min(out.len());
        self.fit_x8(s);
        let mut start = 0;
        while start < n {
            let take = (n - start).min(8);
            for j in 0..d {
                let mut lane = [0.0f32; 8];
                for (k, v) in lane.iter_mut().enumerate() {
                    // Short groups repeat their last configuration.
                    *v = qs[(start + k.min(take - 1)) * d + j];
                }
                s.lanes[j] = lane.into();
            }
            let lanes = std::mem::take(&mut s.lanes);
            self.validity.fetch_add(take as u64, Ordering::Relaxed);
            let valid = self.lanes_valid(&lanes, s);
            s.lanes = lanes;
            for k in 0..take {
                out[start + k] = valid & (1 << k) != 0;
            }
            start += take;
        }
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
        for &(a, b) in self.all_pairs() {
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
    /// two first, a bisection order without a queue), 8 states at a time
    /// through the 8-lane checker (the "rake" of vectorized planners): the
    /// verdict is the scalar one, found with a fraction of the work. `a` is
    /// assumed valid; `q` is a buffer of the dof's length. Counts one validity
    /// check per state tested.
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
        if n <= 1 || q.len() != a.len() || b.len() != a.len() {
            return true;
        }
        let x8 = s.x8.get_or_insert_with(|| Box::new(self.scratch_x8()));
        let mut group = [0usize; 8];
        let mut g = 0;
        let mut step = 1usize << (usize::BITS - 1 - (n - 1).leading_zeros());
        while step >= 1 {
            let mut k = step;
            while k < n {
                group[g] = k;
                g += 1;
                if g == 8 {
                    if !self.rake(a, b, n, &group, x8, q) {
                        return false;
                    }
                    g = 0;
                }
                k += 2 * step;
            }
            step /= 2;
        }
        g == 0 || self.rake(a, b, n, &group[..g], x8, q)
    }

    /// The states `a + (k/n)(b − a)` for the `ks` (1 to 8) in one 8-lane
    /// check (short groups repeat their last state); `true` when all are valid.
    fn rake(
        &self,
        a: &[f32],
        b: &[f32],
        n: usize,
        ks: &[usize],
        x8: &mut CheckScratchX8,
        q: &mut [f32],
    ) -> bool {
        self.validity.fetch_add(ks.len() as u64, Ordering::Relaxed);
        self.fit_x8(x8);
        let mut cols = [[0.0f32; 8]; 64];
        let d = a.len();
        if d > cols.len() {
            // More joints than the stack buffer holds: state by state.
            return ks.iter().all(|&k| {
                let t = k as f32 / n as f32;
                for j in 0..d {
                    q[j] = a[j] + t * (b[j] - a[j]);
                }
                self.robot.fk32(q, &mut x8.one.frames);
                self.within_limits32(q) && self.collision_free(&mut x8.one)
            });
        }
        for lane in 0..8 {
            let t = ks[lane.min(ks.len() - 1)] as f32 / n as f32;
            // The scalar interpolation, term for term.
            for j in 0..d {
                q[j] = a[j] + t * (b[j] - a[j]);
                cols[j][lane] = q[j];
            }
        }
        for (lane, col) in x8.lanes.iter_mut().zip(&cols[..d]) {
            *lane = (*col).into();
        }
        let lanes = std::mem::take(&mut x8.lanes);
        let valid = self.lanes_valid(&lanes, x8);
        x8.lanes = lanes;
        let want = (1u32 << ks.len()) - 1;
        valid & want == want
    }

    /// Limits (and finiteness) of an f32 configuration, as [`Self::is_valid32`] tests them.
    fn within_limits32(&self, q: &[f32]) -> bool {
        q.iter().enumerate().all(|(i, &v)| {
            v.is_finite() && (!self.bounded[i] || (v >= self.lower32[i] && v <= self.upper32[i]))
        })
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
            .all_pairs()
            .copied()
            .filter(|&(a, b)| self.link_pair_hits(&s, a, b))
            .collect())
    }

    /// Finds never- and always-colliding link pairs by sampling `samples`
    /// uniform configurations (the method of MoveIt's setup assistant):
    /// returns `(a, b, colliding samples)` for pairs colliding in none, or in
    /// at least [`ALWAYS_FRACTION`] of them (the assistant's "Always").
    pub fn sample_acm(&self, samples: usize, seed: u64) -> Vec<(usize, usize, usize)> {
        let always = always_count(samples);
        self.pair_collision_counts(samples, seed)
            .into_iter()
            .filter(|&(_, _, c)| c == 0 || c >= always)
            .collect()
    }

    /// For every checked link pair (moving and static), in how many of
    /// `samples` seeded uniform configurations (within the limits) its
    /// spheres touch: `(a, b, colliding samples)`. Bounding spheres first, so
    /// pairs far apart cost one test each.
    pub fn pair_collision_counts(&self, samples: usize, seed: u64) -> Vec<(usize, usize, usize)> {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let pairs: Vec<(usize, usize)> = self.all_pairs().copied().collect();
        let mut counts = vec![0usize; pairs.len()];
        let mut s = self.scratch();
        let mut q = vec![0f32; self.lower.len()];
        for _ in 0..samples {
            for (i, v) in q.iter_mut().enumerate() {
                *v = rng.random_range(self.lower32[i]..=self.upper32[i]);
            }
            self.robot.fk32(&q, &mut s.frames);
            self.collision_free_all(&mut s);
            for (k, &(a, b)) in pairs.iter().enumerate() {
                let (ba, bb) = (s.bounds[a], s.bounds[b]);
                let d = [ba[0] - bb[0], ba[1] - bb[1], ba[2] - bb[2]];
                let rr = ba[3] + bb[3];
                if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= rr * rr
                    && self.link_pair_hits(&s, a, b)
                {
                    counts[k] += 1;
                }
            }
        }
        pairs
            .into_iter()
            .zip(counts)
            .map(|((a, b), c)| (a, b, c))
            .collect()
    }
}

/// Fraction of sampled configurations in which a link pair must touch to
/// count as always colliding (MoveIt setup assistant: 95 %).
pub const ALWAYS_FRACTION: f64 = 0.95;

/// Colliding samples (of `samples`) that make a pair "always colliding".
pub fn always_count(samples: usize) -> usize {
    ((ALWAYS_FRACTION * samples as f64).ceil() as usize).max(1)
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
