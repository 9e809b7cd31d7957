//! Running a suite: expand it into cases and jobs, pick a shard, run every
//! job, hand each record to the caller as it completes.
//!
//! Jobs are numbered case × planner × run in suite order; `--shard I/N`
//! keeps the jobs whose number is `I − 1` modulo `N`, so the shards of one
//! suite are disjoint, together make the whole, and do not depend on the
//! machine or thread count. Each run plans with `suite.seed + run`.
//!
//! Concurrency: with `threads = T`, `T` runs of single-threaded planners go
//! at once, each inside its own one-thread rayon pool (so a planner with an
//! internal `par_iter`, such as PRM's roadmap construction, stays on its
//! run's thread); parallel planners (`parallel-rrt-connect`) then run one at
//! a time on a `T`-thread pool. Records say which (`planner_threads`,
//! `concurrent_runs`). A run's result depends on its seed, not on `T`
//! (timings aside).
//!
//! A run counts as a success only when its final path starts at the start,
//! ends at the goal, keeps every waypoint within the joint limits and every
//! segment is certified collision-free for the sphere model (continuous
//! check: [`crate::collision::CollisionChecker::certify_motion32`]); records
//! say so (`"certified": "spheres"`).

use std::path::{Path, PathBuf};
#[cfg(feature = "parallel")]
use std::sync::atomic::AtomicUsize;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use crate::bench::record::{Machine, Record};
use crate::bench::suite::{check_planner, Suite};
use crate::collision::CollisionChecker;
use crate::error::{Error, Result, ResultExt};
use crate::path::{certified_checker, first_invalid_segment, path_length, postprocess};
use crate::planners::{planner_by_name, Problem, Stop};
use crate::scene::{Scene, Setup, SetupOptions};

/// Shortcut attempts of the simplification step.
pub const SHORTCUT_ATTEMPTS: usize = 100;

/// How to run a suite (the command line's overrides).
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Runs per (query, planner), replacing the suite's.
    pub runs: Option<usize>,
    /// Runs at once / threads of parallel planners (default: all cores).
    pub threads: Option<usize>,
    /// `(i, n)`: run only shard `i` of `n` (1-based).
    pub shard: Option<(usize, usize)>,
    /// Planners, replacing the suite's list.
    pub planners: Vec<String>,
    /// Data folder replacing every `[[moveit]]` entry's `data`.
    pub data: Option<PathBuf>,
    /// Planning group replacing every entry's (`--group`).
    pub group: Option<String>,
}

/// One robot + scene + query, ready to plan.
#[derive(Debug, Clone)]
pub struct Case {
    /// The checker (robot, spheres, world, ACM).
    pub checker: Arc<CollisionChecker>,
    /// Robot name.
    pub robot: String,
    /// Scene label.
    pub scene: String,
    /// Set label.
    pub set: String,
    /// Query name.
    pub query: String,
    /// Start.
    pub start: Vec<f64>,
    /// Goal.
    pub goal: Vec<f64>,
}

/// One run: a case, a planner, a run index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Job {
    /// Number in suite order (before sharding).
    pub index: usize,
    /// Index into [`Prepared::cases`].
    pub case: usize,
    /// Index into [`Prepared::planners`].
    pub planner: usize,
    /// Run index (seed = suite seed + run).
    pub run: usize,
}

/// A suite expanded and checked: every file read, every planner known.
#[derive(Debug)]
pub struct Prepared {
    /// The suite.
    pub suite: Suite,
    /// Cases in suite order.
    pub cases: Vec<Case>,
    /// Planner names.
    pub planners: Vec<String>,
    /// Runs per (case, planner).
    pub runs: usize,
    /// The jobs of the selected shard, in suite order.
    pub jobs: Vec<Job>,
    /// Jobs of the whole suite (all shards).
    pub total_jobs: usize,
    /// This machine and build, copied into every record.
    pub machine: Machine,
}

/// Parses `I/N` (1 ≤ I ≤ N).
pub fn parse_shard(s: &str) -> Result<(usize, usize)> {
    let bad = || Error::InvalidArgument {
        what: "--shard".into(),
        value: s.into(),
        reason: "expected I/N with 1 <= I <= N, e.g. 1/2".into(),
    };
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if i == 0 || n == 0 || i > n {
        return Err(bad());
    }
    Ok((i, n))
}

/// The most runs (cases × planners × runs, all shards together) a suite
/// may ask for: the job list is built in memory, and a run of this many
/// jobs would take weeks anyway.
pub const MAX_JOBS: usize = 1_000_000;

/// The most threads per core `--threads` may ask for ([`max_threads`]).
pub const THREADS_PER_CORE: usize = 4;

/// The most threads `--threads` may ask for: [`THREADS_PER_CORE`] × the
/// hardware threads of this machine.
pub fn max_threads() -> usize {
    THREADS_PER_CORE
        * std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
}

/// Where `runs` comes from, for messages: `--runs`, or the suite's `runs`.
fn runs_error(suite: &Suite, opts: &RunOptions, runs: usize, reason: String) -> Error {
    if opts.runs.is_some() {
        Error::InvalidArgument {
            what: "--runs".into(),
            value: runs.to_string(),
            reason,
        }
    } else {
        Error::Format {
            file: suite.file.display().to_string(),
            message: format!("runs = {runs}: {reason}"),
        }
    }
}

/// The checks of [`prepare`] that need no file: planners known, runs and
/// threads in range, the shard well-formed, and runs × planners within
/// [`MAX_JOBS`]. The command line calls it before anything else.
pub fn check_options(suite: &Suite, opts: &RunOptions) -> Result<()> {
    let planners = if opts.planners.is_empty() {
        &suite.planners
    } else {
        &opts.planners
    };
    for p in planners {
        check_planner(p)?;
    }
    let runs = opts.runs.unwrap_or(suite.runs);
    if runs == 0 {
        return Err(runs_error(suite, opts, runs, "must be at least 1".into()));
    }
    if let Some(t) = opts.threads {
        let cap = max_threads();
        if t == 0 || t > cap {
            return Err(Error::InvalidArgument {
                what: "--threads".into(),
                value: t.to_string(),
                reason: format!(
                    "must be 1 to {cap}: {THREADS_PER_CORE} per hardware thread, {} here",
                    cap / THREADS_PER_CORE
                ),
            });
        }
    }
    if let Some((i, n)) = opts.shard {
        if i == 0 || i > n {
            return Err(Error::InvalidArgument {
                what: "--shard".into(),
                value: format!("{i}/{n}"),
                reason: "expected 1 <= I <= N".into(),
            });
        }
    }
    // Every suite has at least one case: checked again with the real count.
    if runs.saturating_mul(planners.len()) > MAX_JOBS {
        return Err(runs_error(
            suite,
            opts,
            runs,
            format!(
                "{runs} runs x {} planners is more than the cap of {MAX_JOBS} runs in all",
                planners.len()
            ),
        ));
    }
    Ok(())
}

/// Loads every robot, scene and query of `suite` and lists the jobs: every
/// bad file, planner or option is reported here, before anything runs.
pub fn prepare(suite: Suite, opts: &RunOptions) -> Result<Prepared> {
    check_options(&suite, opts)?;
    let planners = if opts.planners.is_empty() {
        suite.planners.clone()
    } else {
        opts.planners.clone()
    };
    let runs = opts.runs.unwrap_or(suite.runs);
    let mut cases = Vec::new();
    for e in &suite.scenes {
        let file = suite.resolve(&e.file);
        let setup = Setup::load(
            &file,
            &SetupOptions {
                group: opts.group.clone(),
                ..Default::default()
            },
        )?;
        let stem = stem(&file);
        let queries: Vec<_> = if e.queries.is_empty() {
            setup.scene.queries.clone()
        } else {
            e.queries
                .iter()
                .map(|q| setup.scene.query(Some(q)).cloned())
                .collect::<Result<_>>()?
        };
        if queries.is_empty() {
            return Err(Error::Format {
                file: file.display().to_string(),
                message: "the scene has no queries to benchmark".into(),
            });
        }
        for q in queries {
            // Checked here, before any run: a query of the wrong length or
            // with NaN is an error naming the scene and the query.
            for (which, v) in [("start", &q.start), ("goal", &q.goal)] {
                setup
                    .robot
                    .check_configuration(v)
                    .context(|| format!("{}: query '{}' {which}", file.display(), q.name))?;
            }
            cases.push(Case {
                checker: setup.checker.clone(),
                robot: setup.robot.name().to_string(),
                scene: stem.clone(),
                set: stem.clone(),
                query: q.name,
                start: q.start,
                goal: q.goal,
            });
        }
    }
    for e in &suite.arms {
        let file = suite.resolve(&e.scene);
        let scene = Scene::load(&file)?;
        let stem = stem(&file);
        for r in &e.robots {
            let setup = Setup::new(
                scene.clone(),
                &SetupOptions {
                    robot: Some(suite.resolve(&r.urdf)),
                    spheres: r.spheres.as_ref().map(|s| suite.resolve(s)),
                    srdf: r.srdf.as_ref().map(|s| suite.resolve(s)),
                    group: opts.group.clone().or(r.group.clone()),
                    ..Default::default()
                },
            )?;
            for q in &e.queries {
                let mut ends = Vec::with_capacity(2);
                for (which, spec) in [("start", &q.start), ("goal", &q.goal)] {
                    ends.push(spec.resolve(&setup.robot).map_err(|n| Error::Format {
                        file: suite.file.display().to_string(),
                        message: format!(
                            "query '{}' {which} has {n} values but robot {} has {} joints",
                            q.name,
                            setup.robot.name(),
                            setup.robot.dof()
                        ),
                    })?);
                }
                let goal = ends.pop().unwrap_or_default();
                let start = ends.pop().unwrap_or_default();
                cases.push(Case {
                    checker: setup.checker.clone(),
                    robot: setup.robot.name().to_string(),
                    scene: stem.clone(),
                    set: stem.clone(),
                    query: q.name.clone(),
                    start,
                    goal,
                });
            }
        }
    }
    for e in &suite.moveit {
        let data = match &opts.data {
            Some(d) => d.clone(),
            None => suite.resolve(&e.data),
        };
        if !data.is_dir() {
            return Err(Error::InvalidArgument {
                what: "data folder".into(),
                value: data.display().to_string(),
                reason: format!(
                    "does not exist (suite {}: give the MotionBenchMaker folder with --data DIR)",
                    suite.file.display()
                ),
            });
        }
        let setup_opts = SetupOptions {
            robot: Some(data.join(&e.robot)),
            srdf: e.srdf.as_ref().map(|s| data.join(s)),
            spheres: e.spheres.as_ref().map(|s| data.join(s)),
            group: opts.group.clone().or(e.group.clone()),
            ..Default::default()
        };
        for set in &e.sets {
            let dir = data.join("problems").join(format!("{set}_{}", e.suffix));
            for (scene_file, request) in moveit_pairs(&dir)? {
                let opts = SetupOptions {
                    request: Some(request.clone()),
                    ..setup_opts.clone()
                };
                let setup = Setup::load(&scene_file, &opts)?;
                let req = setup
                    .request
                    .clone()
                    .ok_or_else(|| Error::InvalidArgument {
                        what: "request".into(),
                        value: request.display().to_string(),
                        reason: "was not read".into(),
                    })?;
                cases.push(Case {
                    checker: setup.checker.clone(),
                    robot: setup.robot.name().to_string(),
                    scene: format!("{set}/{}", stem(&scene_file)),
                    set: set.clone(),
                    query: stem(&request),
                    start: req.query.start,
                    goal: req.query.goal,
                });
            }
        }
    }
    // Jobs are numbered (case × planners + planner) × runs + run; a shard
    // I/N keeps the numbers ≡ I − 1 (mod N), listed without walking the rest.
    let total_jobs = cases
        .len()
        .checked_mul(planners.len())
        .and_then(|n| n.checked_mul(runs))
        .filter(|&n| n <= MAX_JOBS)
        .ok_or_else(|| {
            runs_error(
                &suite,
                opts,
                runs,
                format!(
                    "{} cases x {} planners x {runs} runs is more than the cap of {MAX_JOBS} runs",
                    cases.len(),
                    planners.len()
                ),
            )
        })?;
    let (first, step) = opts.shard.map_or((0, 1), |(i, n)| (i - 1, n));
    if first >= total_jobs && total_jobs > 0 {
        return Err(Error::InvalidArgument {
            what: "--shard".into(),
            value: opts
                .shard
                .map(|(i, n)| format!("{i}/{n}"))
                .unwrap_or_default(),
            reason: format!("the suite has only {total_jobs} runs, so this shard has none"),
        });
    }
    let jobs: Vec<Job> = (first..total_jobs)
        .step_by(step)
        .map(|index| Job {
            index,
            case: index / (planners.len() * runs),
            planner: (index / runs) % planners.len(),
            run: index % runs,
        })
        .collect();
    Ok(Prepared {
        suite,
        cases,
        planners,
        runs,
        jobs,
        total_jobs,
        machine: Machine::current(),
    })
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// `sceneNNNN.yaml` / `requestNNNN.yaml` pairs of a MoveIt problem folder,
/// in name order; a scene without its request is an error.
fn moveit_pairs(dir: &Path) -> Result<Vec<(PathBuf, PathBuf)>> {
    let entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    let mut scenes: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("scene") && n.ends_with(".yaml"))
        })
        .collect();
    scenes.sort();
    if scenes.is_empty() {
        return Err(Error::InvalidArgument {
            what: "problem folder".into(),
            value: dir.display().to_string(),
            reason: "holds no sceneNNNN.yaml files".into(),
        });
    }
    scenes
        .into_iter()
        .map(|s| {
            let name = s
                .file_name()
                .and_then(|n| n.to_str())
                .unwrap_or_default()
                .replacen("scene", "request", 1);
            let r = s.with_file_name(name);
            if r.is_file() {
                Ok((s, r))
            } else {
                Err(Error::InvalidArgument {
                    what: "request file".into(),
                    value: r.display().to_string(),
                    reason: format!("missing beside {}", s.display()),
                })
            }
        })
        .collect()
}

impl Prepared {
    /// Runs one job to its record (never fails: failures are records).
    pub fn run_job(&self, job: &Job, planner_threads: usize, concurrent_runs: usize) -> Record {
        let case = &self.cases[job.case];
        let name = &self.planners[job.planner];
        let seed = self.suite.seed + job.run as u64;
        let limit = self.suite.time_limit;
        let mut rec = Record {
            suite: self.suite.name.clone(),
            robot: case.robot.clone(),
            dof: case.start.len(),
            arms: case.checker.robot().tips().len().max(1),
            scene: case.scene.clone(),
            query: case.query.clone(),
            set: case.set.clone(),
            planner: name.clone(),
            seed,
            run: job.run,
            success: false,
            time_s: 0.0,
            simplify_s: 0.0,
            time_limit_s: limit,
            path_length: None,
            path_length_raw: None,
            path_waypoints: None,
            validity_checks: 0,
            motion_checks: 0,
            nodes: 0,
            iterations: 0,
            termination: "error".into(),
            failure: None,
            certified: "none".into(),
            planner_threads,
            concurrent_runs,
            machine: self.machine.clone(),
        };
        let problem = Problem::new(case.checker.clone(), case.start.clone(), case.goal.clone());
        if let Err(e) = problem.validate() {
            rec.termination = "invalid_problem".into();
            rec.failure = Some(e.to_string());
            return rec;
        }
        let planner = match planner_by_name(name, seed) {
            Ok(p) => p,
            Err(e) => {
                rec.failure = Some(e.to_string());
                return rec;
            }
        };
        let mut stop = Stop::after(Duration::from_secs_f64(limit));
        if let Some(n) = self.suite.iteration_cap(name) {
            stop = stop.with_iterations(n);
        }
        let sol = match planner.solve(&problem, &stop) {
            Ok(s) => s,
            Err(e) => {
                rec.failure = Some(e.to_string());
                return rec;
            }
        };
        rec.time_s = sol.stats.time_s;
        rec.validity_checks = sol.stats.validity_checks;
        rec.motion_checks = sol.stats.motion_checks;
        rec.nodes = sol.stats.nodes;
        rec.iterations = sol.stats.iterations;
        rec.termination = sol.termination.as_str().into();
        let Some(raw) = sol.path else {
            rec.failure = Some(format!("no path ({})", rec.termination));
            return rec;
        };
        rec.path_length_raw = Some(path_length(&problem.space, &raw));
        // Output paths are repaired and revalidated with certified edges.
        let dense = Arc::new(certified_checker(&case.checker));
        let t = std::time::Instant::now();
        let path = if self.suite.simplify {
            postprocess(
                &case.checker,
                &dense,
                &problem.space,
                &raw,
                SHORTCUT_ATTEMPTS,
                seed,
                &Stop::after(Duration::from_secs_f64(limit)),
            )
        } else {
            Ok(raw)
        };
        rec.simplify_s = t.elapsed().as_secs_f64();
        let path = match path {
            Ok(p) => p,
            Err(seg) => {
                rec.failure = Some(format!(
                    "segment {seg} is not certified collision-free and could not be repaired"
                ));
                return rec;
            }
        };
        if let Some(why) = revalidate(&problem, &dense, &path) {
            rec.failure = Some(why);
            return rec;
        }
        rec.success = true;
        rec.certified = "spheres".into();
        rec.path_length = Some(path_length(&problem.space, &path));
        rec.path_waypoints = Some(path.len());
        rec
    }

    /// Runs the jobs, calling `sink` with each record as it completes (from
    /// worker threads, one at a time). The first error `sink` returns stops
    /// the remaining jobs and is returned.
    pub fn run<F>(&self, threads: usize, sink: F) -> Result<()>
    where
        F: FnMut(Record) -> Result<()> + Send,
    {
        #[cfg(feature = "parallel")]
        let threads = threads.max(1);
        #[cfg(not(feature = "parallel"))]
        let _ = threads;
        let sink = Mutex::new(sink);
        let failed: Mutex<Option<Error>> = Mutex::new(None);
        let stop = AtomicBool::new(false);
        let deliver = |rec: Record| {
            if stop.load(Ordering::Relaxed) {
                return;
            }
            let mut s = sink.lock().unwrap_or_else(|p| p.into_inner());
            if let Err(e) = (*s)(rec) {
                stop.store(true, Ordering::Relaxed);
                failed
                    .lock()
                    .unwrap_or_else(|p| p.into_inner())
                    .get_or_insert(e);
            }
        };
        // Planners that use the whole pool themselves (`Planner::is_parallel`).
        let pooled: Vec<bool> = self
            .planners
            .iter()
            .map(|name| planner_by_name(name, 0).is_ok_and(|p| p.is_parallel()))
            .collect();
        let (parallel, serial): (Vec<Job>, Vec<Job>) =
            self.jobs.iter().partition(|j| pooled[j.planner]);
        #[cfg(feature = "parallel")]
        {
            self.run_serial(&serial, threads, &stop, &deliver)?;
            self.run_parallel(&parallel, threads, &stop, &deliver)?;
        }
        #[cfg(not(feature = "parallel"))]
        {
            self.run_in_order(&serial, &stop, &deliver);
            self.run_in_order(&parallel, &stop, &deliver);
        }
        match failed.into_inner().unwrap_or_else(|p| p.into_inner()) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    #[cfg(feature = "parallel")]
    fn run_serial(
        &self,
        jobs: &[Job],
        threads: usize,
        stop: &AtomicBool,
        deliver: &(dyn Fn(Record) + Sync),
    ) -> Result<()> {
        let workers = threads.min(jobs.len()).max(1);
        let pools = (0..workers)
            .map(|_| rayon::ThreadPoolBuilder::new().num_threads(1).build())
            .collect::<std::result::Result<Vec<_>, _>>()
            .map_err(pool_error)?;
        let next = AtomicUsize::new(0);
        std::thread::scope(|s| {
            for pool in &pools {
                s.spawn(|| loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    if k >= jobs.len() || stop.load(Ordering::Relaxed) {
                        break;
                    }
                    let rec = pool.install(|| self.run_job(&jobs[k], 1, workers));
                    deliver(rec);
                });
            }
        });
        Ok(())
    }

    /// Without rayon: every job on this thread, in order.
    #[cfg(not(feature = "parallel"))]
    fn run_in_order(&self, jobs: &[Job], stop: &AtomicBool, deliver: &(dyn Fn(Record) + Sync)) {
        for j in jobs {
            if stop.load(Ordering::Relaxed) {
                break;
            }
            deliver(self.run_job(j, 1, 1));
        }
    }

    #[cfg(feature = "parallel")]
    fn run_parallel(
        &self,
        jobs: &[Job],
        threads: usize,
        stop: &AtomicBool,
        deliver: &(dyn Fn(Record) + Sync),
    ) -> Result<()> {
        if jobs.is_empty() {
            return Ok(());
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(pool_error)?;
        for j in jobs {
            if stop.load(Ordering::Relaxed) {
                break;
            }
            deliver(pool.install(|| self.run_job(j, threads, 1)));
        }
        Ok(())
    }
}

#[cfg(feature = "parallel")]
fn pool_error(e: rayon::ThreadPoolBuildError) -> Error {
    Error::InvalidArgument {
        what: "--threads".into(),
        value: String::new(),
        reason: format!("cannot start the thread pool: {e}"),
    }
}

/// Why `path` is not a valid answer to `problem` under `dense`, if it is
/// not: it must start at the start and end at the goal (within 1e-9), keep
/// every waypoint within the joint limits, and pass `dense`'s edge checks.
pub fn revalidate(
    problem: &Problem,
    dense: &CollisionChecker,
    path: &[Vec<f64>],
) -> Option<String> {
    let (Some(first), Some(last)) = (path.first(), path.last()) else {
        return Some("empty path".into());
    };
    let off = |a: &[f64], b: &[f64]| a.iter().zip(b).any(|(x, y)| (x - y).abs() > 1e-9);
    if off(first, &problem.start) || off(last, &problem.goal) {
        return Some("the path does not join start and goal".into());
    }
    for (i, q) in path.iter().enumerate() {
        match dense.limit_violations(q) {
            Ok(v) if v.is_empty() => {}
            Ok(v) => {
                let (joint, value, lo, hi) = &v[0];
                return Some(format!(
                    "waypoint {i}: {joint} = {value} outside [{lo}, {hi}]"
                ));
            }
            Err(e) => return Some(format!("waypoint {i}: {e}")),
        }
    }
    first_invalid_segment(dense, path)
        .map(|seg| format!("segment {seg} is not certified collision-free (continuous check)"))
}
