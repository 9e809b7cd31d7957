//! Differential checks (issue #15 item 5):
//!
//! * the sphere checker against the exact (parry3d) checker on random
//!   scenes with every obstacle shape — cuboid, sphere, cylinder, capsule,
//!   triangle mesh, point cloud — near the origin and with robot and scene
//!   moved out to the range cap (±1e4 m): with a covering sphere model no
//!   exact collision may be missed (tests/conservative.rs covers the four
//!   primitives near the origin in more configurations);
//! * every grid planner on random maps (free, occupied and unknown cells,
//!   4- and 8-connected, with and without corner cutting) against a
//!   brute-force O(n²) Dijkstra written here from the move rule;
//! * graph searches against brute-force path enumeration, costs near the
//!   `f64` overflow included: a goal reachable only through paths whose cost
//!   overflows is [`Error::CostOverflow`], never "no path".

use crate::common;

use std::sync::Arc;

use armplan::collision::world::{Obstacle, ObstacleShape};
use armplan::collision::{CollisionChecker, ExactChecker, StateChecker, World};
use armplan::graph::{Graph, NamedGraph};
use armplan::grid::{
    dijkstra_distances, CellState, Connectivity, DStarLite, GridAlgorithm, GridPath, GridSearch,
    GridSettings, Heuristic, NavigationFunction, OccupancyGrid,
};
use armplan::math::pose_rpy;
use armplan::mesh::TriangleMesh;
use armplan::scene::{Setup, SetupOptions};
use armplan::Error;
use nalgebra::{Isometry3, Vector3};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A small deterministic PRNG (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

// ---------------------------------------------------------------- sphere vs exact

/// A closed box mesh of half extents `h` (12 triangles, outward normals).
fn box_mesh(h: [f32; 3]) -> TriangleMesh {
    let mut vertices = Vec::new();
    for i in 0..8 {
        vertices.push([
            if i & 1 == 0 { -h[0] } else { h[0] },
            if i & 2 == 0 { -h[1] } else { h[1] },
            if i & 4 == 0 { -h[2] } else { h[2] },
        ]);
    }
    let triangles = vec![
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6],
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7],
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5],
    ];
    TriangleMesh {
        vertices,
        triangles,
    }
}

/// Random obstacles of every shape around `center` (the robot's base).
fn every_shape(rng: &mut Rng, center: [f64; 3], n: usize) -> Vec<Obstacle> {
    let mut out = Vec::new();
    for i in 0..n {
        let p = [
            center[0] + rng.range(-0.8, 0.8),
            center[1] + rng.range(-0.8, 0.8),
            center[2] + rng.range(0.0, 1.0),
        ];
        let rpy = [
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
            rng.range(-3.0, 3.0),
        ];
        let shape = match i % 6 {
            0 => ObstacleShape::Cuboid {
                size: [
                    rng.range(0.02, 0.2),
                    rng.range(0.02, 0.2),
                    rng.range(0.02, 0.2),
                ],
            },
            1 => ObstacleShape::Sphere {
                radius: rng.range(0.02, 0.1),
            },
            2 => ObstacleShape::Cylinder {
                radius: rng.range(0.02, 0.08),
                length: rng.range(0.05, 0.3),
            },
            3 => ObstacleShape::Capsule {
                radius: rng.range(0.02, 0.06),
                length: rng.range(0.05, 0.3),
            },
            4 => ObstacleShape::Mesh {
                mesh: Arc::new(box_mesh([
                    rng.range(0.02, 0.15) as f32,
                    rng.range(0.02, 0.15) as f32,
                    rng.range(0.02, 0.15) as f32,
                ])),
                file: "<box mesh>".into(),
            },
            _ => {
                let k = 5 + rng.below(60);
                let pts = (0..k)
                    .map(|_| {
                        [
                            rng.range(-0.15, 0.15) as f32,
                            rng.range(-0.15, 0.15) as f32,
                            rng.range(-0.15, 0.15) as f32,
                        ]
                    })
                    .collect();
                ObstacleShape::Points {
                    points: Arc::new(pts),
                    radius: rng.range(0.0, 0.03),
                }
            }
        };
        out.push(Obstacle::new(format!("o{i}"), pose_rpy(p, rpy), shape));
    }
    out
}

/// Exact collisions missed by the spheres, over `n` random configurations
/// with robot and obstacles moved by `offset` (m); also returns the number
/// of exact collisions seen (the test must say something).
fn sphere_vs_exact(scene: &str, offset: [f64; 3], seed: u64, n: usize) -> (usize, Vec<String>) {
    let s = Setup::load(
        format!("{ROOT}/scenes/{scene}.toml"),
        &SetupOptions::default(),
    )
    .unwrap();
    let root = Isometry3::translation(offset[0], offset[1], offset[2]) * s.robot.root_pose();
    let robot = Arc::new(s.robot.as_ref().clone().with_root_pose(root).unwrap());
    let mut rng = Rng(seed);
    let mut obstacles: Vec<Obstacle> = s
        .world
        .obstacles()
        .iter()
        .map(|o| {
            let mut o = o.clone();
            o.pose = Isometry3::from_parts(
                (o.pose.translation.vector + Vector3::from(offset)).into(),
                o.pose.rotation,
            );
            o
        })
        .collect();
    obstacles.extend(every_shape(&mut rng, offset, 30));
    let world = Arc::new(World::new(obstacles, "<every shape>").unwrap());
    let spheres = CollisionChecker::new(
        robot.clone(),
        s.checker.spheres().clone(),
        world.clone(),
        s.acm.clone(),
    )
    .unwrap();
    let exact = ExactChecker::new(robot.clone(), world, s.acm.clone()).unwrap();
    let limits = robot.position_limits();
    let mut hits = 0;
    let mut missed = Vec::new();
    for _ in 0..n {
        let q: Vec<f64> = limits.iter().map(|&(a, b)| rng.range(a, b)).collect();
        if !exact.is_collision_free(&q).unwrap() {
            hits += 1;
            if spheres.is_valid(&q) && missed.len() < 5 {
                missed.push(format!("{:?} at {q:?}", exact.contacts(&q).unwrap()));
            }
        }
    }
    (hits, missed)
}

fn assert_conservative(scene: &str, seed: u64) {
    for offset in [
        [0.0, 0.0, 0.0],
        [9990.0, -9990.0, 0.0],
        [-7000.0, 5000.0, -9990.0],
        [9998.0, 9998.0, 9998.0],
    ] {
        let (hits, missed) = sphere_vs_exact(scene, offset, seed, 1500);
        assert!(
            hits > 100,
            "{scene} at {offset:?}: only {hits} exact collisions"
        );
        assert!(
            missed.is_empty(),
            "{scene} at {offset:?}: {} of {hits} exact collisions missed by the spheres:\n{}",
            missed.len(),
            missed.join("\n")
        );
    }
}

#[test]
fn panda_spheres_miss_no_exact_collision_with_any_shape_up_to_the_range_cap() {
    assert_conservative("panda_table", 7);
}

#[test]
fn ur5_spheres_miss_no_exact_collision_with_any_shape_up_to_the_range_cap() {
    assert_conservative("ur5_table", 8);
}

// ---------------------------------------------------------------- grids

fn free(g: &OccupancyGrid, x: i64, y: i64) -> bool {
    g.contains(x, y) && g.is_free(x as usize, y as usize)
}

/// The move rule, written out: a step to a free neighbour; a diagonal step
/// needs both orthogonal neighbours free (one, with corner cutting).
fn step_ok(g: &OccupancyGrid, a: (usize, usize), b: (usize, usize), st: &GridSettings) -> bool {
    let (ax, ay, bx, by) = (a.0 as i64, a.1 as i64, b.0 as i64, b.1 as i64);
    let (dx, dy) = (bx - ax, by - ay);
    if dx.abs() > 1 || dy.abs() > 1 || (dx == 0 && dy == 0) || !free(g, bx, by) {
        return false;
    }
    if dx != 0 && dy != 0 {
        if st.connectivity == Connectivity::Four {
            return false;
        }
        let (p, q) = (free(g, ax + dx, ay), free(g, ax, ay + dy));
        return if st.corner_cutting { p || q } else { p && q };
    }
    true
}

/// Brute-force Dijkstra: O(n²) selection of the closest open cell, every
/// neighbour tried by [`step_ok`]. Distances from `s` (∞ where unreachable).
fn brute_dijkstra(g: &OccupancyGrid, s: (usize, usize), st: &GridSettings) -> Vec<f64> {
    let (w, h) = (g.width(), g.height());
    let mut dist = vec![f64::INFINITY; w * h];
    let mut done = vec![false; w * h];
    dist[s.1 * w + s.0] = 0.0;
    loop {
        let mut best = None;
        for i in 0..w * h {
            if !done[i] && dist[i].is_finite() && best.is_none_or(|b: usize| dist[i] < dist[b]) {
                best = Some(i);
            }
        }
        let Some(u) = best else { break };
        done[u] = true;
        let (ux, uy) = (u % w, u / w);
        for dy in -1i64..=1 {
            for dx in -1i64..=1 {
                let (vx, vy) = (ux as i64 + dx, uy as i64 + dy);
                if !g.contains(vx, vy) || !step_ok(g, (ux, uy), (vx as usize, vy as usize), st) {
                    continue;
                }
                let v = vy as usize * w + vx as usize;
                let c = if dx != 0 && dy != 0 {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                };
                if dist[u] + c < dist[v] {
                    dist[v] = dist[u] + c;
                }
            }
        }
    }
    dist
}

/// A returned path: from `s` to `t`, legal steps, length = sum of its steps.
fn path_ok(
    g: &OccupancyGrid,
    p: &GridPath,
    s: (usize, usize),
    t: (usize, usize),
    st: &GridSettings,
) -> Result<(), String> {
    if p.cells.first() != Some(&s) || p.cells.last() != Some(&t) {
        return Err(format!("ends {:?}", p.cells));
    }
    let mut len = 0.0;
    for w in p.cells.windows(2) {
        if !step_ok(g, w[0], w[1], st) {
            return Err(format!("illegal step {:?} -> {:?}", w[0], w[1]));
        }
        len += if w[0].0 != w[1].0 && w[0].1 != w[1].1 {
            std::f64::consts::SQRT_2
        } else {
            1.0
        };
    }
    if (len - p.length).abs() > 1e-9 {
        return Err(format!("length {} but steps sum to {len}", p.length));
    }
    Ok(())
}

fn random_map(rng: &mut Rng) -> OccupancyGrid {
    let (w, h) = (1 + rng.below(24), 1 + rng.below(24));
    let (blocked, unknown) = (rng.below(45), rng.below(10));
    let cells = (0..w * h)
        .map(|_| {
            let r = rng.below(100);
            if r < blocked {
                CellState::Occupied
            } else if r < blocked + unknown {
                CellState::Unknown
            } else {
                CellState::Free
            }
        })
        .collect();
    OccupancyGrid::from_cells(w, h, cells).unwrap()
}

fn random_free(rng: &mut Rng, g: &OccupancyGrid) -> Option<(usize, usize)> {
    if g.free_count() == 0 {
        return None;
    }
    loop {
        let c = (rng.below(g.width()), rng.below(g.height()));
        if g.is_free(c.0, c.1) {
            return Some(c);
        }
    }
}

#[test]
fn grid_planners_equal_brute_force_dijkstra_on_random_maps() {
    let mut rng = Rng(2024);
    let mut ws = GridSearch::new();
    let (mut solved, mut unsolvable) = (0, 0);
    for trial in 0..600 {
        let g = random_map(&mut rng);
        let (Some(s), Some(t)) = (random_free(&mut rng, &g), random_free(&mut rng, &g)) else {
            continue;
        };
        for (conn, cc) in [
            (Connectivity::Four, false),
            (Connectivity::Eight, false),
            (Connectivity::Eight, true),
        ] {
            let st = GridSettings {
                corner_cutting: cc,
                ..GridSettings::with_connectivity(conn)
            };
            let brute = brute_dijkstra(&g, s, &st);
            let want = brute[t.1 * g.width() + t.0];
            if want.is_finite() {
                solved += 1;
            } else {
                unsolvable += 1;
            }
            let ctx = format!("trial {trial} {conn:?} corner_cutting {cc} {s:?} -> {t:?}");
            // Distances to every cell.
            let d = dijkstra_distances(&g, s, &st).unwrap();
            for (i, (a, b)) in d.iter().zip(&brute).enumerate() {
                assert!(
                    a == b || (a - b).abs() < 1e-9,
                    "{ctx}: dijkstra_distances cell {i}: {a} vs {b}"
                );
            }
            let nav = NavigationFunction::compute(&g, t, &st).unwrap();
            let mut results: Vec<(&str, armplan::Result<GridPath>)> = vec![
                (
                    "dijkstra",
                    ws.search(GridAlgorithm::Dijkstra, &g, s, t, &st),
                ),
                ("astar", ws.search(GridAlgorithm::Astar, &g, s, t, &st)),
                ("wavefront", nav.descend(&g, s)),
                ("dstar_lite", DStarLite::new(&g, s, t, &st).unwrap().plan()),
            ];
            for hz in [Heuristic::Euclidean, Heuristic::Zero, Heuristic::Octile] {
                let sh = GridSettings {
                    heuristic: hz,
                    ..st
                };
                results.push((
                    "astar/heuristic",
                    ws.search(GridAlgorithm::Astar, &g, s, t, &sh),
                ));
            }
            if conn == Connectivity::Four {
                results.push(("bfs", ws.search(GridAlgorithm::Bfs, &g, s, t, &st)));
                let sh = GridSettings {
                    heuristic: Heuristic::Manhattan,
                    ..st
                };
                results.push((
                    "astar/manhattan",
                    ws.search(GridAlgorithm::Astar, &g, s, t, &sh),
                ));
            }
            if conn == Connectivity::Eight && !cc {
                results.push(("jps", ws.search(GridAlgorithm::Jps, &g, s, t, &st)));
            }
            for (name, r) in results {
                match r {
                    Ok(p) => {
                        path_ok(&g, &p, s, t, &st).unwrap_or_else(|e| panic!("{ctx}: {name}: {e}"));
                        assert!(
                            (p.length - want).abs() < 1e-9,
                            "{ctx}: {name} length {} vs brute force {want}",
                            p.length
                        );
                    }
                    Err(Error::NoPath { .. }) => {
                        assert!(
                            want.is_infinite(),
                            "{ctx}: {name} says no path, brute force {want}"
                        )
                    }
                    Err(e) => panic!("{ctx}: {name}: {e}"),
                }
            }
            // Weighted A*: a legal path within the weight's bound.
            let sw = GridSettings { weight: 2.5, ..st };
            match ws.search(GridAlgorithm::Astar, &g, s, t, &sw) {
                Ok(p) => {
                    path_ok(&g, &p, s, t, &st).unwrap_or_else(|e| panic!("{ctx}: weighted: {e}"));
                    assert!(
                        p.length <= 2.5 * want + 1e-9,
                        "{ctx}: weighted {} vs {want}",
                        p.length
                    );
                }
                Err(Error::NoPath { .. }) => assert!(want.is_infinite(), "{ctx}: weighted"),
                Err(e) => panic!("{ctx}: weighted: {e}"),
            }
        }
    }
    assert!(
        solved > 500 && unsolvable > 50,
        "{solved} solved, {unsolvable} unsolvable"
    );
}

// ---------------------------------------------------------------- graphs

/// Brute force over every simple path from `a` to `b`: the least cost as
/// summed along the path (`None`: unreachable; `Some(∞)`: every path's sum
/// overflows).
fn brute_paths(adj: &[Vec<(usize, f64)>], a: usize, b: usize) -> Option<f64> {
    fn go(
        adj: &[Vec<(usize, f64)>],
        u: usize,
        b: usize,
        cost: f64,
        seen: &mut Vec<bool>,
        best: &mut Option<f64>,
    ) {
        if u == b {
            *best = Some(best.map_or(cost, |x: f64| x.min(cost)));
            return;
        }
        for &(v, c) in &adj[u] {
            if !seen[v] {
                seen[v] = true;
                go(adj, v, b, cost + c, seen, best);
                seen[v] = false;
            }
        }
    }
    let mut seen = vec![false; adj.len()];
    seen[a] = true;
    let mut best = None;
    go(adj, a, b, 0.0, &mut seen, &mut best);
    best
}

#[test]
fn graph_searches_equal_brute_force_with_costs_near_overflow() {
    let mut rng = Rng(99);
    let (mut overflowed, mut unreachable, mut found) = (0, 0, 0);
    for trial in 0..3000 {
        let n = 2 + rng.below(6);
        let directed = rng.below(2) == 0;
        let mut g = Graph::with_nodes(n, directed);
        let mut adj = vec![Vec::new(); n];
        for _ in 0..rng.below(2 * n + 1) {
            let (u, v) = (rng.below(n), rng.below(n));
            let c = match rng.below(4) {
                0 => rng.range(0.0, 10.0),
                1 => f64::MAX,
                2 => rng.range(0.5, 1.0) * f64::MAX,
                _ => rng.range(0.2, 0.6) * f64::MAX,
            };
            g.add_edge(u, v, c).unwrap();
            adj[u].push((v, c));
            if !directed && u != v {
                adj[v].push((u, c));
            }
        }
        let (a, b) = (rng.below(n), rng.below(n));
        let want = brute_paths(&adj, a, b);
        let ctx = format!("trial {trial}: {n} nodes, directed {directed}, {a} -> {b}, {adj:?}");
        let searches = [
            ("dijkstra", g.dijkstra(a, b)),
            ("astar", g.astar(a, b, |_| 0.0)),
            ("weighted", g.weighted_astar(a, b, |_| 0.0, 2.0)),
            ("bidirectional", g.bidirectional_dijkstra(a, b)),
        ];
        match want {
            None => unreachable += 1,
            Some(c) if c.is_infinite() => overflowed += 1,
            Some(_) => found += 1,
        }
        for (name, r) in searches {
            match (want, r) {
                (None, Err(Error::NoPath { .. })) => {}
                (Some(c), Err(Error::CostOverflow { .. })) if c.is_infinite() => {}
                (Some(c), Ok(r)) if c.is_finite() => {
                    assert!(
                        (r.cost - c).abs() <= 1e-12 * c.max(1.0),
                        "{ctx}: {name} cost {} vs brute force {c}",
                        r.cost
                    );
                    assert_eq!(
                        g.path_cost(&r.path).map(|x| x.is_finite()),
                        Some(true),
                        "{ctx}: {name}"
                    );
                }
                (w, r) => panic!("{ctx}: {name}: brute force {w:?}, search {r:?}"),
            }
        }
        // Breadth-first: fewest edges; its cost sum may overflow on its own.
        match (want, g.bfs(a, b)) {
            (None, Err(Error::NoPath { .. })) => {}
            (Some(_), Ok(r)) => assert!(r.cost.is_finite(), "{ctx}: bfs cost {}", r.cost),
            (Some(_), Err(Error::CostOverflow { .. })) => {}
            (w, r) => panic!("{ctx}: bfs: brute force {w:?}, search {r:?}"),
        }
    }
    assert!(
        overflowed > 100 && unreachable > 100 && found > 100,
        "{overflowed} {unreachable} {found}"
    );
}

#[test]
fn graph_file_costs_that_overflow_are_an_overflow_error() {
    let toml = "[[edges]]\nfrom = \"A\"\nto = \"B\"\ncost = 1e308\n\n\
                [[edges]]\nfrom = \"B\"\nto = \"C\"\ncost = 1e308\n\n\
                [[edges]]\nfrom = \"D\"\nto = \"E\"\ncost = 1.0\n";
    let g = NamedGraph::from_toml_str(toml, "<overflow>").unwrap();
    assert_eq!(g.dijkstra("A", "B").unwrap().cost, 1e308);
    for r in [
        g.dijkstra("A", "C"),
        g.astar("A", "C"),
        g.bfs("A", "C"),
        g.bidirectional_dijkstra("A", "C"),
    ] {
        match r {
            Err(e @ Error::CostOverflow { .. }) => {
                let m = e.to_string();
                assert!(
                    m.contains("'A'") && m.contains("'C'") && m.contains("overflows"),
                    "{m}"
                );
            }
            other => panic!("{other:?}"),
        }
    }
    assert!(matches!(g.dijkstra("A", "E"), Err(Error::NoPath { .. })));
    // The CLI says so too, for every algorithm.
    let dir = std::env::temp_dir().join(format!("armplan-differential-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("overflow.toml");
    std::fs::write(&f, toml).unwrap();
    for algo in ["dijkstra", "astar", "bfs", "bidirectional"] {
        let out = common::command()
            .args([
                "graph",
                f.to_str().unwrap(),
                "--from",
                "A",
                "--to",
                "C",
                "--algo",
                algo,
            ])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && err.contains("overflows"),
            "{algo}: {err}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
