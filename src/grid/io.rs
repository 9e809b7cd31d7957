//! Loading occupancy grids: ROS `map_server` YAML + image, plain PGM/PNG,
//! Moving AI `.map` (see [`super::movingai`]) and a simple ASCII form.
//!
//! # ROS map_server (`map.yaml`)
//! ```yaml
//! image: map.pgm            # relative to the YAML file
//! resolution: 0.05          # metres per cell
//! origin: [-10.0, -10.0, 0.0]   # lower-left corner: x, y, yaw
//! occupied_thresh: 0.65     # default 0.65
//! free_thresh: 0.196        # default 0.196
//! negate: 0                 # default 0
//! mode: trinary             # trinary (default) | scale | raw
//! ```
//! As in `map_server`, a pixel's occupancy is `p = (255 − v) / 255` (or
//! `v / 255` with `negate`): `p > occupied_thresh` is occupied,
//! `p < free_thresh` free, anything between unknown. Colour images are
//! converted to luminance. `raw` mode reads `v` itself as a percentage
//! (`v > 100·occupied_thresh` occupied, `v < 100·free_thresh` free, else
//! unknown). `scale` is read like `trinary` (the grid has three states).
//!
//! # Plain PGM / PNG
//! Read as a trinary map with the default thresholds, resolution 1 and origin 0.
//!
//! # ASCII
//! One text line per row, all the same length: `.` (or space, `G`, `S`)
//! free; `#` `@` `O` `T` `W` `X` occupied; `?` unknown.
//!
//! # Limits
//! Files are read with [`crate::fileio::read_bytes`]: regular files only,
//! at most `ARMPLAN_MAX_FILE` bytes (default 1 GiB). A grid holds at most
//! [`MAX_CELLS`] (2^28) cells; an image's or map's declared dimensions are
//! checked against that before it is decoded.

use std::path::Path;

use serde::Deserialize;

use super::{CellState, OccupancyGrid, MAX_CELLS};
use crate::{Error, Result, ResultExt};

#[derive(Debug, Deserialize)]
struct RosYaml {
    image: String,
    resolution: f64,
    origin: Vec<f64>,
    #[serde(default = "default_occ")]
    occupied_thresh: f64,
    #[serde(default = "default_free")]
    free_thresh: f64,
    #[serde(default)]
    negate: serde_norway::Value,
    #[serde(default)]
    mode: Option<String>,
}

fn default_occ() -> f64 {
    0.65
}
fn default_free() -> f64 {
    0.196
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Mode {
    Trinary,
    Raw,
}

impl OccupancyGrid {
    /// Loads a grid, choosing the format by extension: `.yaml`/`.yml` (ROS
    /// map_server), `.map` (Moving AI), `.pgm`/`.png` (plain image), anything
    /// else ASCII.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let ext = crate::fileio::extension(path);
        match ext.as_str() {
            "yaml" | "yml" => Self::from_ros_yaml(path),
            "pgm" | "png" | "pnm" => Self::from_image(path),
            _ => {
                let text = crate::fileio::read_text(path)?;
                let name = path.display().to_string();
                if ext == "map" {
                    Self::from_movingai_str(&text, &name)
                } else {
                    Self::from_ascii_str(&text, &name)
                }
            }
        }
    }

    /// Parses the ASCII form; `file` names it in errors.
    ///
    /// ```
    /// use armplan::grid::{CellState, OccupancyGrid};
    ///
    /// let g = OccupancyGrid::from_ascii_str("..#\n?..\n", "<string>")?;
    /// assert_eq!(g.state(2, 0), Some(CellState::Occupied));
    /// assert_eq!(g.state(0, 1), Some(CellState::Unknown));
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub fn from_ascii_str(text: &str, file: &str) -> Result<Self> {
        let bad = |m: String| Error::Format {
            file: file.into(),
            message: m,
        };
        let rows: Vec<&str> = text
            .lines()
            .map(|l| l.trim_end_matches('\r'))
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .skip_while(|l| l.trim().is_empty())
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect();
        if rows.is_empty() {
            return Err(bad("no grid rows".into()));
        }
        let w = rows[0].chars().count();
        if w.saturating_mul(rows.len()) > MAX_CELLS {
            return Err(bad(format!(
                "{w}x{} cells, more than the cap of {MAX_CELLS} (2^28)",
                rows.len()
            )));
        }
        let mut cells = Vec::with_capacity(w * rows.len());
        for (y, row) in rows.iter().enumerate() {
            if row.chars().count() != w {
                return Err(bad(format!(
                    "row {y} has {} characters, row 0 has {w}",
                    row.chars().count()
                )));
            }
            for (x, ch) in row.chars().enumerate() {
                cells.push(match ch {
                    '.' | ' ' | 'G' | 'S' => CellState::Free,
                    '#' | '@' | 'O' | 'T' | 'W' | 'X' => CellState::Occupied,
                    '?' => CellState::Unknown,
                    c => {
                        return Err(bad(format!(
                            "row {y}, column {x}: unknown cell character '{c}'"
                        )))
                    }
                });
            }
        }
        OccupancyGrid::from_cells(w, rows.len(), cells)
    }

    /// Loads a ROS `map_server` pair from its YAML file.
    pub fn from_ros_yaml(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = crate::fileio::read_text(path)?;
        let file = path.display().to_string();
        let base = path.parent().unwrap_or(Path::new("."));
        Self::from_ros_yaml_str(&text, &file, base)
    }

    /// Parses ROS `map_server` YAML text; the image is looked up relative to
    /// `base_dir` (unless absolute).
    pub fn from_ros_yaml_str(text: &str, file: &str, base_dir: &Path) -> Result<Self> {
        let bad = |m: String| Error::Format {
            file: file.into(),
            message: m,
        };
        let y: RosYaml = serde_norway::from_str(text)
            .map_err(|e| bad(crate::fileio::with_suggestion(e.to_string())))?;
        if !(y.resolution.is_finite() && y.resolution > 0.0) {
            return Err(bad(format!("resolution {} must be > 0", y.resolution)));
        }
        if y.origin.len() != 3 || y.origin.iter().any(|v| !v.is_finite()) {
            return Err(bad(format!(
                "origin {:?} must be three finite numbers [x, y, yaw]",
                y.origin
            )));
        }
        let (occ, free) = (y.occupied_thresh, y.free_thresh);
        if !(0.0..=1.0).contains(&occ) || !(0.0..=1.0).contains(&free) || free > occ {
            return Err(bad(format!(
                "thresholds must satisfy 0 <= free_thresh ({free}) <= occupied_thresh ({occ}) <= 1"
            )));
        }
        let negate = match &y.negate {
            serde_norway::Value::Null => false,
            serde_norway::Value::Bool(b) => *b,
            serde_norway::Value::Number(n) if n.as_i64() == Some(0) => false,
            serde_norway::Value::Number(n) if n.as_i64() == Some(1) => true,
            v => return Err(bad(format!("negate must be 0 or 1, found {v:?}"))),
        };
        let mode = match y.mode.as_deref() {
            None | Some("trinary") | Some("scale") => Mode::Trinary,
            Some("raw") => Mode::Raw,
            Some(m) => return Err(bad(format!("unknown mode '{m}' (trinary, scale or raw)"))),
        };
        let img_path = base_dir.join(&y.image);
        let grid = Self::decode_image(&img_path, occ, free, negate, mode)?;
        grid.with_geometry(y.resolution, [y.origin[0], y.origin[1], y.origin[2]])
    }

    /// Loads a plain PGM or PNG (trinary, default thresholds, resolution 1).
    pub fn from_image(path: impl AsRef<Path>) -> Result<Self> {
        Self::decode_image(
            path.as_ref(),
            default_occ(),
            default_free(),
            false,
            Mode::Trinary,
        )
    }

    fn decode_image(path: &Path, occ: f64, free: f64, negate: bool, mode: Mode) -> Result<Self> {
        let bytes = crate::fileio::read_bytes(path)?;
        let cannot = |e: &dyn std::fmt::Display| Error::Format {
            file: path.display().to_string(),
            message: format!("cannot decode the image: {e}"),
        };
        let reader = || {
            image::ImageReader::new(std::io::Cursor::new(&bytes[..]))
                .with_guessed_format()
                .map_err(|e| cannot(&e))
        };
        // The header's dimensions first: a small file may declare a huge image.
        let (dw, dh) = reader()?.into_dimensions().map_err(|e| cannot(&e))?;
        let declared = u64::from(dw) * u64::from(dh);
        if dw == 0 || dh == 0 || declared > MAX_CELLS as u64 {
            return Err(Error::Format {
                file: path.display().to_string(),
                message: format!(
                    "the image declares {dw}x{dh} = {declared} pixels; a grid holds \
                     1 to {MAX_CELLS} (2^28) cells"
                ),
            });
        }
        let img = reader()?.decode().map_err(|e| cannot(&e))?;
        let luma = img.to_luma8();
        let (w, h) = (luma.width() as usize, luma.height() as usize);
        let cells = luma
            .pixels()
            .map(|p| {
                let v = p.0[0] as f64;
                match mode {
                    Mode::Trinary => {
                        let p = if negate {
                            v / 255.0
                        } else {
                            (255.0 - v) / 255.0
                        };
                        if p > occ {
                            CellState::Occupied
                        } else if p < free {
                            CellState::Free
                        } else {
                            CellState::Unknown
                        }
                    }
                    Mode::Raw => {
                        if v > 100.0 * occ && v <= 100.0 {
                            CellState::Occupied
                        } else if v < 100.0 * free {
                            CellState::Free
                        } else {
                            CellState::Unknown
                        }
                    }
                }
            })
            .collect();
        OccupancyGrid::from_cells(w, h, cells).context(|| path.display().to_string())
    }
}
