//! `armplan gen-arm --dof N [--kind planar|spatial|dual] [--reach METRES] -o FILE`.
//!
//! `--kind dual`: two arms of N joints on a torso; the SRDF with its groups
//! (`left_arm`, `right_arm`, `both_arms`) is written beside FILE (`.srdf`).

use std::path::PathBuf;

use armplan::robot::generate::{generate_arm, generate_dual_srdf, ArmKind, ArmSpec};

/// Arguments of `armplan gen-arm`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Number of revolute joints (2..=64).
    #[arg(long)]
    dof: usize,
    /// Axis pattern.
    #[arg(long, value_enum, default_value_t = Kind::Spatial)]
    kind: Kind,
    /// Total reach, first joint to flange (m).
    #[arg(long, default_value_t = 1.0)]
    reach: f64,
    /// Output URDF file.
    #[arg(short, long)]
    output: PathBuf,
}

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum Kind {
    Planar,
    Spatial,
    Dual,
}

pub fn run(a: Args) -> armplan::Result<()> {
    armplan::util::check_output_path(&a.output)?;
    let kind = match a.kind {
        Kind::Planar => ArmKind::Planar,
        Kind::Spatial => ArmKind::Spatial,
        Kind::Dual => ArmKind::Dual,
    };
    let spec = ArmSpec {
        dof: a.dof,
        kind,
        reach: a.reach,
    };
    let text = generate_arm(&spec)?;
    // Validate by loading before anything is written.
    let mut robot = armplan::Robot::from_urdf_str(&text, ".")?;
    let srdf = (kind == ArmKind::Dual).then(|| generate_dual_srdf(&spec));
    if let Some(s) = &srdf {
        let parsed = armplan::robot::Srdf::parse(s, "generated SRDF")?;
        robot = robot.with_group(&parsed, "both_arms")?;
    }
    armplan::util::write_file(&a.output, &text)?;
    if let Some(s) = &srdf {
        let p = a.output.with_extension("srdf");
        armplan::util::write_file(&p, s)?;
        println!(
            "wrote {} (groups left_arm, right_arm, both_arms)",
            p.display()
        );
    }
    println!(
        "wrote {} ({} dof, {} links)",
        a.output.display(),
        robot.dof(),
        robot.links().len()
    );
    Ok(())
}
