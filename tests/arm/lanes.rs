//! The 8-configuration checker (`valid_lanes_x8`, `valid_batch32`) and FK
//! (`fk32x8`) agree with the scalar ones configuration by configuration.

use crate::common;

use std::path::PathBuf;

use armplan::collision::CollisionChecker;
use armplan::robot::{Pose32x8, Robot};
use armplan::scene::{moveit, Setup, SetupOptions};
use rand::RngExt;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// `n` configurations, flat: uniform in the limits widened by 10% (so some
/// fall outside), a few NaN.
fn samples(c: &CollisionChecker, n: usize, seed: u64) -> Vec<f32> {
    let mut rng = common::rng(seed);
    let lim = c.robot().position_limits();
    let mut out = Vec::with_capacity(n * lim.len());
    for i in 0..n {
        for &(a, b) in &lim {
            let w = 0.05 * (b - a);
            let v = rng.random_range(a - w..b + w) as f32;
            out.push(if i % 97 == 13 { f32::NAN } else { v });
        }
    }
    out
}

fn agree(c: &CollisionChecker, n: usize, seed: u64) -> (usize, usize) {
    let d = c.robot().dof();
    let qs = samples(c, n, seed);
    let mut batch = vec![false; n];
    let mut sx = c.scratch_x8();
    c.valid_batch32(&qs, &mut batch, &mut sx);
    let mut s = c.scratch();
    let mut valid = 0;
    for i in 0..n {
        let one = c.is_valid32(&qs[i * d..(i + 1) * d], &mut s);
        assert_eq!(
            one,
            batch[i],
            "configuration {i}: {:?}",
            &qs[i * d..(i + 1) * d]
        );
        valid += one as usize;
    }
    (valid, n)
}

#[test]
fn lanes_agree_with_the_scalar_checker_on_every_mbm_set() {
    let Some(mbm) = common::data("benchmarks/mbm/panda") else {
        return;
    };
    let opts = SetupOptions {
        robot: Some(PathBuf::from(format!("{mbm}/panda_spherized.urdf"))),
        srdf: Some(PathBuf::from(format!("{mbm}/panda.srdf"))),
        group: Some("panda_arm".into()),
        ..Default::default()
    };
    for set in [
        "bookshelf_small",
        "bookshelf_tall",
        "bookshelf_thin",
        "box",
        "cage",
        "table_pick",
        "table_under_pick",
    ] {
        for i in [1, 41] {
            let dir = format!("{mbm}/problems/{set}_panda");
            let s = Setup::load(format!("{dir}/scene{i:04}.yaml"), &opts).unwrap();
            let (valid, n) = agree(&s.checker, 3_000, i as u64);
            // Both verdicts occur, so the agreement means something.
            assert!(valid > 0 && valid < n, "{set} {i}: {valid}/{n} valid");
        }
        // The problem's own start and goal (table_pick 41's goal is invalid).
        let dir = format!("{mbm}/problems/{set}_panda");
        let s = Setup::load(format!("{dir}/scene0041.yaml"), &opts).unwrap();
        let r = moveit::load_motion_plan_request(
            &PathBuf::from(format!("{dir}/request0041.yaml")),
            &s.robot,
        )
        .unwrap();
        let qs: Vec<f32> = r
            .query
            .start
            .iter()
            .chain(&r.query.goal)
            .map(|&v| v as f32)
            .collect();
        let mut out = [false; 2];
        s.checker
            .valid_batch32(&qs, &mut out, &mut s.checker.scratch_x8());
        assert!(out[0], "{set} 41 start");
        assert_eq!(out[1], set != "table_pick", "{set} 41 goal");
    }
}

#[test]
fn lanes_agree_for_other_robots_and_point_clouds() {
    for (scene, robot) in [
        ("scenes/ur5_shelf.toml", None),
        ("scenes/panda_narrow.toml", None),
        ("scenes/gen_arm_14.toml", None),
        ("scenes/bench/dof_scene.toml", Some("robots/gen/arm_30dof")),
        ("scenes/bench/dof_scene.toml", Some("robots/gen/arm_3dof")),
    ] {
        let opts = match robot {
            Some(r) => SetupOptions {
                robot: Some(format!("{ROOT}/{r}.urdf").into()),
                spheres: Some(format!("{ROOT}/{r}.spheres.toml").into()),
                ..Default::default()
            },
            None => SetupOptions::default(),
        };
        let s = Setup::load(format!("{ROOT}/{scene}"), &opts).unwrap();
        let (valid, n) = agree(&s.checker, 2_000, 7);
        assert!(valid > 0 && valid < n, "{scene}: {valid}/{n}");
    }
    // A point cloud takes the lane-by-lane path.
    let s = Setup::load(
        format!("{ROOT}/scenes/panda_table.toml"),
        &SetupOptions::default(),
    )
    .unwrap();
    let pts: Vec<[f32; 3]> = (0..2000)
        .map(|i| {
            [
                0.3 + (i % 40) as f32 * 0.02,
                -0.4 + (i / 40) as f32 * 0.016,
                0.45,
            ]
        })
        .collect();
    let world = armplan::collision::World::new(
        vec![armplan::collision::world::Obstacle::new(
            "cloud",
            armplan::math::pose_rpy([0.0; 3], [0.0; 3]),
            armplan::collision::world::ObstacleShape::Points {
                points: std::sync::Arc::new(pts),
                radius: 0.01,
            },
        )],
        "<test>",
    )
    .unwrap();
    let c = CollisionChecker::new(
        s.robot.clone(),
        s.checker.spheres().clone(),
        std::sync::Arc::new(world),
        s.acm.clone(),
    )
    .unwrap();
    let (valid, n) = agree(&c, 1_000, 3);
    assert!(valid > 0 && valid < n, "cloud: {valid}/{n}");
}

#[test]
fn fk_lanes_equal_scalar_fk_bit_for_bit() {
    for name in ["panda/panda", "ur5/ur5", "gen/arm_7dof", "gen/arm_30dof"] {
        let r = Robot::from_urdf_file(format!("{ROOT}/robots/{name}.urdf")).unwrap();
        let d = r.dof();
        let mut rng = common::rng(5);
        let lim = r.position_limits();
        let mut frames8 = vec![Pose32x8::IDENTITY; r.links().len()];
        let mut frames = r.new_frames32();
        for _ in 0..200 {
            let qs: Vec<Vec<f32>> = (0..8)
                .map(|_| {
                    lim.iter()
                        .map(|&(a, b)| rng.random_range(a..b) as f32)
                        .collect()
                })
                .collect();
            let lanes: Vec<wide::f32x8> = (0..d)
                .map(|j| std::array::from_fn::<f32, 8, _>(|k| qs[k][j]).into())
                .collect();
            r.fk32x8(&lanes, &mut frames8);
            for (k, q) in qs.iter().enumerate() {
                r.fk32(q, &mut frames);
                for (l, f) in frames.iter().enumerate() {
                    let g = frames8[l].lane(k);
                    for j in 0..4 {
                        for i in 0..3 {
                            assert_eq!(
                                f.m[j][i].to_bits(),
                                g.m[j][i].to_bits(),
                                "{name} link {l} entry ({i},{j})"
                            );
                        }
                    }
                }
            }
        }
    }
}

/// Configurations within a few f32 steps of the free-space boundary
/// (bisection between valid and invalid samples: world and self contacts
/// alike), where a check that rounds differently would flip: the 8-lane
/// and the single check still agree on each.
#[test]
fn lanes_agree_on_the_free_space_boundary() {
    let mut setups = vec![Setup::load(
        format!("{ROOT}/scenes/panda_shelf.toml"),
        &SetupOptions::default(),
    )
    .unwrap()];
    if let Some(mbm) = common::data("benchmarks/mbm/panda") {
        let opts = SetupOptions {
            robot: Some(PathBuf::from(format!("{mbm}/panda_spherized.urdf"))),
            srdf: Some(PathBuf::from(format!("{mbm}/panda.srdf"))),
            group: Some("panda_arm".into()),
            ..Default::default()
        };
        let dir = format!("{mbm}/problems/cage_panda");
        setups.push(Setup::load(format!("{dir}/scene0007.yaml"), &opts).unwrap());
    }
    for s in &setups {
        let c = &s.checker;
        let d = c.robot().dof();
        let mut sc = c.scratch();
        let qs = samples(c, 4000, 31);
        let lim = c.robot().position_limits();
        let inside = |q: &[f32]| {
            q.iter()
                .zip(&lim)
                .all(|(&v, &(a, b))| v.is_finite() && v as f64 >= a && v as f64 <= b)
        };
        let (mut free, mut hit) = (Vec::new(), Vec::new());
        for q in qs.chunks(d).filter(|q| inside(q)) {
            if c.is_valid32(q, &mut sc) {
                free.push(q.to_vec());
            } else {
                hit.push(q.to_vec());
            }
        }
        assert!(free.len() > 10 && hit.len() > 10);
        let mut near = Vec::new();
        for (a, b) in free.iter().zip(&hit) {
            let (mut lo, mut hi) = (0.0f32, 1.0f32);
            let at =
                |t: f32| -> Vec<f32> { a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect() };
            for k in 0..40 {
                let mid = 0.5 * (lo + hi);
                let q = at(mid);
                if c.is_valid32(&q, &mut sc) {
                    lo = mid;
                } else {
                    hi = mid;
                }
                if k >= 20 {
                    near.extend(q);
                }
            }
        }
        let n = near.len() / d;
        let mut batch = vec![false; n];
        c.valid_batch32(&near, &mut batch, &mut c.scratch_x8());
        let mut both = [0usize; 2];
        for (i, &v) in batch.iter().enumerate() {
            let q = &near[i * d..(i + 1) * d];
            assert_eq!(c.is_valid32(q, &mut sc), v, "at {q:?}");
            both[v as usize] += 1;
        }
        assert!(both[0] > 0 && both[1] > 0, "{both:?}");
    }
}
