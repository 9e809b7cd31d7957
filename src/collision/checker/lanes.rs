//! The 8-configuration check (one configuration per SIMD lane).

use std::sync::atomic::Ordering;

use super::{CheckScratchX8, CollisionChecker};
use crate::collision::kernels::{Real, SphereBatch};
use crate::robot::kinematics::Pose32x8;

/// Marks a self pair (by its index in the low bits) in
/// [`CheckScratchX8::culprit`]; without it the value is a link index.
const CULPRIT_PAIR: u32 = 1 << 31;

impl CollisionChecker {
    /// Buffers for [`Self::valid_lanes_x8`].
    pub fn scratch_x8(&self) -> CheckScratchX8 {
        let mut s = CheckScratchX8::default();
        self.fit_x8(&mut s);
        s
    }

    #[inline]
    pub(super) fn fit_x8(&self, s: &mut CheckScratchX8) {
        if s.fitted != self.m.id {
            self.refit_x8(s);
        }
    }

    /// Sizes every buffer of `s` (and of its scalar scratch) for this
    /// checker's model.
    fn refit_x8(&self, s: &mut CheckScratchX8) {
        s.fitted = self.m.id;
        let nl = self.m.robot.links().len();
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
        // The root's frame, once: the checks' FK computes the others.
        self.m.fk.set_root_x8(&mut s.frames);
        if s.spheres.len() != self.m.spheres.len() {
            s.spheres = vec![far; self.m.spheres.len()];
        }
        let d = self.m.robot.dof();
        if s.q1.len() != d {
            s.q1 = vec![0.0; d];
            s.lanes = vec![wide::f32x8::ZERO; d];
        }
        if s.infl.len() != nl {
            s.infl = vec![wide::f32x8::ZERO; nl];
            s.travel = vec![0.0; nl];
            s.axes = vec![[wide::f32x8::ZERO; 3]; nl];
        }
        if s.pair_adj.len() != self.m.self_pairs.len() {
            s.pair_adj = vec![wide::f32x8::ZERO; self.m.self_pairs.len()];
            s.pair_travel = vec![0.0; self.m.self_pairs.len()];
        }
        if s.order.len() != self.m.env_links.len() {
            s.order = (0..self.m.env_links.len() as u16).collect();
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
    #[inline]
    pub(super) fn lanes_valid(&self, q: &[wide::f32x8], s: &mut CheckScratchX8) -> u32 {
        self.lanes_valid_by::<false, false>(q, s)
    }

    /// Whether all 8 configurations are valid (the rake of an edge check):
    /// [`Self::lanes_valid`]`== 0xff`, but it stops at the first lane found
    /// in collision instead of going on until every lane is.
    #[inline]
    pub(super) fn lanes_all_valid(&self, q: &[wide::f32x8], s: &mut CheckScratchX8) -> bool {
        self.lanes_valid_by::<false, true>(q, s) == 0xff
    }

    /// [`Self::lanes_valid`] with, when `INFLATE`, every sphere of link `l`
    /// (and its bound) grown by `s.infl[l]` (one amount per lane). With
    /// `ALL`, only "all 8 valid" matters: it returns 0 as soon as one lane
    /// is out (the others unknown), else 0xff.
    pub(super) fn lanes_valid_by<const INFLATE: bool, const ALL: bool>(
        &self,
        q: &[wide::f32x8],
        s: &mut CheckScratchX8,
    ) -> u32 {
        if q.len() != self.m.lower32.len() {
            return 0;
        }
        let alive = self.limits_alive(q);
        if alive == 0 || self.m.static_blocked || (ALL && alive != 0xff) {
            return 0;
        }
        self.fit_x8(s);
        if self.m.world.has_clouds_or_meshes() {
            let mut valid = 0;
            for k in 0..8 {
                if alive & (1 << k) == 0 {
                    continue;
                }
                for (j, v) in q.iter().enumerate() {
                    s.q1[j] = v.to_array()[k];
                }
                if INFLATE {
                    for (o, g) in s.one.infl.iter_mut().zip(&s.infl) {
                        *o = g.to_array()[k];
                    }
                }
                self.m.robot.fk32_by(&self.m.fk, &s.q1, &mut s.one.frames);
                if self.collision_free_by::<INFLATE>(&mut s.one) {
                    valid |= 1 << k;
                } else if ALL {
                    return 0;
                }
            }
            return valid;
        }
        self.m.robot.fk32x8_steps(&self.m.fk, q, &mut s.frames);
        self.frames_valid_by::<INFLATE, ALL>(alive, s)
    }

    /// The grown verdicts of 8 configurations (the midpoints of certified
    /// pieces) and which of those that fail collide plainly, sharing one
    /// FK: `grow` sets each link's growth per lane (`s.infl`) from the
    /// lanes' frames, and each self pair's adjustment (`s.pair_adj`, ≤ 0, 0
    /// to grow the pair by its links' growths; worlds with point clouds or
    /// meshes, tested lane by lane, ignore it); bit `k` of the first mask
    /// is set when lane `k` of `want` is valid with link `l`'s spheres
    /// grown by it; of the second, only when lane `k` of `want` is not
    /// valid plainly either (its midpoint collides).
    ///
    /// The second mask is a subset of the colliding lanes: a failed lane is
    /// tested plainly only at the link or self pair it failed at first
    /// ([`CheckScratchX8::culprit`]), not at every link — on the 700
    /// MotionBenchMaker problems 45 of 19,626 batches with a failed lane
    /// had a colliding midpoint, so the full plain test was nearly always
    /// spent in vain. A collision elsewhere is usually found at a later,
    /// smaller piece, once the growth has shrunk (else the edge ends
    /// uncertified); only when bisection stops on colliding edges depends
    /// on it, never a "free" verdict. Worlds with point clouds or meshes
    /// (tested lane by lane) still re-test failed lanes at every link.
    pub(super) fn lanes_grown_and_plain(
        &self,
        q: &[wide::f32x8],
        want: u32,
        s: &mut CheckScratchX8,
        grow: impl FnOnce(&[Pose32x8], &mut [wide::f32x8], &mut [wide::f32x8]),
    ) -> (u32, u32) {
        let alive = if q.len() == self.m.lower32.len() {
            self.limits_alive(q)
        } else {
            0
        };
        if alive == 0 || self.m.static_blocked {
            // Every lane fails both checks: no FK needed.
            return (0, want);
        }
        self.fit_x8(s);
        self.m.robot.fk32x8_steps(&self.m.fk, q, &mut s.frames);
        grow(&s.frames, &mut s.infl, &mut s.pair_adj);
        if self.m.world.has_clouds_or_meshes() {
            let free = want & self.lanes_valid_by::<true, false>(q, s);
            let failed = want & !free;
            let colliding = if failed != 0 {
                failed & !self.lanes_valid(q, s)
            } else {
                0
            };
            return (free, colliding);
        }
        let free = want & self.frames_valid_by::<true, false>(alive, s);
        let failed = want & !free;
        if failed == 0 {
            return (free, 0);
        }
        // Lanes out of the limits are in `failed` and not in `alive`: they
        // collide, as their plain check says.
        (
            free,
            (failed & !alive) | self.culprits_collide(alive & failed, s),
        )
    }

    /// Lanes of `lanes` (each failed an inflated [`Self::frames_valid_by`]
    /// of this call) that collide plainly at their culprit: the link or
    /// self pair they failed at first, tested with the spheres' own radii.
    fn culprits_collide(&self, mut lanes: u32, s: &mut CheckScratchX8) -> u32 {
        use wide::f32x8;
        let mut colliding = 0;
        while lanes != 0 {
            let c = s.culprit[lanes.trailing_zeros() as usize];
            // Every lane with the same culprit, tested at once.
            let mut same = 0u32;
            for k in 0..8 {
                if lanes & (1 << k) != 0 && s.culprit[k] == c {
                    same |= 1 << k;
                }
            }
            lanes &= !same;
            let plain_bound = |s: &CheckScratchX8, l: usize| SphereBatch {
                r: f32x8::splat(self.m.bounds32[l][3]),
                ..s.bounds[l]
            };
            // Placed again with their own radii (the grown ones are done with).
            let replace = |s: &mut CheckScratchX8, l: usize| {
                s.placed[l] = false;
                self.place_x8::<false>(s, l);
            };
            if c & CULPRIT_PAIR != 0 {
                let (a, b) = self.m.self_pairs[(c & !CULPRIT_PAIR) as usize];
                let (ba, bb) = (plain_bound(s, a), plain_bound(s, b));
                let near = bounds_near::<false>(&ba, &bb, f32x8::ZERO) & same;
                if near != 0 {
                    replace(s, a);
                    replace(s, b);
                    colliding |= self.pair_hits::<false, false>(a, b, &bb, f32x8::ZERO, near, s);
                }
            } else {
                let l = c as usize;
                let bound = plain_bound(s, l);
                s.cands.clear();
                self.m.world.prim_candidates_x8(
                    &bound,
                    same,
                    &self.m.reach[l],
                    self.m.reach_within[l],
                    &mut s.cands,
                );
                if s.cands.is_empty() {
                    continue;
                }
                replace(s, l);
                colliding |= self.candidates_hit::<false>(s, l);
            }
        }
        colliding
    }

    /// Lanes in which link `l`'s spheres (placed in `s.spheres`) touch one
    /// of the coarse pass's candidates `s.cands`, each tested on the lanes
    /// it was found in that no earlier one hit. With `ALL`, it returns as
    /// soon as a lane hits (that candidate's hits only).
    #[inline(always)]
    fn candidates_hit<const ALL: bool>(&self, s: &CheckScratchX8, l: usize) -> u32 {
        let spheres = &s.spheres[self.m.spheres.ranges[l].clone()];
        let mut hit = 0u32;
        for &(id, lanes) in &s.cands {
            let need = lanes & !hit;
            if need == 0 {
                continue;
            }
            let h = self.m.world.prim_mask_spheres_x8::<ALL>(id, spheres, need);
            if ALL && h != 0 {
                return h;
            }
            hit |= h;
        }
        hit
    }

    /// Lanes of `near` in which a sphere of link `a` overlaps one of link
    /// `b` (both placed in `s.spheres`; `bb` is `b`'s bound), every radius
    /// sum changed by `adj` when `ADJ`. With `ALL`, it returns as soon as
    /// a lane hits (that sphere's hits only).
    #[inline(always)]
    fn pair_hits<const ADJ: bool, const ALL: bool>(
        &self,
        a: usize,
        b: usize,
        bb: &SphereBatch,
        adj: wide::f32x8,
        mut near: u32,
        s: &CheckScratchX8,
    ) -> u32 {
        use wide::f32x8;
        let m = &self.m.spheres;
        let reach = |sum: f32x8| if ADJ { sum + adj } else { sum };
        // The kernels' squared distance (Real::dot3), as the scalar check.
        let d2 = |x: f32x8, y: f32x8, z: f32x8| f32x8::dot3([x, y, z], [x, y, z]);
        let mut hit = 0u32;
        let (sphere_a, sphere_b) = (
            &s.spheres[m.ranges[a].clone()],
            &s.spheres[m.ranges[b].clone()],
        );
        for &sa in sphere_a {
            // Sphere i of a against b's bounding sphere first.
            let (dx, dy, dz) = (bb.x - sa.x, bb.y - sa.y, bb.z - sa.z);
            let rr = reach(bb.r + sa.r);
            let mut want = d2(dx, dy, dz).simd_le(rr * rr).to_bitmask() & near;
            for sb in sphere_b {
                if want == 0 {
                    break;
                }
                let (dx, dy, dz) = (sb.x - sa.x, sb.y - sa.y, sb.z - sa.z);
                let rr = reach(sb.r + sa.r);
                let h = d2(dx, dy, dz).simd_le(rr * rr).to_bitmask() & want;
                if ALL && h != 0 {
                    return h;
                }
                hit |= h;
                near &= !h;
                want &= !h;
            }
            if near == 0 {
                break;
            }
        }
        hit
    }

    /// Lanes of `q` that are finite and within the limits.
    #[inline]
    fn limits_alive(&self, q: &[wide::f32x8]) -> u32 {
        use wide::f32x8;
        let mut alive = 0xffu32;
        for (i, &v) in q.iter().enumerate() {
            // NaN fails every comparison, so it is invalid too.
            alive &= v.abs().simd_lt(f32x8::splat(f32::INFINITY)).to_bitmask();
            if self.m.bounded[i] {
                alive &= (v.simd_ge(f32x8::splat(self.m.lower32[i]))
                    & v.simd_le(f32x8::splat(self.m.upper32[i])))
                .to_bitmask();
            }
        }
        alive
    }

    /// The collision tests of [`Self::lanes_valid_by`] on the frames already
    /// in `s.frames` (FK of the same lanes), for the lanes of `alive`.
    fn frames_valid_by<const INFLATE: bool, const ALL: bool>(
        &self,
        mut alive: u32,
        s: &mut CheckScratchX8,
    ) -> u32 {
        use wide::f32x8;
        s.placed.fill(false);
        for pos in 0..s.order.len() {
            let l = self.m.env_links[s.order[pos] as usize];
            let [bx, by, bz, br] = self.m.bounds32[l];
            let c = s.frames[l].transform_point([bx, by, bz]);
            let bound = SphereBatch {
                x: c[0],
                y: c[1],
                z: c[2],
                r: if INFLATE {
                    f32x8::splat(br) + s.infl[l]
                } else {
                    f32x8::splat(br)
                },
            };
            s.bounds[l] = bound;
            if self.m.world_fixed[l] {
                continue;
            }
            s.cands.clear();
            // The most any lane's bound grew, plus the padding beyond the
            // model the reach was made for: primitives farther out of the
            // link's reach than that are skipped.
            let reach = &self.m.reach[l];
            let within = if INFLATE {
                let grown = s.infl[l].to_array().iter().fold(0.0f32, |m, &g| m.max(g));
                reach.within(grown + self.m.reach_by[l])
            } else {
                self.m.reach_within[l]
            };
            self.m
                .world
                .prim_candidates_x8(&bound, alive, reach, within, &mut s.cands);
            if s.cands.is_empty() {
                continue;
            }
            self.place_x8::<INFLATE>(s, l);
            let hit = self.candidates_hit::<ALL>(s, l);
            if hit != 0 {
                s.order[..=pos].rotate_right(1);
                if ALL {
                    return 0;
                }
                if INFLATE {
                    set_culprit(&mut s.culprit, hit, l as u32);
                }
            }
            alive &= !hit;
            if alive == 0 {
                return 0;
            }
        }
        for (p, &(a, b)) in self.m.self_pairs.iter().enumerate() {
            let (ba, bb) = (s.bounds[a], s.bounds[b]);
            // Grown, the pair's radius sums shrink by its adjustment: the
            // pair grows by its relative-motion bound, not both links' growths.
            let adj = if INFLATE { s.pair_adj[p] } else { f32x8::ZERO };
            let near = bounds_near::<INFLATE>(&ba, &bb, adj) & alive;
            if near == 0 {
                continue;
            }
            self.place_x8::<INFLATE>(s, a);
            self.place_x8::<INFLATE>(s, b);
            let hit = self.pair_hits::<INFLATE, ALL>(a, b, &bb, adj, near, s);
            if ALL && hit != 0 {
                return 0;
            }
            if INFLATE && hit != 0 {
                set_culprit(&mut s.culprit, hit, CULPRIT_PAIR | p as u32);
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
    pub(super) fn place_x8<const INFLATE: bool>(&self, s: &mut CheckScratchX8, l: usize) {
        use wide::f32x8;
        if s.placed[l] {
            return;
        }
        s.placed[l] = true;
        let t = &s.frames[l];
        let m = &self.m.spheres;
        let range = m.ranges[l].clone();
        let grow = s.infl[l];
        // Zipped slices: one bounds check per link, not four per sphere.
        let local = m.x[range.clone()]
            .iter()
            .zip(&m.y[range.clone()])
            .zip(&m.z[range.clone()])
            .zip(&m.r[range.clone()]);
        for (out, (((&x, &y), &z), &r)) in s.spheres[range].iter_mut().zip(local) {
            let (lx, ly, lz) = (f32x8::splat(x), f32x8::splat(y), f32x8::splat(z));
            // The scalar batch formula, term for term.
            let [x, y, z] = t.transform_lanes([lx, ly, lz]);
            *out = SphereBatch {
                x,
                y,
                z,
                r: if INFLATE {
                    f32x8::splat(r) + grow
                } else {
                    f32x8::splat(r)
                },
            };
        }
    }

    /// Validity of many configurations (`qs`: `n × dof` values, f32), 8 at a
    /// time through [`Self::valid_lanes_x8`]; `out[i]` for configuration `i`.
    /// Counts `n` validity checks.
    pub fn valid_batch32(&self, qs: &[f32], out: &mut [bool], s: &mut CheckScratchX8) {
        let d = self.m.lower32.len().max(1);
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
}

/// Lanes in which two links' bounds `a` and `b` are within their radius
/// sum (plus `adj` when `ADJ`; the kernels' squared distance, as the
/// scalar check).
#[inline(always)]
fn bounds_near<const ADJ: bool>(a: &SphereBatch, b: &SphereBatch, adj: wide::f32x8) -> u32 {
    use wide::f32x8;
    let (dx, dy, dz) = (a.x - b.x, a.y - b.y, a.z - b.z);
    let rr = if ADJ { a.r + b.r + adj } else { a.r + b.r };
    f32x8::dot3([dx, dy, dz], [dx, dy, dz])
        .simd_le(rr * rr)
        .to_bitmask()
}

/// Records `what` as the culprit of every lane of `lanes`.
#[inline]
fn set_culprit(culprit: &mut [u32; 8], lanes: u32, what: u32) {
    for (k, c) in culprit.iter_mut().enumerate() {
        if lanes & (1 << k) != 0 {
            *c = what;
        }
    }
}
