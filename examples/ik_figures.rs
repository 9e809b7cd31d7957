//! The IK figures of README: success rate and solve time on random reachable
//! poses (the tip pose at random collision-free configurations), full pose,
//! 1e-5 m / 1e-4 rad, a 5 ms budget per pose, self-collision-aware (the
//! robot's SRDF and spheres, no obstacles), every solution re-checked by FK.
//! `descents`: descents per pose (seed + restarts); `in_coll`: converged
//! descents per pose the checker rejected.
//!
//! `cargo run --release --example ik_figures [-- POSES [ROBOT...]]`
//! (robots: `panda`, `ur5`, `arm_14dof`; default all, 10,000 poses).

use std::path::PathBuf;

use armplan::collision::StateChecker;
use armplan::ik::{target_error, IkSettings, IkSolver, IkTarget};
use armplan::scene::{RobotSpec, Scene, Setup, SetupOptions};
use armplan::space::{ConfigSpace, JointSpace};
use rand::SeedableRng;

fn setup(name: &str) -> armplan::Result<Setup> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let (urdf, srdf, spheres) = match name {
        "panda" | "ur5" => {
            let d = root.join("robots").join(name);
            (
                d.join(format!("{name}.urdf")),
                Some(d.join(format!("{name}.srdf"))),
                d.join(format!("{name}.spheres.toml")),
            )
        }
        _ => {
            let d = root.join("robots/gen");
            (
                d.join(format!("{name}.urdf")),
                None,
                d.join(format!("{name}.spheres.toml")),
            )
        }
    };
    let scene = Scene {
        file: urdf.clone(),
        robot: Some(RobotSpec {
            urdf,
            srdf,
            spheres: Some(spheres),
            ..Default::default()
        }),
        obstacles: Vec::new(),
        queries: Vec::new(),
        allowed: Vec::new(),
        named: Vec::new(),
    };
    Setup::new(scene, &SetupOptions::default())
}

fn main() -> armplan::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let robots: Vec<String> = if args.len() > 1 {
        args[1..].to_vec()
    } else {
        vec!["panda".into(), "ur5".into(), "arm_14dof".into()]
    };
    println!(
        "{:<10} {:>4} {:>7} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "robot",
        "dof",
        "poses",
        "success",
        "median_us",
        "mean_us",
        "p99_us",
        "max_us",
        "descents",
        "in_coll"
    );
    for name in &robots {
        let s = setup(name)?;
        let robot = s.robot.as_ref();
        let checker: &dyn StateChecker = s.checker.as_ref();
        let space = JointSpace::of_robot(robot);
        let tip = robot.chain().tip;
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(7);
        let mut q = vec![0.0; robot.dof()];
        let mut solver = IkSolver::new(robot);
        let mut times = Vec::with_capacity(n);
        let mut ok = 0usize;
        let (mut att, mut rej) = (0u64, 0u64);
        for i in 0..n {
            loop {
                space.sample(&mut rng, &mut q);
                if checker.is_valid(&q) {
                    break;
                }
            }
            let target = IkTarget::pose(tip, robot.link_pose(&q, tip)?);
            let settings = IkSettings {
                seed: i as u64,
                ..Default::default()
            };
            let r = solver.solve(&target, &settings, None, Some(checker))?;
            times.push(r.time_s * 1e6);
            att += r.attempts as u64;
            rej += r.rejected_invalid as u64;
            if let Some(sol) = r.solutions.first() {
                let (dp, dr) = target_error(robot, &target, &sol.q)?;
                assert!(dp <= settings.position_tolerance && dr <= settings.orientation_tolerance);
                assert!(checker.is_valid(&sol.q));
                ok += 1;
            }
        }
        times.sort_by(|a, b| a.total_cmp(b));
        let pct = |p: f64| times[((times.len() - 1) as f64 * p).round() as usize];
        println!(
            "{:<10} {:>4} {:>7} {:>8.2}% {:>9.1} {:>9.1} {:>9.1} {:>9.1} {:>9.2} {:>9.2}",
            name,
            robot.dof(),
            n,
            100.0 * ok as f64 / n as f64,
            pct(0.5),
            times.iter().sum::<f64>() / n as f64,
            pct(0.99),
            pct(1.0),
            att as f64 / n as f64,
            rej as f64 / n as f64
        );
    }
    Ok(())
}
