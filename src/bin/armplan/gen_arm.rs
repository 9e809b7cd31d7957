//! `armplan gen-arm --dof N [--kind planar|spatial] [--reach METRES] -o FILE`.

use std::path::PathBuf;

use armplan::robot::generate::{generate_arm, ArmKind, ArmSpec};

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
}

pub fn run(a: Args) -> armplan::Result<()> {
    let kind = match a.kind {
        Kind::Planar => ArmKind::Planar,
        Kind::Spatial => ArmKind::Spatial,
    };
    let text = generate_arm(&ArmSpec {
        dof: a.dof,
        kind,
        reach: a.reach,
    })?;
    // Validate by loading before anything is written.
    let robot = armplan::Robot::from_urdf_str(&text, ".")?;
    std::fs::write(&a.output, &text).map_err(|e| armplan::Error::io(&a.output, e))?;
    println!(
        "wrote {} ({} dof, {} links)",
        a.output.display(),
        robot.dof(),
        robot.links().len()
    );
    Ok(())
}
