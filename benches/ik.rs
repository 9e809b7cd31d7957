//! Inverse kinematics: one full-pose solve (1e-5 m, 1e-4 rad, no checker)
//! of a fixed set of reachable poses (the tip pose at random
//! configurations), for the shipped Panda and UR5 and the generated 14-DoF
//! arm. The success-rate figure of README is `examples/ik_figures.rs`.

use std::hint::black_box;

use armplan::ik::{IkSettings, IkSolver, IkTarget};
use armplan::space::{ConfigSpace, JointSpace};
use armplan::Robot;
use criterion::{criterion_group, criterion_main, Criterion};
use rand::SeedableRng;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn solve(c: &mut Criterion) {
    let mut g = c.benchmark_group("ik/pose");
    for (name, urdf) in [
        ("panda", "robots/panda/panda.urdf"),
        ("ur5", "robots/ur5/ur5.urdf"),
        ("arm_14dof", "robots/gen/arm_14dof.urdf"),
    ] {
        let robot = Robot::from_urdf_file(format!("{ROOT}/{urdf}")).unwrap();
        let space = JointSpace::of_robot(&robot);
        let tip = robot.chain().tip;
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(3);
        let mut q = vec![0.0; robot.dof()];
        let targets: Vec<IkTarget> = (0..64)
            .map(|_| {
                space.sample(&mut rng, &mut q);
                IkTarget::pose(tip, robot.link_pose(&q, tip).unwrap())
            })
            .collect();
        let mut solver = IkSolver::new(&robot);
        let mut i = 0usize;
        g.bench_function(name, |b| {
            b.iter(|| {
                i += 1;
                let settings = IkSettings {
                    seed: i as u64,
                    ..Default::default()
                };
                let t = &targets[i % targets.len()];
                black_box(solver.solve(t, &settings, None, None).unwrap())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, solve);
criterion_main!(benches);
