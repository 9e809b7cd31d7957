//! Sphere approximations of a robot's links, stored struct-of-arrays.
//!
//! A [`SphereModel`] holds, for each link, spheres in the link frame
//! (metres). All spheres of all links sit in four flat `f32` arrays
//! `x[], y[], z[], r[]`, grouped by link, so a checker can transform and test
//! them 8 lanes at a time. Each link also gets one bounding sphere enclosing
//! its spheres, tested first (coarse, then fine).
//!
//! Sources:
//! - a spherized URDF, whose collision elements are all `<sphere>`
//!   ([`SphereModel::from_urdf_spheres`]);
//! - a sphere file in the `collision_spheres` layout, TOML, JSON or YAML
//!   ([`SphereModel::from_file`]):
//!   ```toml
//!   [collision_spheres]
//!   panda_link1 = [ { center = [0.0, -0.08, 0.0], radius = 0.06 } ]
//!   ```
//!   JSON files may put the map under `spheres` instead, with a `meta` object
//!   beside it; links named in `meta.links_not_in_target_urdf` are skipped.
//!   YAML files (cuRobo robot configs) are searched for a `collision_spheres` map.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::robot::model::{Robot, Shape};

/// One sphere in a link frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sphere {
    /// Centre in the link frame (m).
    pub center: [f64; 3],
    /// Radius (m).
    pub radius: f64,
}

/// Spheres per link name, the layout of sphere files.
pub type SphereMap = BTreeMap<String, Vec<Sphere>>;

/// Per-link spheres of one robot, struct-of-arrays (see the module docs).
#[derive(Debug, Clone, Default)]
pub struct SphereModel {
    /// Sphere centres x (link frame, m), grouped by link.
    pub x: Vec<f32>,
    /// Sphere centres y.
    pub y: Vec<f32>,
    /// Sphere centres z.
    pub z: Vec<f32>,
    /// Sphere radii (m).
    pub r: Vec<f32>,
    /// For each robot link (by index), the range of its spheres in the arrays.
    pub ranges: Vec<std::ops::Range<usize>>,
    /// For each robot link, a sphere enclosing all of its spheres (link frame);
    /// radius 0 for links without spheres.
    pub bounds: Vec<Sphere>,
    /// Link index of every sphere.
    pub link_of: Vec<u32>,
}

#[derive(Deserialize)]
struct SphereFile {
    #[serde(default)]
    collision_spheres: Option<SphereMap>,
    #[serde(default)]
    spheres: Option<SphereMap>,
    #[serde(default)]
    meta: Option<SphereMeta>,
}

#[derive(Deserialize, Default)]
struct SphereMeta {
    #[serde(default)]
    links_not_in_target_urdf: Vec<String>,
}

impl SphereModel {
    /// Builds a model from spheres per link name; every name must be a link of `robot`.
    pub fn from_map(robot: &Robot, map: &SphereMap, file: &str) -> Result<SphereModel> {
        let mut per_link: Vec<Vec<Sphere>> = vec![Vec::new(); robot.links().len()];
        for (name, spheres) in map {
            let l = robot.link_index(name).ok_or_else(|| Error::UnknownLink {
                file: file.into(),
                role: "sphere-model",
                link: name.clone(),
            })?;
            for (i, s) in spheres.iter().enumerate() {
                let m = crate::fileio::MAX_MAGNITUDE;
                let ok = s.center.iter().all(|v| v.is_finite() && v.abs() <= m)
                    && s.radius.is_finite()
                    && (0.0..=m).contains(&s.radius);
                if !ok {
                    return Err(Error::Format {
                        file: file.into(),
                        message: format!(
                            "link '{name}' sphere {i}: center {:?} radius {} (need finite numbers within ±1e4 m, radius from 0 to 1e4 m)",
                            s.center, s.radius
                        ),
                    });
                }
            }
            per_link[l].extend_from_slice(spheres);
        }
        Ok(Self::from_link_spheres(&per_link))
    }

    /// Builds a model from spheres indexed by link.
    pub fn from_link_spheres(per_link: &[Vec<Sphere>]) -> SphereModel {
        let mut m = SphereModel::default();
        for (l, spheres) in per_link.iter().enumerate() {
            let start = m.x.len();
            for s in spheres {
                m.x.push(s.center[0] as f32);
                m.y.push(s.center[1] as f32);
                m.z.push(s.center[2] as f32);
                m.r.push(s.radius as f32);
                m.link_of.push(l as u32);
            }
            m.ranges.push(start..m.x.len());
            m.bounds.push(bounding_sphere(spheres));
        }
        m
    }

    /// The spheres of a spherized URDF: every collision element of every link
    /// must be a `<sphere>` (links without collision geometry are fine).
    pub fn from_urdf_spheres(robot: &Robot) -> Result<SphereModel> {
        let mut per_link = Vec::with_capacity(robot.links().len());
        for link in robot.links() {
            let mut spheres = Vec::new();
            for g in &link.collision {
                match g.shape {
                    Shape::Sphere { radius } => {
                        let c = g.origin.translation.vector;
                        spheres.push(Sphere {
                            center: [c.x, c.y, c.z],
                            radius,
                        });
                    }
                    ref other => {
                        return Err(Error::Format {
                            file: robot.source().into(),
                            message: format!(
                                "link '{}' has a non-sphere collision element ({}), so the URDF is not spherized",
                                link.name,
                                shape_name(other)
                            ),
                        })
                    }
                }
            }
            per_link.push(spheres);
        }
        Ok(Self::from_link_spheres(&per_link))
    }

    /// `true` when every collision element of the robot is a sphere (and there is at least one).
    pub fn is_spherized(robot: &Robot) -> bool {
        let mut any = false;
        for l in robot.links() {
            for g in &l.collision {
                if !matches!(g.shape, Shape::Sphere { .. }) {
                    return false;
                }
                any = true;
            }
        }
        any
    }

    /// Loads a sphere file (TOML, JSON or YAML by extension) for `robot`.
    pub fn from_file(robot: &Robot, path: impl AsRef<Path>) -> Result<SphereModel> {
        let path = path.as_ref();
        let map = read_sphere_file(path)?;
        Self::from_map(robot, &map, &path.display().to_string())
    }

    /// The model for `robot`: from `file` when given, else from the URDF's own
    /// sphere collision elements (a spherized URDF), else an error saying what to give.
    pub fn load_for(robot: &Robot, file: Option<&Path>) -> Result<SphereModel> {
        match file {
            Some(p) => Self::from_file(robot, p),
            None if Self::is_spherized(robot) => Self::from_urdf_spheres(robot),
            None => Err(Error::InvalidArgument {
                what: "sphere model".into(),
                value: robot.source().into(),
                reason: "the URDF is not spherized and no sphere file was given (`armplan spherize` makes one)".into(),
            }),
        }
    }

    /// The model as spheres per link name (links without spheres left out).
    pub fn to_map(&self, robot: &Robot) -> SphereMap {
        let mut map = SphereMap::new();
        for (l, range) in self.ranges.iter().enumerate() {
            if range.is_empty() {
                continue;
            }
            let spheres = range
                .clone()
                .map(|i| Sphere {
                    center: [self.x[i] as f64, self.y[i] as f64, self.z[i] as f64],
                    radius: self.r[i] as f64,
                })
                .collect();
            map.insert(robot.links()[l].name.clone(), spheres);
        }
        map
    }

    /// A copy with every radius grown by `margin` metres (a safety padding).
    pub fn padded(&self, margin: f64) -> SphereModel {
        let mut m = self.clone();
        for r in &mut m.r {
            *r += margin as f32;
        }
        for b in &mut m.bounds {
            if b.radius > 0.0 {
                b.radius += margin;
            }
        }
        m
    }

    /// A copy with the radii of the links `grow[l]` marks grown by `margin`
    /// metres (their bounds too); the others' unchanged.
    pub fn padded_links(&self, margin: f64, grow: &[bool]) -> SphereModel {
        let mut m = self.clone();
        for (l, range) in self.ranges.iter().enumerate() {
            if !grow.get(l).copied().unwrap_or(false) {
                continue;
            }
            for r in &mut m.r[range.clone()] {
                *r += margin as f32;
            }
            if let Some(b) = m.bounds.get_mut(l) {
                if b.radius > 0.0 {
                    b.radius += margin;
                }
            }
        }
        m
    }

    /// Number of spheres.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// `true` when the model has no spheres.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Links of `robot` that have collision geometry and move with its
    /// active joints but have no sphere here: a model that leaves them out
    /// would call every configuration of those links collision-free.
    pub fn uncovered_moving_links(&self, robot: &Robot) -> Vec<usize> {
        (0..robot.links().len())
            .filter(|&l| {
                !robot.links()[l].collision.is_empty()
                    && robot.link_moves(l)
                    && self.ranges.get(l).is_none_or(|r| r.is_empty())
            })
            .collect()
    }

    /// Links (by index) that carry spheres.
    pub fn links_with_spheres(&self) -> impl Iterator<Item = usize> + '_ {
        self.ranges
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.is_empty())
            .map(|(l, _)| l)
    }
}

fn shape_name(s: &Shape) -> &'static str {
    match s {
        Shape::Box { .. } => "box",
        Shape::Sphere { .. } => "sphere",
        Shape::Cylinder { .. } => "cylinder",
        Shape::Capsule { .. } => "capsule",
        Shape::Mesh { .. } => "mesh",
    }
}

/// A sphere enclosing `spheres` (centre = mean of centres; radius = the
/// farthest reach). Not minimal, but cheap and always enclosing.
pub fn bounding_sphere(spheres: &[Sphere]) -> Sphere {
    if spheres.is_empty() {
        return Sphere {
            center: [0.0; 3],
            radius: 0.0,
        };
    }
    let n = spheres.len() as f64;
    let mut c = [0.0; 3];
    for s in spheres {
        for (ck, sk) in c.iter_mut().zip(s.center) {
            *ck += sk / n;
        }
    }
    let radius = spheres
        .iter()
        .map(|s| {
            let d = (0..3)
                .map(|k| (s.center[k] - c[k]).powi(2))
                .sum::<f64>()
                .sqrt();
            d + s.radius
        })
        .fold(0.0, f64::max);
    Sphere { center: c, radius }
}

/// Reads a `collision_spheres` map from TOML, JSON or YAML.
pub fn read_sphere_file(path: &Path) -> Result<SphereMap> {
    let file = path.display().to_string();
    let text = crate::fileio::read_text(path)?;
    let ext = crate::fileio::extension(path);
    let bad = |m: String| Error::Format {
        file: file.clone(),
        message: m,
    };
    let parsed: SphereFile = match ext.as_str() {
        "toml" => toml::from_str(&text).map_err(|e| {
            bad(crate::fileio::with_suggestion(format!(
                "malformed sphere file: {e}"
            )))
        })?,
        "json" => serde_json::from_str(&text).map_err(|e| {
            bad(crate::fileio::with_suggestion(format!(
                "malformed sphere file: {e}"
            )))
        })?,
        "yml" | "yaml" => {
            let v: serde_json::Value = serde_norway::from_str(&text).map_err(|e| {
                bad(crate::fileio::with_suggestion(format!(
                    "malformed sphere file: {e}"
                )))
            })?;
            let found = find_key(&v, "collision_spheres")
                .ok_or_else(|| bad("no 'collision_spheres' map in the YAML file".into()))?;
            let map: SphereMap = serde_json::from_value(found.clone())
                .map_err(|e| bad(format!("malformed collision_spheres: {e}")))?;
            SphereFile {
                collision_spheres: Some(map),
                spheres: None,
                meta: None,
            }
        }
        other => {
            return Err(bad(format!(
                "unknown sphere-file extension '{other}' (toml, json, yaml)"
            )))
        }
    };
    let mut map = parsed
        .collision_spheres
        .or(parsed.spheres)
        .ok_or_else(|| bad("no 'collision_spheres' (or 'spheres') table".into()))?;
    if let Some(meta) = parsed.meta {
        for l in meta.links_not_in_target_urdf {
            map.remove(&l);
        }
    }
    Ok(map)
}

fn find_key<'a>(v: &'a serde_json::Value, key: &str) -> Option<&'a serde_json::Value> {
    match v {
        serde_json::Value::Object(m) => {
            if let Some(x) = m.get(key) {
                return Some(x);
            }
            m.values().find_map(|x| find_key(x, key))
        }
        serde_json::Value::Array(a) => a.iter().find_map(|x| find_key(x, key)),
        _ => None,
    }
}

/// Writes a sphere map as TOML in the `collision_spheres` layout.
pub fn write_sphere_toml(map: &SphereMap, header: &str) -> String {
    let mut out = String::new();
    for line in header.lines() {
        out.push_str("# ");
        out.push_str(line);
        out.push('\n');
    }
    out.push_str("[collision_spheres]\n");
    for (link, spheres) in map {
        out.push_str(&format!("{link} = [\n"));
        for s in spheres {
            out.push_str(&format!(
                "  {{ center = [{:.6}, {:.6}, {:.6}], radius = {:.6} }},\n",
                s.center[0], s.center[1], s.center[2], s.radius
            ));
        }
        out.push_str("]\n");
    }
    out
}
