//! Certified edges of the sphere model: a segment `a → b` is proved free at
//! every configuration along it, not only at samples.
//!
//! The segment is split into pieces `[t₀, t₁]`. A piece is free when, at its
//! midpoint, the model is collision-free with every sphere of link `l` grown
//! by `½ (t₁ − t₀) · D_l`, where `D_l` bounds how far any sphere centre of
//! `l` travels over the whole segment ([`crate::collision::DisplacementBound`]):
//! every sphere's sweep over the piece lies inside its grown copy at the
//! midpoint, so nothing the grown spheres miss can be touched. Self pairs
//! are grown by the smaller of their links' two growths and the bound on
//! their relative motion (only the joints between the links and their
//! common ancestor count: [`crate::collision::DisplacementBound::pair_coefficients`]),
//! since only the distance between the links matters. A piece that
//! fails is split in two; when its midpoint itself collides the segment is
//! [`Certification::Colliding`]; when pieces shrink below
//! [`crate::collision::CERTIFY_FLOOR`] (a touching contact) or their number
//! passes [`CERTIFY_MAX_PIECES`] it is [`Certification::Uncertified`] (the
//! bisection itself is [`crate::collision::motion`]'s, shared with the exact
//! checker). Pieces are
//! tested 8 at a time, one per lane of the 8-configuration check, coarse
//! first (breadth-first), so collisions in the middle of an edge surface
//! early, as in the rake of discrete edges.

use std::sync::atomic::Ordering;

use wide::f32x8;

use super::{CheckScratch, CollisionChecker, SCRATCH};
use crate::collision::motion::{certify_by_bisection, initial_pieces, largest_step};
use crate::collision::{Certification, CERTIFY_MAX_PIECES};
use crate::error::Result;
use crate::robot::kinematics::Pose32x8;

impl CollisionChecker {
    /// Certifies the straight segment `a → b` (f32, one value per active
    /// joint) for the sphere model: see the module docs. Both ends are
    /// tested; continuous joints move along the straight line too, as in
    /// every edge check of this checker. Counts one validity check per
    /// state (or grown-state) test.
    pub fn certify_motion32(&self, a: &[f32], b: &[f32], s: &mut CheckScratch) -> Certification {
        self.certify_from32(a, b, s, true)
    }

    /// [`Self::certify_motion32`], testing the start `a` for collisions only
    /// `with_start` (else it is assumed collision-free, as the discrete edge
    /// check assumes it: along a path, each start is the end just tested; a
    /// start that collides would fail the first piece's grown test anyway).
    /// A start out of the limits or not finite is `Colliding` either way.
    pub(super) fn certify_from32(
        &self,
        a: &[f32],
        b: &[f32],
        s: &mut CheckScratch,
        with_start: bool,
    ) -> Certification {
        let d = self.m.lower32.len();
        if a.len() != d
            || b.len() != d
            || !(if with_start {
                self.is_valid32(a, s)
            } else {
                self.within_limits32(a)
            })
            || !self.is_valid32(b, s)
        {
            return Certification::Colliding;
        }
        let span = largest_step(a, b);
        if span == 0.0 {
            return Certification::Free;
        }
        let x8 = s.x8.get_or_insert_with(|| Box::new(self.scratch_x8()));
        self.fit_x8(x8);
        self.m.bound.travels32(a, b, &mut x8.travel);
        self.pair_travels32(a, b, &mut x8.pair_travel);
        let mut pieces = std::mem::take(&mut x8.pieces);
        let mut lanes = std::mem::take(&mut x8.lanes);
        let travel = x8.travel.iter().fold(0.0f32, |m, &t| m.max(t));
        // Long motions start from finer pieces (`initial_pieces`).
        let initial = initial_pieces(travel as f64, 8);
        let verdict = certify_by_bisection(
            span as f64,
            8,
            initial,
            CERTIFY_MAX_PIECES,
            &mut pieces,
            |group| {
                // Short groups repeat their last piece.
                let piece = |k: usize| group[k.min(group.len() - 1)];
                let mid: [f32; 8] =
                    std::array::from_fn(|k| (0.5 * (piece(k).0 + piece(k).1)) as f32);
                let half: [f32; 8] =
                    std::array::from_fn(|k| (0.5 * (piece(k).1 - piece(k).0)) as f32);
                for (j, lane) in lanes.iter_mut().enumerate() {
                    let (aj, dj) = (a[j], b[j] - a[j]);
                    *lane = mid.map(|t| aj + t * dj).into();
                }
                let half8: wide::f32x8 = half.into();
                self.validity
                    .fetch_add(group.len() as u64, Ordering::Relaxed);
                let want = (1u32 << group.len()) - 1;
                let travel = std::mem::take(&mut x8.travel);
                let pair_travel = std::mem::take(&mut x8.pair_travel);
                let mut axes = std::mem::take(&mut x8.axes);
                let grow = |frames: &[Pose32x8], infl: &mut [f32x8], adj: &mut [f32x8]| {
                    self.piece_growth((a, b), half8, &travel, frames, &mut axes, infl);
                    self.pair_growth(half8, &pair_travel, infl, adj);
                };
                // A failed piece whose midpoint collides ends the search.
                let (free, colliding) = self.lanes_grown_and_plain(&lanes, want, x8, grow);
                x8.travel = travel;
                x8.pair_travel = pair_travel;
                x8.axes = axes;
                Ok::<_, std::convert::Infallible>((free, colliding != 0))
            },
        );
        x8.lanes = lanes;
        x8.pieces = pieces;
        match verdict {
            Ok(v) => v,
            Err(never) => match never {},
        }
    }

    /// Each link's growth for the pieces of half-width `half` (per lane, in
    /// `t`) whose midpoints' frames are `frames`: the smaller of the static
    /// bound `half · T_l` (`travel[l]`) and the bound at the midpoint
    /// ([`crate::collision::LinkChain`]: each revolute joint's lever is a
    /// link point's distance from the joint's axis plus the spheres' reach
    /// from that point — the frame origin, or the bound's centre when the
    /// sphere centres are closer to it: `lever_points`), plus the f32 slack.
    /// The midpoint bound's distances are measured in f32 FK; they take the
    /// slack too.
    fn piece_growth(
        &self,
        (a, b): (&[f32], &[f32]),
        half: f32x8,
        travel: &[f32],
        frames: &[Pose32x8],
        axes: &mut [[f32x8; 3]],
        infl: &mut [f32x8],
    ) {
        let eps = f32x8::splat(self.m.certify_eps);
        let step = |i: usize| (b[i] as f64 - a[i] as f64).abs();
        // Each revolute joint's axis in the world, once per call: its child
        // frame's rotation applied to the axis in that frame.
        for &(j, ax) in &self.m.rev_axes {
            let f = &frames[j].m;
            let (x, y, z) = (
                f32x8::splat(ax[0]),
                f32x8::splat(ax[1]),
                f32x8::splat(ax[2]),
            );
            axes[j] = [
                f[0][0] * x + f[1][0] * y + f[2][0] * z,
                f[0][1] * x + f[1][1] * y + f[2][1] * z,
                f[0][2] * x + f[1][2] * y + f[2][2] * z,
            ];
        }
        for &l in &self.m.env_links {
            let t = f32x8::splat(travel[l]);
            let fixed = half * t;
            let chain = self.m.bound.chain(l);
            // The lever's point, fixed in the link: the frame origin or the
            // bound's centre (`lever_points`); every sphere centre is within
            // `reach` of it. Placed in f32 like the frames, plus one more
            // transform's rounding.
            let (point, reach) = self.m.lever_points[l];
            let p = frames[l].transform_point(point);
            let reach = f32x8::splat(reach) + eps + eps;
            let (mut sum, mut w_rev) = (f32x8::ZERO, 0.0f64);
            for &(j, i, scale) in &chain.revolute {
                let w = scale * step(i);
                if w == 0.0 {
                    continue;
                }
                w_rev += w;
                let oj = &frames[j].m[3];
                let u = &axes[j];
                // The point's distance from the axis: |(p − o_j) × u|.
                let (dx, dy, dz) = (p[0] - oj[0], p[1] - oj[1], p[2] - oj[2]);
                let (cx, cy, cz) = (
                    dy * u[2] - dz * u[1],
                    dz * u[0] - dx * u[2],
                    dx * u[1] - dy * u[0],
                );
                let rho = (cx * cx + cy * cy + cz * cz).sqrt();
                sum += f32x8::splat(w as f32) * (rho + reach);
            }
            let w_pri: f64 = chain.prismatic.iter().map(|&(i, s)| s * step(i)).sum();
            let local =
                half * (sum + half * t * f32x8::splat(w_rev as f32) + f32x8::splat(w_pri as f32));
            // NaN-safe: a lane whose local bound is not a number keeps the static one.
            let g = local.simd_lt(fixed).bitselect(local, fixed);
            infl[l] = g + eps;
        }
    }

    /// Per self pair, the bound on the change of its links' distance along
    /// `a → b` (`Σ_i c_{pair,i} |b_i − a_i|`, see
    /// [`crate::collision::DisplacementBound::pair_coefficients`]).
    fn pair_travels32(&self, a: &[f32], b: &[f32], out: &mut [f32]) {
        let d = a.len();
        for (p, o) in out.iter_mut().enumerate() {
            let c = &self.m.pair_coeff[p * d..(p + 1) * d];
            let t: f64 = c
                .iter()
                .zip(a.iter().zip(b))
                .map(|(c, (x, y))| c * (*y as f64 - *x as f64).abs())
                .sum();
            *o = t as f32;
        }
    }

    /// Each self pair's adjustment for pieces of half-width `half`: the
    /// pair is grown by `half · pair_travel[p]` (its relative-motion bound)
    /// plus both links' f32 slack when that is less than the sum of the
    /// links' growths `infl` (from [`Self::piece_growth`]); `adj[p]` is the
    /// difference, never positive.
    fn pair_growth(&self, half: f32x8, pair_travel: &[f32], infl: &[f32x8], adj: &mut [f32x8]) {
        let eps2 = f32x8::splat(2.0 * self.m.certify_eps);
        for (p, &(la, lb)) in self.m.self_pairs.iter().enumerate() {
            let rel = half * f32x8::splat(pair_travel[p]) + eps2;
            let d = rel - (infl[la] + infl[lb]);
            // NaN-safe: a lane whose difference is not a number keeps the links' growths.
            adj[p] = d.simd_lt(f32x8::ZERO).bitselect(d, f32x8::ZERO);
        }
    }

    /// [`Self::certify_motion32`] from f64 states with a per-thread scratch;
    /// a wrong length or a non-finite value is an error.
    pub fn certify_motion(&self, a: &[f64], b: &[f64]) -> Result<Certification> {
        self.m.robot.check_configuration(a)?;
        self.m.robot.check_configuration(b)?;
        let a32: Vec<f32> = a.iter().map(|&v| v as f32).collect();
        let b32: Vec<f32> = b.iter().map(|&v| v as f32).collect();
        Ok(SCRATCH.with(|cell| self.certify_motion32(&a32, &b32, &mut cell.borrow_mut())))
    }
}
