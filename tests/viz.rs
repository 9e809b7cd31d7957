//! rerun recordings (feature `rerun`): written, then read back with rerun's
//! own decoder (`armplan::viz::read_recording`).
#![cfg(feature = "rerun")]

#[allow(dead_code)]
mod common;

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use armplan::collision::world::{Obstacle, ObstacleShape, World};
use armplan::grid::{
    potential_field, reaction_diffusion, CellState, DStarLite, GridAlgorithm, GridSearch,
    GridSettings, LocalSettings, OccupancyGrid, Outcome, RdSettings,
};
use armplan::math::pose_rpy;
use armplan::mesh::TriangleMesh;
use armplan::path::trajectory::{Trajectory, TrajectoryPoint};
use armplan::path::{postprocess, time_parameterize, DENSE_RESOLUTION};
use armplan::planners::{
    Planner, Prm, PrmSettings, Problem, RrtConnect, RrtStar, RrtStarSettings, SearchKind, Stop,
};
use armplan::polygon::{PolygonAlgorithm, PolygonMap, ARC_SEGMENTS};
use armplan::scene::{Setup, SetupOptions};
use armplan::viz::{
    read_recording, BenchSummary, DStarStep, GridField, Recorder, PLAN_TIME, TIME, TRIAL,
};
use armplan::Robot;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn tmp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("armplan-viz-{}-{name}.rrd", std::process::id()))
}

fn bundled() -> Setup {
    Setup::load(
        format!("{ROOT}/scenes/panda_table.toml"),
        &SetupOptions::default(),
    )
    .unwrap()
}

#[test]
fn planned_panda_trajectory_reads_back_with_one_frame_per_point() {
    let setup = bundled();
    let query = setup.scene.query(None).unwrap().clone();
    let problem = Problem::new(setup.checker.clone(), query.start, query.goal);
    let sol = RrtConnect::default()
        .solve(&problem, &Stop::after(Duration::from_secs(5)))
        .unwrap();
    let raw = sol.path.clone().expect("the bundled query is solvable");
    let dense = Arc::new(
        setup
            .checker
            .as_ref()
            .clone()
            .with_resolution(DENSE_RESOLUTION)
            .unwrap(),
    );
    let stop = Stop::after(Duration::from_secs(5));
    let path = postprocess(&setup.checker, &dense, &problem.space, &raw, 200, 1, &stop).unwrap();
    let vmax = setup.robot.velocity_limits();
    let traj = time_parameterize(&path, &vmax, &vec![2.0; vmax.len()]).unwrap();

    let file = tmp("plan");
    let mut rec = Recorder::save(&file).unwrap();
    rec.log_world(&setup.world).unwrap();
    let report = rec
        .log_robot(&setup.robot, Some(setup.checker.spheres()))
        .unwrap();
    rec.log_search(
        &setup.robot,
        &sol.search.as_ref().unwrap().trace(),
        Some(&raw),
    )
    .unwrap();
    rec.log_planner_stats(&sol).unwrap();
    rec.log_path(&setup.robot, &raw, "raw").unwrap();
    rec.log_trajectory(&setup.robot, &traj, "simplified")
        .unwrap();
    rec.finish().unwrap();

    // The shipped Panda: primitive visuals and 51 spheres on its 9 links with geometry.
    assert_eq!(report.visual_links, 9, "{report:?}");
    assert_eq!(report.sphere_links, 9);
    assert!(report.problems.is_empty(), "{report:?}");

    let s = read_recording(&file).unwrap();
    for p in [
        "world",
        "world/robot/panda_link0",
        "world/robot/panda_link0/geometry/0",
        "world/robot/panda_hand",
        "world/spheres/panda_link1",
        "world/scene/table",
        "world/scene/box",
        "world/scene/can",
        "world/trajectory/simplified/ee_path",
        "world/trajectory/raw/ee_path",
        "world/trajectory/simplified/waypoints",
        "world/search/edges",
        "world/search/nodes",
        "world/search/path",
        "plan/validity_checks",
    ] {
        assert!(
            s.entity(p).is_some(),
            "{p} missing: {:?}",
            s.entities.keys()
        );
    }
    // One frame per trajectory point, for every posed link and sphere layer.
    let n = traj.points.len();
    assert!(n >= 2);
    for p in s
        .paths_under("world/robot")
        .chain(s.paths_under("world/spheres"))
    {
        let e = s.entity(p).unwrap();
        if p.contains("/geometry/") {
            assert_eq!(e.frames(TIME), 0, "{p}: geometry is static");
            assert!(e.static_rows > 0, "{p}");
        } else {
            assert_eq!(e.frames(TIME), n, "{p}");
            assert_eq!(e.temporal_rows[TIME], n, "{p}");
        }
    }
    // Times are the trajectory's own (durations in ns).
    let times: Vec<i64> = s.entity("world/robot/panda_hand").unwrap().times[TIME]
        .iter()
        .copied()
        .collect();
    let expect: Vec<i64> = traj
        .points
        .iter()
        .map(|p| (p.t * 1e9).round() as i64)
        .collect();
    assert_eq!(times, expect);
    let obstacles = s.entity("world/scene/box").unwrap();
    assert!(obstacles
        .components
        .iter()
        .any(|c| c.starts_with("Boxes3D")));
    let checks = s.entity("plan/validity_checks").unwrap();
    assert!(checks.frames(PLAN_TIME) >= 1);
    std::fs::remove_file(&file).ok();
}

/// A straight joint-space path sampled at `points` waypoints.
fn line(from: &[f64], to: &[f64], points: usize) -> Vec<Vec<f64>> {
    (0..points)
        .map(|i| {
            let s = i as f64 / (points - 1) as f64;
            from.iter().zip(to).map(|(a, b)| a + s * (b - a)).collect()
        })
        .collect()
}

fn record_frames(robot: &Robot, points: usize, name: &str) -> (u64, PathBuf) {
    // Inside the limits of the 7 arm joints; any further joints at their middle.
    let limits = robot.position_limits();
    let pick = |v: [f64; 7]| -> Vec<f64> {
        (0..robot.dof())
            .map(|j| {
                v.get(j)
                    .copied()
                    .unwrap_or((limits[j].0 + limits[j].1) / 2.0)
            })
            .collect()
    };
    let start = pick([0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8]);
    let goal = pick([0.8, 0.2, 0.3, -1.5, 0.2, 2.0, 0.2]);
    // A trajectory of exactly `points` frames, 50 ms apart.
    let traj = Trajectory {
        points: line(&start, &goal, points)
            .into_iter()
            .enumerate()
            .map(|(i, q)| TrajectoryPoint {
                t: i as f64 * 0.05,
                qd: vec![0.0; q.len()],
                qdd: vec![0.0; q.len()],
                q,
            })
            .collect(),
    };
    let file = tmp(name);
    let mut rec = Recorder::save(&file).unwrap();
    let report = rec.log_robot(robot, None).unwrap();
    assert!(report.meshes >= 9, "{report:?}");
    rec.log_trajectory(robot, &traj, "simplified").unwrap();
    rec.finish().unwrap();
    (std::fs::metadata(&file).unwrap().len(), file)
}

#[test]
fn meshes_are_logged_once_not_per_frame() {
    let Some(shared) = common::data("") else {
        return;
    };
    // The vendor Panda: STL visual meshes on every link.
    let robot = Robot::from_urdf_file(format!("{shared}/robots/panda/panda.urdf")).unwrap();
    let (small, f2) = record_frames(&robot, 2, "frames2");
    let (large, f200) = record_frames(&robot, 200, "frames200");
    let posed = robot
        .links()
        .iter()
        .filter(|l| !l.visual.is_empty() || !l.collision.is_empty())
        .count() as u64;
    // A link pose on the timeline: translation, quaternion, row id, time
    // (≈ 60 bytes before compression); allow 128.
    let per_frame = posed * 128;
    eprintln!(
        "2 frames: {small} B, 200 frames: {large} B, {posed} posed links, bound {} B",
        2 * small + 198 * per_frame
    );
    assert!(
        large <= 2 * small + 198 * per_frame,
        "{large} B for 200 frames vs {small} B for 2"
    );
    for f in [&f2, &f200] {
        let s = read_recording(f).unwrap();
        let meshes: Vec<_> = s
            .entities
            .iter()
            .filter(|(_, e)| e.components.iter().any(|c| c.starts_with("Mesh3D")))
            .collect();
        assert!(meshes.len() >= 9);
        for (p, e) in meshes {
            assert!(e.temporal_rows.is_empty(), "{p} has temporal rows");
            // The shape's origin transform and the mesh: one static row each.
            assert!(e.static_rows <= 2, "{p}: {} static rows", e.static_rows);
        }
        std::fs::remove_file(f).ok();
    }
}

#[test]
fn every_obstacle_type_is_logged_with_its_shape() {
    let tri = TriangleMesh {
        vertices: vec![
            [0.0, 0.0, 0.0],
            [0.1, 0.0, 0.0],
            [0.0, 0.1, 0.0],
            [0.0, 0.0, 0.1],
        ],
        triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    };
    let at = |x: f64| pose_rpy([x, 0.5, 0.3], [0.0, 0.3, 0.0]);
    let obstacles = vec![
        Obstacle::new("ball", at(0.0), ObstacleShape::Sphere { radius: 0.1 }),
        Obstacle::new(
            "crate",
            at(0.3),
            ObstacleShape::Cuboid {
                size: [0.1, 0.2, 0.3],
            },
        ),
        Obstacle::new(
            "pill",
            at(0.6),
            ObstacleShape::Capsule {
                radius: 0.05,
                length: 0.2,
            },
        ),
        Obstacle::new(
            "pipe",
            at(0.9),
            ObstacleShape::Cylinder {
                radius: 0.05,
                length: 0.3,
            },
        ),
        Obstacle::new(
            "tetra",
            at(1.2),
            ObstacleShape::Mesh {
                mesh: Arc::new(tri),
                file: "<test>".into(),
            },
        ),
        Obstacle::new(
            "cloud",
            at(1.5),
            ObstacleShape::Points {
                points: Arc::new(vec![[0.0, 0.0, 0.0], [0.02, 0.0, 0.0], [0.0, 0.02, 0.0]]),
                radius: 0.01,
            },
        ),
    ];
    let world = World::new(obstacles, "<test>").unwrap();
    let file = tmp("world");
    let rec = Recorder::save(&file).unwrap();
    rec.log_world(&world).unwrap();
    rec.finish().unwrap();
    let s = read_recording(&file).unwrap();
    for (name, archetype) in [
        ("ball", "Ellipsoids3D"),
        ("crate", "Boxes3D"),
        ("pill", "Capsules3D"),
        ("pipe", "Cylinders3D"),
        ("tetra", "Mesh3D"),
        ("cloud", "Points3D"),
    ] {
        let e = s
            .entity(&format!("world/scene/{name}"))
            .unwrap_or_else(|| panic!("{name} missing"));
        assert!(
            e.components.iter().any(|c| c.starts_with(archetype)),
            "{name}: {:?}",
            e.components
        );
        assert!(e.components.iter().any(|c| c.starts_with("Transform3D")));
        assert!(e.temporal_rows.is_empty());
    }
    std::fs::remove_file(&file).ok();
}

#[test]
fn roadmaps_trees_and_rrt_star_series() {
    let setup = bundled();
    let query = setup.scene.query(Some("ready_to_left")).unwrap().clone();
    let problem = Problem::new(setup.checker.clone(), query.start, query.goal);
    let prm = Prm::new(PrmSettings {
        try_direct: false,
        ..PrmSettings::default()
    })
    .solve(&problem, &Stop::after(Duration::from_secs(10)))
    .unwrap();
    let trace = prm.search.as_ref().unwrap().trace();
    assert_eq!(trace.kind, SearchKind::Roadmap);
    assert_eq!(trace.len() as u64, prm.stats.nodes);
    assert!(trace
        .edges
        .iter()
        .all(|&[a, b]| trace.groups[a as usize] == trace.groups[b as usize]));
    let star = RrtStar::new(RrtStarSettings {
        try_direct: false,
        ..RrtStarSettings::default()
    })
    .solve(&problem, &Stop::iterations(1500))
    .unwrap();
    assert!(!star.cost_history.is_empty());
    let file = tmp("search");
    let rec = Recorder::save(&file).unwrap();
    rec.log_search(&setup.robot, &trace, prm.path.as_deref())
        .unwrap();
    rec.log_planner_stats(&star).unwrap();
    rec.finish().unwrap();
    let s = read_recording(&file).unwrap();
    assert!(s.entity("world/search/edges").is_some());
    assert!(s.entity("world/search/path").is_some());
    let cost = s.entity("plan/cost").unwrap();
    assert_eq!(cost.temporal_rows[PLAN_TIME], star.cost_history.len());
    let checks = s.entity("plan/validity_checks").unwrap();
    assert_eq!(
        checks.temporal_rows[PLAN_TIME],
        star.search.as_ref().unwrap().checks_over_time.len()
    );
    std::fs::remove_file(&file).ok();
}

#[test]
fn grid_map_search_and_dstar_steps() {
    let mut grid = OccupancyGrid::from_ascii_str(
        "..........\n\
         ....#.....\n\
         ....#.....\n\
         ..........\n",
        "<string>",
    )
    .unwrap()
    .with_geometry(0.5, [1.0, -2.0, 0.0])
    .unwrap();
    let settings = GridSettings::default();
    let mut ws = GridSearch::new();
    let path = ws
        .search(GridAlgorithm::Astar, &grid, (0, 1), (9, 1), &settings)
        .unwrap();
    let explored: Vec<bool> = (0..grid.width() * grid.height())
        .map(|i| ws.was_expanded(&grid, i % grid.width(), i / grid.width()))
        .collect();
    let file = tmp("grid");
    let rec = Recorder::save(&file).unwrap();
    rec.log_grid(&grid).unwrap();
    rec.log_grid_search(&grid, Some(&path), &explored).unwrap();
    // D* Lite: plan, block a cell of the plan, replan.
    let mut d = DStarLite::new(&grid, (0, 1), (9, 1), &settings).unwrap();
    let first = d.plan().unwrap();
    let blocked = first.cells[2];
    rec.log_dstar_step(
        &grid,
        &DStarStep {
            step: 0,
            robot: (0, 1),
            path: Some(&first),
            changed: &[],
        },
    )
    .unwrap();
    grid.set(blocked.0, blocked.1, CellState::Occupied).unwrap();
    d.update_cells(&[(blocked, CellState::Occupied)]).unwrap();
    let second = d.plan().unwrap();
    assert!(!second.cells.contains(&blocked));
    rec.log_dstar_step(
        &grid,
        &DStarStep {
            step: 1,
            robot: (0, 1),
            path: Some(&second),
            changed: &[blocked],
        },
    )
    .unwrap();
    rec.finish().unwrap();
    let s = read_recording(&file).unwrap();
    let map = s.entity("grid/map").unwrap();
    assert!(map.components.iter().any(|c| c.starts_with("GridMap")));
    assert!(s.entity("grid/path").is_some());
    assert!(s.entity("grid/explored").is_some());
    for p in ["grid/dstar/robot", "grid/dstar/path", "grid/dstar/changed"] {
        assert_eq!(s.entity(p).unwrap().frames("replan_step"), 2, "{p}");
    }
    std::fs::remove_file(&file).ok();
}

/// Whether `path` holds line strips (`LineStrips3D:strips`).
fn has_strips(s: &armplan::viz::RecordingSummary, path: &str) -> bool {
    s.entity(path)
        .is_some_and(|e| e.components.iter().any(|c| c == "LineStrips3D:strips"))
}

#[test]
fn polygon_maps_roadmaps_cells_and_paths() {
    // A block in a 10 × 10 box, grown by 0.5 for a disc robot.
    let map = PolygonMap::from_toml_str(
        "bounds = [0, 0, 10, 10]\n[[obstacle]]\npoints = [[4, 4], [6, 4], [6, 6], [4, 6]]\n",
        "<string>",
    )
    .unwrap();
    let grown = map.grown(0.5, ARC_SEGMENTS).unwrap();
    for algo in PolygonAlgorithm::ALL {
        let plan = algo.run(&grown, (1.0, 5.0), (9.0, 5.0)).unwrap();
        let file = tmp(&format!("polygon-{}", algo.name()));
        let rec = Recorder::save(&file).unwrap();
        rec.log_polygon_map(&map, Some(&grown)).unwrap();
        rec.log_polygon_plan(&plan).unwrap();
        rec.finish().unwrap();
        let s = read_recording(&file).unwrap();
        // The potential field searches no roadmap: nothing logged for it.
        let roadmap = algo != PolygonAlgorithm::Potential;
        for p in [
            "polygon/bounds",
            "polygon/obstacles",
            "polygon/grown",
            "polygon/grown_bounds",
            "polygon/roadmap/edges",
            "polygon/path",
        ] {
            if p.starts_with("polygon/roadmap") && !roadmap {
                assert!(s.entity(p).is_none(), "{p}");
                continue;
            }
            assert!(
                has_strips(&s, p),
                "{}: {p} in {:?}",
                algo.name(),
                s.entities.keys()
            );
            assert_eq!(s.entity(p).unwrap().static_rows, 1, "{p}");
        }
        for p in ["polygon/start", "polygon/goal", "polygon/roadmap/nodes"] {
            let want = roadmap || !p.starts_with("polygon/roadmap");
            assert_eq!(s.entity(p).is_some(), want, "{}: {p}", algo.name());
        }
        // Trapezoids only for the cell decomposition.
        assert_eq!(
            has_strips(&s, "polygon/cells"),
            algo == PolygonAlgorithm::Cells,
            "{}",
            algo.name()
        );
        std::fs::remove_file(&file).ok();
    }
    // A map as read, no growth: no grown layer.
    let plan = PolygonAlgorithm::Visibility
        .run(&map, (1.0, 5.0), (9.0, 5.0))
        .unwrap();
    let file = tmp("polygon-plain");
    let rec = Recorder::save(&file).unwrap();
    rec.log_polygon_map(&map, None).unwrap();
    rec.log_polygon_plan(&plan).unwrap();
    rec.finish().unwrap();
    let s = read_recording(&file).unwrap();
    assert!(has_strips(&s, "polygon/obstacles") && s.entity("polygon/grown").is_none());
    std::fs::remove_file(&file).ok();
}

/// A cup open to the left, the goal behind its bottom: the plain field is
/// caught inside.
const CUP: &str = "...............\n\
                   ...............\n\
                   .......####....\n\
                   ..........#....\n\
                   ..........#....\n\
                   ..........#....\n\
                   .......####....\n\
                   ...............\n\
                   ...............\n";

#[test]
fn grid_fields_walks_hits_and_trials() {
    let grid = OccupancyGrid::from_ascii_str(CUP, "<string>").unwrap();
    let s = GridSettings::default();
    let (start, goal) = ((1, 4), (13, 4));
    let file = tmp("grid-local");
    let rec = Recorder::save(&file).unwrap();
    rec.log_grid(&grid).unwrap();
    // The potential field and its stuck descent.
    let ls = LocalSettings {
        repulsive_gain: 0.0,
        ..LocalSettings::default()
    };
    let u = potential_field(&grid, goal, &ls).unwrap();
    rec.log_grid_field(&grid, GridField::Potential, &u).unwrap();
    let run = GridAlgorithm::Potential
        .run_local(&grid, start, goal, &s, &ls)
        .unwrap();
    assert_eq!(run.outcome, Outcome::Stuck { at: (9, 4) });
    rec.log_local_run(&grid, goal, &run).unwrap();
    // The wave's arrival times.
    let rd = reaction_diffusion(&grid, start, goal, &s, &RdSettings::default()).unwrap();
    rec.log_grid_field(&grid, GridField::Wave, &rd.arrival)
        .unwrap();
    // One value per cell, or an error.
    let err = rec
        .log_grid_field(&grid, GridField::Navigation, &u[1..])
        .unwrap_err();
    assert!(
        matches!(err, armplan::Error::InvalidArgument { .. }),
        "{err}"
    );
    rec.finish().unwrap();
    let r = read_recording(&file).unwrap();
    for p in ["grid/field/potential", "grid/field/wave"] {
        let e = r.entity(p).unwrap();
        assert!(e.components.iter().any(|c| c.starts_with("GridMap")), "{p}");
        assert_eq!(e.static_rows, 1);
    }
    assert!(r.entity("grid/field/navigation").is_none());
    assert!(has_strips(&r, "grid/walk"));
    assert!(r.entity("grid/stop").is_some() && r.entity("grid/goal").is_some());
    assert!(r.entity("grid/hits").is_none(), "no hits for the field");
    std::fs::remove_file(&file).ok();

    // Bug2 round a wall: one hit, one leave.
    let wall = OccupancyGrid::from_ascii_str(
        ".........\n....#....\n....#....\n....#....\n.........\n",
        "<string>",
    )
    .unwrap();
    let run = GridAlgorithm::Bug2
        .run_local(&wall, (0, 2), (8, 2), &s, &LocalSettings::default())
        .unwrap();
    assert_eq!((run.hits.len(), run.leaves.len()), (1, 1));
    let file = tmp("grid-bug");
    let rec = Recorder::save(&file).unwrap();
    rec.log_local_run(&wall, (8, 2), &run).unwrap();
    rec.finish().unwrap();
    let r = read_recording(&file).unwrap();
    for p in [
        "grid/walk",
        "grid/hits",
        "grid/leaves",
        "grid/start",
        "grid/goal",
    ] {
        assert!(r.entity(p).is_some(), "{p}");
    }
    assert!(r.entity("grid/stop").is_none(), "reached");
    std::fs::remove_file(&file).ok();

    // RTAA*: one frame per trial on `trial`.
    let ls = LocalSettings {
        lookahead: 2,
        trials: 5,
        ..LocalSettings::default()
    };
    let run = GridAlgorithm::Rtaa
        .run_local(&grid, start, goal, &s, &ls)
        .unwrap();
    assert_eq!(run.trials.len(), 5);
    for t in &run.trials {
        assert_eq!(t.cells.len(), t.steps + 1);
        assert_eq!((t.cells[0], *t.cells.last().unwrap()), (start, goal));
    }
    let file = tmp("grid-rtaa");
    let rec = Recorder::save(&file).unwrap();
    rec.log_local_run(&grid, goal, &run).unwrap();
    rec.finish().unwrap();
    let r = read_recording(&file).unwrap();
    for p in ["grid/trial/path", "grid/trial/length"] {
        let e = r.entity(p).unwrap();
        assert_eq!(e.frames(TRIAL), 5, "{p}");
        assert_eq!(
            e.times[TRIAL],
            (1..=5).collect::<std::collections::BTreeSet<i64>>(),
            "{p}"
        );
    }
    assert!(has_strips(&r, "grid/trial/path"));
    std::fs::remove_file(&file).ok();
}

#[test]
fn cli_polygon_and_local_grid_recordings() {
    let dir = std::env::temp_dir().join(format!("armplan-viz-{}-maps", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cup = dir.join("cup.txt");
    std::fs::write(&cup, CUP).unwrap();
    let cup = cup.to_str().unwrap();

    let poly = tmp("cli-polygon");
    let (ok, stdout, err) = common::armplan(&[
        "polygon",
        "scenes/maps/office.txt",
        "--start",
        "2,2",
        "--goal",
        "37,15",
        "--algo",
        "cells",
        "--radius",
        "0.4",
        "--rrd",
        poly.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(
        stdout.lines().next().unwrap().starts_with("length: "),
        "{stdout}"
    );
    assert_eq!(
        stdout.lines().last(),
        Some(format!("recording: {}", poly.display()).as_str())
    );
    let s = read_recording(&poly).unwrap();
    for p in [
        "polygon/obstacles",
        "polygon/grown",
        "polygon/cells",
        "polygon/path",
    ] {
        assert!(has_strips(&s, p), "{p}");
    }

    // The field's recording is written although the run fails (exit 1).
    let field = tmp("cli-potential");
    let (ok, stdout, _) = common::armplan(&[
        "grid",
        cup,
        "--start",
        "1,4",
        "--goal",
        "13,4",
        "--algo",
        "potential",
        "--repulsive-gain",
        "0",
        "--rrd",
        field.to_str().unwrap(),
    ]);
    assert!(!ok);
    assert_eq!(
        stdout.lines().next(),
        Some("result: stuck (local minimum at 9,4)"),
        "{stdout}"
    );
    let s = read_recording(&field).unwrap();
    assert!(s.entity("grid/map").is_some() && s.entity("grid/field/potential").is_some());
    assert!(s.entity("grid/stop").is_some() && has_strips(&s, "grid/walk"));

    let wave = tmp("cli-rd");
    let (ok, stdout, err) = common::armplan(&[
        "grid",
        "scenes/maps/office.txt",
        "--start",
        "2,2",
        "--goal",
        "37,15",
        "--algo",
        "rd",
        "--rrd",
        wave.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(
        stdout.lines().next().unwrap().starts_with("length: "),
        "{stdout}"
    );
    let s = read_recording(&wave).unwrap();
    assert!(s.entity("grid/field/wave").is_some() && has_strips(&s, "grid/path"));

    let bug = tmp("cli-distbug");
    let (ok, stdout, err) = common::armplan(&[
        "grid",
        cup,
        "--start",
        "1,4",
        "--goal",
        "13,4",
        "--algo",
        "distbug",
        "--rrd",
        bug.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert_eq!(stdout.lines().next(), Some("result: reached"), "{stdout}");
    let s = read_recording(&bug).unwrap();
    assert!(s.entity("grid/hits").is_some() && s.entity("grid/leaves").is_some());

    let rt = tmp("cli-lrta");
    let (ok, stdout, err) = common::armplan(&[
        "grid",
        cup,
        "--start",
        "1,4",
        "--goal",
        "13,4",
        "--algo",
        "lrta",
        "--trials",
        "4",
        "--rrd",
        rt.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(stdout.starts_with("trial 1: length "), "{stdout}");
    let s = read_recording(&rt).unwrap();
    assert_eq!(s.entity("grid/trial/path").unwrap().frames(TRIAL), 4);
    for f in [poly, field, wave, bug, rt] {
        std::fs::remove_file(f).ok();
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bench_summary_scalars_over_dof() {
    let file = tmp("bench");
    let rec = Recorder::save(&file).unwrap();
    let rows = [
        BenchSummary {
            planner: "rrt-connect",
            dof: 7,
            success_rate: 1.0,
            median_time_s: 0.001,
        },
        BenchSummary {
            planner: "rrt-connect",
            dof: 14,
            success_rate: 0.9,
            median_time_s: 0.004,
        },
        BenchSummary {
            planner: "prm",
            dof: 7,
            success_rate: 0.95,
            median_time_s: 0.02,
        },
    ];
    rec.log_bench_summary(&rows).unwrap();
    rec.finish().unwrap();
    let s = read_recording(&file).unwrap();
    let e = s.entity("bench/rrt-connect/success_rate").unwrap();
    assert_eq!(
        e.times["dof"].iter().copied().collect::<Vec<_>>(),
        vec![7, 14]
    );
    assert_eq!(
        s.entity("bench/prm/median_time_s").unwrap().frames("dof"),
        1
    );
    std::fs::remove_file(&file).ok();
}

#[test]
fn not_a_recording_is_an_error() {
    let file = std::env::temp_dir().join(format!("armplan-viz-{}-bad.rrd", std::process::id()));
    std::fs::write(&file, b"not an rrd file at all").unwrap();
    let e = read_recording(&file).unwrap_err();
    assert!(matches!(e, armplan::Error::Recording { .. }), "{e}");
    std::fs::remove_file(&file).ok();
}

#[test]
fn cli_plan_view_and_grid_write_recordings() {
    let plan = tmp("cli-plan");
    let out = std::env::temp_dir().join(format!("armplan-viz-{}-traj.json", std::process::id()));
    let (ok, stdout, err) = common::armplan(&[
        "plan",
        "--rrd",
        plan.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(
        stdout
            .lines()
            .any(|l| l == format!("recording: {}", plan.display())),
        "{stdout}"
    );
    assert!(std::fs::metadata(&plan).unwrap().len() > 0);
    let s = read_recording(&plan).unwrap();
    let points = serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(&out).unwrap())
        .unwrap()["points"]
        .as_array()
        .unwrap()
        .len();
    assert_eq!(
        s.entity("world/robot/panda_hand").unwrap().frames(TIME),
        points
    );
    assert!(s.entity("world/search/edges").is_some());

    let view = tmp("cli-view");
    let (ok, stdout, err) = common::armplan(&[
        "view",
        "scenes/panda_shelf.toml",
        "--q",
        "0,-0.785,0,-2.356,0,1.571,0.785",
        "--rrd",
        view.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    assert!(stdout.contains("recording: "), "{stdout}");
    let s = read_recording(&view).unwrap();
    let hand = s.entity("world/robot/panda_hand").unwrap();
    assert!(hand.temporal_rows.is_empty() && hand.static_rows == 1);

    let grid = tmp("cli-grid");
    let (ok, stdout, err) = common::armplan(&[
        "grid",
        "scenes/maps/office.yaml",
        "--start",
        "2,2",
        "--goal",
        "37,15",
        "--algo",
        "dstar-lite",
        "--block",
        "11,5",
        "--rrd",
        grid.to_str().unwrap(),
    ]);
    assert!(ok, "{err}\n{stdout}");
    assert!(stdout.lines().any(|l| l == "replans: 1"), "{stdout}");
    let walked: usize = stdout
        .lines()
        .find_map(|l| l.strip_prefix("walked: "))
        .and_then(|l| l.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{stdout}"));
    let s = read_recording(&grid).unwrap();
    assert!(s.entity("grid/map").is_some() && s.entity("grid/path").is_some());
    let robot = s.entity("grid/dstar/robot").unwrap();
    assert_eq!(robot.frames("replan_step"), walked + 1);
    for f in [plan, view, grid, out] {
        std::fs::remove_file(f).ok();
    }
}

#[test]
fn cli_bench_logs_its_summary() {
    let file = tmp("cli-bench");
    let out = std::env::temp_dir().join(format!("armplan-viz-{}-bench-out", std::process::id()));
    let (ok, stdout, err) = common::armplan(&[
        "bench",
        "scenes/bench/dof.toml",
        "--runs",
        "1",
        "--planner",
        "rrt-connect",
        "--out",
        out.to_str().unwrap(),
        "--rrd",
        file.to_str().unwrap(),
    ]);
    assert!(ok, "{stdout}\n{err}");
    assert!(stdout.contains(&format!("recording: {}", file.display())));
    let s = read_recording(&file).unwrap();
    // One point per DoF of the suite on the `dof` timeline.
    let e = s.entity("bench/rrt-connect/success_rate").unwrap();
    assert_eq!(
        e.times["dof"].iter().copied().collect::<Vec<_>>(),
        vec![2, 3, 4, 6, 7, 10, 14, 20, 30]
    );
    assert_eq!(
        s.entity("bench/rrt-connect/median_time_s")
            .unwrap()
            .frames("dof"),
        9
    );
    std::fs::remove_file(&file).ok();
    std::fs::remove_dir_all(&out).ok();
}
