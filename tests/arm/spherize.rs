//! Sphere-model generation (`armplan::robot::spherize`, `armplan spherize`):
//! coverage, known answers, budget monotonicity, shipped files, determinism,
//! bad input and the CLI contract.

use crate::common;
use crate::common::armplan;

use std::path::{Path, PathBuf};

use armplan::mesh::load_mesh;
use armplan::robot::spheres::{read_sphere_file, Sphere, SphereMap, SphereModel};
use armplan::robot::spherize::{evaluate, spherize, LinkReport, SpherizeSettings};
use armplan::robot::Shape;
use armplan::{Error, Robot};
use nalgebra::{Point3, Vector3};
use rand::RngExt;
use rand_xoshiro::Xoshiro256PlusPlus;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The robots this project ships, with their sphere files.
const SHIPPED: [&str; 12] = [
    "panda/panda",
    "ur5/ur5",
    "gen/arm_2dof",
    "gen/arm_3dof",
    "gen/arm_4dof",
    "gen/arm_6dof",
    "gen/arm_7dof",
    "gen/arm_10dof",
    "gen/arm_14dof",
    "gen/arm_20dof",
    "gen/arm_30dof",
    "gen/planar_3dof",
];

/// Floating-point slack of the coverage checks (the generator's 1 µm
/// rounding only ever grows spheres).
const EPS: f64 = 1e-9;

fn covered(spheres: &[Sphere], p: &Point3<f64>, eps: f64) -> bool {
    spheres
        .iter()
        .any(|s| (p - Point3::from(s.center)).norm() <= s.radius + eps)
}

/// A uniform random point on a primitive's surface (shape frame), written
/// independently of the generator's own sampler.
fn surface_point(shape: &Shape, rng: &mut Xoshiro256PlusPlus) -> Vector3<f64> {
    let dir = |rng: &mut Xoshiro256PlusPlus| -> Vector3<f64> {
        loop {
            let v = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            let n = v.norm();
            if n > 1e-3 && n <= 1.0 {
                return v / n;
            }
        }
    };
    match *shape {
        Shape::Sphere { radius } => dir(rng) * radius,
        Shape::Box { size } => {
            // Pick a face by area, a point on it uniformly.
            let h = Vector3::from(size) / 2.0;
            let areas = [size[1] * size[2], size[0] * size[2], size[0] * size[1]];
            let mut t = rng.random_range(0.0..areas.iter().sum::<f64>());
            let mut k = 0;
            while k < 2 && t >= areas[k] {
                t -= areas[k];
                k += 1;
            }
            let mut p = Vector3::new(
                rng.random_range(-h.x..=h.x),
                rng.random_range(-h.y..=h.y),
                rng.random_range(-h.z..=h.z),
            );
            p[k] = if rng.random_range(0.0..1.0) < 0.5 {
                -h[k]
            } else {
                h[k]
            };
            p
        }
        Shape::Cylinder { radius, length } => {
            let a = rng.random_range(0.0..std::f64::consts::TAU);
            if rng.random_range(0.0..radius + length) < length {
                Vector3::new(
                    radius * a.cos(),
                    radius * a.sin(),
                    rng.random_range(-length / 2.0..=length / 2.0),
                )
            } else {
                // A cap, uniformly; one point in eight exactly on the rim,
                // where spheres fit worst.
                let r = if rng.random_range(0..8) == 0 {
                    radius
                } else {
                    radius * rng.random_range(0.0..=1.0f64).sqrt()
                };
                let z = if rng.random_range(0..2) == 0 {
                    -length / 2.0
                } else {
                    length / 2.0
                };
                Vector3::new(r * a.cos(), r * a.sin(), z)
            }
        }
        Shape::Capsule { radius, length } => {
            if rng.random_range(0.0..length + 2.0 * radius) < length {
                let a = rng.random_range(0.0..std::f64::consts::TAU);
                Vector3::new(
                    radius * a.cos(),
                    radius * a.sin(),
                    rng.random_range(-length / 2.0..=length / 2.0),
                )
            } else {
                let d: Vector3<f64> = dir(rng) * radius;
                d + Vector3::z() * (length / 2.0).copysign(d.z)
            }
        }
        Shape::Mesh { .. } => unreachable!("primitives only"),
    }
}

/// A uniform random point inside a primitive (rejection in its bounding box).
fn interior_point(shape: &Shape, rng: &mut Xoshiro256PlusPlus) -> Vector3<f64> {
    let h = match *shape {
        Shape::Sphere { radius } => Vector3::repeat(radius),
        Shape::Box { size } => Vector3::from(size) / 2.0,
        Shape::Cylinder { radius, length } => Vector3::new(radius, radius, length / 2.0),
        Shape::Capsule { radius, length } => Vector3::new(radius, radius, length / 2.0 + radius),
        Shape::Mesh { .. } => unreachable!("primitives only"),
    };
    loop {
        let p = Vector3::new(
            rng.random_range(-h.x..=h.x),
            rng.random_range(-h.y..=h.y),
            rng.random_range(-h.z..=h.z),
        );
        if shape.contains_local([p.x, p.y, p.z], 0.0) {
            return p;
        }
    }
}

/// Every link's primitives, surface and interior, are covered by its spheres.
fn assert_primitives_covered(robot: &Robot, map: &SphereMap, per_shape: usize, eps: f64) -> usize {
    let mut rng = common::rng(12345);
    let mut checked = 0;
    for link in robot.links() {
        let spheres = map.get(&link.name).map(Vec::as_slice).unwrap_or(&[]);
        for g in &link.collision {
            if matches!(g.shape, Shape::Mesh { .. }) {
                continue;
            }
            for i in 0..per_shape {
                let local = if i % 4 == 3 {
                    interior_point(&g.shape, &mut rng)
                } else {
                    surface_point(&g.shape, &mut rng)
                };
                let p = g.origin * Point3::from(local);
                assert!(
                    covered(spheres, &p, eps),
                    "{}: {}: point {p} of {:?} is outside every sphere",
                    robot.name(),
                    link.name,
                    g.shape
                );
                checked += 1;
            }
        }
    }
    checked
}

/// Every vertex, every triangle centroid and `per_triangle` random points of
/// every triangle of every collision mesh are covered.
fn assert_meshes_covered(robot: &Robot, map: &SphereMap, per_triangle: usize, eps: f64) -> usize {
    let mut rng = common::rng(777);
    let mut checked = 0;
    for link in robot.links() {
        let spheres = map.get(&link.name).map(Vec::as_slice).unwrap_or(&[]);
        for g in &link.collision {
            let Shape::Mesh { uri, scale } = &g.shape else {
                continue;
            };
            let mesh = load_mesh(&robot.resolve_mesh(&link.name, uri).unwrap(), *scale).unwrap();
            let v: Vec<Point3<f64>> = mesh
                .vertices
                .iter()
                .map(|v| g.origin * Point3::new(v[0] as f64, v[1] as f64, v[2] as f64))
                .collect();
            let mut check = |p: Point3<f64>| {
                assert!(
                    covered(spheres, &p, eps),
                    "{}: {}: mesh point {p} of {uri} uncovered",
                    robot.name(),
                    link.name
                );
                checked += 1;
            };
            for p in &v {
                check(*p);
            }
            for t in &mesh.triangles {
                let [a, b, c] = t.map(|i| v[i as usize]);
                check(Point3::from((a.coords + b.coords + c.coords) / 3.0));
                for _ in 0..per_triangle {
                    let (s, w): (f64, f64) = (
                        rng.random_range(0.0..=1.0f64).sqrt(),
                        rng.random_range(0.0..=1.0),
                    );
                    check(a + (b - a) * (s * (1.0 - w)) + (c - a) * (s * w));
                }
            }
        }
    }
    checked
}

fn shipped(name: &str) -> Robot {
    Robot::from_urdf_file(format!("{ROOT}/robots/{name}.urdf")).unwrap()
}

fn vendor(name: &str) -> Robot {
    let shared = common::shared_path("");
    Robot::from_urdf_file(format!("{shared}/robots/{name}.urdf")).unwrap()
}

fn settings(max_per_link: usize, tolerance: f64) -> SpherizeSettings {
    SpherizeSettings {
        max_per_link,
        tolerance,
        ..SpherizeSettings::default()
    }
}

/// Writes a one-link URDF with the given collision elements into a fresh folder.
fn one_link_urdf(tag: &str, collision: &str) -> (PathBuf, Robot) {
    let dir = std::env::temp_dir().join(format!("armplan-spherize-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = format!(r#"<robot name="{tag}"><link name="body">{collision}</link></robot>"#);
    let path = dir.join("robot.urdf");
    std::fs::write(&path, &text).unwrap();
    let robot = Robot::from_urdf_file(&path).unwrap();
    (dir, robot)
}

fn report<'a>(reports: &'a [LinkReport], link: &str) -> &'a LinkReport {
    reports.iter().find(|r| r.link == link).unwrap()
}

/// Largest distance to a primitive over many random points on the spheres
/// (an estimate independent of the generator's probe directions).
fn measured_protrusion(spheres: &[Sphere], shape: &Shape) -> f64 {
    let mut rng = common::rng(3);
    let dist = |p: Vector3<f64>| -> f64 {
        match *shape {
            Shape::Cylinder { radius, length } => {
                let dr = (p.x.hypot(p.y) - radius).max(0.0);
                let dz = (p.z.abs() - length / 2.0).max(0.0);
                dr.hypot(dz)
            }
            Shape::Capsule { radius, length } => {
                let z = p.z.clamp(-length / 2.0, length / 2.0);
                ((p - Vector3::z() * z).norm() - radius).max(0.0)
            }
            _ => unreachable!(),
        }
    };
    let mut worst: f64 = 0.0;
    for s in spheres {
        for _ in 0..4000 {
            let d = surface_point(&Shape::Sphere { radius: s.radius }, &mut rng);
            worst = worst.max(dist(Vector3::from(s.center) + d));
        }
    }
    worst
}

// ------------------------------------------------------------------ (a) coverage

#[test]
fn shipped_robots_primitives_are_covered() {
    let mut checked = 0;
    for name in SHIPPED {
        let robot = shipped(name);
        let (map, reports) = spherize(&robot, &SpherizeSettings::default()).unwrap();
        assert!(
            reports
                .iter()
                .all(|r| r.covered && r.spheres >= 1 && r.spheres <= 8),
            "{name}: {reports:?}"
        );
        checked += assert_primitives_covered(&robot, &map, 800, EPS);
    }
    assert!(checked > 100_000, "{checked}");
}

#[test]
fn vendor_panda_meshes_are_covered() {
    let Some(_) = common::need_shared() else {
        return;
    };
    let robot = vendor("panda/panda");
    let (map, reports) = spherize(&robot, &SpherizeSettings::default()).unwrap();
    assert!(reports.len() >= 9, "{reports:?}");
    assert!(
        reports.iter().all(|r| r.covered && r.spheres <= 8),
        "{reports:?}"
    );
    let checked = assert_meshes_covered(&robot, &map, 20, EPS);
    assert!(checked > 20_000, "{checked}");
}

#[test]
fn vendor_ur5_meshes_are_covered() {
    let Some(_) = common::need_shared() else {
        return;
    };
    let robot = vendor("ur5/ur5");
    let (map, reports) = spherize(&robot, &SpherizeSettings::default()).unwrap();
    // Measuring the result again agrees: covered, and no worse against the
    // union of each link's geometry than against each sphere's own element.
    let again = evaluate(&robot, &map, &SpherizeSettings::default()).unwrap();
    for (a, b) in reports.iter().zip(&again) {
        assert_eq!((&a.link, a.spheres), (&b.link, b.spheres));
        assert!(b.covered && b.worst_gap == 0.0, "{b:?}");
        assert!(
            b.worst_protrusion <= a.worst_protrusion + 1e-9,
            "{a:?} {b:?}"
        );
    }
    assert!(reports.len() >= 7, "{reports:?}");
    assert!(
        reports.iter().all(|r| r.covered && r.spheres <= 8),
        "{reports:?}"
    );
    let checked = assert_meshes_covered(&robot, &map, 20, EPS);
    assert!(checked > 20_000, "{checked}");
}

// ------------------------------------------------------------------ (b) known answers

#[test]
fn a_sphere_gives_itself() {
    let (_, robot) = one_link_urdf(
        "sphere",
        r#"<collision><origin xyz="0.1 -0.2 0.3" rpy="0.4 0.5 0.6"/><geometry><sphere radius="0.07"/></geometry></collision>"#,
    );
    let (map, reports) = spherize(&robot, &settings(8, 0.0)).unwrap();
    let s = &map["body"];
    assert_eq!(s.len(), 1);
    let c = Vector3::from(s[0].center);
    assert!((c - Vector3::new(0.1, -0.2, 0.3)).norm() < 2e-6, "{s:?}");
    assert!(s[0].radius >= 0.07 && s[0].radius < 0.07 + 3e-6, "{s:?}");
    assert!(report(&reports, "body").worst_protrusion < 3e-6);
}

#[test]
fn a_box_with_one_sphere_gets_its_circumsphere() {
    let (_, robot) = one_link_urdf(
        "box",
        r#"<collision><origin xyz="0 0 0.5" rpy="0 0 0"/><geometry><box size="0.2 0.4 0.4"/></geometry></collision>"#,
    );
    let (map, reports) = spherize(&robot, &settings(1, 0.0)).unwrap();
    let s = &map["body"];
    assert_eq!(s.len(), 1);
    assert!((Vector3::from(s[0].center) - Vector3::new(0.0, 0.0, 0.5)).norm() < 2e-6);
    assert!((s[0].radius - 0.3).abs() < 3e-6, "{s:?}");
    // It reaches 0.3 − 0.1 = 0.2 m past the thin faces.
    assert!((report(&reports, "body").worst_protrusion - 0.2).abs() < 1e-3);
}

#[test]
fn a_long_cylinder_is_covered_within_tolerance() {
    let shape = Shape::Cylinder {
        radius: 0.02,
        length: 0.5,
    };
    let (_, robot) = one_link_urdf(
        "cylinder",
        r#"<collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.02" length="0.5"/></geometry></collision>"#,
    );
    let (map, reports) = spherize(&robot, &settings(32, 0.01)).unwrap();
    let r = report(&reports, "body");
    assert!(r.covered && r.spheres <= 32, "{r:?}");
    assert!(r.worst_protrusion <= 0.01, "{r:?}");
    // An independent estimate agrees (within the probe resolution).
    let measured = measured_protrusion(&map["body"], &shape);
    assert!(measured <= 0.0105, "measured {measured}");
    // A row along the axis.
    assert!(map["body"]
        .iter()
        .all(|s| s.center[0].abs() < 1e-6 && s.center[1].abs() < 1e-6));
    assert_primitives_covered(&robot, &map, 20_000, EPS);
}

#[test]
fn a_capsule_gets_the_shortest_row_within_tolerance() {
    // Row of n spheres, spacing d = L/(n−1), radius √(r² + d²/4); protrusion R − r ≤ 5 mm
    // needs d ≤ 2√(0.055² − 0.05²) = 45.8 mm, so n − 1 ≥ 0.3/0.0458 = 6.55: n = 8.
    let shape = Shape::Capsule {
        radius: 0.05,
        length: 0.3,
    };
    let (_, robot) = one_link_urdf(
        "capsule",
        r#"<collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><capsule radius="0.05" length="0.3"/></geometry></collision>"#,
    );
    let (map, reports) = spherize(&robot, &settings(16, 0.005)).unwrap();
    let r = report(&reports, "body");
    assert_eq!(r.spheres, 8, "{reports:?}");
    assert!(r.worst_protrusion <= 0.005, "{r:?}");
    let measured = measured_protrusion(&map["body"], &shape);
    assert!(measured <= 0.0051, "measured {measured}");
    assert_primitives_covered(&robot, &map, 20_000, EPS);
}

#[test]
fn a_flat_cylinder_uses_sectors_and_beats_one_sphere() {
    let (_, robot) = one_link_urdf(
        "disc",
        r#"<collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.1" length="0.02"/></geometry></collision>"#,
    );
    let (_, one) = spherize(&robot, &settings(1, 0.0)).unwrap();
    let (map, eight) = spherize(&robot, &settings(8, 0.0)).unwrap();
    // One sphere: R = √(0.1² + 0.01²), reaching R − 0.01 past the faces.
    let expect = (0.1f64.hypot(0.01)) - 0.01;
    assert!((one[0].worst_protrusion - expect).abs() < 1e-3, "{one:?}");
    assert!(
        eight[0].worst_protrusion < 0.6 * one[0].worst_protrusion,
        "{eight:?}"
    );
    assert!(
        map["body"]
            .iter()
            .any(|s| s.center[0].hypot(s.center[1]) > 0.01),
        "{map:?}"
    );
    assert_primitives_covered(&robot, &map, 20_000, EPS);
}

// ------------------------------------------------------------------ (c) budget

#[test]
fn more_budget_never_increases_protrusion() {
    let Some(shared) = common::data("") else {
        return;
    };
    let (_dir, mesh_robot) = one_link_urdf(
        "budget-mesh",
        &format!(
            r#"<collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="{shared}/robots/panda/meshes/collision/link3.stl"/></geometry></collision>"#
        ),
    );
    for robot in [
        shipped("panda/panda"),
        shipped("gen/planar_3dof"),
        mesh_robot,
    ] {
        let mut last: Option<Vec<LinkReport>> = None;
        for k in 1..=10 {
            let (_, reports) = spherize(&robot, &settings(k, 0.0)).unwrap();
            for r in &reports {
                assert!(r.spheres <= k, "{r:?}");
            }
            if let Some(prev) = &last {
                for (a, b) in prev.iter().zip(&reports) {
                    assert!(
                        b.worst_protrusion <= a.worst_protrusion + 1e-9,
                        "{}: budget {} → {}: {} → {}",
                        a.link,
                        k - 1,
                        k,
                        a.worst_protrusion,
                        b.worst_protrusion
                    );
                }
            }
            last = Some(reports);
        }
        let (one, ten) = (
            spherize(&robot, &settings(1, 0.0)).unwrap().1,
            last.unwrap(),
        );
        let worst = |r: &[LinkReport]| r.iter().map(|x| x.worst_protrusion).fold(0.0, f64::max);
        assert!(
            worst(&ten) < worst(&one),
            "{}: more spheres should help somewhere",
            robot.name()
        );
    }
}

// ------------------------------------------------------------------ (d) shipped files

/// The settings the shipped sphere files were generated with (see their headers).
fn shipped_settings() -> SpherizeSettings {
    SpherizeSettings::default()
}

#[test]
fn shipped_sphere_files_match_the_generator_and_cover() {
    for name in SHIPPED {
        let robot = shipped(name);
        let file = format!("{ROOT}/robots/{name}.spheres.toml");
        let on_disk = read_sphere_file(Path::new(&file)).unwrap();
        let (now, _) = spherize(&robot, &shipped_settings()).unwrap();
        assert_eq!(
            on_disk.keys().collect::<Vec<_>>(),
            now.keys().collect::<Vec<_>>(),
            "{file}: links differ; regenerate with `armplan spherize`"
        );
        for (link, spheres) in &now {
            let disk = &on_disk[link];
            assert_eq!(disk.len(), spheres.len(), "{file}: {link}: regenerate");
            for (a, b) in disk.iter().zip(spheres) {
                // Equal up to the file's last digit (another libm may round
                // a trigonometric result differently).
                let d = (Vector3::from(a.center) - Vector3::from(b.center))
                    .amax()
                    .max((a.radius - b.radius).abs());
                assert!(d <= 2.5e-6, "{file}: {link}: {a:?} != {b:?}; regenerate");
            }
        }
        let model = SphereModel::from_file(&robot, &file).unwrap();
        assert_eq!(model.len(), now.values().map(Vec::len).sum::<usize>());
        // The f32 model still covers (f32 rounding ≪ the 1 µm margin).
        assert_primitives_covered(&robot, &model.to_map(&robot), 200, 1e-6);
    }
}

#[test]
fn shipped_panda_has_a_sensible_count() {
    let map = read_sphere_file(Path::new(&format!(
        "{ROOT}/robots/panda/panda.spheres.toml"
    )))
    .unwrap();
    let total: usize = map.values().map(Vec::len).sum();
    assert!((40..=80).contains(&total), "{total}");
}

// ------------------------------------------------------------------ (e) determinism

#[test]
fn same_seed_same_spheres() {
    let Some(shared) = common::data("") else {
        return;
    };
    let (_dir, robot) = one_link_urdf(
        "seed",
        &format!(
            r#"<collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="{shared}/robots/ur5/meshes/collision/wrist3.stl"/></geometry></collision>
               <collision><origin xyz="0 0 0.2" rpy="0 0 0"/><geometry><cylinder radius="0.03" length="0.1"/></geometry></collision>"#
        ),
    );
    let s = SpherizeSettings {
        seed: 42,
        ..SpherizeSettings::default()
    };
    let a = spherize(&robot, &s).unwrap();
    let b = spherize(&robot, &s).unwrap();
    assert_eq!(a, b);
    let c = spherize(&robot, &SpherizeSettings { seed: 43, ..s }).unwrap();
    assert!(c.1.iter().all(|r| r.covered));
    assert_meshes_covered(&robot, &c.0, 20, EPS);
}

// ------------------------------------------------------------------ (f) bad input

#[test]
fn missing_mesh_is_mesh_not_found() {
    let (_dir, robot) = one_link_urdf(
        "missing",
        r#"<collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="meshes/nowhere.stl"/></geometry></collision>"#,
    );
    match spherize(&robot, &SpherizeSettings::default()) {
        Err(Error::MeshNotFound { link, uri, .. }) => {
            assert_eq!(link, "body");
            assert_eq!(uri, "meshes/nowhere.stl");
        }
        other => panic!("expected MeshNotFound, got {other:?}"),
    }
}

#[test]
fn malformed_mesh_is_format_error() {
    let (dir, robot) = one_link_urdf(
        "malformed",
        r#"<collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><mesh filename="bad.stl"/></geometry></collision>"#,
    );
    std::fs::write(
        dir.join("bad.stl"),
        "solid nonsense\n this is not an stl file\n",
    )
    .unwrap();
    match spherize(&robot, &SpherizeSettings::default()) {
        Err(e @ Error::Format { .. }) => assert!(e.to_string().contains("bad.stl"), "{e}"),
        other => panic!("expected Format, got {other:?}"),
    }
}

#[test]
fn absurd_primitive_sizes_are_invalid_arguments() {
    // A 10-km box is refused when the URDF is read (lengths are within ±1e4 m),
    // naming the link and the field, before spherize sees it.
    let dir = std::env::temp_dir().join(format!("armplan-spherize-huge-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("robot.urdf");
    std::fs::write(
        &path,
        r#"<robot name="huge"><link name="body"><collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="1e7 1 1"/></geometry></collision></link></robot>"#,
    )
    .unwrap();
    match Robot::from_urdf_file(&path) {
        Err(Error::OutOfRange { element, field, .. }) => {
            assert!(element.contains("body"), "{element}");
            assert_eq!(field, "box size");
        }
        other => panic!("expected OutOfRange, got {other:?}"),
    }
}

#[test]
fn bad_settings_are_invalid_arguments() {
    let robot = shipped("gen/arm_2dof");
    for s in [
        settings(0, 0.01),
        settings(65, 0.01),
        settings(8, -0.001),
        settings(8, f64::NAN),
        SpherizeSettings {
            samples_per_m2: 0.0,
            ..SpherizeSettings::default()
        },
        SpherizeSettings {
            samples_per_m2: f64::INFINITY,
            ..SpherizeSettings::default()
        },
    ] {
        match spherize(&robot, &s) {
            Err(Error::InvalidArgument { .. }) => {}
            other => panic!("{s:?}: expected InvalidArgument, got {other:?}"),
        }
    }
}

// ------------------------------------------------------------------ (g) CLI

#[test]
fn cli_writes_a_loadable_file_and_reports_each_link() {
    let out =
        std::env::temp_dir().join(format!("armplan-spherize-cli-{}.toml", std::process::id()));
    let o = out.to_str().unwrap();
    let (ok, stdout, stderr) = armplan(&[
        "spherize",
        "robots/gen/planar_3dof.urdf",
        "-o",
        o,
        "--max-per-link",
        "6",
        "--tolerance",
        "0.02",
    ]);
    assert!(ok, "{stderr}");
    let robot = shipped("gen/planar_3dof");
    let lines: Vec<&str> = stdout.lines().collect();
    let with_geometry: Vec<&str> = robot
        .links()
        .iter()
        .filter(|l| !l.collision.is_empty())
        .map(|l| l.name.as_str())
        .collect();
    assert_eq!(lines.len(), with_geometry.len() + 1, "{stdout}");
    let mut total = 0;
    for (line, link) in lines.iter().zip(&with_geometry) {
        // `link1: 6 spheres, worst protrusion 0.0123 m`
        let rest = line
            .strip_prefix(&format!("{link}: "))
            .unwrap_or_else(|| panic!("{line}"));
        let (n, rest) = rest
            .split_once(" spheres, worst protrusion ")
            .unwrap_or_else(|| panic!("{line}"));
        let n: usize = n.parse().unwrap();
        assert!((1..=6).contains(&n), "{line}");
        let m: f64 = rest.strip_suffix(" m").unwrap().parse().unwrap();
        assert!(m >= 0.0, "{line}");
        total += n;
    }
    assert!(
        lines
            .last()
            .unwrap()
            .starts_with(&format!("total: {total} spheres")),
        "{stdout}"
    );
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with("# Generated by: armplan spherize robots/gen/planar_3dof.urdf"),
        "{text}"
    );
    assert!(text.contains("--max-per-link 6 --tolerance 0.02"), "{text}");
    let model = SphereModel::from_file(&robot, &out).unwrap();
    assert_eq!(model.len(), total);
    std::fs::remove_file(&out).ok();
}

#[test]
fn cli_bad_input_fails_and_writes_nothing() {
    let dir = std::env::temp_dir().join(format!("armplan-spherize-cli-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let fresh = dir.join("fresh.toml");
    let f = fresh.to_str().unwrap();
    let kept = dir.join("kept.toml");
    std::fs::write(&kept, "previous content\n").unwrap();
    let k = kept.to_str().unwrap();
    let urdf = dir.join("missing_mesh.urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="m"><link name="body"><collision><geometry><mesh filename="gone.stl"/></geometry></collision></link></robot>"#,
    )
    .unwrap();
    let u = urdf.to_str().unwrap();
    let cases: [(&[&str], &str); 6] = [
        (
            &["spherize", "robots/gen/arm_2dof.urdf", "-o", "spheres.txt"],
            ".toml or .json",
        ),
        (&["spherize", "no/such.urdf", "-o", f], "no/such.urdf"),
        (
            &[
                "spherize",
                "robots/gen/arm_2dof.urdf",
                "-o",
                f,
                "--max-per-link",
                "0",
            ],
            "max_per_link",
        ),
        (
            &[
                "spherize",
                "robots/gen/arm_2dof.urdf",
                "-o",
                f,
                "--tolerance",
                "-0.01",
            ],
            "tolerance",
        ),
        (&["spherize", u, "-o", f], "gone.stl"),
        (&["spherize", u, "-o", k], "gone.stl"),
    ];
    for (args, needle) in cases {
        let (ok, stdout, stderr) = armplan(args);
        assert!(!ok, "{args:?} succeeded: {stdout}");
        assert!(
            stderr.starts_with("error: ") && stderr.contains(needle),
            "{args:?}: {stderr}"
        );
        assert!(!fresh.exists(), "{args:?} wrote {f}");
    }
    assert_eq!(
        std::fs::read_to_string(&kept).unwrap(),
        "previous content\n"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn cli_evaluates_an_existing_sphere_file() {
    let (ok, stdout, stderr) = armplan(&[
        "spherize",
        "robots/panda/panda.urdf",
        "--evaluate",
        "robots/panda/panda.spheres.toml",
    ]);
    assert!(ok, "{stderr}");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 10, "{stdout}");
    assert!(
        lines[..9].iter().all(|l| l.ends_with(", covered")),
        "{stdout}"
    );
    assert!(lines[9].ends_with("0 links not covered"), "{stdout}");
    // A model with a link's spheres shrunk is reported as missing it.
    let dir = std::env::temp_dir().join(format!("armplan-spherize-eval-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("shrunk.toml");
    std::fs::write(
        &file,
        "[collision_spheres]\npanda_link1 = [ { center = [0.0, 0.0, -0.1], radius = 0.05 } ]\n",
    )
    .unwrap();
    let (ok, stdout, stderr) = armplan(&[
        "spherize",
        "robots/panda/panda.urdf",
        "--evaluate",
        file.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let l1 = stdout
        .lines()
        .find(|l| l.starts_with("panda_link1:"))
        .unwrap();
    assert!(l1.contains("NOT covered (misses by up to"), "{l1}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn more_elements_than_budget_are_merged_and_still_covered() {
    // Panda link5 has three elements; with one or two spheres they are merged.
    let robot = shipped("panda/panda");
    for k in [1, 2] {
        let (map, reports) = spherize(&robot, &settings(k, 0.0)).unwrap();
        assert_eq!(report(&reports, "panda_link5").spheres, k);
        assert!(reports.iter().all(|r| r.covered && r.spheres <= k));
        assert_primitives_covered(&robot, &map, 2_000, EPS);
    }
}

#[test]
fn an_obj_cube_with_big_triangles_is_covered() {
    // 12 triangles, 0.2 m edges: the cover step must cut them up.
    let (dir, robot) = one_link_urdf(
        "obj",
        r#"<collision><origin xyz="0.1 0 0" rpy="0 0 0.3"/><geometry><mesh filename="cube.obj" scale="1 2 1"/></geometry></collision>"#,
    );
    let mut obj = String::new();
    for x in [-0.1, 0.1] {
        for y in [-0.1, 0.1] {
            for z in [-0.1, 0.1] {
                obj.push_str(&format!("v {x} {y} {z}\n"));
            }
        }
    }
    // Vertex i = 4·[x>0] + 2·[y>0] + [z>0] + 1 (OBJ counts from 1).
    for f in [
        [1, 3, 4, 2],
        [5, 6, 8, 7],
        [1, 2, 6, 5],
        [3, 7, 8, 4],
        [1, 5, 7, 3],
        [2, 4, 8, 6],
    ] {
        obj.push_str(&format!(
            "f {} {} {}\nf {} {} {}\n",
            f[0], f[1], f[2], f[0], f[2], f[3]
        ));
    }
    std::fs::write(dir.join("cube.obj"), obj).unwrap();
    let (map, reports) = spherize(&robot, &settings(8, 0.0)).unwrap();
    let r = report(&reports, "body");
    assert!(r.covered && r.spheres <= 8, "{r:?}");
    // A 0.2 × 0.4 × 0.2 box: one sphere would reach √(0.1² + 0.2² + 0.1²) − 0.1 = 0.145 m out.
    assert!(r.worst_protrusion < 0.1, "{r:?}");
    assert_meshes_covered(&robot, &map, 400, EPS);
}

#[test]
fn cli_writes_json_by_extension() {
    let out = std::env::temp_dir().join(format!("armplan-spherize-{}.json", std::process::id()));
    let (ok, _, stderr) = armplan(&[
        "spherize",
        "robots/gen/arm_2dof.urdf",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    let robot = shipped("gen/arm_2dof");
    let from_json = read_sphere_file(&out).unwrap();
    let (now, _) = spherize(&robot, &SpherizeSettings::default()).unwrap();
    assert_eq!(from_json, now);
    std::fs::remove_file(&out).ok();
}
