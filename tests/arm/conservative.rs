//! The sphere model is conservative: with a covering sphere model, every
//! configuration the exact (parry3d) checker finds in collision is also in
//! collision for the sphere checker. 10,000 random configurations per robot
//! in cluttered scenes.

use crate::common;

use std::sync::Arc;

use armplan::collision::world::{Obstacle, ObstacleShape};
use armplan::collision::{CollisionChecker, ExactChecker, StateChecker, World};
use armplan::math::pose_rpy;
use armplan::scene::{Setup, SetupOptions};
use rand::RngExt;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn clutter(seed: u64) -> Vec<Obstacle> {
    let mut rng = common::rng(seed);
    let mut out = Vec::new();
    for i in 0..24 {
        let p = [
            rng.random_range(-0.8..0.8),
            rng.random_range(-0.8..0.8),
            rng.random_range(0.0..1.0),
        ];
        let rpy = [
            rng.random_range(-3.0..3.0),
            rng.random_range(-3.0..3.0),
            rng.random_range(-3.0..3.0),
        ];
        let shape = match i % 4 {
            0 => ObstacleShape::Cuboid {
                size: [
                    rng.random_range(0.02..0.2),
                    rng.random_range(0.02..0.2),
                    rng.random_range(0.02..0.2),
                ],
            },
            1 => ObstacleShape::Sphere {
                radius: rng.random_range(0.02..0.1),
            },
            2 => ObstacleShape::Cylinder {
                radius: rng.random_range(0.02..0.08),
                length: rng.random_range(0.05..0.3),
            },
            _ => ObstacleShape::Capsule {
                radius: rng.random_range(0.02..0.06),
                length: rng.random_range(0.05..0.3),
            },
        };
        out.push(Obstacle::new(format!("o{i}"), pose_rpy(p, rpy), shape));
    }
    out
}

fn conservative(scene: &str, seed: u64) {
    let s = Setup::load(
        format!("{ROOT}/scenes/{scene}.toml"),
        &SetupOptions::default(),
    )
    .unwrap();
    let mut obstacles = s.world.obstacles().to_vec();
    obstacles.extend(clutter(seed));
    let world = Arc::new(World::new(obstacles, "<clutter>").unwrap());
    let spheres = CollisionChecker::new(
        s.robot.clone(),
        s.checker.spheres().clone(),
        world.clone(),
        s.acm.clone(),
    )
    .unwrap();
    let exact = ExactChecker::new(s.robot.clone(), world, s.acm.clone()).unwrap();
    let mut rng = common::rng(seed + 100);
    let limits = s.robot.position_limits();
    let (mut exact_hits, mut sphere_hits) = (0, 0);
    for _ in 0..10_000 {
        let q: Vec<f64> = limits
            .iter()
            .map(|&(a, b)| rng.random_range(a..b))
            .collect();
        let exact_free = exact.is_collision_free(&q).unwrap();
        let sphere_free = spheres.is_valid(&q);
        if !exact_free {
            exact_hits += 1;
            assert!(
                !sphere_free,
                "{scene}: exact collision {:?} missed by the spheres at {q:?}",
                exact.contacts(&q).unwrap()
            );
        }
        sphere_hits += !sphere_free as usize;
    }
    // The scenes are cluttered enough for the property to say something.
    assert!(
        exact_hits > 1000,
        "{scene}: only {exact_hits} exact collisions"
    );
    assert!(sphere_hits >= exact_hits);
}

#[test]
fn panda_spheres_are_conservative() {
    conservative("panda_table", 1);
}

#[test]
fn ur5_spheres_are_conservative() {
    conservative("ur5_table", 2);
}

/// A configuration of the bundled Panda scene where parry 0.31's GJK calls
/// panda_link5's elbow cylinder and the box intersecting although they are
/// about 5 mm apart (a separating plane exists): the exact checker must
/// agree with the covering spheres that it is free.
#[test]
fn exact_checker_refutes_gjk_false_contacts() {
    let s = Setup::load(
        format!("{ROOT}/scenes/panda_table.toml"),
        &SetupOptions::default(),
    )
    .unwrap();
    let q = [
        -0.19410484522698707,
        0.46924692790921935,
        -0.13924928072560358,
        -1.5572210542557139,
        -0.24393127568404266,
        2.0788092266339024,
        0.9297773526134793,
    ];
    assert!(s.checker.is_valid(&q));
    let exact = s.exact().unwrap();
    assert!(exact.is_collision_free(&q).unwrap());
    assert_eq!(exact.contacts(&q).unwrap(), []);
}

/// The exact checker's distance never exceeds the true distance (the
/// certifier relies on it): cylinder against box in 20,000 random poses,
/// against the distance of points sampled on the cylinder (an upper bound
/// on the true distance). parry's own GJK distance exceeded it by up to
/// 10 mm here.
#[test]
fn exact_distance_is_a_lower_bound() {
    use armplan::collision::parry::{distance, ParryShapeKind};
    let (hl, r, h) = (0.09375, 0.0565, [0.06, 0.06, 0.2]);
    let cuboid = ParryShapeKind::Cuboid(h.map(|v| v as f32)).build([0.0; 3], [0.0, 0.0, 0.0, 1.0]);
    let mut rng = common::rng(5);
    let mut near = 0;
    for _ in 0..20_000 {
        let t: [f64; 3] = std::array::from_fn(|_| rng.random_range(-0.4..0.4));
        let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        ));
        let c = q.coords;
        let cylinder = ParryShapeKind::Cylinder(hl as f32, r as f32).build(t, [c.x, c.y, c.z, c.w]);
        let d = distance(&cylinder, &cuboid) as f64;
        let mut upper = f64::INFINITY;
        for a in 0..48 {
            let ang = a as f64 * std::f64::consts::TAU / 48.0;
            for k in 0..=24 {
                for rr in [0.0, r] {
                    let local = nalgebra::Vector3::new(
                        rr * ang.cos(),
                        rr * ang.sin(),
                        -hl + 2.0 * hl * k as f64 / 24.0,
                    );
                    let p = q * local + nalgebra::Vector3::from(t);
                    let out: f64 = (0..3).map(|i| (p[i].abs() - h[i]).max(0.0).powi(2)).sum();
                    upper = upper.min(out.sqrt());
                }
            }
        }
        near += (upper < 0.05) as usize;
        assert!(
            d <= upper + 1e-5,
            "distance {d} above the sampled {upper} at {t:?} {q:?}"
        );
    }
    assert!(near > 1000, "only {near} near poses");
}
