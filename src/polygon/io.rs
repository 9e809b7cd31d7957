//! Polygon map files (TOML or JSON, chosen by extension):
//!
//! ```toml
//! bounds = [0.0, 0.0, 10.0, 8.0]   # xmin, ymin, xmax, ymax
//!
//! [[obstacle]]
//! name = "table"                   # optional; default "obstacle N" (from 1)
//! points = [[2, 2], [5, 2], [5, 4], [2, 4]]
//! ```
//!
//! JSON has the same fields: `{"bounds": [...], "obstacle": [{"points": ...}]}`.
//! Each obstacle is a simple polygon of at least three points, in either
//! order, inside the box; coordinates are finite with `|v| ≤ 1e4`.
//! Edges may touch other obstacles; a polygon may not touch itself.

use std::path::Path;

use serde::Deserialize;

use super::geometry::{orient, segments_meet};
use super::grow::triangulate;
use super::{Obstacle, Point, PolygonMap};
use crate::{fileio, Error, Result};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MapFile {
    bounds: [f64; 4],
    #[serde(default, alias = "obstacles")]
    obstacle: Vec<ObstacleFile>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ObstacleFile {
    name: Option<String>,
    points: Vec<[f64; 2]>,
}

impl PolygonMap {
    /// Reads a polygon map file: `.json` as JSON, anything else as TOML.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = fileio::read_text(path)?;
        let name = path.display().to_string();
        let json = path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"));
        if json {
            Self::from_json_str(&text, &name)
        } else {
            Self::from_toml_str(&text, &name)
        }
    }

    /// Parses the TOML form; `file` names it in errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self> {
        let m: MapFile = toml::from_str(text).map_err(|e| Error::Format {
            file: file.into(),
            message: fileio::with_suggestion(format!("malformed polygon map: {e}")),
        })?;
        build(m, file)
    }

    /// Parses the JSON form; `file` names it in errors.
    pub fn from_json_str(text: &str, file: &str) -> Result<Self> {
        let m: MapFile = serde_json::from_str(text).map_err(|e| Error::Format {
            file: file.into(),
            message: fileio::with_suggestion(format!("malformed polygon map: {e}")),
        })?;
        build(m, file)
    }
}

fn build(m: MapFile, file: &str) -> Result<PolygonMap> {
    for (v, field) in m.bounds.iter().zip(["xmin", "ymin", "xmax", "ymax"]) {
        fileio::check_magnitude(file, "bounds", field, *v)?;
    }
    let [x0, y0, x1, y1] = m.bounds;
    if x0 >= x1 || y0 >= y1 {
        return Err(Error::Format {
            file: file.into(),
            message: format!("bounds [{x0}, {y0}, {x1}, {y1}]: need xmin < xmax and ymin < ymax"),
        });
    }
    let mut obstacles = Vec::new();
    for (i, o) in m.obstacle.into_iter().enumerate() {
        let name = o.name.unwrap_or_else(|| format!("obstacle {}", i + 1));
        let bad = |message: String| Error::InvalidObstacle {
            file: file.into(),
            obstacle: name.clone(),
            message,
        };
        if o.points.len() < 3 {
            return Err(bad(format!(
                "a polygon needs at least 3 points, got {}",
                o.points.len()
            )));
        }
        let element = format!("obstacle '{name}'");
        for (k, p) in o.points.iter().enumerate() {
            for (v, axis) in p.iter().zip(["x", "y"]) {
                fileio::check_magnitude(file, &element, &format!("point {} {axis}", k + 1), *v)?;
            }
            if p[0] < x0 || p[0] > x1 || p[1] < y0 || p[1] > y1 {
                return Err(bad(format!(
                    "point {} ({}, {}) is outside the bounds [{x0}, {y0}, {x1}, {y1}]",
                    k + 1,
                    p[0],
                    p[1]
                )));
            }
        }
        let mut ring: Vec<Point> = o.points.iter().map(|p| (p[0], p[1])).collect();
        check_simple(&ring).map_err(&bad)?;
        let area: f64 = (0..ring.len())
            .map(|k| {
                let (a, b) = (ring[k], ring[(k + 1) % ring.len()]);
                a.0 * b.1 - a.1 * b.0
            })
            .sum();
        if area == 0.0 {
            return Err(bad("the polygon has zero area".into()));
        }
        if area < 0.0 {
            ring.reverse();
        }
        let convex = (0..ring.len()).all(|k| {
            let n = ring.len();
            orient(ring[(k + n - 1) % n], ring[k], ring[(k + 1) % n]) >= 0.0
        });
        let pieces = if convex {
            vec![ring
                .iter()
                .enumerate()
                .filter(|&(k, _)| {
                    let n = ring.len();
                    orient(ring[(k + n - 1) % n], ring[k], ring[(k + 1) % n]) > 0.0
                })
                .map(|(_, &p)| p)
                .collect()]
        } else {
            triangulate(&ring)
        };
        obstacles.push(Obstacle::new(name, vec![ring], pieces));
    }
    Ok(PolygonMap::from_parts(m.bounds, obstacles))
}

/// Fails unless the ring is simple: no repeated consecutive point, and no
/// two edges meet except neighbours at their shared point.
fn check_simple(ring: &[Point]) -> std::result::Result<(), String> {
    let n = ring.len();
    for k in 0..n {
        if ring[k] == ring[(k + 1) % n] {
            return Err(format!(
                "points {} and {} are the same",
                k + 1,
                (k + 1) % n + 1
            ));
        }
    }
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        for j in i + 1..n {
            let (c, d) = (ring[j], ring[(j + 1) % n]);
            let neighbours = j == i + 1 || (i == 0 && j == n - 1);
            let meet = if neighbours {
                // Neighbours share one point; they must not fold back.
                let (p, q, r) = if j == i + 1 { (a, b, d) } else { (c, a, b) };
                orient(p, q, r) == 0.0
                    && (q.0 - p.0) * (r.0 - q.0) + (q.1 - p.1) * (r.1 - q.1) < 0.0
            } else {
                segments_meet(a, b, c, d)
            };
            if meet {
                return Err(format!(
                    "the polygon is not simple: edge {}–{} meets edge {}–{}",
                    i + 1,
                    (i + 1) % n + 1,
                    j + 1,
                    (j + 1) % n + 1
                ));
            }
        }
    }
    Ok(())
}
