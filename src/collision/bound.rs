//! Displacement bounds of straight-line joint motions: how far any point of
//! a link can travel while the configuration moves from `a` to `b`.
//!
//! For a straight-line motion `q(t) = a + t (b − a)`, `t ∈ [0, 1]`, a point
//! `p` fixed in link `l` moves with velocity
//!
//! ```text
//! ṗ = Σ_j  s_j Δq_i(j) · ω_j × (p − o_j)      (revolute and continuous joints j)
//!   + Σ_j  s_j Δq_i(j) · u_j                  (prismatic joints j)
//! ```
//!
//! over the movable joints `j` between the root and `l` (`o_j` a point of
//! joint `j`'s axis — its frame origin —, `ω_j` and `u_j` unit axes, `s_j`
//! the joint's scale on configuration value `i(j)`: 1 for an active joint,
//! the multiplier for a mimic joint). So `|ṗ| ≤ Σ_j |s_j| |Δq_i(j)| R_j`,
//! with `R_j ≥ |p − o_j|` for every configuration (1 for a prismatic joint),
//! and integrating over `t`
//!
//! ```text
//! |p(t₁) − p(t₀)| ≤ |t₁ − t₀| · Σ_i c_{l,i} |b_i − a_i|,     c_{l,i} = Σ_{j: i(j) = i} |s_j| R_j.
//! ```
//!
//! `R_j` is bounded without FK by the triangle inequality along the chain:
//! the lengths of the fixed joint offsets from `o_j` down to `l`, the
//! largest travel of the prismatic joints among them, and the reach of the
//! link's model from its own frame (sphere centres for the sphere model, the
//! farthest point of the collision geometry for the exact one). The
//! coefficients `c_{l,i}` are computed once, at load.
//!
//! This is the bound of conservative advancement (Mirtich, "Impulse-based
//! dynamic simulation of rigid body systems", PhD thesis, 1996) in the form
//! Schwarzer, Saha and Latombe use for certified edges of articulated robots
//! ("Adaptive dynamic collision checking for single and multiple
//! articulated robots in complex environments", IEEE T-RO 21(3), 2005): a
//! piece of an edge is free when, at its midpoint, every link's model is
//! farther from everything it must not touch than the distance that link can
//! travel over half the piece.
//!
//! Between two links `a` and `b` only their relative motion matters: seen
//! from the frame of their lowest common ancestor `c`, a point of `a` moves
//! only with the joints between `c` and `a`, so the distance between a point
//! of `a` and a point of `b` changes by at most
//!
//! ```text
//! |t₁ − t₀| · Σ_i (c_{a|c,i} + c_{b|c,i}) |b_i − a_i|
//! ```
//!
//! with `c_{l|c,i}` the sum above taken only over the joints below `c`
//! ([`DisplacementBound::pair_coefficients`]; distances do not depend on the
//! frame they are measured in). For links on one chain (`c = b`) only the
//! joints between them count: the wrist's links move little relative to
//! each other while they sweep far through the world.

use crate::robot::{JointKind, Robot};

/// Per link and per configuration value, the coefficient `c_{l,i}` of the
/// displacement bound (metres per radian, or per metre for prismatic joints).
#[derive(Debug, Clone, PartialEq)]
pub struct DisplacementBound {
    dof: usize,
    /// Largest distance from the root frame's origin to a point of any model.
    extent: f64,
    /// Link-major: `coeff[l * dof + i]`.
    coeff: Vec<f64>,
    /// Per link: the joints above it, for [`DisplacementBound::chain`].
    chains: Vec<LinkChain>,
    /// Per link: the link itself, its parent, …, the root.
    ancestors: Vec<Vec<usize>>,
    /// Per link: each driven joint above it as `(depth, value, c)`, `depth`
    /// being the position of the joint's child in the link's `ancestors`
    /// and `c` its term of `c_{l,value}`.
    terms: Vec<Vec<(usize, usize, f64)>>,
}

/// The movable joints between the root and a link, for a bound taken at a
/// configuration (the midpoint of a certified piece) rather than over all
/// of them: `|p − o_j|` is then known at the midpoint from FK.
///
/// A revolute joint moves `p` with speed `|ω_j × (p − o_j)|`: `p`'s distance
/// `ρ_j(p)` from the joint's axis, not from a point of it. Over a piece
/// `|t − t_m| ≤ h` of a motion with per-unit-`t` travel bound `T_l` (from
/// the coefficients), `p` seen from joint `j`'s frame (where the axis stays
/// put) moves only with the joints below `j`, so
/// `ρ_j(p(t)) ≤ ρ_j(o_l)(t_m) + reach_l + h·T_l` (`o_l` the link frame's
/// origin, `reach_l` the model's reach from it); integrating the speed bound
/// above,
///
/// ```text
/// |p(t) − p(t_m)| ≤ h · ( Σ_rev w_j (ρ_j(o_l)(t_m) + reach_l + h·T_l) + Σ_pri w_j ),
/// ```
///
/// `w_j = |s_j| |b_i(j) − a_i(j)|`: the local form of the bound of
/// Schwarzer, Saha and Latombe (2005), often much smaller than `h·T_l`
/// (the triangle inequality along the chain assumes every offset points the
/// same way, and counts the offsets along the axis, which a rotation about
/// it does not move: a wrist's roll joints barely move the hand's spheres).
/// Either bound holds; a checker may use the smaller.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LinkChain {
    /// Revolute and continuous joints driven by a value: `(link, value, |s|)`
    /// with `link` the joint's child, whose frame origin lies on the axis.
    pub revolute: Vec<(usize, usize, f64)>,
    /// The unit axis of each joint of `revolute`, in its child's frame.
    pub axes: Vec<[f64; 3]>,
    /// Prismatic joints driven by a value: `(value, |s|)`.
    pub prismatic: Vec<(usize, f64)>,
    /// Largest distance from the link's frame origin to a point of its model.
    pub reach: f64,
}

impl DisplacementBound {
    /// The bound for `robot`'s planned joints, `reach[l]` being the largest
    /// distance from link `l`'s frame origin to a point of its model (0 for a
    /// link without one). Links that no planned joint moves get zeros.
    pub fn new(robot: &Robot, reach: &[f64]) -> DisplacementBound {
        let dof = robot.dof();
        let links = robot.links();
        let joints = robot.joints();
        let mut coeff = vec![0.0; links.len() * dof];
        let mut extent = 0.0f64;
        let mut chains = vec![LinkChain::default(); links.len()];
        let mut ancestors = vec![Vec::new(); links.len()];
        let mut terms = vec![Vec::new(); links.len()];
        for (l, chain) in chains.iter_mut().enumerate() {
            // d bounds |p − origin of the current frame| for every point p of
            // link l's model, climbing from l towards the root.
            let mut d = reach.get(l).copied().unwrap_or(0.0).max(0.0);
            chain.reach = d;
            let mut cur = l;
            ancestors[l].push(l);
            while let Some(j) = links[cur].parent_joint {
                let joint = &joints[j];
                let src = robot.sources[j];
                let offset = joint.origin.translation.vector.norm();
                let depth = ancestors[l].len() - 1;
                match (joint.kind, src.index) {
                    (JointKind::Revolute | JointKind::Continuous, Some(i)) => {
                        coeff[l * dof + i] += src.scale.abs() * d;
                        terms[l].push((depth, i, src.scale.abs() * d));
                        chain.revolute.push((cur, i, src.scale.abs()));
                        chain.axes.push([joint.axis.x, joint.axis.y, joint.axis.z]);
                    }
                    (JointKind::Prismatic, Some(i)) => {
                        coeff[l * dof + i] += src.scale.abs();
                        terms[l].push((depth, i, src.scale.abs()));
                        chain.prismatic.push((i, src.scale.abs()));
                    }
                    _ => {}
                }
                if joint.kind == JointKind::Prismatic {
                    // The child frame sits `value` along the axis from the joint origin.
                    let travel = match src.index {
                        Some(_) => {
                            let lo = src.scale * joint.limits.lower + src.offset;
                            let hi = src.scale * joint.limits.upper + src.offset;
                            lo.abs().max(hi.abs())
                        }
                        None => src.offset.abs(),
                    };
                    d += travel;
                }
                d += offset;
                cur = joint.parent;
                ancestors[l].push(cur);
            }
            extent = extent.max(d);
        }
        DisplacementBound {
            dof,
            extent,
            coeff,
            chains,
            ancestors,
            terms,
        }
    }

    /// The coefficients of the bound on how much the distance between a
    /// point of link `a` and a point of link `b` changes along a straight
    /// motion, one per configuration value: `c_{a|c,i} + c_{b|c,i}` with `c`
    /// the links' lowest common ancestor (see the module docs). Each is at
    /// most `c_{a,i} + c_{b,i}`.
    pub fn pair_coefficients(&self, a: usize, b: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.dof];
        let (up_a, up_b) = (&self.ancestors[a], &self.ancestors[b]);
        // Depths of the common ancestor along each chain (the root is shared).
        let common = up_b
            .iter()
            .enumerate()
            .find_map(|(kb, l)| up_a.iter().position(|x| x == l).map(|ka| (ka, kb)));
        let (ka, kb) = common.unwrap_or((up_a.len(), up_b.len()));
        for (l, below) in [(a, ka), (b, kb)] {
            for &(depth, i, c) in &self.terms[l] {
                if depth < below {
                    out[i] += c;
                }
            }
        }
        out
    }

    /// The joints above link `l` ([`LinkChain`]).
    pub fn chain(&self, l: usize) -> &LinkChain {
        &self.chains[l]
    }

    /// Number of configuration values.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// Largest distance from the root frame's origin to a point of any
    /// link's model, over all configurations (a bound).
    pub fn extent(&self) -> f64 {
        self.extent
    }

    /// The coefficients `c_{l,i}` of link `l`, one per configuration value.
    pub fn coefficients(&self, l: usize) -> &[f64] {
        &self.coeff[l * self.dof..(l + 1) * self.dof]
    }

    /// Largest distance any point of link `l`'s model travels along the
    /// straight motion `a → b` (`Σ_i c_{l,i} |b_i − a_i|`).
    pub fn link_travel(&self, l: usize, a: &[f64], b: &[f64]) -> f64 {
        self.travel(l, a.iter().zip(b).map(|(x, y)| (y - x).abs()))
    }

    /// [`Self::link_travel`] for every link, from f32 ends, into `out` (one per link).
    pub fn travels32(&self, a: &[f32], b: &[f32], out: &mut [f32]) {
        for (l, o) in out.iter_mut().enumerate() {
            let steps = a.iter().zip(b).map(|(x, y)| (*y as f64 - *x as f64).abs());
            *o = self.travel(l, steps) as f32;
        }
    }

    /// `Σ_i c_{l,i} · steps_i`: the one formula of the bound.
    fn travel(&self, l: usize, steps: impl Iterator<Item = f64>) -> f64 {
        self.coefficients(l)
            .iter()
            .zip(steps)
            .map(|(c, d)| c * d)
            .sum()
    }
}
