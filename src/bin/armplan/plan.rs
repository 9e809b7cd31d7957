//! `armplan plan [SCENE] [--query NAME] [--planner NAME] [--time S] [--seed N]
//! [--no-simplify] [--out FILE] [--csv FILE] [--rrd FILE | --spawn]
//! [--robot URDF --srdf FILE --spheres FILE --request REQ.yaml]
//! [--timing totg|trapezoid|jerk] [--max-jerk J] [--dt S] [--max-deviation RAD]
//! [--joint-limits joint_limits.yaml] [--velocity-scaling F] [--acceleration-scaling F]`.
//!
//! `--out FILE.yaml` (or `.yml`) writes a `moveit_msgs/RobotTrajectory`
//! instead of the JSON file.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

use armplan::collision::{MotionChecker, StateChecker};
use armplan::path::output::{TrajectoryFile, TrajectoryStats};
use armplan::path::{
    certified_checker, first_invalid_segment, path_length, postprocess, smooth_chaikin,
    time_parameterize, Trajectory, DENSE_RESOLUTION,
};
use armplan::planners::{planner_by_name, Problem, Stop};

/// The bundled default scene.
pub const DEFAULT_SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/panda_table.toml");

/// Arguments of `armplan plan`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scene file (default: the bundled Panda table scene).
    scene: Option<PathBuf>,
    /// Query of the scene (default: the first).
    #[arg(long)]
    query: Option<String>,
    /// Start at the SRDF named state NAME (`group_state`) instead of the query's start.
    #[arg(long, value_name = "NAME")]
    start: Option<String>,
    /// Goal: the SRDF named state NAME instead of the query's goal.
    #[arg(long, value_name = "NAME")]
    goal: Option<String>,
    /// Goal: a pose of the tip link, `x,y,z` or `x,y,z,qx,qy,qz,qw` (world
    /// frame), reached through IK solutions (a goal region) instead of the
    /// query's goal configuration.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "goal")]
    goal_pose: Option<String>,
    /// Link that must reach --goal-pose (default: the chain's or group's tip).
    #[arg(long, requires = "goal_pose")]
    tip: Option<String>,
    /// Tolerances of --goal-pose, `m,rad`: position distance and rotation angle.
    #[arg(long, default_value = "1e-5,1e-4")]
    tolerance: String,
    /// Planner: rrt-connect, rrt, rrt-star, prm, prm-star, lazy-prm, parallel-rrt-connect.
    #[arg(long, default_value = "rrt-connect")]
    planner: String,
    /// Planning time limit (s).
    #[arg(long, default_value_t = 5.0)]
    time: f64,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Keep the planner's raw path.
    #[arg(long)]
    no_simplify: bool,
    /// Shortcut attempts.
    #[arg(long, default_value_t = 200)]
    shortcuts: usize,
    /// Corner-cutting smoothing passes after simplification (each cut checked densely).
    #[arg(long, default_value_t = 0)]
    smooth: usize,
    /// Also certify every segment against the exact (parry3d) link geometry.
    #[arg(long)]
    exact_certify: bool,
    /// Acceleration limit for every joint (rad/s² or m/s²) that --joint-limits gives none.
    #[arg(long, default_value_t = 2.0)]
    max_accel: f64,
    /// Time parameterization: totg (time-optimal along a blended path),
    /// trapezoid (rest to rest on every segment) or jerk (jerk-limited
    /// S-curves, rest to rest on every segment).
    #[arg(long, default_value = "totg")]
    timing: String,
    /// Sample period of the trajectory (s); default 0.01 for totg, the
    /// profile breakpoints for trapezoid.
    #[arg(long)]
    dt: Option<f64>,
    /// Jerk limit for every joint (rad/s³ or m/s³; --timing jerk).
    #[arg(long, default_value_t = 10.0)]
    max_jerk: f64,
    /// Largest distance of the blended path from a waypoint (rad; totg).
    #[arg(long, default_value_t = 0.1)]
    max_deviation: f64,
    /// MoveIt joint_limits.yaml: velocity and acceleration limits and default scaling factors.
    #[arg(long)]
    joint_limits: Option<PathBuf>,
    /// Velocity scaling factor in (0, 1] (default: the joint_limits file's, else 1).
    #[arg(long)]
    velocity_scaling: Option<f64>,
    /// Acceleration scaling factor in (0, 1] (default: the joint_limits file's, else 1).
    #[arg(long)]
    acceleration_scaling: Option<f64>,
    /// Trajectory JSON output.
    #[arg(long, default_value = "out/trajectory.json")]
    out: PathBuf,
    /// Also write the trajectory as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    #[command(flatten)]
    with: crate::scene_args::SceneArgs,
    #[command(flatten)]
    viz: crate::viz_args::VizArgs,
}

impl Args {
    /// `armplan plan` with every default: the bundled scene.
    pub fn bundled_default() -> Args {
        Args {
            scene: None,
            query: None,
            start: None,
            goal: None,
            goal_pose: None,
            tip: None,
            tolerance: "1e-5,1e-4".into(),
            planner: "rrt-connect".into(),
            time: 5.0,
            seed: 1,
            no_simplify: false,
            shortcuts: 200,
            smooth: 0,
            exact_certify: false,
            max_accel: 2.0,
            timing: "totg".into(),
            dt: None,
            max_jerk: 10.0,
            max_deviation: 0.1,
            joint_limits: None,
            velocity_scaling: None,
            acceleration_scaling: None,
            out: PathBuf::from("out/trajectory.json"),
            csv: None,
            with: Default::default(),
            // With rerun compiled in, the default job also writes a recording.
            viz: crate::viz_args::VizArgs {
                rrd: cfg!(feature = "rerun").then(|| PathBuf::from("out/plan.rrd")),
                spawn: false,
            },
        }
    }
}

pub fn run(a: Args) -> armplan::Result<()> {
    armplan::Error::positive("--max-accel", a.max_accel, "rad/s²")?;
    if !(a.time.is_finite() && a.time > 0.0 && a.time <= 1e6) {
        return Err(armplan::Error::InvalidArgument {
            what: "--time".into(),
            value: a.time.to_string(),
            reason: "must be positive seconds, at most 1e6".into(),
        });
    }
    check_timing_args(&a)?;
    a.viz.check_available()?;
    // Output targets are checked before any work (a directory is refused).
    armplan::util::check_output_path(&a.out)?;
    if let Some(c) = &a.csv {
        armplan::util::check_output_path(c)?;
    }
    let planner = planner_by_name(&a.planner, a.seed)?;
    let scene_path = a
        .scene
        .clone()
        .unwrap_or_else(|| PathBuf::from(DEFAULT_SCENE));
    let setup = a.with.setup(&scene_path)?;
    let mut query = match a.with.request_query(&setup)? {
        Some(q) => q,
        None if setup.scene.queries.is_empty()
            && a.start.is_some()
            && (a.goal.is_some() || a.goal_pose.is_some()) =>
        {
            armplan::scene::Query {
                name: "named".into(),
                start: Vec::new(),
                goal: Vec::new(),
            }
        }
        None => setup.scene.query(a.query.as_deref())?.clone(),
    };
    if let Some(n) = &a.start {
        query.start = setup.named_state(n)?;
    }
    if let Some(n) = &a.goal {
        query.goal = setup.named_state(n)?;
    }
    // The trajectory needs a speed limit for every joint: check before planning.
    if let Some(j) = setup
        .robot
        .active_joints()
        .find(|j| !(j.limits.velocity.is_finite() && j.limits.velocity > 0.0))
    {
        return Err(armplan::Error::InvalidArgument {
            what: "velocity limit".into(),
            value: format!("joint '{}' = {}", j.name, j.limits.velocity),
            reason: format!(
                "{}: the URDF gives joint '{}' no positive velocity limit (velocity=\"0\" or none), which timing the trajectory needs",
                setup.robot.source(),
                j.name
            ),
        });
    }
    let request_goal = setup.request.as_ref().and_then(|r| r.pose_goal.clone());
    let goal_target = match (&a.goal_pose, &request_goal) {
        (Some(pose), _) => {
            let (tol_p, tol_o) = crate::ik::parse_tolerance(&a.tolerance, "--tolerance")?;
            let link = match &a.tip {
                Some(name) => setup.robot.require_link(name, "goal-pose tip")?,
                None => setup.robot.chain().tip,
            };
            let target = crate::ik::parse_pose(pose, "--goal-pose", link)?;
            Some((target, tol_p, tol_o))
        }
        (None, Some(g)) if a.goal.is_none() => {
            // The request's position (+ orientation) constraints: IK inside the region.
            let link = setup.robot.require_link(&g.link, "position constraint")?;
            let target = match g.orientation {
                Some((rot, _)) => armplan::ik::IkTarget::pose(
                    link,
                    nalgebra::Isometry3::from_parts(g.region_pose.translation, rot),
                ),
                None => armplan::ik::IkTarget::position(
                    link,
                    nalgebra::Point3::from(g.region_pose.translation.vector),
                ),
            };
            Some((
                target,
                g.position_tolerance(),
                g.orientation_tolerance().unwrap_or(1.0),
            ))
        }
        _ => None,
    };
    let goal_target = goal_target.map(|(target, tol_p, tol_o)| {
        let settings = armplan::ik::IkSettings {
            position_tolerance: tol_p,
            orientation_tolerance: tol_o,
            seed: a.seed,
            time_limit: Duration::from_millis(5),
            ..Default::default()
        };
        // The query's goal only fills the problem; the region replaces it.
        if query.goal.is_empty() {
            query.goal = query.start.clone();
        }
        (target, settings)
    });
    let mut problem = Problem::new(
        setup.checker.clone(),
        query.start.clone(),
        query.goal.clone(),
    );
    let stop = Stop::after(Duration::from_secs_f64(a.time));
    let planned = match &goal_target {
        Some((target, settings)) => {
            let sampler = armplan::planners::IkGoalSampler::new(
                setup.checker.clone(),
                *target,
                settings.clone(),
            );
            let goal = armplan::planners::Goal::Sampler(Arc::new(sampler));
            planner.solve_goal(&problem, &goal, &stop).map(|g| {
                if let Some(q) = &g.goal {
                    problem.goal.clone_from(q);
                }
                (g.solution.clone(), Some(g))
            })
        }
        None => planner.solve(&problem, &stop).map(|s| (s, None)),
    };
    let sol = match planned {
        Err(armplan::Error::InCollision { which, contacts }) => {
            if let Some(h) = crate::scene_args::acm_hint(&setup, &contacts) {
                eprintln!("hint: {h}");
            }
            return Err(armplan::Error::InCollision { which, contacts });
        }
        r => r?,
    };
    let (sol, reached) = sol;
    println!("planner: {} (seed {})", planner.name(), a.seed);
    println!("scene: {}  query: {}", scene_path.display(), query.name);
    println!(
        "robot: {} ({} dof, {} spheres, {} obstacles)",
        setup.robot.name(),
        setup.robot.dof(),
        setup.checker.spheres().len(),
        setup.world.len()
    );
    let Some(raw) = sol.path.clone() else {
        println!(
            "result: no solution ({}) after {:.4} s, {} iterations, {} nodes",
            sol.termination.as_str(),
            sol.stats.time_s,
            sol.stats.iterations,
            sol.stats.nodes
        );
        return Err(armplan::Error::InvalidArgument {
            what: "problem".into(),
            value: query.name,
            reason: format!("no path found within {} s", a.time),
        });
    };
    println!(
        "result: {} in {:.6} s, {} iterations, {} nodes, {} validity checks, {} motion checks",
        sol.termination.as_str(),
        sol.stats.time_s,
        sol.stats.iterations,
        sol.stats.nodes,
        sol.stats.validity_checks,
        sol.stats.motion_checks
    );
    if let (Some(g), Some((target, _))) = (&reached, &goal_target) {
        let (dp, dr) = armplan::ik::target_error(&setup.robot, target, &problem.goal)?;
        println!(
            "goal: pose of {} reached at goal configuration {} of {} (position error {:.2e} m, angle {:.2e} rad)",
            setup.robot.links()[target.link].name,
            g.goal_index.unwrap_or(0),
            g.goals_known,
            dp,
            dr
        );
    }
    // Simplify and repair with the certified checker: every edge it keeps
    // is proved free at every configuration along it.
    let t_simplify = Instant::now();
    let certified = Arc::new(certified_checker(&setup.checker));
    let attempts = if a.no_simplify { 0 } else { a.shortcuts };
    let stop = Stop::after(Duration::from_secs_f64(a.time));
    let path = postprocess(
        &setup.checker,
        &certified,
        &problem.space,
        &raw,
        attempts,
        a.seed,
        &stop,
    )
    .map_err(|seg| armplan::Error::InvalidArgument {
        what: "path".into(),
        value: format!("segment {seg}"),
        reason: "is not certified collision-free (continuous check, sphere model) and could not be repaired".into(),
    })?;
    let path = if a.smooth > 0 {
        smooth_chaikin(&certified, &problem.space, &path, a.smooth)
    } else {
        path
    };
    let simplify_s = t_simplify.elapsed().as_secs_f64();
    let (raw_len, len) = (
        path_length(&problem.space, &raw),
        path_length(&problem.space, &path),
    );
    println!(
        "path: {} -> {} waypoints, length {:.4} -> {:.4} rad, simplification {:.6} s",
        raw.len(),
        path.len(),
        raw_len,
        len,
        simplify_s
    );
    // The sampled re-check of earlier versions, kept as a second opinion
    // (a certified path passes it).
    let dense = setup
        .checker
        .as_ref()
        .clone()
        .with_resolution(DENSE_RESOLUTION)?;
    if let Some(seg) = first_invalid_segment(&dense, &path) {
        return Err(armplan::Error::InvalidArgument {
            what: "path".into(),
            value: format!("segment {seg}"),
            reason: format!("fails the dense re-check at {DENSE_RESOLUTION} rad"),
        });
    }
    println!("dense re-check ({DENSE_RESOLUTION} rad): valid");
    println!("continuous check: certified (sphere model)");
    let mut certified_against = "spheres";
    if a.exact_certify {
        let exact = setup.exact()?;
        for (i, w) in path.windows(2).enumerate() {
            match exact.certify_motion(&w[0], &w[1])? {
                armplan::collision::Certification::Free => {}
                verdict => {
                    return Err(armplan::Error::InvalidArgument {
                        what: "path".into(),
                        value: format!("segment {i}"),
                        reason: format!(
                            "is not certified against the exact geometry ({})",
                            if verdict == armplan::collision::Certification::Colliding {
                                "a configuration on it collides"
                            } else {
                                "a contact within the floor: uncertified"
                            }
                        ),
                    })
                }
            }
        }
        println!("continuous check: certified (exact geometry)");
        certified_against = "exact";
    }
    let request_scaling = setup.request.as_ref().map_or((None, None), |r| {
        (r.velocity_scaling, r.acceleration_scaling)
    });
    let (traj, description) = timing(&a, &setup.robot, request_scaling, certified.as_ref(), &path)?;
    println!("duration: {:.3} s ({description})", traj.duration());
    let stats = TrajectoryStats {
        planning_time_s: sol.stats.time_s,
        simplify_time_s: simplify_s,
        iterations: sol.stats.iterations,
        nodes: sol.stats.nodes,
        validity_checks: sol.stats.validity_checks
            + certified.validity_checks()
            + dense.validity_checks(),
        motion_checks: sol.stats.motion_checks + certified.motion_checks() + dense.motion_checks(),
        path_length_raw: raw_len,
        path_length: len,
        certified: certified_against,
    };
    let names = setup.robot.joint_names();
    let file = TrajectoryFile::new(&names, &traj, planner.name(), a.seed, stats);
    if is_yaml(&a.out) {
        let msg = armplan::path::output::RobotTrajectory::new(&names, &traj);
        armplan::util::write_file(&a.out, msg.to_yaml())?;
    } else {
        armplan::util::write_file(&a.out, file.to_json())?;
    }
    println!(
        "trajectory: {} ({} points)",
        a.out.display(),
        traj.points.len()
    );
    if let Some(c) = &a.csv {
        armplan::util::write_file(c, traj.to_csv(&names))?;
        println!("csv: {}", c.display());
    }
    #[cfg(feature = "rerun")]
    if let Some(mut rec) = a.viz.open()? {
        rec.log_world(&setup.world)?;
        rec.log_robot(&setup.robot, Some(setup.checker.spheres()))?;
        if let Some(search) = &sol.search {
            rec.log_search(&setup.robot, &search.trace(), Some(raw.as_slice()))?;
        }
        rec.log_planner_stats(&sol)?;
        rec.log_path(&setup.robot, &raw, "raw")?;
        rec.log_trajectory(&setup.robot, &traj, "simplified")?;
        rec.finish()?;
        println!("recording: {}", a.viz.describe());
    }
    Ok(())
}

/// `true` for an output file named `*.yaml` / `*.yml`.
fn is_yaml(p: &std::path::Path) -> bool {
    p.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("yaml") || e.eq_ignore_ascii_case("yml"))
}

fn invalid(what: &str, value: impl ToString, reason: &str) -> armplan::Error {
    armplan::Error::InvalidArgument {
        what: what.into(),
        value: value.to_string(),
        reason: reason.into(),
    }
}

/// The timing options, checked before any planning.
fn check_timing_args(a: &Args) -> armplan::Result<()> {
    if !["totg", "trapezoid", "jerk"].contains(&a.timing.as_str()) {
        return Err(invalid(
            "--timing",
            &a.timing,
            "known timings: totg, trapezoid, jerk",
        ));
    }
    if !(a.max_jerk.is_finite() && a.max_jerk > 0.0) {
        return Err(invalid(
            "--max-jerk",
            a.max_jerk,
            "must be a positive number",
        ));
    }
    if let Some(dt) = a.dt {
        if !(1e-4..=10.0).contains(&dt) {
            return Err(invalid("--dt", dt, "must be seconds in [1e-4, 10]"));
        }
    }
    if !(a.max_deviation.is_finite() && (0.0..=10.0).contains(&a.max_deviation)) {
        return Err(invalid(
            "--max-deviation",
            a.max_deviation,
            "must be in [0, 10] rad",
        ));
    }
    for (what, v) in [
        ("--velocity-scaling", a.velocity_scaling),
        ("--acceleration-scaling", a.acceleration_scaling),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0 && v <= 1.0) {
                return Err(invalid(what, v, "must be in (0, 1]"));
            }
        }
    }
    Ok(())
}

/// Velocity and acceleration limits of the planned joints: the URDF's
/// velocities and `--max-accel`, overridden per joint by a MoveIt
/// joint_limits.yaml, times the scaling factors: `--velocity-scaling` /
/// `--acceleration-scaling`, else the MoveIt request's
/// `max_*_scaling_factor` (`request`), else the joint_limits file's
/// defaults, else 1. Returns the limits and their description for the
/// `duration` line.
fn limits(
    a: &Args,
    robot: &armplan::Robot,
    request: (Option<f64>, Option<f64>),
) -> armplan::Result<(Vec<f64>, Vec<f64>, String)> {
    let names = robot.joint_names();
    let mut vmax = robot.velocity_limits();
    let mut amax = vec![a.max_accel; vmax.len()];
    let mut source = format!("URDF velocity limits, {} rad/s^2", a.max_accel);
    let (mut vs, mut as_) = (1.0, 1.0);
    if let Some(f) = &a.joint_limits {
        let file = armplan::scene::moveit::JointLimitsFile::load(f)?;
        for (list, out) in [(&file.velocity, &mut vmax), (&file.acceleration, &mut amax)] {
            for (n, v) in list {
                if let Some(i) = names.iter().position(|x| x == n) {
                    out[i] = *v;
                }
            }
        }
        vs = file.velocity_scaling.unwrap_or(1.0);
        as_ = file.acceleration_scaling.unwrap_or(1.0);
        source = format!(
            "limits from the URDF and {}, {} rad/s^2 elsewhere",
            f.display(),
            a.max_accel
        );
    }
    vs = a.velocity_scaling.or(request.0).unwrap_or(vs);
    as_ = a.acceleration_scaling.or(request.1).unwrap_or(as_);
    if vs != 1.0 || as_ != 1.0 {
        source.push_str(&format!(", scaled {vs} (velocity) {as_} (acceleration)"));
    }
    vmax.iter_mut().for_each(|v| *v *= vs);
    amax.iter_mut().for_each(|v| *v *= as_);
    Ok((vmax, amax, source))
}

/// Times the certified `path` as `--timing` asks.
fn timing(
    a: &Args,
    robot: &armplan::Robot,
    request_scaling: (Option<f64>, Option<f64>),
    certified: &armplan::collision::CollisionChecker,
    path: &[Vec<f64>],
) -> armplan::Result<(Trajectory, String)> {
    let (vmax, amax, source) = limits(a, robot, request_scaling)?;
    let trapezoids = time_parameterize(path, &vmax, &amax)?;
    if a.timing == "trapezoid" {
        let traj = match a.dt {
            Some(dt) => trapezoids.resample(dt)?,
            None => trapezoids,
        };
        return Ok((traj, format!("trapezoidal; {source}")));
    }
    // The blends leave the certified path: shrink the ones that collide.
    let (dev, shrunk) = armplan::path::collision_free_deviations(certified, path, a.max_deviation)?;
    let settings = armplan::path::TotgSettings {
        max_deviation: a.max_deviation,
        ..Default::default()
    };
    let totg = armplan::path::Totg::best(path, |i| dev[i], &vmax, &amax, &settings)?;
    let traj = totg.sample(a.dt.unwrap_or(0.01))?;
    if a.timing == "jerk" {
        let jmax = vec![a.max_jerk; vmax.len()];
        let jerk = armplan::path::JerkLimited::new(path, &vmax, &amax, &jmax)?;
        return Ok((
            jerk.sample(a.dt.unwrap_or(0.01))?,
            format!(
                "jerk-limited S-curves per segment, rest to rest, {} rad/s^3; {source}; TOTG {:.3} s",
                a.max_jerk,
                totg.duration()
            ),
        ));
    }
    Ok((
        traj,
        format!(
            "time-optimal (TOTG), blends <= {} rad, {shrunk} shrunk to stay collision-free; {source}; trapezoids {:.3} s",
            a.max_deviation,
            trapezoids.duration()
        ),
    ))
}
