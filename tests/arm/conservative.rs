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
