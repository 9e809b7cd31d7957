//! `armplan inspect ROBOT.urdf [--q …] [--base-link L] [--tip-link L]
//! [--srdf F [--group G]]`.
//!
//! With `--srdf`, one line per SRDF group in exactly the form
//! `group NAME: N dof (joint_a, joint_b, …)` (other tools parse it); with
//! `--group` the joints, limits and tip links shown are that group's.

use std::path::PathBuf;

use armplan::robot::Srdf;
use armplan::{ChainSpec, Robot};

/// Arguments of `armplan inspect`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The URDF file.
    urdf: PathBuf,
    /// Configuration, comma-separated, one value per active joint (default: all zero).
    #[arg(long, allow_hyphen_values = true)]
    q: Option<String>,
    /// First link of the chain (default: the root).
    #[arg(long)]
    base_link: Option<String>,
    /// Last link of the chain (default: the end of the longest chain).
    #[arg(long)]
    tip_link: Option<String>,
    /// SRDF: list its planning groups.
    #[arg(long)]
    srdf: Option<PathBuf>,
    /// Planning group of the SRDF to show instead of the default chain.
    #[arg(long, requires = "srdf")]
    group: Option<String>,
}

pub fn run(a: Args) -> armplan::Result<()> {
    let spec = ChainSpec {
        base_link: a.base_link,
        tip_link: a.tip_link,
    };
    let mut robot = Robot::from_urdf_file_with(&a.urdf, &spec)?;
    let srdf = a.srdf.as_ref().map(Srdf::load).transpose()?;
    if let (Some(s), Some(g)) = (&srdf, &a.group) {
        robot = robot.with_group(s, g)?;
    }
    let q = match &a.q {
        Some(s) => crate::parse_list(s, "--q")?,
        None => vec![0.0; robot.dof()],
    };
    let pose = robot.end_effector_pose(&q)?;
    let links = robot.links();
    let chain = robot.chain();
    println!("robot: {}", robot.name());
    println!("dof: {}", robot.dof());
    println!("joints:");
    for j in robot.active_joints() {
        println!(
            "  {:<24} {:<10} [{:+.4}, {:+.4}]  vel {:.3}  effort {:.1}",
            j.name,
            j.kind.as_str(),
            j.limits.lower,
            j.limits.upper,
            j.limits.velocity,
            j.limits.effort
        );
    }
    let names: Vec<&str> = links.iter().map(|l| l.name.as_str()).collect();
    println!("links ({}): {}", links.len(), names.join(" "));
    if let Some(g) = robot.group_name() {
        let tips: Vec<&str> = robot
            .tips()
            .iter()
            .map(|&l| links[l].name.as_str())
            .collect();
        println!("group: {g}");
        println!("tips: {}", tips.join(", "));
    } else {
        let mut chain_links = vec![links[chain.base].name.as_str()];
        for &j in &chain.joints {
            chain_links.push(links[robot.joints()[j].child].name.as_str());
        }
        println!("chain: {}", chain_links.join(" -> "));
    }
    // Print tiny values as 0 rather than -0.000000.
    let c = |v: f64| if v.abs() < 5e-7 { 0.0 } else { v };
    let t = pose.translation.vector.map(c);
    let (r, p, y) = pose.rotation.euler_angles();
    let (r, p, y) = (c(r), c(p), c(y));
    let qt = pose.rotation.quaternion().coords.map(c);
    println!(
        "q: [{}]",
        q.iter()
            .map(|v| format!("{v}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!(
        "end effector ({}): position [{:.6}, {:.6}, {:.6}] rpy [{:.6}, {:.6}, {:.6}] quat_xyzw [{:.6}, {:.6}, {:.6}, {:.6}]",
        links[chain.tip].name, t.x, t.y, t.z, r, p, y, qt.x, qt.y, qt.z, qt.w
    );
    if let Some(s) = &srdf {
        for g in &s.groups {
            let r = s.group_joints(&robot, &g.name)?;
            let names: Vec<&str> = r
                .active
                .iter()
                .map(|&j| robot.joints()[j].name.as_str())
                .collect();
            println!(
                "group {}: {} dof ({})",
                g.name,
                names.len(),
                names.join(", ")
            );
        }
    }
    Ok(())
}
