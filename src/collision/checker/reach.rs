//! Which primitive obstacles each link can reach at all, for the coarse
//! pass ([`crate::collision::world::Reachable`]).
//!
//! Climbing from link `l` to the root, let `j*` be the highest joint driven
//! by a configuration value. Everything above `j*` stays put, so the origin
//! `o*` of `j*`'s joint frame (its parent's frame moved by its fixed
//! origin) is a point fixed in the world, found by FK at any configuration.
//! A joint's child frame origin is its joint frame origin, moved along the
//! axis by the value for a prismatic joint; a rotation moves nothing at its
//! own origin. By the triangle inequality along the chain, every point of
//! `l`'s bounding sphere (centre `c`, radius `r` in the link frame) stays
//! within
//!
//! ```text
//! R_l = |c| + r + Σ_{j below j*} |t_j| + Σ_{prismatic j up to j*} max |v_j|
//! ```
//!
//! of `o*` (`t_j` the fixed offsets, `v_j` the prismatic values over the
//! limits the checker enforces: unbounded for a prismatic joint mimicking
//! a continuous one) — the triangle inequality along the chain, as the
//! displacement bound ([`crate::collision::bound`]) uses it. A primitive farther than `R_l` from
//! `o*` never meets the link's bound, whatever the configuration; a link
//! without a driven joint above it does not move (its world test is made
//! once, at construction) and keeps every primitive.

use crate::collision::world::{Reachable, World};
use crate::robot::{JointKind, Robot, SphereModel};

/// Per link of `robot`, the primitives of `world` its bound (from
/// `spheres`) can reach (see the module docs).
pub(super) fn link_reach(robot: &Robot, spheres: &SphereModel, world: &World) -> Vec<Reachable> {
    let links = robot.links();
    let joints = robot.joints();
    let limits = robot.position_limits();
    // Continuous joints' values are not held to their nominal limits by
    // the checks: a prismatic joint mimicking one travels without bound.
    let unbounded: Vec<bool> = robot
        .active_joints()
        .map(|j| j.kind == JointKind::Continuous)
        .collect();
    // Any configuration within the limits: the frames above each link's
    // highest driven joint do not depend on it.
    let q: Vec<f64> = limits
        .iter()
        .map(|&(lo, hi)| {
            if lo.is_finite() && hi.is_finite() {
                0.5 * (lo + hi)
            } else if lo.is_finite() {
                lo
            } else if hi.is_finite() {
                hi
            } else {
                0.0
            }
        })
        .collect();
    let mut frames = robot.new_frames();
    robot.fk_unchecked(&q, &mut frames);
    (0..links.len())
        .map(|l| {
            let Some(b) = spheres.bounds.get(l) else {
                return world.everything().clone();
            };
            let c = b.center;
            let mut d = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt() + b.radius.max(0.0);
            // (joint frame origin of the highest driven joint, reach from it)
            let mut anchor: Option<([f64; 3], f64)> = None;
            let mut cur = l;
            while let Some(j) = links[cur].parent_joint {
                let joint = &joints[j];
                let src = robot.sources[j];
                if joint.kind == JointKind::Prismatic {
                    d += match src.index {
                        Some(i) if unbounded.get(i).copied().unwrap_or(true) => f64::INFINITY,
                        Some(i) => {
                            let lo = src.scale * limits[i].0 + src.offset;
                            let hi = src.scale * limits[i].1 + src.offset;
                            lo.abs().max(hi.abs())
                        }
                        None => src.offset.abs(),
                    };
                }
                if joint.kind.is_movable() && src.index.is_some() {
                    let o = frames[joint.parent]
                        * nalgebra::Point3::from(joint.origin.translation.vector);
                    anchor = Some(([o.x, o.y, o.z], d));
                }
                d += joint.origin.translation.vector.norm();
                cur = joint.parent;
            }
            match anchor {
                Some((o, reach)) if reach.is_finite() => {
                    world.reachable(o.map(|v| v as f32), reach as f32)
                }
                _ => world.everything().clone(),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::world::{Obstacle, ObstacleShape, REACH_MARGIN};
    use crate::robot::generate::{generate_arm, ArmKind, ArmSpec, BASE_HEIGHT};
    use crate::robot::Sphere;

    /// The planar two-link arm (links of 0.5 m along x at z = 0.1 about
    /// z axes) with one sphere of radius 0.1 at the middle of each link:
    /// link 1's bound stays within 0.25 + 0.1 m of joint 1, link 2's within
    /// 0.5 + 0.35 m; a ball of radius 0.2 at 2 m from joint 1 is 1.45 m and
    /// 0.95 m out of their reach, one at 0.5 m within link 2's.
    #[test]
    fn known_gaps_on_a_planar_arm() {
        let text = generate_arm(&ArmSpec {
            dof: 2,
            kind: ArmKind::Planar,
            reach: 1.0,
        })
        .unwrap();
        let robot = Robot::from_urdf_str(&text, ".").unwrap();
        let mut per_link = vec![Vec::new(); robot.links().len()];
        let (l1, l2) = (
            robot.link_index("link1").unwrap(),
            robot.link_index("link2").unwrap(),
        );
        for l in [l1, l2] {
            per_link[l] = vec![Sphere {
                center: [0.25, 0.0, 0.0],
                radius: 0.1,
            }];
        }
        let spheres = SphereModel::from_link_spheres(&per_link);
        let ball = |x: f64| {
            Obstacle::new(
                "b",
                crate::math::pose_rpy([x, 0.0, BASE_HEIGHT], [0.0; 3]),
                ObstacleShape::Sphere { radius: 0.2 },
            )
        };
        let world = World::new(vec![ball(-2.2), ball(0.7)], "<test>").unwrap();
        let reach = link_reach(&robot, &spheres, &world);
        let gap = |l: usize, k: u32| reach[l].near.iter().find(|e| e.0 == k).unwrap().1 as f64;
        let close = |got: f64, want: f64| {
            // From below, to the bisection's millimetre.
            assert!(got <= want - REACH_MARGIN as f64 + 1e-6, "{got} vs {want}");
            assert!(
                got >= want - REACH_MARGIN as f64 - 1.1e-3,
                "{got} vs {want}"
            );
        };
        close(gap(l1, 0), 2.0 - 0.35);
        close(gap(l2, 0), 2.0 - 0.85);
        close(gap(l1, 1), 0.5 - 0.35);
        close(gap(l2, 1), 0.5 - 0.85);
        // Ascending gaps.
        assert_eq!(
            reach[l1].near.iter().map(|e| e.0).collect::<Vec<_>>(),
            [1, 0]
        );
    }
}
