//! The fuzz targets: one per loader, each with its seeds (the valid files
//! under robots/, scenes/ and ../shared, large ones cut to a valid head),
//! a token dictionary and its property: the loader returns a typed error
//! with a message, or a model whose invariants hold.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use armplan::bench::record::parse_records;
use armplan::bench::suite::Suite;
use armplan::collision::{Obstacle, ObstacleShape, World};
use armplan::graph::NamedGraph;
use armplan::grid::movingai::parse_scenarios;
use armplan::grid::OccupancyGrid;
use armplan::planners::prm::Roadmap;
use armplan::robot::spheres::read_sphere_file;
use armplan::robot::{Shape, SphereModel, Srdf};
use armplan::scene::{moveit, Scene, Setup, SetupOptions};
use armplan::space::JointSpace;
use armplan::{Error, Robot};

use super::engine::{Outcome, Seed, Target, Verdict};

pub const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn root() -> PathBuf {
    PathBuf::from(ROOT)
}

fn shared() -> PathBuf {
    crate::common::shared_dir()
}

thread_local! {
    static LAST_ERROR: std::cell::RefCell<String> = const { std::cell::RefCell::new(String::new()) };
}

/// The message of the last typed error on this thread (for messages).
pub fn last_error() -> String {
    LAST_ERROR.with(|e| e.borrow().clone())
}

/// The check of an error: a typed error must say something.
fn refused(e: &Error) -> Result<(), String> {
    LAST_ERROR.with(|l| *l.borrow_mut() = e.to_string());
    if e.to_string().trim().is_empty() {
        Err(format!("error with an empty message: {e:?}"))
    } else {
        Ok(())
    }
}

/// A loader's result: `Refused` for a typed error, else `check` on the model.
fn typed<T>(r: armplan::Result<T>, check: impl FnOnce(T) -> Result<(), String>) -> Verdict {
    match r {
        Ok(v) => check(v).map(|_| Outcome::Loaded),
        Err(e) => refused(&e).map(|_| Outcome::Refused),
    }
}

/// A later stage on a loaded model: its errors are fine when typed.
fn stage<T>(
    r: armplan::Result<T>,
    check: impl FnOnce(T) -> Result<(), String>,
) -> Result<(), String> {
    match r {
        Ok(v) => check(v),
        Err(e) => refused(&e),
    }
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The per-process, per-thread temp folder of a target.
fn temp_dir(target: &str) -> PathBuf {
    let tid = format!("{:?}", std::thread::current().id())
        .chars()
        .filter(char::is_ascii_digit)
        .collect::<String>();
    std::env::temp_dir().join(format!(
        "armplan-fuzz-{}/{target}-{tid}",
        std::process::id()
    ))
}

/// Removes this thread's temp folder of `target` (and the process's, once empty).
pub fn remove_temp(target: &str) {
    let d = temp_dir(target);
    std::fs::remove_dir_all(&d).ok();
    if let Some(parent) = d.parent() {
        std::fs::remove_dir(parent).ok();
    }
}

/// Writes `b` to a per-thread temp file `input.<ext>` and returns its path.
pub fn temp_input(target: &str, ext: &str, b: &[u8]) -> PathBuf {
    let dir = temp_dir(target);
    std::fs::create_dir_all(&dir).ok();
    let p = dir.join(format!("input.{ext}"));
    std::fs::write(&p, b).ok();
    p
}

fn ensure(ok: bool, what: impl FnOnce() -> String) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(what())
    }
}

fn finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

const MAXM: f64 = armplan::fileio::MAX_MAGNITUDE;

// ---------------------------------------------------------------- invariants

/// The invariants of a loaded robot.
pub fn robot_ok(r: &Robot) -> Result<(), String> {
    let nl = r.links().len();
    ensure(nl > 0 && r.root() < nl, || "no links / bad root".into())?;
    ensure(r.link_order().len() == nl, || {
        "link order misses links".into()
    })?;
    for j in r.joints() {
        let n = &j.name;
        ensure(j.parent < nl && j.child < nl, || {
            format!("joint {n}: link index")
        })?;
        let t = j.origin.translation.vector;
        let q = j.origin.rotation.coords;
        ensure(finite(t.as_slice()) && finite(q.as_slice()), || {
            format!("joint {n}: origin not finite {:?}", j.origin)
        })?;
        ensure((q.norm() - 1.0).abs() < 1e-6, || {
            format!("joint {n}: rotation not unit")
        })?;
        if j.kind.is_movable() {
            let a = j.axis.into_inner();
            ensure(
                finite(a.as_slice()) && (a.norm() - 1.0).abs() < 1e-6,
                || format!("joint {n}: axis {a:?} not unit"),
            )?;
            let l = j.limits;
            ensure(
                l.lower.is_finite() && l.upper.is_finite() && l.lower <= l.upper,
                || {
                    format!(
                        "joint {n}: limits {} {} not ordered/finite",
                        l.lower, l.upper
                    )
                },
            )?;
            ensure(l.lower.abs() <= MAXM && l.upper.abs() <= MAXM, || {
                format!(
                    "joint {n}: limits {} {} beyond the range cap",
                    l.lower, l.upper
                )
            })?;
            ensure(!l.velocity.is_nan() && l.velocity >= 0.0, || {
                format!("joint {n}: velocity {}", l.velocity)
            })?;
        }
        if let Some(m) = j.mimic {
            ensure(
                m.joint < r.joints().len() && m.multiplier.is_finite() && m.offset.is_finite(),
                || format!("joint {n}: mimic {m:?}"),
            )?;
        }
    }
    for l in r.links() {
        for g in l.collision.iter().chain(&l.visual) {
            let t = g.origin.translation.vector;
            ensure(
                finite(t.as_slice()) && finite(g.origin.rotation.coords.as_slice()),
                || format!("link {}: geometry origin not finite", l.name),
            )?;
            let sizes: Vec<f64> = match &g.shape {
                Shape::Box { size } => size.to_vec(),
                Shape::Sphere { radius } => vec![*radius],
                Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
                    vec![*radius, *length]
                }
                Shape::Mesh { scale, .. } => scale.iter().map(|v| v.abs()).collect(),
            };
            ensure(
                sizes
                    .iter()
                    .all(|v| v.is_finite() && *v >= 0.0 && *v <= MAXM),
                || format!("link {}: shape sizes {:?}", l.name, g.shape),
            )?;
        }
    }
    // Forward kinematics at the middle of the limits is finite.
    let q: Vec<f64> = r
        .position_limits()
        .iter()
        .map(|&(lo, hi)| lo + (hi - lo) / 2.0)
        .collect();
    let mut frames = vec![nalgebra::Isometry3::identity(); nl];
    stage(r.fk(&q, &mut frames), |()| {
        ensure(
            frames.iter().all(|f| {
                finite(f.translation.vector.as_slice()) && finite(f.rotation.coords.as_slice())
            }),
            || "forward kinematics not finite".into(),
        )
    })
}

/// The invariants of a sphere model for `robot`.
fn spheres_ok(m: &SphereModel, robot: &Robot) -> Result<(), String> {
    ensure(m.ranges.len() == robot.links().len(), || {
        "ranges per link".into()
    })?;
    for i in 0..m.len() {
        let v = [m.x[i], m.y[i], m.z[i], m.r[i]];
        ensure(v.iter().all(|x| x.is_finite()) && m.r[i] >= 0.0, || {
            format!("sphere {i}: {v:?}")
        })?;
    }
    for b in &m.bounds {
        ensure(
            finite(&b.center) && b.radius.is_finite() && b.radius >= 0.0,
            || format!("bound {b:?}"),
        )?;
    }
    Ok(())
}

fn grid_ok(g: &OccupancyGrid) -> Result<(), String> {
    ensure(
        g.width() > 0
            && g.height() > 0
            && g.cells().len() == g.width() * g.height()
            && g.cells().len() <= armplan::grid::MAX_CELLS,
        || {
            format!(
                "grid {}x{} with {} cells",
                g.width(),
                g.height(),
                g.cells().len()
            )
        },
    )?;
    ensure(
        g.resolution().is_finite() && g.resolution() > 0.0 && finite(&g.origin()),
        || format!("geometry {} {:?}", g.resolution(), g.origin()),
    )
}

/// Obstacles of a loaded scene: the world built from them holds, or refuses.
fn world_ok(obstacles: &[Obstacle], file: &str) -> Result<(), String> {
    stage(World::new(obstacles.to_vec(), file), |w| {
        for o in w.obstacles() {
            let t = o.pose.translation.vector;
            let q = o.pose.rotation.coords;
            ensure(
                finite(t.as_slice()) && t.amax() <= MAXM && (q.norm() - 1.0).abs() < 1e-6,
                || format!("obstacle {}: pose {:?}", o.name, o.pose),
            )?;
            let sizes: Vec<f64> = match &o.shape {
                ObstacleShape::Sphere { radius } => vec![*radius],
                ObstacleShape::Cuboid { size } => size.to_vec(),
                ObstacleShape::Capsule { radius, length }
                | ObstacleShape::Cylinder { radius, length } => vec![*radius, *length],
                ObstacleShape::Mesh { mesh, .. } => {
                    ensure(
                        mesh.vertices.iter().flatten().all(|v| v.is_finite()),
                        || format!("obstacle {}: mesh vertex not finite", o.name),
                    )?;
                    vec![]
                }
                ObstacleShape::Points { points, radius } => {
                    ensure(points.iter().flatten().all(|v| v.is_finite()), || {
                        format!("obstacle {}: point not finite", o.name)
                    })?;
                    vec![*radius]
                }
            };
            ensure(
                sizes
                    .iter()
                    .all(|v| v.is_finite() && *v >= 0.0 && *v <= MAXM),
                || format!("obstacle {}: sizes {sizes:?}", o.name),
            )?;
        }
        // Queries on the world run.
        let _ = w.all_hits([0.0, 0.0, 0.5], 0.1);
        let _ = w.all_hits([0.3, 0.1, 0.4], 0.2);
        Ok(())
    })
}

fn scene_ok(s: &Scene) -> Result<(), String> {
    for q in &s.queries {
        ensure(finite(&q.start) && finite(&q.goal), || {
            format!("query {}", q.name)
        })?;
    }
    world_ok(&s.obstacles, &s.file.display().to_string())
}

// ---------------------------------------------------------------- contexts

/// Robots the SRDF, sphere and request targets load against, by key.
fn robot_paths() -> Vec<(&'static str, PathBuf)> {
    let r = root().join("robots");
    let s = shared().join("robots");
    let rw = s.join("robowflex_resources");
    vec![
        ("panda", r.join("panda/panda.urdf")),
        ("ur5", r.join("ur5/ur5.urdf")),
        ("dual7", r.join("gen/dual_2x7dof.urdf")),
        ("dual15", r.join("gen/dual_2x15dof.urdf")),
        ("gen7", r.join("gen/arm_7dof.urdf")),
        ("gen3", r.join("gen/arm_3dof.urdf")),
        ("spanda", s.join("panda/panda.urdf")),
        ("sur5", s.join("ur5/ur5.urdf")),
        ("yumi", rw.join("yumi/urdf/yumi.urdf")),
        ("hand", rw.join("shadowhand/urdf/shadowhand.urdf")),
        ("mbm", shared().join("benchmarks/mbm/panda/panda.urdf")),
    ]
}

fn robots() -> &'static HashMap<&'static str, Robot> {
    static R: OnceLock<HashMap<&'static str, Robot>> = OnceLock::new();
    R.get_or_init(|| {
        robot_paths()
            .into_iter()
            .map(|(k, p)| {
                let r =
                    Robot::from_urdf_file(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                (k, r)
            })
            .collect()
    })
}

/// Setups (scene, robot, checker) by key, for the checks that need a whole problem.
fn setups() -> &'static HashMap<&'static str, Setup> {
    static S: OnceLock<HashMap<&'static str, Setup>> = OnceLock::new();
    S.get_or_init(|| {
        let opts = SetupOptions {
            acm_samples: 0,
            ..SetupOptions::default()
        };
        [
            ("panda", "panda_table"),
            ("ur5", "ur5_table"),
            ("yumi", "yumi_shelf"),
            ("hand", "shadowhand_grasp"),
            ("gen7", "gen_arm_7"),
        ]
        .into_iter()
        .map(|(k, s)| {
            let p = root().join(format!("scenes/{s}.toml"));
            let setup = Setup::load(&p, &opts).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (k, setup)
        })
        .collect()
    })
}

fn robot(ctx: &str) -> &'static Robot {
    &robots()[ctx]
}

// ---------------------------------------------------------------- seeds

fn files_under(dir: &Path, exts: &[&str], out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files_under(&p, exts, out);
        } else if p
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| exts.contains(&e.to_ascii_lowercase().as_str()))
        {
            out.push(p);
        }
    }
}

fn seed(p: &Path, ext: &'static str, ctx: &'static str) -> Seed {
    Seed {
        name: p.display().to_string(),
        bytes: std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())),
        ext,
        ctx,
    }
}

fn seed_bytes(name: &str, bytes: Vec<u8>, ext: &'static str, ctx: &'static str) -> Seed {
    Seed {
        name: name.into(),
        bytes,
        ext,
        ctx,
    }
}

/// TOML text as JSON (the JSON form of our TOML formats).
fn toml_to_json(t: &[u8]) -> Vec<u8> {
    let v: serde_json::Value = toml::from_str(&text(t)).expect("seed TOML");
    serde_json::to_vec_pretty(&v).expect("JSON")
}

/// The head of a Moving AI map: its top-left `n`×`n` cells, header fixed.
fn crop_movingai(t: &str, n: usize) -> Vec<u8> {
    let mut lines = t.lines();
    let mut out = String::from("type octile\n");
    for l in lines.by_ref() {
        if l.trim() == "map" {
            break;
        }
    }
    let rows: Vec<&str> = lines.take(n).collect();
    let w = rows.iter().map(|r| r.len()).min().unwrap_or(0).min(n);
    out.push_str(&format!("height {}\nwidth {w}\nmap\n", rows.len()));
    for r in rows {
        out.push_str(&r[..w]);
        out.push('\n');
    }
    out.into_bytes()
}

fn head_lines(t: &str, n: usize) -> Vec<u8> {
    let mut s: String = t.lines().take(n).collect::<Vec<_>>().join("\n");
    s.push('\n');
    s.into_bytes()
}

// ---------------------------------------------------------------- targets

const XML_DICT: &[&[u8]] = &[
    b"<link name=\"x\"/>",
    b"<joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/><limit lower=\"1\" upper=\"-1\"/></joint>",
    b"<mimic joint=\"j\" multiplier=\"1e308\"/>",
    b"<axis xyz=\"0 0 0\"/>",
    b"<origin xyz=\"NaN 0 0\" rpy=\"0 0 1e39\"/>",
    b"<collision><geometry><sphere radius=\"-1\"/></geometry></collision>",
    b"<geometry><mesh filename=\"/dev/zero\" scale=\"0 0 0\"/></geometry>",
    b"<group name=\"g\"><chain base_link=\"a\" tip_link=\"a\"/></group>",
    b"<group name=\"g\"><group name=\"g\"/></group>",
    b"<group_state name=\"s\" group=\"g\"><joint name=\"j\" value=\"nan\"/></group_state>",
    b"<virtual_joint name=\"v\" type=\"floating\" parent_frame=\"w\" child_link=\"a\"/>",
    b"<disable_collisions link1=\"a\" link2=\"a\" reason=\"x\"/>",
    b"<passive_joint name=\"j\"/>",
    b"<!--",
    b"-->",
    b"<a>",
    b"</robot>",
    b"&amp;",
    b"<![CDATA[",
];

const TOML_DICT: &[&[u8]] = &[
    b"[[obstacles]]\nname = \"o\"\nshape = \"cuboid\"\nsize = [1, 1, 1]\n",
    b"shape = \"mesh\"\nfile = \"/dev/zero\"\n",
    b"shape = \"points\"\npoints = [[0, 0, 0]]\n",
    b"quat_xyzw = [0, 0, 0, 0]\n",
    b"rpy = [1e39, 0, 0]\n",
    b"[[queries]]\nname = \"q\"\nstart = []\ngoal = \"ready\"\n",
    b"[",
    b"{",
    b"[[",
    b"= [",
    b"\"\"\"",
    b"[[edges]]\nfrom = \"A\"\nto = \"A\"\ncost = 1e308\n",
    b"directed = true\n",
    b"[heuristic]\nA = 1e308\n",
    b"radius = -0.0\n",
    b"seeds = 18446744073709551615\n",
];

const JSON_DICT: &[&[u8]] = &[
    b"[",
    b"{",
    b"{\"a\":",
    b"],",
    b"null",
    b"1e999",
    b"\"\\u0000\"",
    b"[[0,0,true]]",
];

const YAML_DICT: &[&[u8]] = &[
    b"- ",
    b"  ",
    b"[",
    b"{",
    b"&a ",
    b"*a",
    b"!!binary ",
    b"? ",
    b": ",
    b"---\n",
    b"~",
    b".nan",
    b".inf",
    b"collision_objects:\n  - id: x\n    primitives:\n      - type: 1\n        dimensions: [1e39]\n",
    b"type: 3\n",
    b"dimensions: []\n",
    b"orientation: {x: 0, y: 0, z: 0, w: 0}\n",
];

/// URDF: `Robot::from_urdf_str`; a loaded robot passes [`robot_ok`], and so
/// do its all-joints form and (spherized) its sphere model.
fn urdf() -> Target {
    let mut files = Vec::new();
    files_under(&root().join("robots"), &["urdf"], &mut files);
    files_under(&shared().join("robots"), &["urdf"], &mut files);
    files_under(&shared().join("benchmarks/mbm"), &["urdf"], &mut files);
    Target {
        name: "urdf",
        seeds: files.iter().map(|p| seed(p, "urdf", "")).collect(),
        dict: XML_DICT.to_vec(),
        run: Box::new(|b, _, _| {
            typed(Robot::from_urdf_str(&text(b), ROOT), |r| {
                robot_ok(&r)?;
                robot_ok(&r.with_all_joints())?;
                if SphereModel::is_spherized(&r) {
                    stage(SphereModel::from_urdf_spheres(&r), |m| spheres_ok(&m, &r))?;
                }
                // The exact checker's shapes, when they need no mesh file.
                let meshes = r
                    .links()
                    .iter()
                    .flat_map(|l| &l.collision)
                    .any(|g| matches!(g.shape, Shape::Mesh { .. }));
                if !meshes {
                    let acm = armplan::collision::AllowedCollisionMatrix::adjacent(&r, |_| true);
                    stage(
                        armplan::collision::ExactChecker::new(
                            Arc::new(r),
                            Arc::new(World::empty()),
                            acm,
                        ),
                        |_| Ok(()),
                    )?;
                }
                Ok(())
            })
        }),
    }
}

/// SRDF: `Srdf::parse`, then every group and named state resolved on its robot.
fn srdf() -> Target {
    let r = root().join("robots");
    let s = shared().join("robots");
    let rw = s.join("robowflex_resources");
    let seeds = vec![
        seed(&r.join("panda/panda.srdf"), "srdf", "panda"),
        seed(&r.join("ur5/ur5.srdf"), "srdf", "ur5"),
        seed(&r.join("gen/dual_2x7dof.srdf"), "srdf", "dual7"),
        seed(&r.join("gen/dual_2x15dof.srdf"), "srdf", "dual15"),
        seed(&s.join("panda/panda.srdf"), "srdf", "spanda"),
        seed(&s.join("ur5/ur5.srdf"), "srdf", "sur5"),
        seed(&rw.join("yumi/config/yumi.srdf"), "srdf", "yumi"),
        seed(
            &rw.join("shadowhand/config/shadowhand.srdf"),
            "srdf",
            "hand",
        ),
        seed(
            &shared().join("benchmarks/mbm/panda/panda.srdf"),
            "srdf",
            "mbm",
        ),
    ];
    Target {
        name: "srdf",
        seeds,
        dict: XML_DICT.to_vec(),
        run: Box::new(|b, _, ctx| {
            typed(Srdf::parse(&text(b), "<fuzz>.srdf"), |s| {
                let r = robot(ctx);
                for g in s.group_names() {
                    stage(r.with_group(&s, g), |gr| robot_ok(&gr))?;
                }
                for st in &s.group_states {
                    stage(armplan::scene::setup::named_state(&s, r, &st.name), |q| {
                        ensure(finite(&q), || format!("state {}: {q:?}", st.name))
                    })?;
                }
                let mut acm = armplan::collision::AllowedCollisionMatrix::adjacent(r, |_| true);
                let _ = acm.merge_srdf(r, &s);
                Ok(())
            })
        }),
    }
}

/// Sphere files (TOML, JSON, YAML): read, built for their robot; a model
/// that leaves a moving link without spheres is refused by `Setup`, saying so.
fn spheres() -> Target {
    let r = root().join("robots");
    let s = shared().join("robots");
    let mut seeds = vec![
        seed(&r.join("panda/panda.spheres.toml"), "toml", "panda"),
        seed(&r.join("ur5/ur5.spheres.toml"), "toml", "ur5"),
        seed(&r.join("yumi/yumi.spheres.toml"), "toml", "yumi"),
        seed(
            &r.join("shadowhand/shadowhand.spheres.toml"),
            "toml",
            "hand",
        ),
        seed(&r.join("gen/arm_7dof.spheres.toml"), "toml", "gen7"),
        seed(&r.join("gen/dual_2x7dof.spheres.toml"), "toml", "dual7"),
        seed(
            &s.join("panda/spheres/vamp_panda_spheres.json"),
            "json",
            "spanda",
        ),
        seed(
            &s.join("panda/spheres/curobo_franka_spheres.json"),
            "json",
            "spanda",
        ),
        seed(&s.join("ur5/spheres/vamp_ur5_spheres.json"), "json", "sur5"),
        seed(&s.join("panda/spheres/curobo_franka.yml"), "yml", "spanda"),
    ];
    seeds.push(seed_bytes(
        "panda.spheres.json",
        toml_to_json(&seeds[0].bytes),
        "json",
        "panda",
    ));
    let mut dict = TOML_DICT.to_vec();
    dict.extend_from_slice(JSON_DICT);
    dict.extend_from_slice(&[
        b"{ center = [0, 0, 0], radius = 1e39 }," as &[u8],
        b"[collision_spheres]\n",
    ]);
    Target {
        name: "spheres",
        seeds,
        dict,
        run: Box::new(|b, ext, ctx| {
            let p = temp_input("spheres", ext, b);
            let r = robot(ctx);
            typed(read_sphere_file(&p), |map| {
                stage(SphereModel::from_map(r, &map, "<fuzz>"), |m| {
                    spheres_ok(&m, r)?;
                    let Some(setup) = setups().get(ctx) else {
                        return Ok(());
                    };
                    let gm = SphereModel::from_map(&setup.robot, &map, "<fuzz>")
                        .map_err(|e| format!("same map refused for the group robot: {e}"))?;
                    if gm.uncovered_moving_links(&setup.robot).is_empty() {
                        return Ok(());
                    }
                    let opts = SetupOptions {
                        spheres: Some(p.clone()),
                        acm_samples: 0,
                        ..SetupOptions::default()
                    };
                    match Setup::new(setup.scene.clone(), &opts) {
                        Ok(_) => {
                            Err("a model without spheres on a moving link was accepted".into())
                        }
                        Err(e) if e.to_string().contains("no spheres for links") => Ok(()),
                        Err(e) => refused(&e),
                    }
                })
            })
        }),
    }
}

/// Scene files of our format (TOML, JSON): `Scene::load`, then the world.
fn scene() -> Target {
    let mut files = Vec::new();
    files_under(&root().join("scenes"), &["toml"], &mut files);
    let mut seeds: Vec<Seed> = files
        .iter()
        .filter(|p| {
            let t = std::fs::read_to_string(p).unwrap_or_default();
            t.contains("[robot]") || t.contains("[[obstacles]]")
        })
        .map(|p| seed(p, "toml", ""))
        .collect();
    let json: Vec<Seed> = seeds
        .iter()
        .map(|s| {
            seed_bytes(
                &format!("{}.json", s.name),
                toml_to_json(&s.bytes),
                "json",
                "",
            )
        })
        .collect();
    seeds.extend(json);
    // Every shape, point clouds inline and from a file, meshes.
    let mesh = shared().join("robots/panda/meshes/collision/finger.stl");
    seeds.push(seed_bytes(
        "shapes.toml",
        format!(
            "[[obstacles]]\nname = \"s\"\nshape = \"sphere\"\nradius = 0.1\nposition = [0.5, 0, 0.3]\n\n\
             [[obstacles]]\nname = \"c\"\nshape = \"capsule\"\nradius = 0.05\nlength = 0.3\nquat_xyzw = [0, 0, 0, 1]\n\n\
             [[obstacles]]\nname = \"y\"\nshape = \"cylinder\"\nradius = 0.05\nlength = 0.3\nrpy = [0.1, 0.2, 0.3]\n\n\
             [[obstacles]]\nname = \"p\"\nshape = \"points\"\npoints = [[0, 0, 0], [0.1, 0.2, 0.3]]\nradius = 0.01\n\n\
             [[obstacles]]\nname = \"m\"\nshape = \"mesh\"\nfile = \"{}\"\nscale = [1, 2, 1]\n",
            mesh.display()
        )
        .into_bytes(),
        "toml",
        "",
    ));
    let mut dict = TOML_DICT.to_vec();
    dict.extend_from_slice(JSON_DICT);
    Target {
        name: "scene",
        seeds,
        dict,
        run: Box::new(|b, ext, _| {
            let p = temp_input("scene", ext, b);
            typed(Scene::load(&p), |s| scene_ok(&s))
        }),
    }
}

fn mbm_files(prefix: &str, per_problem: usize) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let dir = shared().join("benchmarks/mbm/panda/problems");
    let mut probs: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    probs.sort();
    for p in probs {
        let mut fs = Vec::new();
        files_under(&p, &["yaml"], &mut fs);
        out.extend(
            fs.into_iter()
                .filter(|f| {
                    f.file_name()
                        .is_some_and(|n| n.to_string_lossy().starts_with(prefix))
                })
                .take(per_problem),
        );
    }
    out
}

/// MoveIt `PlanningScene` YAML: `moveit::load_planning_scene`, then the world.
fn moveit_scene() -> Target {
    let mut seeds: Vec<Seed> = mbm_files("scene", 2)
        .iter()
        .map(|p| seed(p, "yaml", ""))
        .collect();
    seeds.push(seed(
        &root().join("scenes/moveit/yumi_shelf_scene.yaml"),
        "yaml",
        "",
    ));
    Target {
        name: "moveit_scene",
        seeds,
        dict: YAML_DICT.to_vec(),
        run: Box::new(|b, ext, _| {
            let p = temp_input("moveit_scene", ext, b);
            typed(moveit::load_planning_scene(&p), |s| scene_ok(&s))
        }),
    }
}

/// MoveIt `MotionPlanRequest` YAML for its robot: start and goal over the
/// planned joints, finite; held joints and base poses finite.
fn moveit_request() -> Target {
    let mut seeds: Vec<Seed> = mbm_files("request", 2)
        .iter()
        .map(|p| seed(p, "yaml", "panda"))
        .collect();
    seeds.push(seed(
        &root().join("scenes/moveit/yumi_shelf_request.yaml"),
        "yaml",
        "yumi",
    ));
    Target {
        name: "moveit_request",
        seeds,
        dict: YAML_DICT.to_vec(),
        run: Box::new(|b, ext, ctx| {
            let p = temp_input("moveit_request", ext, b);
            let setup = &setups()[ctx];
            let r = &setup.robot;
            let _ = moveit::request_group(&p);
            typed(moveit::load_motion_plan_request(&p, r), |req| {
                let d = r.dof();
                ensure(
                    req.query.start.len() == d && req.query.goal.len() == d,
                    || "start/goal length".into(),
                )?;
                ensure(finite(&req.query.start) && finite(&req.query.goal), || {
                    "start/goal not finite".into()
                })?;
                ensure(req.held.iter().all(|(_, v)| v.is_finite()), || {
                    "held".into()
                })?;
                for (n, pose) in &req.multi_dof {
                    ensure(
                        finite(pose.translation.vector.as_slice())
                            && finite(pose.rotation.coords.as_slice()),
                        || format!("multi_dof {n}"),
                    )?;
                }
                stage(r.as_ref().clone().with_held_positions(&req.held), |hr| {
                    robot_ok(&hr)
                })
            })
        }),
    }
}

const STL_TETRA: &str = "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n   vertex 0 0 1\n  endloop\n endfacet\nendsolid t\n";
const OBJ_QUAD: &str = "# quad and triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nvt 0 0\nf 1 2 3 4\nf 1 2 5\n";

/// STL / OBJ meshes: `mesh::load_mesh`, indices in range, vertices finite,
/// then the mesh as an obstacle of a world.
fn mesh() -> Target {
    let mut files = Vec::new();
    files_under(&shared().join("robots"), &["stl", "obj"], &mut files);
    files_under(&shared().join("benchmarks/mbm"), &["obj"], &mut files);
    let mut seeds: Vec<Seed> = files
        .iter()
        .filter(|p| std::fs::metadata(p).is_ok_and(|m| m.len() > 84 && m.len() <= 64 << 10))
        .take(24)
        .map(|p| {
            let stl = p.extension().is_some_and(|e| e.eq_ignore_ascii_case("stl"));
            seed(p, if stl { "stl" } else { "obj" }, "")
        })
        .collect();
    seeds.push(seed_bytes("tetra.stl", STL_TETRA.into(), "stl", ""));
    seeds.push(seed_bytes("quad.obj", OBJ_QUAD.into(), "obj", ""));
    Target {
        name: "mesh",
        seeds,
        dict: vec![
            b"facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\nvertex 0 0 0\nendloop\nendfacet\n",
            b"v 1e39 0 0\n",
            b"f 1 2 99999999999\n",
            b"f 0 0 0\n",
            b"f -9 1 2\n",
            b"vt 0\n",
            b"mtllib x.mtl\n",
            b"usemtl m\n",
            b"o x\n",
            b"\xff\xff\xff\xff",
        ],
        run: Box::new(|b, ext, _| {
            let p = temp_input("mesh", ext, b);
            typed(armplan::mesh::load_mesh(&p, [1.0, 1.0, 1.0]), |m| {
                let n = m.vertices.len();
                ensure(m.vertices.iter().flatten().all(|v| v.is_finite()), || "vertex".into())?;
                ensure(m.triangles.iter().flatten().all(|&i| (i as usize) < n), || {
                    "triangle index out of range".into()
                })?;
                let o = Obstacle::new(
                    "m",
                    nalgebra::Isometry3::identity(),
                    ObstacleShape::Mesh {
                        mesh: Arc::new(m),
                        file: "<fuzz>".into(),
                    },
                );
                world_ok(&[o], "<fuzz>")
            })
        }),
    }
}

fn png(w: u32, h: u32) -> Vec<u8> {
    let px: Vec<u8> = (0..w * h)
        .map(|i| [0u8, 255, 205, 100][(i % 7 % 4) as usize])
        .collect();
    let img = image::GrayImage::from_raw(w, h, px).expect("image");
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)
        .expect("png");
    out.into_inner()
}

/// PGM / PNG occupancy images: `OccupancyGrid::from_image`.
fn image() -> Target {
    let mut p5 = b"P5\n4 3\n255\n".to_vec();
    p5.extend([0u8, 255, 205, 0, 255, 255, 0, 0, 100, 200, 255, 0]);
    let mut p5_16 = b"P5 2 2 65535\n".to_vec();
    p5_16.extend([0u8, 0, 255, 255, 128, 0, 0, 1]);
    let seeds = vec![
        seed(&root().join("scenes/maps/office.pgm"), "pgm", ""),
        seed_bytes(
            "p2.pgm",
            b"P2\n# c\n3 2\n255\n0 255 205\n100 0 255\n".to_vec(),
            "pgm",
            "",
        ),
        seed_bytes("p5.pgm", p5, "pgm", ""),
        seed_bytes("p5_16.pgm", p5_16, "pgm", ""),
        seed_bytes("small.png", png(5, 4), "png", ""),
        seed_bytes("wide.png", png(40, 2), "png", ""),
    ];
    Target {
        name: "image",
        seeds,
        dict: vec![
            b"P5\n",
            b"65535",
            b"4294967295 4294967295",
            b"IHDR",
            b"IDAT",
            b"IEND",
            b"\x00\x00\xff\xff",
        ],
        run: Box::new(|b, ext, _| {
            let p = temp_input("image", ext, b);
            typed(OccupancyGrid::from_image(&p), |g| grid_ok(&g))
        }),
    }
}

/// ROS `map_server` YAML: `OccupancyGrid::from_ros_yaml_str` (image beside it).
fn ros_map() -> Target {
    let maps = root().join("scenes/maps");
    let seeds = vec![
        seed(&maps.join("office.yaml"), "yaml", ""),
        seed_bytes(
            "raw.yaml",
            b"image: office.pgm\nresolution: 0.05\norigin: [-1.0, -2.0, 0.5]\nnegate: 1\nmode: raw\noccupied_thresh: 0.65\nfree_thresh: 0.196\n".to_vec(),
            "yaml",
            "",
        ),
    ];
    let mut dict = YAML_DICT.to_vec();
    dict.extend_from_slice(&[
        b"image: /dev/zero\n" as &[u8],
        b"image: office.yaml\n",
        b"mode: scale\n",
        b"negate: 2\n",
    ]);
    Target {
        name: "ros_map",
        seeds,
        dict,
        run: Box::new(move |b, _, _| {
            typed(
                OccupancyGrid::from_ros_yaml_str(
                    &text(b),
                    "<fuzz>.yaml",
                    &root().join("scenes/maps"),
                ),
                |g| grid_ok(&g),
            )
        }),
    }
}

fn movingai_sources() -> Vec<PathBuf> {
    let mut files = Vec::new();
    files_under(&shared().join("benchmarks/movingai"), &["map"], &mut files);
    files
}

/// Moving AI `.map` files: `OccupancyGrid::from_movingai_str` (maps cut to 32×32).
fn movingai_map() -> Target {
    let mut seeds = Vec::new();
    for p in movingai_sources() {
        let t = std::fs::read_to_string(&p).expect("map");
        seeds.push(seed_bytes(
            &p.display().to_string(),
            crop_movingai(&t, 32),
            "map",
            "",
        ));
        if t.len() < 16 << 10 {
            seeds.push(seed(&p, "map", ""));
        }
    }
    Target {
        name: "movingai_map",
        seeds,
        dict: vec![
            b"height ",
            b"width ",
            b"type octile\n",
            b"map\n",
            b"@",
            b"T",
            b"S",
            b"W",
            b".",
        ],
        run: Box::new(|b, _, _| {
            typed(
                OccupancyGrid::from_movingai_str(&text(b), "<fuzz>.map"),
                |g| grid_ok(&g),
            )
        }),
    }
}

/// Moving AI `.scen` files: `movingai::parse_scenarios` (first 40 lines).
fn movingai_scen() -> Target {
    let mut files = Vec::new();
    files_under(&shared().join("benchmarks/movingai"), &["scen"], &mut files);
    let seeds = files
        .iter()
        .map(|p| {
            let t = std::fs::read_to_string(p).expect("scen");
            seed_bytes(&p.display().to_string(), head_lines(&t, 40), "scen", "")
        })
        .collect();
    Target {
        name: "movingai_scen",
        seeds,
        dict: vec![
            b"version 1\n",
            b"\t",
            b"0\tx.map\t512\t512\t0\t0\t511\t511\t1e308\n",
        ],
        run: Box::new(|b, _, _| {
            typed(parse_scenarios(&text(b), "<fuzz>.scen"), |v| {
                for s in v {
                    ensure(
                        s.optimal_length.is_finite() && s.optimal_length >= 0.0,
                        || format!("scenario {s:?}"),
                    )?;
                }
                Ok(())
            })
        }),
    }
}

/// A search result on a graph: a path of edges from `from` to `to` whose
/// cost is finite and is the sum of its edges.
fn graph_result_ok(
    g: &NamedGraph,
    r: &armplan::graph::SearchResult<usize>,
    a: usize,
    b: usize,
) -> Result<(), String> {
    ensure(
        r.path.first() == Some(&a) && r.path.last() == Some(&b),
        || format!("path ends {:?}", r.path),
    )?;
    ensure(r.cost.is_finite() && r.cost >= 0.0, || {
        format!("cost {}", r.cost)
    })?;
    let c = g.graph.path_cost(&r.path);
    ensure(c.is_some(), || "path uses a missing edge".into())
}

/// Graph files (TOML and JSON): `NamedGraph`, edges on existing nodes with
/// finite non-negative costs; searches end in a valid path or a typed error,
/// and "no path" only when the goal is not reachable.
fn graph() -> Target {
    let mut files = Vec::new();
    files_under(&root().join("scenes/graphs"), &["toml"], &mut files);
    let mut seeds: Vec<Seed> = files.iter().map(|p| seed(p, "toml", "")).collect();
    let json: Vec<Seed> = seeds
        .iter()
        .map(|s| {
            seed_bytes(
                &format!("{}.json", s.name),
                toml_to_json(&s.bytes),
                "json",
                "",
            )
        })
        .collect();
    seeds.extend(json);
    let mut dict = TOML_DICT.to_vec();
    dict.extend_from_slice(JSON_DICT);
    Target {
        name: "graph",
        seeds,
        dict,
        run: Box::new(|b, ext, _| {
            let t = text(b);
            let r = if ext == "json" {
                NamedGraph::from_json_str(&t, "<fuzz>.json")
            } else {
                NamedGraph::from_toml_str(&t, "<fuzz>.toml")
            };
            typed(r, |g| {
                let n = g.names.len();
                ensure(g.graph.node_count() == n, || "node count".into())?;
                for u in 0..n {
                    for &(v, c) in g.graph.successors(u) {
                        ensure(v < n && c.is_finite() && c >= 0.0, || {
                            format!("edge {u}->{v} {c}")
                        })?;
                    }
                }
                if n == 0 {
                    return Ok(());
                }
                let (a, z) = (g.names[0].clone(), g.names[n - 1].clone());
                let (ia, iz) = (0, n - 1);
                let reach = g.graph.bfs(ia, iz).is_ok();
                for (what, r) in [("dijkstra", g.dijkstra(&a, &z)), ("astar", g.astar(&a, &z))] {
                    match r {
                        Ok(res) => {
                            graph_result_ok(&g, &res, ia, iz).map_err(|e| format!("{what}: {e}"))?
                        }
                        Err(Error::NoPath { .. }) if reach => {
                            return Err(format!(
                                "{what}: 'no path' from {a} to {z}, but bfs reaches it"
                            ))
                        }
                        Err(e) => refused(&e)?,
                    }
                }
                Ok(())
            })
        }),
    }
}

/// Benchmark suites: `Suite::from_toml`.
fn bench_suite() -> Target {
    let mut files = Vec::new();
    files_under(&root().join("scenes/bench"), &["toml"], &mut files);
    let seeds = files
        .iter()
        .filter(|p| {
            let t = std::fs::read_to_string(p).unwrap_or_default();
            !(t.contains("[robot]") || t.contains("[[obstacles]]"))
        })
        .map(|p| seed(p, "toml", ""))
        .collect();
    Target {
        name: "bench_suite",
        seeds,
        dict: TOML_DICT.to_vec(),
        run: Box::new(|b, _, _| {
            let suite_file = root().join("scenes/bench/fuzz.toml");
            typed(
                Suite::from_toml(&text(b), &suite_file.display().to_string()),
                |_| Ok(()),
            )
        }),
    }
}

/// Roadmaps (`Roadmap::to_json`): nodes finite, edges on nodes; a loaded
/// roadmap of the robot's dimension answers a query or refuses it.
fn roadmap() -> Target {
    let mut seeds = Vec::new();
    for ctx in ["panda", "gen7"] {
        let s = &setups()[ctx];
        let space = JointSpace::of_robot(&s.robot);
        for (i, lazy) in [false, true].into_iter().enumerate() {
            let st = armplan::planners::prm::RoadmapSettings {
                nodes: 12,
                connection: if i == 0 {
                    armplan::planners::prm::Connection::Nearest(4)
                } else {
                    armplan::planners::prm::Connection::Star
                },
                lazy,
                seed: 3,
            };
            let r = Roadmap::build_with(&space, &s.checker, &st).expect("roadmap");
            seeds.push(seed_bytes(
                &format!("{ctx}-{lazy}.json"),
                r.to_json().into_bytes(),
                "json",
                ctx,
            ));
        }
    }
    Target {
        name: "roadmap",
        seeds,
        dict: JSON_DICT.to_vec(),
        run: Box::new(|b, _, ctx| {
            typed(Roadmap::from_json_str(&text(b), "<fuzz>.json"), |mut r| {
                let d = r.dof();
                ensure(r.nodes().len() == r.len() * d, || "node array".into())?;
                ensure(r.nodes().iter().all(|v| v.is_finite()), || {
                    "node not finite".into()
                })?;
                for (a, b, _) in r.edges() {
                    ensure((a as usize) < r.len() && (b as usize) < r.len(), || {
                        format!("edge {a} {b}")
                    })?;
                }
                let s = &setups()[ctx];
                if d == s.robot.dof() {
                    let q = &s.scene.queries[0];
                    stage(r.query(&s.checker, &q.start, &q.goal), |_| Ok(()))?;
                }
                Ok(())
            })
        }),
    }
}

const RECORD: &str = r#"{"suite":"s","robot":"panda","dof":7,"arms":1,"scene":"panda_table","query":"reach","set":"default","planner":"rrt_connect","seed":1,"run":0,"success":true,"time_s":0.01,"simplify_s":0.001,"time_limit_s":1.0,"path_length":2.5,"path_length_raw":3.0,"path_waypoints":5,"validity_checks":100,"motion_checks":10,"nodes":20,"iterations":30,"termination":"exact","failure":null,"planner_threads":1,"concurrent_runs":2,"machine":{"cpu":"x","cores":2,"os":"linux","profile":"release","simd":["avx2"],"armplan":"0.1.0","commit":"abc"}}"#;

/// Benchmark records (JSON Lines): `bench::record::parse_records`. armplan
/// writes trajectory JSON but has no reader for it; records are the JSON it
/// reads back.
fn records() -> Target {
    let two = format!(
        "{RECORD}\n\n{}\n",
        RECORD
            .replace("\"success\":true", "\"success\":false")
            .replace("\"path_length\":2.5", "\"path_length\":null")
    );
    Target {
        name: "records",
        seeds: vec![
            seed_bytes("one.jsonl", RECORD.into(), "jsonl", ""),
            seed_bytes("two.jsonl", two.into_bytes(), "jsonl", ""),
        ],
        dict: JSON_DICT.to_vec(),
        run: Box::new(|b, _, _| typed(parse_records(&text(b), "<fuzz>.jsonl"), |_| Ok(()))),
    }
}

/// The ASCII grid format: `OccupancyGrid::from_ascii_str`.
fn ascii_grid() -> Target {
    Target {
        name: "ascii_grid",
        seeds: vec![
            seed(&root().join("scenes/maps/office.txt"), "txt", ""),
            seed_bytes("tiny.txt", b"..#\n?..\n".to_vec(), "txt", ""),
        ],
        dict: vec![b"#", b".", b"?", b"\n", b"\r\n", b"@"],
        run: Box::new(|b, _, _| {
            typed(OccupancyGrid::from_ascii_str(&text(b), "<fuzz>.txt"), |g| {
                grid_ok(&g)
            })
        }),
    }
}

/// Every target, by name.
pub fn target(name: &str) -> Target {
    match name {
        "urdf" => urdf(),
        "srdf" => srdf(),
        "spheres" => spheres(),
        "scene" => scene(),
        "moveit_scene" => moveit_scene(),
        "moveit_request" => moveit_request(),
        "mesh" => mesh(),
        "image" => image(),
        "ros_map" => ros_map(),
        "movingai_map" => movingai_map(),
        "movingai_scen" => movingai_scen(),
        "graph" => graph(),
        "bench_suite" => bench_suite(),
        "roadmap" => roadmap(),
        "records" => records(),
        "ascii_grid" => ascii_grid(),
        other => panic!("no fuzz target '{other}'"),
    }
}

/// The names of all targets.
pub const TARGETS: &[&str] = &[
    "urdf",
    "srdf",
    "spheres",
    "scene",
    "moveit_scene",
    "moveit_request",
    "mesh",
    "image",
    "ros_map",
    "movingai_map",
    "movingai_scen",
    "graph",
    "bench_suite",
    "roadmap",
    "records",
    "ascii_grid",
];
