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
use crate::collision::bound::DisplacementBound;
use crate::collision::kernels::SphereBatch;
use crate::collision::world::World;

mod certify;
mod edges;
mod lanes;
mod reach;
mod report;
mod scalar;

use crate::collision::{MotionChecker, StateChecker};
use crate::error::{Error, Result};
use crate::robot::kinematics::{FkPlan, Pose32, Pose32x8};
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
    /// An f64 edge's ends in f32 and its interpolation buffer, end to end
    /// (`edge_valid_f64`: no allocation per edge).
    ends32: Vec<f32>,
    /// Per link: the amount its spheres grow by in an inflated check (m).
    infl: Vec<f32>,
    /// The 8-lane buffers of edge checks (made on the first edge).
    x8: Option<Box<CheckScratchX8>>,
    /// Id of the model the buffers were last sized for (0: none).
    fitted: u64,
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
    /// Per link: the amount its spheres grow by, per lane, in an inflated check (m).
    infl: Vec<wide::f32x8>,
    /// Per link: its displacement bound over the edge being certified (m).
    travel: Vec<f32>,
    /// Per link that is the child of a revolute joint: the joint's axis in
    /// the world, per lane (midpoint bound of certified pieces).
    axes: Vec<[wide::f32x8; 3]>,
    /// Per self pair: the bound on the change of its links' distance over
    /// the edge being certified (m).
    pair_travel: Vec<f32>,
    /// Per self pair, per lane, in an inflated check: the amount (≤ 0) its
    /// test's radius sum differs from the sum of the links' grown radii,
    /// so the pair is grown by its relative-motion bound instead.
    pair_adj: Vec<wide::f32x8>,
    /// Pieces `(t₀, t₁)` of the edge being certified still to test.
    pieces: std::collections::VecDeque<(f64, f64)>,
    /// The order the 8-lane check visits the links with spheres in
    /// (positions in the checker's list): a link found in collision moves to
    /// the front, so the next check of a nearby state tests it first. Only
    /// the time to the verdict depends on it, never the verdict.
    order: Vec<u16>,
    /// Per lane, in an inflated check: what it failed at first — a link
    /// (its index) or a self pair ([`CULPRIT_PAIR`] with the pair's index);
    /// the plain re-test of a failed certified piece tests only that. Only
    /// meaningful for the lanes that failed the latest inflated call.
    culprit: [u32; 8],
    /// Id of the model the buffers were last sized for (0: none).
    fitted: u64,
}

thread_local! {
    static SCRATCH: RefCell<CheckScratch> = RefCell::new(CheckScratch::default());
}

/// Robot (sphere model) vs world and self. `Send + Sync`; counts its checks.
///
/// Cloning is cheap (one reference count): the model — spheres, pairs,
/// limits, bounds — is shared, and the clone's counters start at zero, which
/// is how every `solve` counts its own checks.
#[derive(Debug)]
pub struct CollisionChecker {
    /// Everything fixed at construction, shared by the clones.
    m: Arc<Model>,
    resolution: f64,
    /// How edges are checked: sampled, or certified.
    edges: EdgeCheck,
    validity: AtomicU64,
    motions: AtomicU64,
}

/// The part of a [`CollisionChecker`] fixed at construction.
#[derive(Debug)]
struct Model {
    /// Unique among the models of this process ([`next_model_id`]): a
    /// scratch fitted to it records it and skips the size checks next time.
    id: u64,
    robot: Arc<Robot>,
    /// The robot's FK plan without the links the checks never read (no
    /// spheres, no sphere link below them, no joint axis the certified
    /// bound needs): tool frames, grasp targets.
    fk: Arc<FkPlan>,
    spheres: SphereModel,
    world: Arc<World>,
    acm: AllowedCollisionMatrix,
    env_links: Vec<usize>,
    /// Checked link pairs with at least one link that moves with an active joint.
    self_pairs: Vec<(usize, usize)>,
    /// Checked link pairs of which neither link moves: tested once, at construction.
    static_pairs: Vec<(usize, usize)>,
    /// Set when a static pair collides, or a link that does not move
    /// touches the world: then every configuration is in collision.
    static_blocked: bool,
    /// Per link: it does not move with the planned joints, so its world
    /// test (whose answer cannot change) was made once, at construction,
    /// and the checks skip it (its self pairs with moving links are still
    /// tested).
    world_fixed: Vec<bool>,
    /// Per link: the world's primitives its bound can reach at all
    /// (`reach::link_reach`), for the coarse pass; shared by the padded
    /// models made from this one ([`CollisionChecker::with_clearance`]).
    reach: Arc<Vec<crate::collision::world::Reachable>>,
    /// Per link: how much its bound grew beyond the model `reach` was made
    /// for (0 unless padded): primitives whose gap is within it are in reach.
    reach_by: Vec<f32>,
    /// Per link: how many of its `reach` primitives (a prefix) the single
    /// check tests ([`crate::collision::world::Reachable::within`] of `reach_by`).
    reach_within: Vec<usize>,
    /// Link-frame sphere batches (chunks of ≤ 8 spheres per link).
    local_batches: Vec<SphereBatch>,
    /// Per link, its range of chunks in `local_batches`.
    chunk_ranges: Vec<std::ops::Range<usize>>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    lower32: Vec<f32>,
    upper32: Vec<f32>,
    bounded: Vec<bool>,
    /// Displacement bounds of the links' sphere centres (certified edges).
    bound: Arc<DisplacementBound>,
    /// The revolute joints of the bound's chains: `(child link, unit axis in
    /// the child's frame)`, each once, for the midpoint bound's levers.
    rev_axes: Vec<(usize, [f32; 3])>,
    /// Per link: the point of its frame the midpoint bound's levers are
    /// measured from, and the largest distance from it to one of the link's
    /// sphere centres (m, rounded up) ([`lever_points`]).
    lever_points: Vec<([f32; 3], f32)>,
    /// Per link: its bounding sphere in f32, `[x, y, z, r]` in the link's
    /// frame (the model's f64 bound, rounded once instead of in every check).
    bounds32: Vec<[f32; 4]>,
    /// Per self pair (in `self_pairs`' order), pair-major: the coefficients
    /// of the bound on the change of its links' distance
    /// ([`DisplacementBound::pair_coefficients`]).
    pair_coeff: Vec<f64>,
    /// Slack added to every inflation: the f32 rounding of FK and kernels (m).
    certify_eps: f32,
    /// The models [`CollisionChecker::with_clearance`] built from this one,
    /// with their margins (built once each, shared by the clones; at most
    /// [`CLEARANCE_MODELS`] are kept).
    clearance: std::sync::Mutex<Vec<(f64, Arc<Model>)>>,
}

/// How [`CollisionChecker`]'s edge checks ([`crate::collision::MotionChecker`],
/// [`CollisionChecker::is_motion_valid32`]) decide.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EdgeCheck {
    /// The far end, then interior states at the resolution (sampled).
    Discrete,
    /// Certified free for every configuration along the edge
    /// ([`CollisionChecker::certify_motion32`]).
    Certified,
}

impl Clone for CollisionChecker {
    /// The same checker (shared model, same resolution and edge check) with
    /// its counters at zero.
    fn clone(&self) -> Self {
        CollisionChecker {
            m: self.m.clone(),
            resolution: self.resolution,
            edges: self.edges,
            validity: AtomicU64::new(0),
            motions: AtomicU64::new(0),
        }
    }
}

/// The link-frame sphere batches of every link (chunks of ≤ 8 spheres) and
/// each link's range of chunks.
fn link_batches(spheres: &SphereModel) -> (Vec<SphereBatch>, Vec<std::ops::Range<usize>>) {
    let mut local_batches = Vec::new();
    let mut chunk_ranges = Vec::with_capacity(spheres.ranges.len());
    for r in &spheres.ranges {
        let first = local_batches.len();
        let (x, y, z, rr) = (
            &spheres.x[r.clone()],
            &spheres.y[r.clone()],
            &spheres.z[r.clone()],
            &spheres.r[r.clone()],
        );
        let mut start = 0;
        while start < x.len() {
            local_batches.push(SphereBatch::load(x, y, z, rr, start));
            start += 8;
        }
        chunk_ranges.push(first..local_batches.len());
    }
    (local_batches, chunk_ranges)
}

/// A new model id: never 0 (an unfitted scratch), never reused.
fn next_model_id() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl Model {
    /// The same model with `spheres` for its own: the same spheres with the
    /// radii of moving links grown ([`SphereModel::padded_links`]). Nothing
    /// else depends on those radii — the pairs (the same links have
    /// spheres), the displacement bounds (the same centres), the tests made
    /// at construction (links that do not move keep their radii) — so it
    /// carries over instead of being built again.
    fn with_moving_radii(&self, spheres: SphereModel) -> Model {
        let (local_batches, chunk_ranges) = link_batches(&spheres);
        // Only radii differ (the caller's contract: the displacement bound and
        // the lever points below carry over because the centres are the same).
        // Built once per margin and cached: the whole check is cheap.
        assert!(
            spheres.x == self.spheres.x
                && spheres.y == self.spheres.y
                && spheres.z == self.spheres.z
                && spheres.ranges == self.spheres.ranges
                && spheres.bounds.len() == self.spheres.bounds.len()
                && (spheres.bounds.iter().zip(&self.spheres.bounds))
                    .all(|(a, b)| a.center == b.center),
            "with_moving_radii: sphere centres changed"
        );
        // The primitives each link can reach are shared; a grown bound
        // reaches those whose gap is within its growth.
        let reach_by: Vec<f32> = (self.reach_by.iter().enumerate())
            .map(|(l, &base)| {
                let by = match (spheres.bounds.get(l), self.spheres.bounds.get(l)) {
                    (Some(new), Some(old)) => (new.radius - old.radius).max(0.0) as f32,
                    _ => 0.0,
                };
                base + by
            })
            .collect();
        let reach = self.reach.clone();
        let bounds32 = bounds32(&spheres);
        let reach_within = reach_within(&reach, &reach_by);
        Model {
            id: next_model_id(),
            reach,
            reach_by,
            reach_within,
            fk: self.fk.clone(),
            robot: self.robot.clone(),
            spheres,
            world: self.world.clone(),
            acm: self.acm.clone(),
            env_links: self.env_links.clone(),
            self_pairs: self.self_pairs.clone(),
            static_pairs: self.static_pairs.clone(),
            static_blocked: self.static_blocked,
            world_fixed: self.world_fixed.clone(),
            local_batches,
            chunk_ranges,
            lower: self.lower.clone(),
            upper: self.upper.clone(),
            lower32: self.lower32.clone(),
            upper32: self.upper32.clone(),
            bounded: self.bounded.clone(),
            bound: self.bound.clone(),
            rev_axes: self.rev_axes.clone(),
            // The same centres: the levers carry over with the bound.
            lever_points: self.lever_points.clone(),
            bounds32,
            pair_coeff: self.pair_coeff.clone(),
            certify_eps: self.certify_eps,
            clearance: std::sync::Mutex::new(Vec::new()),
        }
    }
}

/// Per link, its bounding sphere rounded to f32 (`[x, y, z, r]`).
fn bounds32(spheres: &SphereModel) -> Vec<[f32; 4]> {
    (spheres.bounds.iter())
        .map(|b| {
            [
                b.center[0] as f32,
                b.center[1] as f32,
                b.center[2] as f32,
                b.radius as f32,
            ]
        })
        .collect()
}

/// Per link, how many of its reachable primitives a bound grown by
/// `by[l]` reaches ([`crate::collision::world::Reachable::within`]).
fn reach_within(reach: &[crate::collision::world::Reachable], by: &[f32]) -> Vec<usize> {
    (reach.iter().enumerate())
        .map(|(l, r)| r.within(by.get(l).copied().unwrap_or(0.0)))
        .collect()
}

/// The largest distance (m) from `p` (in link `l`'s frame) to one of the
/// link's sphere centres; 0 for a link without spheres.
fn farthest_centre(spheres: &SphereModel, l: usize, p: [f64; 3]) -> f64 {
    spheres.ranges[l]
        .clone()
        .map(|i| {
            let d = [
                spheres.x[i] as f64 - p[0],
                spheres.y[i] as f64 - p[1],
                spheres.z[i] as f64 - p[2],
            ];
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
        })
        .fold(0.0, f64::max)
}

/// Per link of `spheres`, the point of the link's frame that the midpoint
/// bound of certified pieces measures each joint's lever from, and its
/// reach: every sphere centre `c` of the link is within the reach of the
/// point, so `c`'s distance from any joint axis is at most the point's plus
/// the reach ([`DisplacementBound`]'s [`crate::collision::LinkChain`] takes
/// the frame origin, whose reach `origin_reach[l]` is). Of the frame origin
/// and the centre of the link's bounding sphere, the one with the smaller
/// reach is taken: the centre, for a link whose frame sits at one end of it
/// (a forearm's spheres reach 0.3 m from its origin, half that from their
/// centre). Reaches are rounded up to f32.
fn lever_points(spheres: &SphereModel, origin_reach: &[f64]) -> Vec<([f32; 3], f32)> {
    let up = |r: f64| {
        let r32 = r as f32;
        if (r32 as f64) < r {
            r32.next_up()
        } else {
            r32
        }
    };
    (0..spheres.ranges.len())
        .map(|l| {
            let origin = ([0.0f32; 3], up(origin_reach.get(l).copied().unwrap_or(0.0)));
            let Some(b) = spheres.bounds.get(l) else {
                return origin;
            };
            // The f32 centre the checks place, measured in f64.
            let c = b.center.map(|v| v as f32);
            let r = up(farthest_centre(spheres, l, c.map(f64::from)));
            if r < origin.1 {
                (c, r)
            } else {
                origin
            }
        })
        .collect()
}

/// How many padded models ([`CollisionChecker::with_clearance`]) a checker keeps.
const CLEARANCE_MODELS: usize = 4;

/// Default edge resolution: largest joint change between checked states
/// (rad); the space's ([`crate::space::DEFAULT_RESOLUTION`]).
pub use crate::space::DEFAULT_RESOLUTION;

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
        let (local_batches, chunk_ranges) = link_batches(&spheres);
        let limits = robot.position_limits();
        // Reach of each link's sphere centres from its frame origin, for the
        // displacement bound of certified edges.
        let reach: Vec<f64> = (0..n)
            .map(|l| farthest_centre(&spheres, l, [0.0; 3]))
            .collect();
        let bound = DisplacementBound::new(&robot, &reach);
        let mut rev_axes: Vec<(usize, [f32; 3])> = Vec::new();
        for l in 0..n {
            let ch = bound.chain(l);
            for (&(j, _, _), a) in ch.revolute.iter().zip(&ch.axes) {
                if !rev_axes.iter().any(|e| e.0 == j) {
                    rev_axes.push((j, a.map(|v| v as f32)));
                }
            }
        }
        let pair_coeff: Vec<f64> = self_pairs
            .iter()
            .flat_map(|&(a, b)| bound.pair_coefficients(a, b))
            .collect();
        // f32 FK and kernels round by a few ulps of the largest coordinate
        // (the root's offset plus the farthest any sphere can be from it) at
        // each of up to a few dozen operations: 4e-6 relative covers twice
        // that (the midpoint's error and a sampled state's).
        let extent = robot.root_pose().translation.vector.norm() + bound.extent();
        let certify_eps = (4e-6 * (1.0 + extent)) as f32;
        let bounded: Vec<bool> = robot
            .active_joints()
            .map(|j| j.kind != JointKind::Continuous)
            .collect();
        let mut keep = vec![false; n];
        for &l in &env_links {
            keep[l] = true;
        }
        for &(j, _) in &rev_axes {
            keep[j] = true;
        }
        let fk = Arc::new(robot.fk.pruned(&keep));
        let reach_all = Arc::new(reach::link_reach(&robot, &spheres, &world));
        let reach_by = vec![0.0; n];
        let mut m = Model {
            id: next_model_id(),
            lever_points: lever_points(&spheres, &reach),
            bounds32: bounds32(&spheres),
            fk,
            reach_within: reach_within(&reach_all, &reach_by),
            reach_by,
            reach: reach_all,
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
            world_fixed: vec![false; n],
            local_batches,
            chunk_ranges,
            bound: Arc::new(bound),
            rev_axes,
            pair_coeff,
            certify_eps,
            clearance: std::sync::Mutex::new(Vec::new()),
        };
        // Static pairs, and links that do not move against the world, are
        // tested once, here, by a checker of the model so far.
        let fixed: Vec<usize> = m.env_links.iter().copied().filter(|&l| !moves[l]).collect();
        let static_blocked = (!m.static_pairs.is_empty() || !fixed.is_empty()) && {
            let probe = CollisionChecker::of(Arc::new(Model {
                static_blocked: false,
                ..m
            }));
            let mut s = probe.scratch();
            let q = vec![0f32; probe.m.lower.len()];
            probe.m.robot.fk32(&q, &mut s.frames);
            probe.place_all_spheres(&mut s);
            let sp = &probe.m.spheres;
            let blocked = probe
                .m
                .static_pairs
                .iter()
                .any(|&(a, b)| probe.link_pair_hits(&s, a, b))
                || fixed.iter().any(|&l| {
                    sp.ranges[l].clone().any(|i| {
                        !probe
                            .m
                            .world
                            .all_hits([s.wx[i], s.wy[i], s.wz[i]], sp.r[i])
                            .is_empty()
                    })
                });
            m = Arc::try_unwrap(probe.m).expect("the probe's model is not shared");
            blocked
        };
        for &l in &fixed {
            m.world_fixed[l] = true;
        }
        m.static_blocked = static_blocked;
        let checker = CollisionChecker::of(Arc::new(m));
        Ok(checker)
    }

    fn of(m: Arc<Model>) -> CollisionChecker {
        CollisionChecker {
            m,
            resolution: DEFAULT_RESOLUTION,
            edges: EdgeCheck::Discrete,
            validity: AtomicU64::new(0),
            motions: AtomicU64::new(0),
        }
    }

    /// Same checker with another edge resolution (largest joint step, rad).
    pub fn with_resolution(mut self, resolution: f64) -> Result<Self> {
        self.resolution = Error::positive("resolution", resolution, "rad")?;
        Ok(self)
    }

    /// The same checker (resolution, edge check) demanding `margin` metres
    /// of clearance: every sphere of a link that moves with the planned
    /// joints is grown by `margin` (the links' bounds too), so a
    /// configuration it passes keeps `margin` from every obstacle and from
    /// the links that stay put, and `2 · margin` between two moving links.
    /// [`crate::path::postprocess`]'s shortcuts use it so the paths they
    /// make do not graze obstacles: certifying a grazing edge takes hundreds
    /// of pieces. The model of a margin is built on its first call and
    /// shared after (a few margins are kept). `margin` 0 gives this
    /// checker; a negative or non-finite one is an error.
    pub fn with_clearance(&self, margin: f64) -> Result<CollisionChecker> {
        if !(margin.is_finite() && margin >= 0.0) {
            return Err(Error::InvalidArgument {
                what: "clearance".into(),
                value: margin.to_string(),
                reason: "expected a finite margin ≥ 0 m".into(),
            });
        }
        if margin == 0.0 {
            return Ok(self.clone());
        }
        let build = || {
            let moves: Vec<bool> = (0..self.m.robot.links().len())
                .map(|l| self.m.robot.link_moves(l))
                .collect();
            let padded = self.m.spheres.padded_links(margin, &moves);
            Arc::new(self.m.with_moving_radii(padded))
        };
        let cached = |list: &Vec<(f64, Arc<Model>)>| {
            list.iter()
                .find(|(g, _)| *g == margin)
                .map(|(_, m)| m.clone())
        };
        // A poisoned lock only means another thread panicked while holding
        // it: the list itself is always whole.
        let lock = || self.m.clearance.lock().unwrap_or_else(|e| e.into_inner());
        let found = cached(&lock());
        let m = match found {
            Some(m) => m,
            None => {
                let m = build();
                let mut list = lock();
                if cached(&list).is_none() && list.len() < CLEARANCE_MODELS {
                    list.push((margin, m.clone()));
                }
                m
            }
        };
        Ok(CollisionChecker {
            m,
            resolution: self.resolution,
            edges: self.edges,
            validity: AtomicU64::new(0),
            motions: AtomicU64::new(0),
        })
    }

    /// Same checker whose edge checks are certified
    /// ([`EdgeCheck::Certified`]): every simplifier, repair and planner given
    /// it then keeps only edges proved free at every configuration.
    pub fn with_certified_edges(mut self) -> Self {
        self.edges = EdgeCheck::Certified;
        self
    }

    /// How edges are checked.
    pub fn edge_check(&self) -> EdgeCheck {
        self.edges
    }

    /// The displacement bound of the links' sphere centres.
    pub fn displacement_bound(&self) -> &DisplacementBound {
        &self.m.bound
    }

    /// The robot.
    pub fn robot(&self) -> &Arc<Robot> {
        &self.m.robot
    }

    /// The world.
    pub fn world(&self) -> &Arc<World> {
        &self.m.world
    }

    /// The sphere model.
    pub fn spheres(&self) -> &SphereModel {
        &self.m.spheres
    }

    /// The allowed-collision matrix.
    pub fn acm(&self) -> &AllowedCollisionMatrix {
        &self.m.acm
    }

    /// Link pairs checked for self-collision in every check (at least one
    /// link of each moves with the planned joints).
    pub fn self_pairs(&self) -> &[(usize, usize)] {
        &self.m.self_pairs
    }

    /// Link pairs checked for self-collision once, at construction: neither
    /// link moves with the planned joints.
    pub fn static_pairs(&self) -> &[(usize, usize)] {
        &self.m.static_pairs
    }

    /// All self-collision pairs checked, moving and static.
    fn all_pairs(&self) -> impl Iterator<Item = &(usize, usize)> + '_ {
        self.m.self_pairs.iter().chain(&self.m.static_pairs)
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

    /// Link `l`'s bounding sphere `[x, y, z, r]` in the world, its frame being `t`.
    #[inline]
    fn link_bound(&self, t: &Pose32, l: usize) -> [f32; 4] {
        let [x, y, z, r] = self.m.bounds32[l];
        let c = t.transform_point([x, y, z]);
        [c[0], c[1], c[2], r]
    }

    #[inline]
    fn fit(&self, s: &mut CheckScratch) {
        if s.fitted != self.m.id {
            self.refit(s);
        }
    }

    /// Sizes every buffer of `s` for this checker's model.
    fn refit(&self, s: &mut CheckScratch) {
        s.fitted = self.m.id;
        let nl = self.m.robot.links().len();
        let ns = self.m.spheres.len();
        if s.frames.len() != nl {
            s.frames = vec![Pose32::IDENTITY; nl];
            s.bounds = vec![[0.0; 4]; nl];
            s.infl = vec![0.0; nl];
        }
        if s.batches.len() != self.m.local_batches.len() {
            s.batches = self.m.local_batches.clone();
        }
        if s.wx.len() != ns {
            s.wx = vec![0.0; ns];
            s.wy = vec![0.0; ns];
            s.wz = vec![0.0; ns];
        }
        let d = self.m.robot.dof();
        if s.q32.len() != d {
            s.q32 = vec![0.0; d];
            s.q64 = vec![0.0; d];
        }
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
    let m = crate::collision::motion::largest_step(a, b);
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
