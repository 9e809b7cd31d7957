//! `armplan ik ROBOT [--srdf F --group G] [--spheres F] --pose x,y,z[,qx,qy,qz,qw]
//! [--tip LINK] [--n K] [--seed S] [--time S] [--tolerance m,rad]`.
//!
//! ROBOT is a URDF (self-collision only) or a scene file (its robot and
//! obstacles). Prints one line per solution in exactly the form
//! `q: a,b,c,…` (radians or metres, planning joints in group order), then
//! `solutions: K` and a line `ik: …` with the time and the descents; exits 1
//! with `error: no solution …` when none is found within `--time`.

use std::path::{Path, PathBuf};
use std::time::Duration;

use armplan::ik::{IkSettings, IkSolver, IkTarget};
use armplan::scene::{RobotSpec, Scene, Setup, SetupOptions};
use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion};

/// Arguments of `armplan ik`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// URDF (the robot alone: self-collision) or scene file (robot and obstacles).
    robot: PathBuf,
    /// Target `x,y,z` (position only) or `x,y,z,qx,qy,qz,qw` (full pose), world frame, m.
    #[arg(long, allow_hyphen_values = true)]
    pose: String,
    /// Link that must reach the pose (default: the chain's or group's tip).
    #[arg(long)]
    tip: Option<String>,
    /// Number of distinct solutions wanted.
    #[arg(long, default_value_t = 1)]
    n: usize,
    /// Seed of the random restarts.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Time budget (s; default 5 ms).
    #[arg(long, default_value_t = 0.005)]
    time: f64,
    /// Tolerances `m,rad`: position distance and rotation angle.
    #[arg(long, default_value = "1e-5,1e-4")]
    tolerance: String,
    /// SRDF (groups, disable_collisions); with a URDF, default: ROBOT.srdf beside it if present.
    #[arg(long)]
    srdf: Option<PathBuf>,
    /// Planning group of the SRDF.
    #[arg(long, requires = "srdf")]
    group: Option<String>,
    /// Sphere file; with a URDF, default: ROBOT.spheres.toml beside it.
    #[arg(long)]
    spheres: Option<PathBuf>,
}

/// `file.urdf` → `file.EXT` beside it, when that exists.
fn beside(urdf: &Path, ext: &str) -> Option<PathBuf> {
    let p = urdf.with_extension(ext);
    p.is_file().then_some(p)
}

fn load(a: &Args) -> armplan::Result<Setup> {
    let is_urdf = a
        .robot
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("urdf") || e.eq_ignore_ascii_case("xml"));
    let opts = SetupOptions {
        srdf: a.srdf.clone(),
        spheres: a.spheres.clone(),
        group: a.group.clone(),
        ..Default::default()
    };
    let setup = if is_urdf {
        let scene = Scene {
            file: a.robot.clone(),
            robot: Some(RobotSpec {
                urdf: a.robot.clone(),
                srdf: a.srdf.clone().or_else(|| beside(&a.robot, "srdf")),
                spheres: a
                    .spheres
                    .clone()
                    .or_else(|| beside(&a.robot, "spheres.toml")),
                ..Default::default()
            }),
            obstacles: Vec::new(),
            queries: Vec::new(),
            allowed: Vec::new(),
            named: Vec::new(),
        };
        Setup::new(scene, &opts)?
    } else {
        Setup::load(&a.robot, &opts)?
    };
    for w in &setup.warnings {
        eprintln!("warning: {w}");
    }
    Ok(setup)
}

/// Parses `x,y,z[,qx,qy,qz,qw]` into a target for `link`.
pub(crate) fn parse_pose(s: &str, what: &str, link: usize) -> armplan::Result<IkTarget> {
    let v = crate::parse_list(s, what)?;
    let bad = |reason: String| armplan::Error::InvalidArgument {
        what: what.into(),
        value: s.into(),
        reason,
    };
    if let Some(x) = v.iter().find(|x| !x.is_finite()) {
        return Err(bad(format!("{x} is not a finite number")));
    }
    match v.len() {
        3 => Ok(IkTarget::position(link, Point3::new(v[0], v[1], v[2]))),
        7 => {
            let q = Quaternion::new(v[6], v[3], v[4], v[5]);
            if q.norm() < 1e-9 {
                return Err(bad("the quaternion qx,qy,qz,qw is zero".into()));
            }
            let pose = Isometry3::from_parts(
                Translation3::new(v[0], v[1], v[2]),
                UnitQuaternion::from_quaternion(q),
            );
            Ok(IkTarget::pose(link, pose))
        }
        n => Err(bad(format!(
            "{n} numbers: give x,y,z (position) or x,y,z,qx,qy,qz,qw (pose)"
        ))),
    }
}

/// Parses `m,rad` into positive tolerances.
pub(crate) fn parse_tolerance(s: &str, what: &str) -> armplan::Result<(f64, f64)> {
    let v = crate::parse_list(s, what)?;
    if v.len() != 2 || !v.iter().all(|x| x.is_finite() && *x > 0.0) {
        return Err(armplan::Error::InvalidArgument {
            what: what.into(),
            value: s.into(),
            reason: "give two positive numbers: metres,radians".into(),
        });
    }
    Ok((v[0], v[1]))
}

pub fn run(a: Args) -> armplan::Result<()> {
    if !(a.time.is_finite() && a.time > 0.0 && a.time <= 1e4) {
        return Err(armplan::Error::InvalidArgument {
            what: "--time".into(),
            value: a.time.to_string(),
            reason: "must be positive seconds, at most 1e4".into(),
        });
    }
    if a.n == 0 {
        return Err(armplan::Error::InvalidArgument {
            what: "--n".into(),
            value: "0".into(),
            reason: "ask for at least one solution".into(),
        });
    }
    let (tol_p, tol_o) = parse_tolerance(&a.tolerance, "--tolerance")?;
    let setup = load(&a)?;
    let robot = setup.robot.as_ref();
    let link = match &a.tip {
        Some(name) => robot.require_link(name, "IK tip")?,
        None => robot.chain().tip,
    };
    let target = parse_pose(&a.pose, "--pose", link)?;
    let settings = IkSettings {
        position_tolerance: tol_p,
        orientation_tolerance: tol_o,
        time_limit: Duration::from_secs_f64(a.time),
        seed: a.seed,
        ..Default::default()
    };
    let mut solver = IkSolver::new(robot);
    let report = solver.solve_many(&target, &settings, None, Some(setup.checker.as_ref()), a.n)?;
    if report.solutions.is_empty() {
        return Err(armplan::Error::NoIkSolution {
            link: robot.links()[link].name.clone(),
            target: a.pose.clone(),
            time_s: a.time,
            attempts: report.attempts,
            rejected: report.rejected_invalid,
        });
    }
    for s in &report.solutions {
        let q: Vec<String> = s.q.iter().map(|v| v.to_string()).collect();
        println!("q: {}", q.join(","));
    }
    println!("solutions: {}", report.solutions.len());
    println!(
        "ik: {:.6} s, {} descents, {} in collision, link {}",
        report.time_s,
        report.attempts,
        report.rejected_invalid,
        robot.links()[link].name
    );
    Ok(())
}
