//! `armplan polygon` — plan among polygonal obstacles.
//!
//! `armplan polygon MAP --start X,Y --goal X,Y [--algo visibility|reduced-visibility|voronoi|cells|potential]
//! [--radius R] [--simplify TOL] [--png path.png] [--rrd FILE | --spawn]`
//! (`potential` also takes `--repulsive-gain`, `--influence`, `--escape
//! none|walk|nav`, `--walk-steps`, `--walk-tries`, `--seed`, as `armplan
//! grid` does)
//!
//! `armplan polygon MAP --start X,Y --algo boustrophedon --spacing W [--radius R] [--png …]`
//! covers the start's free component instead (no goal).
//!
//! MAP is a polygon map (`.toml` / `.json`) or any map `armplan grid` reads;
//! a grid map's blocked cells become polygons exactly (cell `(x, y)` is the
//! square `[x, x+1] × [y, y+1]`) and `--start` / `--goal` are cells standing
//! for their centres; lengths are then in cells. Prints `length: …`,
//! `nodes: …`, `edges: …` and `time: … ms`; the coverage prints `cells: …`,
//! `length: …`, `lanes: …` and `time: … ms`; the potential field prints
//! `escapes: …` (when it left minima), `result: …`, then `length: …`,
//! `steps: …`, `time: … ms` when it reached the goal, or `walked: …` and
//! exits 1 when not.

use std::path::{Path, PathBuf};
use std::time::Instant;

use armplan::grid::{Escape, LocalSettings, OccupancyGrid};
use armplan::polygon::{
    Boustrophedon, Point, PolygonAlgorithm, PolygonMap, PolygonOutcome, PolygonPath, PolygonPlan,
    ARC_SEGMENTS,
};
use armplan::{Error, Result};

/// What `--algo` names: a start–goal planner, or the coverage.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Algo {
    Plan(PolygonAlgorithm),
    Boustrophedon,
}

const BOUSTROPHEDON: &str = "boustrophedon";

fn algo_parser() -> impl clap::builder::TypedValueParser<Value = Algo> {
    use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
    let mut values: Vec<PossibleValue> = PolygonAlgorithm::ALL
        .map(|a| PossibleValue::new(a.name()).help(a.description()))
        .to_vec();
    values.push(PossibleValue::new(BOUSTROPHEDON).help(
        "Boustrophedon decomposition: a coverage path over the start's component (needs --spacing, no --goal)",
    ));
    PossibleValuesParser::new(values).try_map(|name| {
        if name == BOUSTROPHEDON {
            Ok(Algo::Boustrophedon)
        } else {
            PolygonAlgorithm::from_name(&name).map(Algo::Plan)
        }
    })
}

/// Arguments of `armplan polygon`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The map: a polygon map (`.toml`, `.json`) or a grid map (`.map`, `.yaml`, `.pgm`, `.png`, ASCII).
    map_file: PathBuf,
    /// Start `X,Y`: a point of a polygon map, a cell (column,row) of a grid map.
    #[arg(long, allow_hyphen_values = true)]
    start: String,
    /// Goal `X,Y`, as --start (every algorithm but boustrophedon needs one).
    #[arg(long, allow_hyphen_values = true)]
    goal: Option<String>,
    /// Planner.
    #[arg(long, value_parser = algo_parser(), default_value = "visibility")]
    algo: Algo,
    /// Lane spacing (the tool's width) of `--algo boustrophedon`, map units
    /// (cells for a grid map).
    #[arg(long)]
    spacing: Option<f64>,
    /// Radius of the disc robot (map units; cells for a grid map): obstacles grow by it.
    #[arg(long, default_value_t = 0.0)]
    radius: f64,
    /// Simplify the obstacle rings first (conservative Douglas–Peucker):
    /// drop corners within this distance (map units; cells for a grid map)
    /// of a chord, only where the simplified obstacle still contains the
    /// original. 0 keeps every corner.
    #[arg(long, default_value_t = 0.0)]
    simplify: f64,
    /// Draw the obstacles (as read, and grown by --radius), the roadmap or
    /// cells and the path into a PNG.
    #[arg(long)]
    png: Option<PathBuf>,
    /// Potential field: repulsive gain η (0: attraction only).
    #[arg(long, default_value_t = 20.0)]
    repulsive_gain: f64,
    /// Potential field: influence distance Q* of the repulsion (map units; cells for a grid map).
    #[arg(long, default_value_t = 3.0)]
    influence: f64,
    /// Potential field at a local minimum: `none` (stop and report it),
    /// `walk` (random walks, then descend again) or `nav` (finish on the
    /// visibility graph's shortest path).
    #[arg(long, default_value = "none", value_parser = ["none", "walk", "nav"])]
    escape: String,
    /// `--escape walk`: steps per random walk (each one descent step long).
    #[arg(long, default_value_t = 20)]
    walk_steps: usize,
    /// `--escape walk`: random walks per run.
    #[arg(long, default_value_t = 50)]
    walk_tries: usize,
    /// `--escape walk`: seed of the walks.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    viz: crate::viz_args::VizArgs,
}

pub fn run(a: Args) -> Result<()> {
    a.viz.check_available()?;
    if let Some(png) = &a.png {
        crate::grid::check_png_path(png)?;
    }
    let ext = a
        .map_file
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let goal_text = check_goal_and_spacing(&a)?;
    let (map, start, goal) = if ext == "toml" || ext == "json" {
        let map = PolygonMap::from_file(&a.map_file)?;
        let start = point(&a.start, "--start")?;
        let goal = goal_text.map(|g| point(g, "--goal")).transpose()?;
        (map, start, goal)
    } else {
        let grid = OccupancyGrid::from_file(&a.map_file)?;
        let start = cell(&a.start, "start", &grid)?;
        let goal = goal_text.map(|g| cell(g, "goal", &grid)).transpose()?;
        (PolygonMap::from_grid(&grid), start, goal)
    };
    let original = map;
    let map = original
        .simplified(a.simplify)?
        .grown(a.radius, ARC_SEGMENTS)?;
    let ls = LocalSettings {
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
        ..LocalSettings::default()
    };
    let t0 = Instant::now();
    let plan = match (a.algo, goal) {
        (Algo::Plan(algo), Some(goal)) => {
            let plan = algo.run_with(&map, start, goal, &ls)?;
            let dt = t0.elapsed().as_secs_f64();
            if algo == PolygonAlgorithm::Potential {
                return report_descent(&a, &original, &map, &plan, (start, goal), dt);
            }
            println!("length: {}", plan.path.length);
            println!("nodes: {}", plan.nodes.len());
            println!("edges: {}", plan.edges.len());
            println!("time: {:.3} ms", dt * 1e3);
            plan
        }
        _ => {
            let spacing = a.spacing.unwrap_or(f64::NAN);
            let b = Boustrophedon::build(&map);
            let cover = b.coverage(&map, start, spacing)?;
            let dt = t0.elapsed().as_secs_f64();
            println!("cells: {}", b.cell_count());
            println!("length: {}", cover.length);
            println!("lanes: {}", cover.lanes);
            println!("time: {:.3} ms", dt * 1e3);
            PolygonPlan {
                path: PolygonPath {
                    points: cover.points,
                    length: cover.length,
                    expansions: 0,
                },
                nodes: Vec::new(),
                edges: Vec::new(),
                cells: b.outlines(),
                outcome: PolygonOutcome::Reached,
                escapes: Vec::new(),
            }
        }
    };
    if let Some(png) = &a.png {
        // The coverage has no goal: its marker goes where the path ends.
        let end = goal.unwrap_or_else(|| plan.path.points.last().copied().unwrap_or(start));
        write_png(png, &original, &map, &plan, (start, end))?;
    }
    record(&a, &original, &map, &plan)
}

/// The potential field's report, as `armplan grid --algo potential` gives
/// it: `escapes:` (the minima left, if any), `result:`, then `length:`,
/// `steps:`, `time:` at the goal; otherwise `walked:` and
/// [`Error::NotReached`] (exit 1), after the drawing.
fn report_descent(
    a: &Args,
    original: &PolygonMap,
    map: &PolygonMap,
    plan: &PolygonPlan,
    ends: (Point, Point),
    dt: f64,
) -> Result<()> {
    if !plan.escapes.is_empty() {
        let at: Vec<String> = plan
            .escapes
            .iter()
            .map(|p| format!("{},{}", p.0, p.1))
            .collect();
        println!("escapes: {}", at.join(" "));
    }
    println!("result: {}", plan.outcome);
    let draw = || -> Result<()> {
        if let Some(png) = &a.png {
            write_png(png, original, map, plan, ends)?;
        }
        record(a, original, map, plan)
    };
    if plan.outcome != PolygonOutcome::Reached {
        println!("walked: {}", plan.path.length);
        draw()?;
        return Err(Error::NotReached {
            algorithm: PolygonAlgorithm::Potential.name(),
            outcome: plan.outcome.to_string(),
        });
    }
    println!("length: {}", plan.path.length);
    println!("steps: {}", plan.path.expansions);
    println!("time: {:.3} ms", dt * 1e3);
    draw()
}

#[cfg(feature = "rerun")]
fn record(a: &Args, original: &PolygonMap, grown: &PolygonMap, plan: &PolygonPlan) -> Result<()> {
    let Some(rec) = a.viz.open()? else {
        return Ok(());
    };
    rec.log_polygon_map(
        original,
        (a.radius > 0.0 || a.simplify > 0.0).then_some(grown),
    )?;
    rec.log_polygon_plan(plan)?;
    rec.finish()?;
    println!("recording: {}", a.viz.describe());
    Ok(())
}

#[cfg(not(feature = "rerun"))]
fn record(_: &Args, _: &PolygonMap, _: &PolygonMap, _: &PolygonPlan) -> Result<()> {
    // check_available() has already refused a recording.
    Ok(())
}

/// The goal's text for a start–goal planner (none for the coverage), after
/// checking that `--goal` and `--spacing` go with `--algo`.
fn check_goal_and_spacing(a: &Args) -> Result<Option<&str>> {
    match a.algo {
        Algo::Plan(algo) => {
            if let Some(s) = a.spacing {
                return Err(Error::InvalidArgument {
                    what: "--spacing".into(),
                    value: s.to_string(),
                    reason: format!("only --algo {BOUSTROPHEDON} takes a spacing"),
                });
            }
            match &a.goal {
                Some(g) => Ok(Some(g)),
                None => Err(Error::InvalidArgument {
                    what: "--goal".into(),
                    value: "(none)".into(),
                    reason: format!(
                        "--algo {} needs a goal (only --algo {BOUSTROPHEDON} takes none)",
                        algo.name()
                    ),
                }),
            }
        }
        Algo::Boustrophedon => {
            if let Some(g) = &a.goal {
                return Err(Error::InvalidArgument {
                    what: "--goal".into(),
                    value: g.clone(),
                    reason: format!(
                        "--algo {BOUSTROPHEDON} covers the start's free space and takes no goal"
                    ),
                });
            }
            if a.spacing.is_none() {
                return Err(Error::InvalidArgument {
                    what: "--spacing".into(),
                    value: "(none)".into(),
                    reason: format!("--algo {BOUSTROPHEDON} needs the lane spacing (tool width)"),
                });
            }
            Ok(None)
        }
    }
}

fn point(s: &str, what: &str) -> Result<Point> {
    let v = crate::parse_list(s, what)?;
    if v.len() != 2 {
        return Err(Error::InvalidArgument {
            what: what.into(),
            value: s.into(),
            reason: "expected X,Y".into(),
        });
    }
    Ok((v[0], v[1]))
}

/// A grid cell `X,Y`, free, as its centre.
fn cell(s: &str, what: &'static str, grid: &OccupancyGrid) -> Result<Point> {
    let v = crate::parse_list(s, &format!("--{what}"))?;
    if v.len() != 2 || v.iter().any(|c| c.fract() != 0.0 || !c.is_finite()) {
        return Err(Error::InvalidArgument {
            what: format!("--{what}"),
            value: s.into(),
            reason: "expected a cell X,Y of whole numbers on a grid map".into(),
        });
    }
    let (x, y) = (v[0] as i64, v[1] as i64);
    grid.check_inside(what, x, y)?;
    grid.check_free(what, (x as usize, y as usize))?;
    Ok((x as f64 + 0.5, y as f64 + 0.5))
}

/// Obstacles as read dark grey, the margin grown by the radius lighter,
/// cell outlines green, roadmap edges blue, the path red, start green, goal
/// blue, the minima a potential field escaped from orange.
fn write_png(
    out: &Path,
    original: &PolygonMap,
    map: &PolygonMap,
    plan: &PolygonPlan,
    (start, goal): (Point, Point),
) -> Result<()> {
    let path: &PolygonPath = &plan.path;
    let [x0, y0, x1, y1] = map.bounds();
    let r = map.radius();
    let (bx0, by0, bx1, by1) = (x0 - r, y0 - r, x1 + r, y1 + r);
    let scale = (800.0 / (bx1 - bx0).max(by1 - by0)).clamp(1.0, 64.0);
    let (w, h) = (
        ((bx1 - bx0) * scale).ceil().max(1.0) as u32,
        ((by1 - by0) * scale).ceil().max(1.0) as u32,
    );
    let mut img = image::RgbImage::from_pixel(w, h, image::Rgb([255, 255, 255]));
    let to_px = |p: Point| ((p.0 - bx0) * scale, (p.1 - by0) * scale);
    // Obstacles: every pixel whose centre is inside one.
    for py in 0..h {
        for px in 0..w {
            let p = (
                bx0 + (px as f64 + 0.5) / scale,
                by0 + (py as f64 + 0.5) / scale,
            );
            if !original.is_free(p) {
                img.put_pixel(px, py, image::Rgb([60, 60, 60]));
            } else if !map.is_free(p) {
                img.put_pixel(px, py, image::Rgb([175, 175, 175]));
            }
        }
    }
    let line = |a: Point, b: Point, c: [u8; 3], thick: i64, img: &mut image::RgbImage| {
        let (pa, pb) = (to_px(a), to_px(b));
        let n = ((pb.0 - pa.0).abs().max((pb.1 - pa.1).abs()) * 2.0)
            .ceil()
            .max(1.0) as usize;
        for k in 0..=n {
            let t = k as f64 / n as f64;
            let (x, y) = (pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1));
            for oy in -thick..=thick {
                for ox in -thick..=thick {
                    let (qx, qy) = (x as i64 + ox, y as i64 + oy);
                    if qx >= 0 && qy >= 0 && (qx as u32) < w && (qy as u32) < h {
                        img.put_pixel(qx as u32, qy as u32, image::Rgb(c));
                    }
                }
            }
        }
    };
    for cell in &plan.cells {
        for k in 0..cell.len() {
            line(
                cell[k],
                cell[(k + 1) % cell.len()],
                [190, 230, 190],
                0,
                &mut img,
            );
        }
    }
    for &(a, b) in &plan.edges {
        line(a, b, [150, 190, 255], 0, &mut img);
    }
    for wnd in path.points.windows(2) {
        line(wnd[0], wnd[1], [220, 30, 30], 1, &mut img);
    }
    for p in &plan.escapes {
        line(*p, *p, [240, 140, 0], 2, &mut img);
    }
    for (p, c) in [(start, [0, 170, 0]), (goal, [0, 90, 230])] {
        line(p, p, c, 3, &mut img);
    }
    crate::grid::encode_png(out, &img)
}
