//! The Moving AI benchmark formats (N. Sturtevant, "Benchmarks for
//! Grid-Based Pathfinding", IEEE Trans. CIAIG 4(2), 2012): `.map` grids and
//! `.scen` scenario lists.
//!
//! `.map`: a header (`type octile`, `height H`, `width W`, `map`) then `H`
//! rows of `W` characters; `.` `G` `S` are passable, `@` `O` `T` `W` blocked.
//! The published optimal lengths assume 8-connected moves (diagonal √2)
//! without corner cutting — [`super::GridSettings::default`].
//!
//! `.scen`: an optional `version` line, then one scenario per line:
//! `bucket map width height start_x start_y goal_x goal_y optimal_length`.
//! An optimal length of 0 between distinct cells means "no path".
//!
//! [`evaluate_file`] runs a [`GridAlgorithm`] on every row of a `.scen` and
//! counts the rows that match the published optimum (`armplan grid --scen`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::{CellState, GridAlgorithm, GridSearch, GridSettings, OccupancyGrid, MAX_CELLS};
use crate::{Error, Result};

/// One row of a `.scen` file.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Difficulty bucket.
    pub bucket: u32,
    /// Map name as written (may include a directory, e.g. `maps/dao/x.map`).
    pub map: String,
    /// Map width the scenario expects.
    pub width: usize,
    /// Map height the scenario expects.
    pub height: usize,
    /// Start cell `(x, y)`.
    pub start: (usize, usize),
    /// Goal cell `(x, y)`.
    pub goal: (usize, usize),
    /// Published optimal length (0 between distinct cells: no path).
    pub optimal_length: f64,
}

impl Scenario {
    /// Whether the file marks this scenario as unsolvable.
    pub fn expects_no_path(&self) -> bool {
        self.optimal_length == 0.0 && self.start != self.goal
    }

    /// Where the map should be: the basename of [`Scenario::map`] in `dir`.
    pub fn map_path_in(&self, dir: &Path) -> PathBuf {
        let base = self.map.rsplit(['/', '\\']).next().unwrap_or(&self.map);
        dir.join(base)
    }
}

/// Reads a `.scen` file.
pub fn load_scenarios(path: impl AsRef<Path>) -> Result<Vec<Scenario>> {
    let path = path.as_ref();
    let text = crate::fileio::read_text(path)?;
    parse_scenarios(&text, &path.display().to_string())
}

/// Parses the text of a `.scen` file; `file` names it in errors.
///
/// ```
/// use armplan::grid::movingai::parse_scenarios;
///
/// let s = parse_scenarios("version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t3.82842712\n", "<string>")?;
/// assert_eq!(s[0].goal, (3, 2));
/// assert_eq!(s[0].optimal_length, 3.82842712);
/// # Ok::<(), armplan::Error>(())
/// ```
pub fn parse_scenarios(text: &str, file: &str) -> Result<Vec<Scenario>> {
    Ok(parse_rows(text, file)?
        .into_iter()
        .map(|r| r.scenario)
        .collect())
}

/// A parsed `.scen` row with where it came from, for messages.
struct Row<'t> {
    /// 1-based line number in the file.
    line: usize,
    /// The line as written (trimmed).
    text: &'t str,
    scenario: Scenario,
}

fn parse_rows<'t>(text: &'t str, file: &str) -> Result<Vec<Row<'t>>> {
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || (k == 0 && line.starts_with("version")) {
            continue;
        }
        let bad = |what: &str| Error::Format {
            file: file.into(),
            message: format!("line {}: {what} in scenario '{line}'", k + 1),
        };
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() != 9 {
            return Err(bad(&format!("expected 9 fields, found {}", f.len())));
        }
        let int = |i: usize, name: &str| -> Result<usize> {
            f[i].parse::<usize>()
                .map_err(|_| bad(&format!("{name} '{}' is not a cell index", f[i])))
        };
        let optimal_length: f64 = f[8]
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite() && *v >= 0.0)
            .ok_or_else(|| bad(&format!("optimal length '{}' is not a number >= 0", f[8])))?;
        let scenario = Scenario {
            bucket: f[0]
                .parse()
                .map_err(|_| bad(&format!("bucket '{}' is not an integer", f[0])))?,
            map: f[1].to_string(),
            width: int(2, "width")?,
            height: int(3, "height")?,
            start: (int(4, "start x")?, int(5, "start y")?),
            goal: (int(6, "goal x")?, int(7, "goal y")?),
            optimal_length,
        };
        out.push(Row {
            line: k + 1,
            text: line,
            scenario,
        });
    }
    Ok(out)
}

/// What [`evaluate_file`] measured.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The map the scenarios ran on.
    pub map_path: PathBuf,
    /// Its width in cells.
    pub width: usize,
    /// Its height in cells.
    pub height: usize,
    /// Rows run (every row of the file).
    pub scenarios: usize,
    /// Rows whose length equals the published optimum within a relative
    /// 1e-5, or that found no path where the file marks none.
    pub agree: usize,
    /// Largest `|length − optimum| / max(optimum, 1)` over the rows that
    /// found a path.
    pub worst_relative_error: f64,
    /// Planning time summed over the rows, in seconds (loading excluded).
    pub total_time_s: f64,
}

/// Runs `algorithm` on every row of the `.scen` file `scen` and compares the
/// lengths with the published optima. The map is `map`, or else the
/// basename of the first row's map column next to the scen file
/// ([`Scenario::map_path_in`]). A row whose map size differs from the map,
/// an empty file, or a planner error other than [`Error::NoPath`] is an
/// error naming the row.
pub fn evaluate_file(
    scen: &Path,
    map: Option<&Path>,
    algorithm: GridAlgorithm,
    settings: &GridSettings,
) -> Result<Evaluation> {
    let text = crate::fileio::read_text(scen)?;
    let rows = parse_rows(&text, &scen.display().to_string())?;
    let Some(first) = rows.first().map(|r| &r.scenario) else {
        return Err(Error::Format {
            file: scen.display().to_string(),
            message: "no scenarios".into(),
        });
    };
    let map_path = match map {
        Some(m) => m.to_path_buf(),
        None => first.map_path_in(scen.parent().unwrap_or(Path::new("."))),
    };
    let grid = OccupancyGrid::from_file(&map_path)?;
    let mut ws = GridSearch::new();
    let mut agree = 0usize;
    let mut total_time_s = 0.0f64;
    let mut worst = 0.0f64;
    // Errors name the row by its 1-based line number and its text.
    let row_error = |row: &Row<'_>, message: String| Error::Format {
        file: scen.display().to_string(),
        message: format!("line {}: scenario '{}': {message}", row.line, row.text),
    };
    for row in &rows {
        let r = &row.scenario;
        if (r.width, r.height) != (grid.width(), grid.height()) {
            return Err(row_error(
                row,
                format!(
                    "map is {}x{}, {} is {}x{}",
                    r.width,
                    r.height,
                    map_path.display(),
                    grid.width(),
                    grid.height()
                ),
            ));
        }
        let t0 = Instant::now();
        let res = algorithm.run(&mut ws, &grid, r.start, r.goal, settings, None);
        total_time_s += t0.elapsed().as_secs_f64();
        let ok = match res {
            Ok(p) => {
                let rel = (p.length - r.optimal_length).abs() / r.optimal_length.max(1.0);
                worst = worst.max(rel);
                !r.expects_no_path() && rel <= 1e-5
            }
            Err(Error::NoPath { .. }) => r.expects_no_path(),
            Err(e) => {
                return Err(e.context(format!(
                    "{}: line {}: scenario '{}'",
                    scen.display(),
                    row.line,
                    row.text
                )))
            }
        };
        agree += usize::from(ok);
    }
    Ok(Evaluation {
        map_path,
        width: grid.width(),
        height: grid.height(),
        scenarios: rows.len(),
        agree,
        worst_relative_error: worst,
        total_time_s,
    })
}

impl OccupancyGrid {
    /// Parses a Moving AI `.map`; `file` names it in errors. CRLF line
    /// endings are accepted.
    ///
    /// ```
    /// use armplan::grid::OccupancyGrid;
    ///
    /// let g = OccupancyGrid::from_movingai_str("type octile\nheight 2\nwidth 3\nmap\n..@\nT..\n", "<string>")?;
    /// assert_eq!((g.width(), g.height()), (3, 2));
    /// assert!(g.is_free(0, 0) && !g.is_free(2, 0) && !g.is_free(0, 1));
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub fn from_movingai_str(text: &str, file: &str) -> Result<Self> {
        let bad = |m: String| Error::Format {
            file: file.into(),
            message: m,
        };
        let mut lines = text.lines().map(|l| l.trim_end_matches('\r')).enumerate();
        let (mut w, mut h) = (None, None);
        loop {
            let Some((k, line)) = lines.next() else {
                return Err(bad("missing the 'map' line that ends the header".into()));
            };
            let mut it = line.split_whitespace();
            match (it.next(), it.next()) {
                (Some("map"), None) => break,
                (Some("type"), Some(_)) => {}
                (Some(key @ ("height" | "width")), Some(v)) => {
                    let n: usize = v.parse().ok().filter(|&n| n > 0).ok_or_else(|| {
                        bad(format!(
                            "line {}: {key} '{v}' is not a positive integer",
                            k + 1
                        ))
                    })?;
                    if key == "height" {
                        h = Some(n)
                    } else {
                        w = Some(n)
                    }
                }
                (None, None) => {}
                _ => {
                    return Err(bad(format!(
                        "line {}: unexpected header line '{line}'",
                        k + 1
                    )))
                }
            }
        }
        let w = w.ok_or_else(|| bad("header has no width".into()))?;
        let h = h.ok_or_else(|| bad("header has no height".into()))?;
        if w.saturating_mul(h) > MAX_CELLS {
            return Err(bad(format!(
                "the header declares {w}x{h} cells, more than the cap of {MAX_CELLS} (2^28)"
            )));
        }
        let mut cells = Vec::with_capacity(w * h);
        let mut rows = 0;
        for (k, line) in lines {
            if rows == h {
                if line.trim().is_empty() {
                    continue;
                }
                return Err(bad(format!("line {}: more than {h} map rows", k + 1)));
            }
            if line.len() != w {
                return Err(bad(format!(
                    "line {} (map row {rows}): {} characters, the header says width {w}",
                    k + 1,
                    line.chars().count()
                )));
            }
            for (x, ch) in line.chars().enumerate() {
                cells.push(match ch {
                    '.' | 'G' | 'S' => CellState::Free,
                    '@' | 'O' | 'T' | 'W' => CellState::Occupied,
                    c => {
                        return Err(bad(format!(
                            "line {} (map row {rows}), column {x}: unknown terrain '{c}'",
                            k + 1
                        )))
                    }
                });
            }
            rows += 1;
        }
        if rows != h {
            return Err(bad(format!("{rows} map rows, the header says height {h}")));
        }
        OccupancyGrid::from_cells(w, h, cells)
    }
}
