//! Certified (continuous) edge checks: the displacement bound holds, a
//! segment certified free has no colliding state at any sampling, a segment
//! with a colliding sample is never certified, for the sphere model and the
//! exact geometry; a 0.5 mm plate that sampling steps over is caught.

use crate::common;

use std::sync::Arc;

use armplan::collision::{Certification, CollisionChecker};
use armplan::scene::{Setup, SetupOptions};
use rand::RngExt;
use rand_xoshiro::Xoshiro256PlusPlus;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn setup(scene: &str) -> Setup {
    Setup::load(format!("{ROOT}/{scene}"), &SetupOptions::default()).unwrap()
}

/// The generated 30-DoF arm in the 14-DoF arm's cluttered cell (the scene
/// file without its 14-value queries), written to a temporary file.
fn setup_30dof() -> Setup {
    let text = std::fs::read_to_string(format!("{ROOT}/scenes/gen_arm_14.toml")).unwrap();
    let cut = text.find("[[queries]]").unwrap_or(text.len());
    let body = text[..cut]
        .replace("arm_14dof", "arm_30dof")
        .replace("\"../robots/", &format!("\"{ROOT}/robots/"));
    let dir = std::env::temp_dir().join(format!("armplan-certified-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("arm_30dof_cell.toml");
    std::fs::write(&path, body).unwrap();
    Setup::load(&path, &SetupOptions::default()).unwrap()
}

/// A uniform configuration within the limits (continuous joints in ±π).
fn uniform(c: &CollisionChecker, rng: &mut Xoshiro256PlusPlus) -> Vec<f64> {
    c.robot()
        .position_limits()
        .iter()
        .map(|&(lo, hi)| rng.random_range(lo..=hi))
        .collect()
}

/// A valid configuration (rejection sampling).
fn valid_sample(c: &CollisionChecker, rng: &mut Xoshiro256PlusPlus) -> Vec<f64> {
    for _ in 0..100_000 {
        let q = uniform(c, rng);
        if c.is_valid_f64(&q) {
            return q;
        }
    }
    panic!("no valid configuration found for {}", c.robot().name());
}

/// `b = a + len · u` for a random unit direction `u`, clamped to the limits.
fn nearby(c: &CollisionChecker, a: &[f64], len: f64, rng: &mut Xoshiro256PlusPlus) -> Vec<f64> {
    let u: Vec<f64> = a.iter().map(|_| rng.random_range(-1.0..1.0)).collect();
    let n = u.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-9);
    let lim = c.robot().position_limits();
    a.iter()
        .zip(&u)
        .zip(&lim)
        .map(|((x, d), &(lo, hi))| (x + len * d / n).clamp(lo, hi))
        .collect()
}

/// Validity of the states `a + (k/n)(b − a)`, `k = 0..=n`, `n` such that no
/// joint moves more than `step` between them (f32, the checker's own
/// interpolation), through the 8-lane batch.
fn sampled_valid(c: &CollisionChecker, a: &[f64], b: &[f64], step: f64) -> bool {
    let a32: Vec<f32> = a.iter().map(|&v| v as f32).collect();
    let b32: Vec<f32> = b.iter().map(|&v| v as f32).collect();
    let span = a32
        .iter()
        .zip(&b32)
        .map(|(x, y)| (y - x).abs())
        .fold(0.0f32, f32::max) as f64;
    let n = ((span / step).ceil() as usize).max(1);
    let d = a.len();
    let mut s = c.scratch_x8();
    let chunk = 4096;
    let mut qs = vec![0f32; chunk * d];
    let mut out = vec![false; chunk];
    let mut k0 = 0;
    while k0 <= n {
        let m = (n + 1 - k0).min(chunk);
        for i in 0..m {
            let t = (k0 + i) as f32 / n as f32;
            for j in 0..d {
                // On the segment: f32 rounding may not step past an end
                // (an end at a joint limit would read as a limit violation).
                let (lo, hi) = (a32[j].min(b32[j]), a32[j].max(b32[j]));
                qs[i * d + j] = (a32[j] + t * (b32[j] - a32[j])).clamp(lo, hi);
            }
        }
        c.valid_batch32(&qs[..m * d], &mut out[..m], &mut s);
        if out[..m].iter().any(|v| !v) {
            return false;
        }
        k0 += m;
    }
    true
}

/// The robots the displacement bounds are tested on: Panda, UR5, the
/// generated 30-DoF arm, and YuMi and the Shadow Hand when ../shared is
/// there (their scenes read them from it).
fn bound_robots() -> Vec<Setup> {
    let mut setups = vec![
        setup("scenes/panda_shelf.toml"),
        setup("scenes/ur5_shelf.toml"),
    ];
    if common::need_shared().is_some() {
        setups.push(setup("scenes/yumi_shelf.toml"));
        setups.push(setup("scenes/shadowhand_grasp.toml"));
    }
    setups.push(setup_30dof());
    setups
}

#[test]
fn displacement_bound_holds_on_random_segments() {
    let setups = bound_robots();
    let mut rng = common::rng(7);
    for s in &setups {
        let c = &s.checker;
        let bound = c.displacement_bound();
        let mut worst = 0.0f64;
        for _ in 0..200 {
            let a = uniform(c, &mut rng);
            let b = uniform(c, &mut rng);
            let start = c.world_spheres(&a).unwrap();
            let travel: Vec<f64> = (0..c.robot().links().len())
                .map(|l| bound.link_travel(l, &a, &b))
                .collect();
            let mut q = vec![0.0; a.len()];
            for k in 1..=32 {
                let t = k as f64 / 32.0;
                for j in 0..a.len() {
                    q[j] = a[j] + t * (b[j] - a[j]);
                }
                for ((l, p, _), (_, p0, _)) in c.world_spheres(&q).unwrap().iter().zip(&start) {
                    let moved = ((p[0] - p0[0]) as f64)
                        .hypot((p[1] - p0[1]) as f64)
                        .hypot((p[2] - p0[2]) as f64);
                    let allowed = t * travel[*l];
                    assert!(
                        moved <= allowed + 1e-5,
                        "{}: a sphere of link {} moved {moved} m > bound {allowed} m",
                        c.robot().name(),
                        c.robot().links()[*l].name
                    );
                    if allowed > 1e-3 {
                        worst = worst.max(moved / allowed);
                    }
                }
            }
        }
        // The bound is not vacuous: some sphere moves a fair share of it.
        assert!(
            worst > 0.05,
            "{}: largest moved/bound {worst}",
            c.robot().name()
        );
    }
}

/// The relative form of the bound for self pairs (what certified pieces
/// grow a pair's test by when it is the smaller): along a straight motion the
/// distance between a sphere centre of link `a` and one of link `b` changes
/// by at most `t · Σ_i c_{pair,i} |b_i − a_i|`; the pair's coefficients never
/// exceed the sum of the two links' own, and are smaller for some pairs.
#[test]
fn pair_displacement_bound_holds_on_random_segments() {
    let setups = bound_robots();
    let mut rng = common::rng(9);
    for s in &setups {
        let c = &s.checker;
        let bound = c.displacement_bound();
        let name = c.robot().name();
        let links = c.robot().links();
        let coeff: Vec<Vec<f64>> = c
            .self_pairs()
            .iter()
            .map(|&(a, b)| bound.pair_coefficients(a, b))
            .collect();
        let mut smaller = 0;
        for (&(a, b), pc) in c.self_pairs().iter().zip(&coeff) {
            let (ca, cb) = (bound.coefficients(a), bound.coefficients(b));
            for i in 0..pc.len() {
                assert!(
                    pc[i] <= ca[i] + cb[i] + 1e-12,
                    "{name}: pair {a}/{b} value {i}: {} > {} + {}",
                    pc[i],
                    ca[i],
                    cb[i]
                );
            }
            let (sp, sl): (f64, f64) = (pc.iter().sum(), ca.iter().chain(cb).sum());
            if sp < 0.5 * sl {
                smaller += 1;
            }
        }
        if !c.self_pairs().is_empty() {
            assert!(
                smaller > 0,
                "{name}: no pair's bound below half the links' sum"
            );
        }
        let mut worst = 0.0f64;
        for _ in 0..60 {
            let qa = uniform(c, &mut rng);
            let qb = uniform(c, &mut rng);
            let at =
                |t: f64| -> Vec<f64> { qa.iter().zip(&qb).map(|(x, y)| x + t * (y - x)).collect() };
            let start = c.world_spheres(&qa).unwrap();
            let travel: Vec<f64> = coeff
                .iter()
                .map(|pc| {
                    pc.iter()
                        .zip(qa.iter().zip(&qb))
                        .map(|(c, (x, y))| c * (y - x).abs())
                        .sum()
                })
                .collect();
            for k in 1..=8 {
                let t = k as f64 / 8.0;
                let now = c.world_spheres(&at(t)).unwrap();
                let dist = |v: &[(usize, [f32; 3], f32)], i: usize, j: usize| {
                    let (p, q) = (v[i].1, v[j].1);
                    ((p[0] - q[0]) as f64)
                        .hypot((p[1] - q[1]) as f64)
                        .hypot((p[2] - q[2]) as f64)
                };
                for (pi, &(a, b)) in c.self_pairs().iter().enumerate() {
                    let allowed = t * travel[pi];
                    for i in (0..now.len()).filter(|&i| now[i].0 == a) {
                        for j in (0..now.len()).filter(|&j| now[j].0 == b) {
                            let change = (dist(&now, i, j) - dist(&start, i, j)).abs();
                            assert!(
                                change <= allowed + 1e-5,
                                "{name}: spheres of {} and {} changed distance by {change} m > bound {allowed} m",
                                links[a].name,
                                links[b].name
                            );
                            if allowed > 1e-3 {
                                worst = worst.max(change / allowed);
                            }
                        }
                    }
                }
            }
        }
        if !c.self_pairs().is_empty() {
            assert!(worst > 0.05, "{name}: largest change/bound {worst}");
        }
    }
}

/// The midpoint form of the bound (`LinkChain`, what certified pieces grow
/// by when it is the smaller): over a piece `|t − t_m| ≤ h`, no sphere centre
/// moves farther from its midpoint position than
/// `h (Σ_rev w_j (min(ρ_j(o_l), ρ_j(c_l) + r_l − reach_l)(t_m) + reach_l + h T_l) + Σ_pri w_j)`,
/// `ρ_j` the distance from joint `j`'s axis, `c_l` the centre of the link's
/// bounding sphere and `r_l` the largest distance from it to a sphere
/// centre (the checker's second lever).
#[test]
fn midpoint_displacement_bound_holds_on_random_pieces() {
    let setups = bound_robots();
    let mut rng = common::rng(8);
    for s in &setups {
        let c = &s.checker;
        let robot = c.robot();
        let bound = c.displacement_bound();
        let mut frames = robot.new_frames();
        let (mut tighter, mut pieces) = (0usize, 0usize);
        let (mut by_centre, mut terms) = (0usize, 0usize);
        let spheres = c.spheres();
        // Per link: its bound's centre (link frame) and the largest distance
        // from it to one of the link's sphere centres.
        let centres: Vec<Option<(nalgebra::Point3<f64>, f64)>> = (0..robot.links().len())
            .map(|l| {
                let b = spheres.bounds.get(l)?;
                let cb = nalgebra::Point3::from(b.center);
                let r = spheres.ranges[l]
                    .clone()
                    .map(|i| {
                        let p = nalgebra::Point3::new(
                            spheres.x[i] as f64,
                            spheres.y[i] as f64,
                            spheres.z[i] as f64,
                        );
                        (p - cb).norm()
                    })
                    .fold(0.0, f64::max);
                Some((cb, r))
            })
            .collect();
        for _ in 0..200 {
            let a = uniform(c, &mut rng);
            let b = uniform(c, &mut rng);
            let h: f64 = rng.random_range(0.001..0.5);
            let tm: f64 = rng.random_range(h..=1.0 - h.min(0.5));
            let at =
                |t: f64| -> Vec<f64> { a.iter().zip(&b).map(|(x, y)| x + t * (y - x)).collect() };
            let qm = at(tm);
            robot.fk(&qm, &mut frames).unwrap();
            let mid = c.world_spheres(&qm).unwrap();
            let n = robot.links().len();
            let local: Vec<f64> = (0..n)
                .map(|l| {
                    let ch = bound.chain(l);
                    let t_l = bound.link_travel(l, &a, &b);
                    let ol = frames[l].translation.vector;
                    let rev: f64 = ch
                        .revolute
                        .iter()
                        .zip(&ch.axes)
                        .map(|(&(j, i, sc), ax)| {
                            // The link origin's distance from the joint's axis.
                            let u =
                                frames[j].rotation * nalgebra::Vector3::new(ax[0], ax[1], ax[2]);
                            let oj = frames[j].translation.vector;
                            let d = (ol - oj).cross(&u).norm() + ch.reach;
                            // The second lever: from the bound's centre.
                            let lever = match centres[l] {
                                Some((cb, r)) => {
                                    let w = (frames[l] * cb).coords;
                                    let dc = (w - oj).cross(&u).norm() + r;
                                    if sc * (b[i] - a[i]).abs() > 0.0 {
                                        terms += 1;
                                        by_centre += usize::from(dc < 0.9 * d);
                                    }
                                    d.min(dc)
                                }
                                None => d,
                            };
                            sc * (b[i] - a[i]).abs() * (lever + h * t_l)
                        })
                        .sum();
                    let pri: f64 = ch
                        .prismatic
                        .iter()
                        .map(|&(i, sc)| sc * (b[i] - a[i]).abs())
                        .sum();
                    h * (rev + pri)
                })
                .collect();
            for (l, &loc) in local.iter().enumerate() {
                let stat = h * bound.link_travel(l, &a, &b);
                if stat > 1e-6 {
                    pieces += 1;
                    if loc < 0.9 * stat {
                        tighter += 1;
                    }
                }
            }
            for k in 0..=16 {
                let t = tm - h + 2.0 * h * k as f64 / 16.0;
                for ((l, p, _), (_, p0, _)) in c.world_spheres(&at(t)).unwrap().iter().zip(&mid) {
                    let moved = ((p[0] - p0[0]) as f64)
                        .hypot((p[1] - p0[1]) as f64)
                        .hypot((p[2] - p0[2]) as f64);
                    assert!(
                        moved <= local[*l] + 1e-5,
                        "{}: a sphere of link {} moved {moved} m > midpoint bound {} m",
                        robot.name(),
                        robot.links()[*l].name,
                        local[*l]
                    );
                }
            }
        }
        // It is worth having: tighter than the static bound for some links.
        assert!(tighter > 0, "{}: never tighter in {pieces}", robot.name());
        // And so is the second lever, for some joints of some links.
        assert!(
            by_centre > 0,
            "{}: the centre lever was never shorter in {terms}",
            robot.name()
        );
    }
}

/// Certifies `n` random segments (length up to `max_len` rad) of `s` and
/// checks them against sampling at 1e-4 rad; returns (free, colliding, uncertified).
fn certify_against_sampling(s: &Setup, n: usize, max_len: f64, seed: u64) -> [usize; 3] {
    let c = &s.checker;
    let mut rng = common::rng(seed);
    let mut counts = [0usize; 3];
    for i in 0..n {
        let a = valid_sample(c, &mut rng);
        let len = rng.random_range(0.0..max_len);
        let b = nearby(c, &a, len, &mut rng);
        let verdict = c.certify_motion(&a, &b).unwrap();
        let sampled = sampled_valid(c, &a, &b, 1e-4);
        match verdict {
            Certification::Free => {
                counts[0] += 1;
                assert!(
                    sampled,
                    "{} segment {i}: certified free, yet a state sampled at 1e-4 rad collides\na = {a:?}\nb = {b:?}",
                    c.robot().name()
                );
            }
            Certification::Colliding => counts[1] += 1,
            Certification::Uncertified => counts[2] += 1,
        }
    }
    counts
}

#[test]
fn certified_sphere_edges_never_hold_a_colliding_sample() {
    // 10,000 segments in all: Panda, UR5, the 30-DoF arm, YuMi's two arms.
    let mut cases: Vec<(Setup, f64)> = vec![
        (setup("scenes/panda_shelf.toml"), 0.4),
        (setup("scenes/ur5_shelf.toml"), 0.4),
        (setup_30dof(), 0.25),
    ];
    // YuMi is read from ../shared by its scene.
    if common::need_shared().is_some() {
        cases.push((setup("scenes/yumi_shelf.toml"), 0.4));
    }
    for (k, (s, len)) in cases.iter().enumerate() {
        let [free, colliding, uncertified] =
            certify_against_sampling(s, 2500, *len, 100 + k as u64);
        let name = s.robot.name().to_string();
        // Both verdicts occur, so the property was exercised both ways.
        assert!(free > 250, "{name}: only {free} of 2500 certified free");
        assert!(colliding > 25, "{name}: only {colliding} of 2500 colliding");
        // Uncertified: an end within a few µm of a contact (YuMi's wrist and
        // gripper spheres graze at some configurations).
        assert!(
            uncertified * 50 <= 2500,
            "{name}: {uncertified} of 2500 uncertified"
        );
        eprintln!("{name}: {free} free, {colliding} colliding, {uncertified} uncertified of 2500");
    }
}

#[test]
fn colliding_samples_are_never_certified_and_free_sampling_mostly_is() {
    let s = setup("scenes/panda_shelf.toml");
    let c = &s.checker;
    let mut rng = common::rng(3);
    let (mut sampled_bad, mut sampled_good, mut good_certified) = (0, 0, 0);
    for _ in 0..1500 {
        let a = valid_sample(c, &mut rng);
        let b = nearby(c, &a, rng.random_range(0.0..0.5), &mut rng);
        let verdict = c.certify_motion(&a, &b).unwrap();
        if sampled_valid(c, &a, &b, 1e-4) {
            sampled_good += 1;
            good_certified += usize::from(verdict == Certification::Free);
        } else {
            sampled_bad += 1;
            assert_ne!(verdict, Certification::Free, "a = {a:?}\nb = {b:?}");
        }
    }
    assert!(
        sampled_bad > 50 && sampled_good > 50,
        "{sampled_bad} / {sampled_good}"
    );
    // Certification is not a blanket "no": nearly every sampled-free edge is proved.
    assert!(
        good_certified * 100 >= sampled_good * 95,
        "{good_certified} of {sampled_good} sampled-free edges certified"
    );
}

/// Edges between random valid ends of `c` (seed `seed`) that `through`
/// accepts, until `want` are found (at most `tries` pairs): how many were
/// found and how many of them certify as `Colliding`.
fn colliding_verdicts(
    c: &CollisionChecker,
    seed: u64,
    want: usize,
    tries: usize,
    through: impl Fn(&[f64], &[f64]) -> bool,
) -> (usize, usize) {
    let mut rng = common::rng(seed);
    let (mut found, mut colliding) = (0, 0);
    for _ in 0..tries {
        if found == want {
            break;
        }
        let (a, b) = (valid_sample(c, &mut rng), valid_sample(c, &mut rng));
        if !through(&a, &b) {
            continue;
        }
        found += 1;
        colliding += usize::from(c.certify_motion(&a, &b).unwrap() == Certification::Colliding);
    }
    (found, colliding)
}

/// An edge through an obstacle between two valid ends is found colliding
/// (a piece's midpoint in the obstacle), not bisected down to the floor and
/// left uncertified: the plain re-test of a failed piece looks only where
/// it failed grown, so this pins that it still finds the collisions.
#[test]
fn edges_through_obstacles_between_valid_ends_are_found_colliding() {
    let s = setup("scenes/panda_shelf.toml");
    let c = &s.checker;
    let (through, colliding) =
        colliding_verdicts(c, 8, 200, 2_000, |a, b| !sampled_valid(c, a, b, 1e-3));
    assert_eq!(through, 200, "too few edges through obstacles");
    assert!(
        colliding * 100 >= through * 95,
        "{colliding} of {through} edges through obstacles found colliding"
    );
}

/// The same for edges whose only collision is the robot with itself (a
/// self pair is where the grown test fails, and where the plain re-test
/// looks), between valid ends.
#[test]
fn edges_through_self_collisions_between_valid_ends_are_found_colliding() {
    use armplan::collision::Contact;
    let s = setup("scenes/panda_shelf.toml");
    let c = &s.checker;
    // The first colliding state at 1e-3 rad touches only the robot itself.
    let only_self = |a: &[f64], b: &[f64]| {
        let n = (a.iter().zip(b))
            .map(|(x, y)| ((y - x).abs() / 1e-3).ceil() as usize)
            .max()
            .unwrap_or(1)
            .max(1);
        let hit = (0..=n).find_map(|k| {
            let t = k as f64 / n as f64;
            let q: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + t * (y - x)).collect();
            (!c.is_valid_f64(&q)).then_some(q)
        });
        hit.is_some_and(|q| {
            let contacts = c.contacts(&q).unwrap();
            !contacts.is_empty()
                && (contacts.iter()).all(|k| matches!(k, Contact::SelfCollision { .. }))
        })
    };
    let (through, colliding) = colliding_verdicts(c, 9, 50, 20_000, only_self);
    assert_eq!(through, 50, "too few edges through self-collisions");
    assert!(
        colliding * 100 >= through * 95,
        "{colliding} of {through} edges through self-collisions found colliding"
    );
}

#[test]
fn exact_certified_edges_never_hold_a_colliding_sample() {
    // 1,000 segments: the generated 7-DoF arm (primitive geometry) in its cell.
    let s = setup("scenes/gen_arm_7.toml");
    let exact = s.exact().unwrap();
    let c = &s.checker;
    let mut rng = common::rng(11);
    let (mut free, mut colliding) = (0, 0);
    let mut q = vec![0.0; c.robot().dof()];
    for i in 0..1000 {
        let a = loop {
            let q = uniform(c, &mut rng);
            if exact.is_collision_free(&q).unwrap() {
                break q;
            }
        };
        let b = nearby(c, &a, rng.random_range(0.0..0.3), &mut rng);
        let verdict = exact.certify_motion(&a, &b).unwrap();
        let span = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (y - x).abs())
            .fold(0.0, f64::max);
        let n = ((span / 1e-4).ceil() as usize).max(1);
        let mut sampled = true;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            for j in 0..a.len() {
                q[j] = a[j] + t * (b[j] - a[j]);
            }
            if !exact.is_collision_free(&q).unwrap() {
                sampled = false;
                break;
            }
        }
        match verdict {
            Certification::Free => {
                free += 1;
                assert!(
                    sampled,
                    "segment {i}: exact-certified, yet a sample collides\na = {a:?}\nb = {b:?}"
                );
            }
            Certification::Colliding => colliding += 1,
            Certification::Uncertified => {}
        }
        if !sampled {
            assert_ne!(verdict, Certification::Free);
        }
    }
    assert!(
        free > 100 && colliding > 10,
        "{free} free, {colliding} colliding"
    );
}

#[test]
fn certified_checker_edges_are_the_certified_verdict() {
    let s = setup("scenes/panda_shelf.toml");
    let certified = Arc::new(s.checker.as_ref().clone().with_certified_edges());
    let mut rng = common::rng(5);
    use armplan::collision::MotionChecker;
    for _ in 0..300 {
        let a = valid_sample(&s.checker, &mut rng);
        let b = nearby(&s.checker, &a, 0.3, &mut rng);
        assert_eq!(
            certified.is_motion_valid(&a, &b),
            s.checker.certify_motion(&a, &b).unwrap() == Certification::Free
        );
    }
    assert!(certified.motion_checks() == 300);
}

/// A certified edge check assumes its start collision-free (the end just
/// tested along a path) but never a start out of the limits or not finite.
#[test]
fn certified_edges_from_a_start_out_of_the_limits_are_not_free() {
    use armplan::collision::MotionChecker;
    let s = setup("scenes/panda_shelf.toml");
    let certified = s.checker.as_ref().clone().with_certified_edges();
    let mut rng = common::rng(6);
    let b = valid_sample(&s.checker, &mut rng);
    let lim = s.checker.robot().position_limits();
    let mut outside = b.clone();
    outside[0] = lim[0].1 + 0.1;
    let mut nan = b.clone();
    nan[0] = f64::NAN;
    for a in [outside, nan, vec![f64::NAN; b.len()]] {
        assert!(!certified.is_motion_valid(&a, &b), "a = {a:?}");
        assert!(!certified.is_segment_valid_f64(&a, &b), "a = {a:?}");
    }
    // And from the valid end itself the edge is free.
    assert!(certified.is_motion_valid(&b, &b));
}

#[test]
fn a_thin_plate_that_sampling_steps_over_is_caught() {
    use armplan::collision::MotionChecker;
    use armplan::path::DENSE_RESOLUTION;
    let s = setup("scenes/panda_thin_plate.toml");
    let q = &s.scene.queries[0];
    let (a, b) = (&q.start, &q.goal);
    // The sampled re-check of old (0.005 rad) and the planners' (0.02 rad) pass it…
    let dense = s
        .checker
        .as_ref()
        .clone()
        .with_resolution(DENSE_RESOLUTION)
        .unwrap();
    assert!(dense.is_motion_valid(a, b));
    assert!(s.checker.is_motion_valid(a, b));
    // … yet a state on the edge collides with the plate (sampled 1e-5 rad apart) …
    assert!(!sampled_valid(&s.checker, a, b, 1e-5));
    let hit = (0..=140_000)
        .map(|k| {
            let t = k as f64 / 140_000.0;
            a.iter()
                .zip(b)
                .map(|(x, y)| x + t * (y - x))
                .collect::<Vec<f64>>()
        })
        .find(|q| !s.checker.is_valid_f64(q))
        .unwrap();
    let contacts = s.checker.contacts(&hit).unwrap();
    assert!(
        contacts
            .iter()
            .all(|c| c.to_string().ends_with("<-> plate")),
        "{contacts:?}"
    );
    // … and the certified check does not pass it.
    assert_eq!(
        s.checker.certify_motion(a, b).unwrap(),
        Certification::Colliding
    );
    // Without the plate, the same edge is certified.
    let mut no_plate = s.scene.clone();
    no_plate.obstacles.retain(|o| o.name != "plate");
    let free = Setup::new(no_plate, &SetupOptions::default()).unwrap();
    assert_eq!(
        free.checker.certify_motion(a, b).unwrap(),
        Certification::Free
    );
}

#[test]
fn no_planner_returns_a_path_through_the_thin_plate() {
    use armplan::path::{certified_checker, path_certified, postprocess};
    use armplan::planners::{planner_by_name, Problem, Stop};
    use std::time::Duration;
    let s = setup("scenes/panda_thin_plate.toml");
    let q = &s.scene.queries[0];
    let certified = Arc::new(certified_checker(&s.checker));
    for name in [
        "rrt-connect",
        "rrt",
        "rrt-star",
        "prm",
        "prm-star",
        "lazy-prm",
        "parallel-rrt-connect",
    ] {
        let planner = planner_by_name(name, 2).unwrap();
        let problem = Problem::new(s.checker.clone(), q.start.clone(), q.goal.clone());
        let sol = planner
            .solve(&problem, &Stop::after(Duration::from_secs(10)))
            .unwrap();
        let raw = sol.path.unwrap_or_else(|| panic!("{name}: no path"));
        let path = postprocess(
            &s.checker,
            &certified,
            &problem.space,
            &raw,
            50,
            2,
            &Stop::after(Duration::from_secs(10)),
        )
        .unwrap_or_else(|seg| panic!("{name}: segment {seg} could not be certified"));
        assert!(path_certified(&s.checker, &path), "{name}");
        for w in path.windows(2) {
            assert!(sampled_valid(&s.checker, &w[0], &w[1], 1e-5), "{name}");
        }
    }
}

/// Interior waypoints are the planner's, not the user's: one in collision,
/// or one so close to an obstacle (on the boundary of the free space, found
/// by bisection) that no edge from it can be certified, is replaced, and the
/// repaired path keeps start and goal and is certified. Before, a segment
/// whose end could not be left was re-planned until the deadline and failed.
#[test]
fn repair_replaces_interior_waypoints_that_cannot_be_certified() {
    use armplan::path::{certified_checker, path_certified, repair_dense};
    use armplan::planners::Stop;
    use std::time::Duration;
    let s = setup("scenes/panda_table.toml");
    let q = &s.scene.queries[0];
    let certified = Arc::new(certified_checker(&s.checker));
    let mut rng = common::rng(5);
    let colliding = loop {
        let c = uniform(&s.checker, &mut rng);
        if !s.checker.is_valid_f64(&c) {
            break c;
        }
    };
    // The last valid state on the straight line from a valid one to the
    // colliding one, to within 2^-50 of the line: micrometres from contact.
    let free = valid_sample(&s.checker, &mut rng);
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    let at = |t: f64| -> Vec<f64> {
        free.iter()
            .zip(&colliding)
            .map(|(a, b)| a + t * (b - a))
            .collect()
    };
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if s.checker.is_valid_f64(&at(mid)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let grazing = at(lo);
    assert!(s.checker.is_valid_f64(&grazing));
    assert!(!s
        .checker
        .with_clearance(1e-5)
        .unwrap()
        .is_valid_f64(&grazing));
    for bad in [colliding, grazing] {
        let path = vec![q.start.clone(), bad.clone(), q.goal.clone()];
        let out = repair_dense(&certified, &path, 3, &Stop::after(Duration::from_secs(20)))
            .unwrap_or_else(|i| panic!("segment {i} not repaired"));
        assert_eq!(out.first(), Some(&q.start));
        assert_eq!(out.last(), Some(&q.goal));
        assert!(path_certified(&s.checker, &out));
        assert!(!out.contains(&bad) || s.checker.is_valid_f64(&bad));
    }
}
