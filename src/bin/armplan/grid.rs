//! `armplan grid` — plan on a 2D occupancy grid, or run a Moving AI
//! scenario file.
//!
//! * `armplan grid MAP --start X,Y --goal X,Y [--algo …] [--connectivity 4|8]
//!   [--inflate METRES] [--world] [--out path.json] [--png path.png]
//!   [--rrd FILE | --spawn] [--block X,Y …]`
//! * `armplan grid --scen FILE.scen [--map FILE.map] [--algo …]`
//!
//! With `--algo dstar-lite` and `--block`, the base walks its plan one cell
//! per step; the `--block` cells, free in the map, turn out to be occupied
//! when the base comes within 2 cells of them, and D* Lite repairs the plan
//! (each step recorded on the `replan_step` timeline with `--rrd`).
//!
//! Start and goal are cells `x,y` (column, row from the top) unless `--world`
//! is given, in which case they are world metres using the map's resolution
//! and origin (ROS convention).

use std::path::{Path, PathBuf};
use std::time::Instant;

use armplan::grid::movingai::{evaluate_file, Evaluation};
use armplan::grid::{
    potential_field, reaction_diffusion, Cell, CellState, Connectivity, DStarLite, Escape,
    GridAlgorithm, GridPath, GridSearch, GridSettings, LocalRun, LocalSettings, NavigationFunction,
    OccupancyGrid, Outcome, RdSettings,
};
use armplan::{Error, Result};

/// `--algo`: the names of [`GridAlgorithm`], each with its one-line help.
fn algo_parser() -> impl clap::builder::TypedValueParser<Value = GridAlgorithm> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    PossibleValuesParser::new(
        GridAlgorithm::ALL.map(|a| PossibleValue::new(a.name()).help(a.description())),
    )
    .try_map(|name| GridAlgorithm::from_name(&name))
}

/// Arguments of `armplan grid`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The map: `.yaml` (ROS map_server), `.map` (Moving AI), `.pgm`/`.png`, or ASCII.
    map_file: Option<PathBuf>,
    /// Start `X,Y`: a cell (column,row), or metres with --world.
    #[arg(long, allow_hyphen_values = true)]
    start: Option<String>,
    /// Goal `X,Y`: a cell (column,row), or metres with --world.
    #[arg(long, allow_hyphen_values = true)]
    goal: Option<String>,
    /// Planner.
    #[arg(long, value_parser = algo_parser(), default_value = "astar")]
    algo: GridAlgorithm,
    /// 4 or 8.
    #[arg(long, default_value_t = 8)]
    connectivity: u8,
    /// Let diagonal moves pass one blocked orthogonal neighbour.
    #[arg(long)]
    corner_cutting: bool,
    /// Heuristic weight of A* (weighted A* when > 1).
    #[arg(long, default_value_t = 1.0)]
    weight: f64,
    /// Inflate obstacles by this robot radius, in metres.
    #[arg(long)]
    inflate: Option<f64>,
    /// Read --start/--goal as world metres instead of cells.
    #[arg(long)]
    world: bool,
    /// Write the path (cells and world points) as JSON.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Draw the map, the explored cells (or the field / wave of potential, nav
    /// and rd), hit and leave points, earlier trials and the path into a PNG.
    #[arg(long)]
    png: Option<PathBuf>,
    /// Run every row of a Moving AI `.scen` file instead.
    #[arg(long, conflicts_with_all = ["start", "goal"])]
    scen: Option<PathBuf>,
    /// The `.map` of --scen (default: the scen's map name, looked up next to the scen).
    #[arg(long)]
    map: Option<PathBuf>,
    /// With `--algo dstar-lite`: a cell `X,Y` (column,row) that is free in the map
    /// but found occupied when the base comes near; repeat for more.
    #[arg(long, value_name = "X,Y", requires = "start")]
    block: Vec<String>,
    /// Real-time search (`lrta`, `rtaa`): states expanded per lookahead search.
    #[arg(long, default_value_t = 1)]
    lookahead: usize,
    /// Real-time search: trials from the start, keeping what was learned.
    #[arg(long, default_value_t = 1)]
    trials: usize,
    /// Sensor-based planners: range of the simulated range sensor, in cells.
    #[arg(long, default_value_t = 5.0)]
    sensor_range: f64,
    /// Sensor-based planners: angle between the sensor's rays, in degrees.
    #[arg(long, default_value_t = 5.0)]
    sensor_resolution: f64,
    /// Potential field: repulsive gain η (0: attraction only).
    #[arg(long, default_value_t = 20.0)]
    repulsive_gain: f64,
    /// Potential field: influence distance Q* of the repulsion, in cells.
    #[arg(long, default_value_t = 3.0)]
    influence: f64,
    /// Potential field at a local minimum: `none` (stop and report it),
    /// `walk` (random walks, then descend again) or `nav` (finish on the
    /// navigation function).
    #[arg(long, default_value = "none", value_parser = ["none", "walk", "nav"])]
    escape: String,
    /// `--escape walk`: moves per random walk.
    #[arg(long, default_value_t = 20)]
    walk_steps: usize,
    /// `--escape walk`: random walks per run.
    #[arg(long, default_value_t = 50)]
    walk_tries: usize,
    /// `--escape walk`: seed of the walks.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Real-time search on an unknown map: the robot sees the cells within
    /// this many cells (at least 1.5) of where it has been and assumes the
    /// rest free.
    #[arg(long)]
    reveal: Option<f64>,
    #[command(flatten)]
    viz: crate::viz_args::VizArgs,
}

pub fn run(a: Args) -> Result<()> {
    a.viz.check_available()?;
    let settings = settings(&a)?;
    if let Some(scen) = &a.scen {
        let map = a.map.as_deref().or(a.map_file.as_deref());
        return print_evaluation(&evaluate_file(scen, map, a.algo, &settings)?, a.algo);
    }
    // Every argument is checked before the search: the outputs, --block's
    // planner, then (with the map) the cells.
    if let Some(out) = &a.out {
        armplan::util::check_output_path(out)?;
    }
    if let Some(png) = &a.png {
        check_png_path(png)?;
    }
    if !a.block.is_empty() && a.algo != GridAlgorithm::DstarLite {
        return Err(Error::InvalidArgument {
            what: "--block".into(),
            value: a.block.join(" "),
            reason: "replanning needs --algo dstar-lite".into(),
        });
    }
    let map_file = a.map_file.as_ref().ok_or_else(|| missing("MAP"))?;
    let mut grid = OccupancyGrid::from_file(map_file)?;
    if let Some(r) = a.inflate {
        grid = grid.inflate(r)?;
    }
    let endpoint = |arg: Option<&str>, what: &'static str| {
        parse_point(arg.ok_or_else(|| missing(what))?, what, &grid, a.world)
    };
    let start = endpoint(a.start.as_deref(), "--start")?;
    let goal = endpoint(a.goal.as_deref(), "--goal")?;
    let blocks = a
        .block
        .iter()
        .map(|b| parse_point(b, "--block", &grid, false))
        .collect::<Result<Vec<Cell>>>()?;
    if a.algo.is_local() {
        return run_local(&a, &grid, start, goal, &settings);
    }
    let t0 = Instant::now();
    let mut explored = vec![false; grid.width() * grid.height()];
    let mut extras = Extras::default();
    let path = if a.algo == GridAlgorithm::Rd {
        // As GridAlgorithm::run does it, keeping the arrival times to draw.
        let r = reaction_diffusion(&grid, start, goal, &settings, &RdSettings::default())?;
        for (e, t) in explored.iter_mut().zip(&r.arrival) {
            *e = t.is_finite();
        }
        extras.field = Some((Field::Wave, r.arrival));
        r.path
    } else {
        a.algo.run(
            &mut GridSearch::new(),
            &grid,
            start,
            goal,
            &settings,
            Some(&mut explored),
        )?
    };
    let dt = t0.elapsed().as_secs_f64();
    println!("length: {}", fmt_len(path.length));
    println!("expansions: {}", path.expansions);
    println!("time: {:.3} ms", dt * 1e3);
    if let Some(out) = &a.out {
        write_json(out, &grid, &path, a.algo, dt)?;
    }
    if let Some(png) = &a.png {
        write_png(png, &grid, &path, &explored, &extras)?;
    }
    let walk = if blocks.is_empty() {
        None
    } else {
        let w = walk_dstar(&grid, start, goal, &settings, &blocks)?;
        println!("replans: {}", w.replans);
        match w.steps.last().and_then(|s| s.path.as_ref()) {
            Some(_) => println!("walked: {} cells to the goal", w.steps.len() - 1),
            None => println!("walked: {} cells, then no path", w.steps.len() - 1),
        }
        Some(w)
    };
    record(&a, &grid, &path, &explored, walk.as_ref(), &extras)
}

/// Which field a drawing or recording shades.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(not(feature = "rerun"), allow(dead_code))] // read by the recording
enum Field {
    Potential,
    Navigation,
    Wave,
}

/// What `--png` and `--rrd` show beside the map and the path: a scalar
/// field over the cells (row-major; infinite where undefined), the Bug
/// family's hit and leave points, where a failed run stopped, the earlier
/// trials of a real-time search.
#[derive(Default)]
struct Extras {
    field: Option<(Field, Vec<f64>)>,
    hits: Vec<Cell>,
    leaves: Vec<Cell>,
    stop: Option<Cell>,
    earlier_trials: Vec<Vec<Cell>>,
    /// The goal, when the path may end elsewhere (a local run).
    goal: Option<Cell>,
}

impl Extras {
    /// From a local run, with the field of `potential` / `nav` when a
    /// drawing or recording wants it.
    fn of_run(
        a: &Args,
        grid: &OccupancyGrid,
        goal: Cell,
        settings: &GridSettings,
        ls: &LocalSettings,
        run: &LocalRun,
    ) -> Result<Extras> {
        let field = match a.algo {
            GridAlgorithm::Potential => Some((Field::Potential, potential_field(grid, goal, ls)?)),
            GridAlgorithm::Nav => Some((
                Field::Navigation,
                NavigationFunction::compute(grid, goal, settings)?
                    .costs()
                    .to_vec(),
            )),
            _ => None,
        };
        let stop = match run.outcome {
            Outcome::Reached => None,
            Outcome::Stuck { at } | Outcome::Unreachable { at } | Outcome::StepLimit { at } => {
                Some(at)
            }
        };
        let n = run.trials.len();
        Ok(Extras {
            field,
            hits: run.hits.clone(),
            leaves: run.leaves.clone(),
            stop,
            goal: Some(goal),
            earlier_trials: run.trials[..n.saturating_sub(1)]
                .iter()
                .map(|t| t.cells.clone())
                .collect(),
        })
    }
}

/// A local planner's report: `result: …` (or one `trial i: …` line per
/// trial), then `length:` / `expansions:` / `time:` when it reached the
/// goal; otherwise `walked:` and a non-zero exit.
fn run_local(
    a: &Args,
    grid: &OccupancyGrid,
    start: Cell,
    goal: Cell,
    settings: &GridSettings,
) -> Result<()> {
    let ls = LocalSettings {
        sensor_range: a.sensor_range,
        sensor_resolution_deg: a.sensor_resolution,
        lookahead: a.lookahead,
        trials: a.trials,
        repulsive_gain: a.repulsive_gain,
        influence: a.influence,
        escape: match a.escape.as_str() {
            "walk" => Escape::RandomWalk {
                steps: a.walk_steps,
                tries: a.walk_tries,
                seed: a.seed,
            },
            "nav" => Escape::Navigation,
            _ => Escape::None,
        },
        reveal: a.reveal,
        ..LocalSettings::default()
    };
    let t0 = Instant::now();
    let run = a.algo.run_local(grid, start, goal, settings, &ls)?;
    let dt = t0.elapsed().as_secs_f64();
    if !run.escapes.is_empty() {
        let at: Vec<String> = run
            .escapes
            .iter()
            .map(|c| format!("{},{}", c.0, c.1))
            .collect();
        println!("escapes: {}", at.join(" "));
    }
    if run.trials.is_empty() {
        println!("result: {}", run.outcome);
    }
    for (i, t) in run.trials.iter().enumerate() {
        println!(
            "trial {}: length {} ({} steps)",
            i + 1,
            fmt_len(t.length),
            t.steps
        );
    }
    let cells = |v: &[Cell]| {
        v.iter()
            .map(|c| format!("{},{}", c.0, c.1))
            .collect::<Vec<_>>()
            .join(" ")
    };
    if !run.hits.is_empty() {
        println!("hits: {}", cells(&run.hits));
        println!("leaves: {}", cells(&run.leaves));
    }
    // The drawing and the recording, after the report's lines.
    let draw = || -> Result<()> {
        if a.png.is_some() || a.viz.wanted() {
            let extras = Extras::of_run(a, grid, goal, settings, &ls, &run)?;
            if let Some(png) = &a.png {
                let explored = vec![false; grid.width() * grid.height()];
                write_png(png, grid, &run.path, &explored, &extras)?;
            }
            record_local(a, grid, goal, &run, &extras)?;
        }
        Ok(())
    };
    if run.outcome != Outcome::Reached {
        println!("walked: {}", fmt_len(run.path.length));
        draw()?;
        return Err(Error::NotReached {
            algorithm: a.algo.name(),
            outcome: run.outcome.to_string(),
        });
    }
    println!("length: {}", fmt_len(run.path.length));
    println!("expansions: {}", run.path.expansions);
    println!("time: {:.3} ms", dt * 1e3);
    if let Some(out) = &a.out {
        write_json(out, grid, &run.path, a.algo, dt)?;
    }
    draw()
}

/// One step of the D* Lite walk: where the base is, its plan, what it sensed.
#[cfg_attr(not(feature = "rerun"), allow(dead_code))] // read by the recording
struct WalkStep {
    at: Cell,
    path: Option<GridPath>,
    changed: Vec<Cell>,
}

/// A D* Lite walk with hidden obstacles.
struct Walk {
    steps: Vec<WalkStep>,
    replans: usize,
}

/// Walks the D* Lite plan one cell per step; `blocks` are revealed within
/// 2 cells (Chebyshev) and the plan repaired. Stops at the goal or when no
/// path is left.
fn walk_dstar(
    grid: &OccupancyGrid,
    start: Cell,
    goal: Cell,
    s: &GridSettings,
    blocks: &[Cell],
) -> Result<Walk> {
    let mut d = DStarLite::new(grid, start, goal, s)?;
    let mut hidden: Vec<Cell> = blocks.to_vec();
    let mut at = start;
    let mut steps = Vec::new();
    let mut replans = 0;
    let mut path = Some(d.plan()?);
    let limit = grid.width() * grid.height();
    loop {
        let near = |c: &Cell| c.0.abs_diff(at.0) <= 2 && c.1.abs_diff(at.1) <= 2;
        let changed: Vec<Cell> = hidden.iter().copied().filter(near).collect();
        hidden.retain(|c| !near(c));
        if !changed.is_empty() {
            let updates: Vec<(Cell, CellState)> =
                changed.iter().map(|&c| (c, CellState::Occupied)).collect();
            d.update_cells(&updates)?;
            replans += 1;
            path = match d.plan() {
                Ok(p) => Some(p),
                Err(Error::NoPath { .. }) => None,
                Err(e) => return Err(e),
            };
        }
        let next = path.as_ref().and_then(|p| p.cells.get(1).copied());
        steps.push(WalkStep {
            at,
            path: path.clone(),
            changed,
        });
        match next {
            Some(n) if at != goal && steps.len() <= limit => {
                at = n;
                d.move_start(at)?;
                path = Some(d.plan()?);
            }
            _ => break,
        }
    }
    Ok(Walk { steps, replans })
}

#[cfg(feature = "rerun")]
fn grid_field(f: Field) -> armplan::viz::GridField {
    match f {
        Field::Potential => armplan::viz::GridField::Potential,
        Field::Navigation => armplan::viz::GridField::Navigation,
        Field::Wave => armplan::viz::GridField::Wave,
    }
}

/// A local planner's recording: the map, its field (potential, nav), the
/// walk with its hit / leave / stop points and the trials.
#[cfg(feature = "rerun")]
fn record_local(
    a: &Args,
    grid: &OccupancyGrid,
    goal: Cell,
    run: &LocalRun,
    extras: &Extras,
) -> Result<()> {
    let Some(rec) = a.viz.open()? else {
        return Ok(());
    };
    rec.log_grid(grid)?;
    if let Some((f, values)) = &extras.field {
        rec.log_grid_field(grid, grid_field(*f), values)?;
    }
    rec.log_local_run(grid, goal, run)?;
    rec.finish()?;
    println!("recording: {}", a.viz.describe());
    Ok(())
}

#[cfg(not(feature = "rerun"))]
fn record_local(_: &Args, _: &OccupancyGrid, _: Cell, _: &LocalRun, _: &Extras) -> Result<()> {
    // check_available() has already refused a recording.
    Ok(())
}

#[cfg(feature = "rerun")]
fn record(
    a: &Args,
    grid: &OccupancyGrid,
    path: &GridPath,
    explored: &[bool],
    walk: Option<&Walk>,
    extras: &Extras,
) -> Result<()> {
    let Some(rec) = a.viz.open()? else {
        return Ok(());
    };
    rec.log_grid(grid)?;
    if let Some((f, values)) = &extras.field {
        rec.log_grid_field(grid, grid_field(*f), values)?;
    }
    rec.log_grid_search(grid, Some(path), explored)?;
    for (k, st) in walk.map_or(&[][..], |w| &w.steps[..]).iter().enumerate() {
        let step = armplan::viz::DStarStep {
            step: k as i64,
            robot: st.at,
            path: st.path.as_ref(),
            changed: &st.changed,
        };
        rec.log_dstar_step(grid, &step)?;
    }
    rec.finish()?;
    println!("recording: {}", a.viz.describe());
    Ok(())
}

#[cfg(not(feature = "rerun"))]
fn record(
    _: &Args,
    _: &OccupancyGrid,
    _: &GridPath,
    _: &[bool],
    _: Option<&Walk>,
    _: &Extras,
) -> Result<()> {
    // check_available() has already refused a recording.
    Ok(())
}

fn missing(what: &str) -> Error {
    Error::InvalidArgument {
        what: what.into(),
        value: String::new(),
        reason: "required (or use --scen)".into(),
    }
}

fn settings(a: &Args) -> Result<GridSettings> {
    let connectivity = match a.connectivity {
        4 => Connectivity::Four,
        8 => Connectivity::Eight,
        c => {
            return Err(Error::InvalidArgument {
                what: "--connectivity".into(),
                value: c.to_string(),
                reason: "must be 4 or 8".into(),
            })
        }
    };
    Ok(GridSettings {
        connectivity,
        corner_cutting: a.corner_cutting,
        weight: a.weight,
        ..GridSettings::default()
    })
}

fn parse_point(s: &str, what: &'static str, grid: &OccupancyGrid, world: bool) -> Result<Cell> {
    let v = crate::parse_list(s, what)?;
    if v.len() != 2 {
        return Err(Error::InvalidArgument {
            what: what.into(),
            value: s.into(),
            reason: "expected X,Y".into(),
        });
    }
    if world {
        return grid
            .world_to_cell(v[0], v[1])
            .ok_or_else(|| Error::InvalidArgument {
                what: what.into(),
                value: s.into(),
                reason: format!(
                    "world point outside the map (resolution {} m, origin {:?})",
                    grid.resolution(),
                    grid.origin()
                ),
            });
    }
    if v.iter().any(|c| c.fract() != 0.0 || !c.is_finite()) {
        return Err(Error::InvalidArgument {
            what: what.into(),
            value: s.into(),
            reason: "cells are whole numbers (use --world for metres)".into(),
        });
    }
    let (x, y) = (v[0] as i64, v[1] as i64);
    grid.check_inside(what.trim_start_matches('-'), x, y)
        .map_err(|e| match e {
            Error::OutOfGrid {
                x,
                y,
                width,
                height,
                ..
            } => Error::OutOfGrid {
                what: match what {
                    "--start" => "start",
                    "--goal" => "goal",
                    _ => "blocked",
                },
                x,
                y,
                width,
                height,
            },
            e => e,
        })?;
    Ok((x as usize, y as usize))
}

/// Lengths: integral values without `.0`, else shortest round-trip.
fn fmt_len(v: f64) -> String {
    format!("{v}")
}

fn write_json(
    out: &Path,
    grid: &OccupancyGrid,
    p: &GridPath,
    algo: GridAlgorithm,
    dt: f64,
) -> Result<()> {
    let cells: Vec<[usize; 2]> = p.cells.iter().map(|&(x, y)| [x, y]).collect();
    let world: Vec<[f64; 2]> = p.world_points(grid).iter().map(|&(x, y)| [x, y]).collect();
    let v = serde_json::json!({
        "algo": format!("{algo:?}"),
        "length_cells": p.length,
        "length_m": p.length * grid.resolution(),
        "expansions": p.expansions,
        "time_s": dt,
        "resolution": grid.resolution(),
        "origin": grid.origin(),
        "cells": cells,
        "world": world,
    });
    let text = serde_json::to_string_pretty(&v).map_err(|e| Error::Format {
        file: out.display().to_string(),
        message: e.to_string(),
    })?;
    armplan::util::write_file(out, text)
}

/// `--png` must be a writable file target ending in `.png` (the only
/// format drawn), checked before the search.
pub(crate) fn check_png_path(out: &Path) -> Result<()> {
    armplan::util::check_output_path(out)?;
    let png = out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !png {
        return Err(Error::InvalidArgument {
            what: "--png".into(),
            value: out.display().to_string(),
            reason: "the image is written as PNG: give a file name ending in .png".into(),
        });
    }
    Ok(())
}

/// A pale colour for a field value scaled to `t` in [0, 1] (a lightened
/// viridis: low dark blue-violet, high yellow), every twentieth of the range
/// banded a little darker so the level sets show.
fn field_colour(t: f64) -> [u8; 3] {
    const STOPS: [[f64; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let t = t.clamp(0.0, 1.0);
    let x = t * (STOPS.len() - 1) as f64;
    let k = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - k as f64;
    let band = if ((t * 20.0).floor() as i64) % 2 == 1 {
        0.9
    } else {
        1.0
    };
    let mut c = [0u8; 3];
    for (i, v) in c.iter_mut().enumerate() {
        let base = STOPS[k][i] + f * (STOPS[k + 1][i] - STOPS[k][i]);
        // Half way to white, so the path and markers stay visible on top.
        *v = ((0.5 * base + 0.5 * 255.0) * band).round() as u8;
    }
    c
}

fn write_png(
    out: &Path,
    grid: &OccupancyGrid,
    p: &GridPath,
    explored: &[bool],
    extras: &Extras,
) -> Result<()> {
    let (w, h) = (grid.width(), grid.height());
    let field = extras.field.as_ref().map(|(_, v)| {
        let (lo, hi) = v
            .iter()
            .filter(|x| x.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                (lo.min(x), hi.max(x))
            });
        (v, lo, if hi > lo { hi - lo } else { 1.0 })
    });
    let scale = (800 / w.max(h)).clamp(1, 16) as u32;
    let mut img = image::RgbImage::new(w as u32 * scale, h as u32 * scale);
    let fill = |x: usize, y: usize, c: [u8; 3], img: &mut image::RgbImage| {
        for dy in 0..scale {
            for dx in 0..scale {
                img.put_pixel(x as u32 * scale + dx, y as u32 * scale + dy, image::Rgb(c));
            }
        }
    };
    for y in 0..h {
        for x in 0..w {
            let shade = field.and_then(|(v, lo, span)| {
                let x = v[y * w + x];
                x.is_finite().then(|| field_colour((x - lo) / span))
            });
            let c = match (grid.state(x, y), shade) {
                (Some(CellState::Free), Some(c)) => c,
                (Some(CellState::Free), None) if explored[y * w + x] => [170, 200, 255],
                (Some(CellState::Free), None) => [255, 255, 255],
                (Some(CellState::Occupied), _) => [0, 0, 0],
                _ => [128, 128, 128],
            };
            fill(x, y, c, &mut img);
        }
    }
    // Segments between consecutive path points (any-angle paths have gaps):
    // earlier trials thin and pale, then the path.
    let polyline = |cells: &[Cell], c: [u8; 3], r: i64, img: &mut image::RgbImage| {
        for wnd in cells.windows(2) {
            let (a, b) = (wnd[0], wnd[1]);
            let n = (a.0.abs_diff(b.0).max(a.1.abs_diff(b.1)) * scale as usize * 2).max(1);
            for k in 0..=n {
                let t = k as f64 / n as f64;
                let x = ((a.0 as f64 + 0.5) + t * (b.0 as f64 - a.0 as f64)) * scale as f64;
                let y = ((a.1 as f64 + 0.5) + t * (b.1 as f64 - a.1 as f64)) * scale as f64;
                let (px, py) = (x as u32, y as u32);
                for oy in -r..=r {
                    for ox in -r..=r {
                        let (qx, qy) = (px as i64 + ox, py as i64 + oy);
                        if qx >= 0
                            && qy >= 0
                            && (qx as u32) < img.width()
                            && (qy as u32) < img.height()
                        {
                            img.put_pixel(qx as u32, qy as u32, image::Rgb(c));
                        }
                    }
                }
            }
        }
    };
    for t in &extras.earlier_trials {
        polyline(t, [250, 175, 110], (scale / 8) as i64, &mut img);
    }
    polyline(&p.cells, [220, 30, 30], (scale / 4).max(1) as i64, &mut img);
    // Markers, at least 6 pixels wide: start (green), goal (blue), hit
    // points (orange), leave points (purple), where a failed run stopped
    // (black); the latter three a little smaller.
    let half = (scale as i64 / 2).max(3);
    let mark = |(x, y): Cell, c: [u8; 3], half: i64, img: &mut image::RgbImage| {
        let cx = (x as i64 * 2 + 1) * scale as i64 / 2;
        let cy = (y as i64 * 2 + 1) * scale as i64 / 2;
        for py in cy - half..cy + half {
            for px in cx - half..cx + half {
                if px >= 0 && py >= 0 && (px as u32) < img.width() && (py as u32) < img.height() {
                    img.put_pixel(px as u32, py as u32, image::Rgb(c));
                }
            }
        }
    };
    let goal = extras.goal.or(p.cells.last().copied());
    for (c, colour) in [p.cells.first().copied(), goal]
        .into_iter()
        .zip([[0, 170, 0], [0, 90, 230]])
    {
        if let Some(c) = c {
            mark(c, colour, half, &mut img);
        }
    }
    let small = (half * 3 / 4).max(3);
    for &c in &extras.hits {
        mark(c, [250, 140, 0], small, &mut img);
    }
    for &c in &extras.leaves {
        mark(c, [150, 40, 200], small, &mut img);
    }
    if let Some(c) = extras.stop {
        mark(c, [0, 0, 0], small, &mut img);
    }
    encode_png(out, &img)
}

/// Encodes an image as PNG and writes it by the one rule for output files.
pub(crate) fn encode_png(out: &Path, img: &image::RgbImage) -> Result<()> {
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Png,
    )
    .map_err(|e| Error::Format {
        file: out.display().to_string(),
        message: format!("cannot encode the PNG: {e}"),
    })?;
    armplan::util::write_file(out, bytes)
}

/// The `--scen` report; its last line, `agreement: N/M within 1e-5`, is
/// what scripts read.
fn print_evaluation(e: &Evaluation, algo: GridAlgorithm) -> Result<()> {
    println!("scenarios: {}", e.scenarios);
    println!("map: {} ({}x{})", e.map_path.display(), e.width, e.height);
    println!("algo: {algo:?}");
    println!(
        "time per query: {:.3} ms",
        e.total_time_s * 1e3 / e.scenarios as f64
    );
    println!("largest relative error: {:.3e}", e.worst_relative_error);
    println!("agreement: {}/{} within 1e-5", e.agree, e.scenarios);
    Ok(())
}
