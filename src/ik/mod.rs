//! Numerical inverse kinematics: joint values that put a link at a pose.
//!
//! [`IkSolver`] runs damped-least-squares descents ([`local`]: Levenberg–
//! Marquardt damping, limit-aware steps, nullspace bias) from a seed, then
//! from random configurations (random restarts, seeded: the same seed gives
//! the same answers when the time budget does not cut the search), until the
//! time budget or the attempt cap runs out. This is the scheme TRAC-IK
//! (Beeson & Ames, "TRAC-IK: An open-source library for improved solving of
//! generic inverse kinematics", Humanoids 2015) found to matter most for
//! Newton-type IK on 7-DoF chains: restart on stagnation and respect the
//! joint limits, rather than trust one descent.
//!
//! A solution is a configuration within the joint limits whose link pose is
//! within [`IkSettings::position_tolerance`] (m) and
//! [`IkSettings::orientation_tolerance`] (rad, rotation angle) of the target
//! (position only for [`IkTarget::position`]). With a [`StateChecker`],
//! solutions it finds invalid (in collision) are dropped and the search goes
//! on: a colliding configuration is never returned. [`IkSolver::solve_many`]
//! collects up to K solutions that differ by more than
//! [`IkSettings::distinct`] in some joint.
//!
//! No solution within the budget is `Ok` with no solutions (as a planner's
//! `Ok(path: None)`: not finding one says nothing about whether one exists);
//! errors are for wrong input (link, non-finite pose, tolerances, seed).

mod local;

use std::time::{Duration, Instant};

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion};
use rand::SeedableRng;

use crate::collision::StateChecker;
use crate::error::{Error, Result};
use crate::robot::Robot;
use crate::space::{ConfigSpace, JointSpace};

use local::{Descent, Local, Task};

/// Where a link must go: a full pose, or a position with any orientation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkTarget {
    /// Index of the link (into [`Robot::links`]).
    pub link: usize,
    /// Target pose of the link's frame in the world frame.
    pub pose: Isometry3<f64>,
    /// `false`: only the position counts.
    pub orientation: bool,
}

impl IkTarget {
    /// A full-pose target.
    pub fn pose(link: usize, pose: Isometry3<f64>) -> IkTarget {
        IkTarget {
            link,
            pose,
            orientation: true,
        }
    }

    /// A position-only target (the link frame's origin at `p`).
    pub fn position(link: usize, p: Point3<f64>) -> IkTarget {
        IkTarget {
            link,
            pose: Isometry3::from_parts(Translation3::from(p.coords), UnitQuaternion::identity()),
            orientation: false,
        }
    }
}

/// Tolerances, budget and search settings.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSettings {
    /// Largest distance of the link origin from the target (m).
    pub position_tolerance: f64,
    /// Largest rotation angle between the link frame and the target (rad).
    pub orientation_tolerance: f64,
    /// Weight of orientation against position error in the descent (m/rad).
    pub orientation_weight: f64,
    /// Iterations of one descent before a restart.
    pub max_iterations: u32,
    /// Wall-clock budget of one call.
    pub time_limit: Duration,
    /// Most descents (seed + restarts) of one call; `None`: only the budget.
    pub max_attempts: Option<u32>,
    /// Seed of the restart samples.
    pub seed: u64,
    /// Preferred configuration: the nullspace bias pulls towards it, and it
    /// is the first seed when the call gives none.
    pub preferred: Option<Vec<f64>>,
    /// Gain `k` of the nullspace bias (0: none).
    pub nullspace_gain: f64,
    /// Two solutions are distinct when some joint differs by more (rad or m).
    pub distinct: f64,
}

impl Default for IkSettings {
    fn default() -> Self {
        IkSettings {
            position_tolerance: 1e-5,
            orientation_tolerance: 1e-4,
            orientation_weight: 0.5,
            max_iterations: 20,
            time_limit: Duration::from_millis(5),
            max_attempts: None,
            seed: 0,
            preferred: None,
            nullspace_gain: 0.1,
            distinct: 1e-2,
        }
    }
}

/// One solution.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint values (planning joints, in group order).
    pub q: Vec<f64>,
    /// Distance of the link origin from the target (m).
    pub position_error: f64,
    /// Rotation angle from the link frame to the target (rad; 0 for position targets).
    pub orientation_error: f64,
}

/// What one call found and did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IkReport {
    /// Distinct valid solutions, in the order found.
    pub solutions: Vec<IkSolution>,
    /// Descents run (the seed and the restarts).
    pub attempts: u32,
    /// Converged descents whose configuration the checker rejected.
    pub rejected_invalid: u32,
    /// Descent iterations in all.
    pub iterations: u64,
    /// Wall time (s).
    pub time_s: f64,
    /// `true` when the time budget ended the search.
    pub timed_out: bool,
}

/// An IK solver for one robot: scratch buffers per target link, reused
/// across calls (no allocation inside a descent).
#[derive(Debug, Clone)]
pub struct IkSolver<'r> {
    robot: &'r Robot,
    space: JointSpace,
    local: Option<(usize, Local)>,
    q: Vec<f64>,
}

fn bad(what: &str, value: impl ToString, reason: impl Into<String>) -> Error {
    Error::InvalidArgument {
        what: what.into(),
        value: value.to_string(),
        reason: reason.into(),
    }
}

fn check_positive(what: &str, v: f64) -> Result<()> {
    Error::positive(what, v, "").map(|_| ())
}

impl<'r> IkSolver<'r> {
    /// A solver for `robot`'s planning joints.
    pub fn new(robot: &'r Robot) -> IkSolver<'r> {
        IkSolver {
            robot,
            space: JointSpace::of_robot(robot),
            local: None,
            q: vec![0.0; robot.dof()],
        }
    }

    /// One solution (the first found), or none within the budget.
    pub fn solve(
        &mut self,
        target: &IkTarget,
        settings: &IkSettings,
        seed: Option<&[f64]>,
        checker: Option<&dyn StateChecker>,
    ) -> Result<IkReport> {
        self.solve_many(target, settings, seed, checker, 1)
    }

    fn validate(
        &self,
        target: &IkTarget,
        settings: &IkSettings,
        seed: Option<&[f64]>,
    ) -> Result<()> {
        let robot = self.robot;
        if target.link >= robot.links.len() {
            return Err(bad(
                "IK target link",
                target.link,
                format!("robot '{}' has {} links", robot.name(), robot.links.len()),
            ));
        }
        let t = &target.pose;
        let finite = t.translation.vector.iter().all(|v| v.is_finite())
            && t.rotation.coords.iter().all(|v| v.is_finite());
        if !finite {
            return Err(bad(
                "IK target pose",
                format!("{t:?}"),
                "position and orientation must be finite",
            ));
        }
        check_positive("IK position tolerance", settings.position_tolerance)?;
        check_positive("IK orientation tolerance", settings.orientation_tolerance)?;
        check_positive("IK orientation weight", settings.orientation_weight)?;
        check_positive("IK distinct-solution distance", settings.distinct)?;
        if !(settings.nullspace_gain.is_finite() && settings.nullspace_gain >= 0.0) {
            return Err(bad(
                "IK nullspace gain",
                settings.nullspace_gain,
                "must be a finite number ≥ 0",
            ));
        }
        if settings.max_iterations == 0 {
            return Err(bad("IK iterations per descent", 0, "must be at least 1"));
        }
        for (what, q) in [
            ("IK seed", seed),
            ("IK preferred configuration", settings.preferred.as_deref()),
        ] {
            if let Some(q) = q {
                robot
                    .check_configuration(q)
                    .map_err(|e| bad(what, format!("{q:?}"), e.to_string()))?;
            }
        }
        Ok(())
    }

    /// Up to `k` distinct valid solutions within the budget.
    pub fn solve_many(
        &mut self,
        target: &IkTarget,
        settings: &IkSettings,
        seed: Option<&[f64]>,
        checker: Option<&dyn StateChecker>,
        k: usize,
    ) -> Result<IkReport> {
        let clock = Instant::now();
        self.validate(target, settings, seed)?;
        let robot = self.robot;
        let mut local = match self.local.take() {
            Some((l, local)) if l == target.link => local,
            _ => Local::new(robot, target.link),
        };
        if !local.moves_link() {
            return Err(bad(
                "IK target link",
                &robot.links[target.link].name,
                format!("no planning joint of robot '{}' moves it", robot.name()),
            ));
        }
        let task = Task {
            target: target.pose,
            link: target.link,
            orientation: target.orientation,
            position_tolerance: settings.position_tolerance,
            orientation_tolerance: settings.orientation_tolerance,
            orientation_weight: settings.orientation_weight,
            max_iterations: settings.max_iterations,
            nullspace_gain: settings.nullspace_gain,
        };
        let deadline = clock.checked_add(settings.time_limit);
        let preferred = settings.preferred.as_deref();
        let first = seed.or(preferred);
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(crate::util::splitmix64(
            settings.seed ^ 0x1c_5eed,
        ));
        let mut report = IkReport::default();
        while report.solutions.len() < k {
            if settings.max_attempts.is_some_and(|m| report.attempts >= m) {
                break;
            }
            if report.attempts > 0 && deadline.is_some_and(|d| Instant::now() >= d) {
                report.timed_out = true;
                break;
            }
            match (report.attempts, first) {
                (0, Some(s)) => self.q.copy_from_slice(s),
                _ => self.space.sample(&mut rng, &mut self.q),
            }
            // A seed outside the limits starts from its clamped image.
            for (i, v) in self.q.iter_mut().enumerate() {
                if !local.unbounded[i] {
                    let (lo, hi) = local.bounds[i];
                    *v = v.clamp(lo, hi);
                }
            }
            report.attempts += 1;
            let (how, it, ep, eo) = local.descend(robot, &task, &mut self.q, preferred, deadline);
            report.iterations += it as u64;
            if how != Descent::Converged {
                continue;
            }
            for (i, v) in self.q.iter_mut().enumerate() {
                if local.unbounded[i] {
                    *v = wrap_angle(*v);
                }
            }
            if checker.is_some_and(|c| !c.is_valid(&self.q)) {
                report.rejected_invalid += 1;
                continue;
            }
            let distinct = report.solutions.iter().all(|s| {
                s.q.iter()
                    .zip(&self.q)
                    .any(|(a, b)| (a - b).abs() > settings.distinct)
            });
            if distinct {
                report.solutions.push(IkSolution {
                    q: self.q.clone(),
                    position_error: ep,
                    orientation_error: eo,
                });
            }
        }
        if report.solutions.len() < k && deadline.is_some_and(|d| Instant::now() >= d) {
            report.timed_out = true;
        }
        self.local = Some((target.link, local));
        report.time_s = clock.elapsed().as_secs_f64();
        Ok(report)
    }
}

/// `v` wrapped into `[−π, π]`.
fn wrap_angle(v: f64) -> f64 {
    use std::f64::consts::PI;
    let w = (v + PI).rem_euclid(2.0 * PI) - PI;
    if w < -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

/// The error of `link`'s pose at `q` against `target`: (distance m, angle rad;
/// angle 0 for position targets). For checking solutions (allocates).
pub fn target_error(robot: &Robot, target: &IkTarget, q: &[f64]) -> Result<(f64, f64)> {
    let pose = robot.link_pose(q, target.link)?;
    let (dp, dr) = local::pose_error(&target.pose, &pose);
    Ok((dp.norm(), if target.orientation { dr.norm() } else { 0.0 }))
}
