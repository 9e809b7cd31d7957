//! 2D occupancy grids and the grid planners a mobile base needs.
//!
//! # Conventions
//!
//! * A cell is `(x, y)` = (column, row); row 0 is the **top** row of the
//!   file (the first line after `map` in a Moving AI file, the first image
//!   row of a PGM/PNG).
//! * World coordinates follow ROS `map_server`: `origin = [x, y, yaw]` is
//!   the world pose (metres, radians) of the lower-left corner of the image,
//!   `resolution` is metres per cell, world y points *up* the image. Maps
//!   without a YAML file have resolution 1 and origin `[0, 0, 0]`.
//! * Moves: 4-connected (cost 1) or 8-connected (diagonal cost √2). By
//!   default a diagonal step needs **both** orthogonal neighbours free (no
//!   corner cutting), the Moving AI benchmark rule; with
//!   [`GridSettings::corner_cutting`] one free side is enough.
//! * Only [`CellState::Free`] cells are traversable: occupied and unknown
//!   cells block.
//! * Path lengths are in cells; multiply by the resolution for metres.
//!
//! # Planners (one file each)
//!
//! | method | algorithm |
//! |---|---|
//! | [`GridAlgorithm::Bfs`] | breadth-first (fewest steps) |
//! | [`GridAlgorithm::Dijkstra`] | Dijkstra |
//! | [`GridAlgorithm::Astar`] | A* (Manhattan / octile / Euclidean), weighted A* |
//! | [`GridAlgorithm::Jps`] | Jump Point Search |
//! | [`GridAlgorithm::Theta`] | Theta* (any-angle) |
//! | [`GridAlgorithm::LazyTheta`] | Lazy Theta* (any-angle) |
//! | [`NavigationFunction`] | wavefront / distance-transform planning |
//! | [`DStarLite`] | D* Lite incremental replanning |
//! | [`VoronoiRoadmap`] | Voronoi roadmap (GVD skeleton of the exact EDT), max-clearance paths |
//! | [`potential_descent`] | potential field descent, local minima reported |
//! | [`bug1`], [`bug2`], [`distbug`], [`wander`] | sensor-based Bug family on a [`RangeSensor`] |
//! | [`lrta_star`], [`rtaa_star`] | real-time search with lookahead, learning over trials |
//! | [`reaction_diffusion`] | FitzHugh–Nagumo autowave, path down its arrival times |
//! | [`simplify_path`] | ray-shooting simplification into straight segments |
//!
//! [`GridAlgorithm`] names the planners (`astar`, `jps`, `dstar-lite`, …) and
//! runs one chosen at run time; [`movingai::evaluate_file`] runs one on a
//! Moving AI scenario file.
//!
//! ```
//! use armplan::grid::{GridAlgorithm, GridSearch, GridSettings, OccupancyGrid};
//!
//! let grid = OccupancyGrid::from_ascii_str(
//!     ".......\n\
//!      ..###..\n\
//!      .......\n",
//!     "<string>",
//! )?;
//! let mut search = GridSearch::new();
//! let path = search.search(GridAlgorithm::Astar, &grid, (0, 1), (6, 1), &GridSettings::default())?;
//! assert_eq!(path.cells.first(), Some(&(0, 1)));
//! assert_eq!(path.cells.last(), Some(&(6, 1)));
//! // Diagonal past the wall's ends, straight along it: 2·√2 + 4.
//! assert!((path.length - (4.0 + 2.0 * 2f64.sqrt())).abs() < 1e-9);
//! # Ok::<(), armplan::Error>(())
//! ```

mod algorithm;
mod astar;
mod bfs;
mod boundary;
mod bug1;
mod bug2;
mod dijkstra;
mod distbug;
mod dstar_lite;
mod edt;
mod io;
mod jps;
mod lazy_theta;
mod local;
mod los;
mod lrta;
pub mod movingai;
mod obstacle_path;
mod potential;
mod reaction_diffusion;
mod realtime;
mod rtaa;
mod search;
mod sensor;
mod simplify;
mod theta;
mod voronoi;
mod wander;
mod wavefront;
mod widest;

pub use algorithm::GridAlgorithm;
pub use bug1::bug1;
pub use bug2::bug2;
pub use dijkstra::dijkstra_distances;
pub use distbug::distbug;
pub use dstar_lite::DStarLite;
pub use edt::{squared_distance_transform_1d, DistanceMap};
pub use local::{Escape, LocalRun, LocalSettings, Outcome, Trial};
pub use los::line_of_sight;
pub use lrta::lrta_star;
pub use potential::{potential_descent, potential_field};
pub use reaction_diffusion::{reaction_diffusion, RdRun, RdSettings};
pub use rtaa::rtaa_star;
pub use search::GridSearch;
pub use sensor::RangeSensor;
pub use simplify::simplify_path;
pub use voronoi::VoronoiRoadmap;
pub use wander::wander;
pub use wavefront::NavigationFunction;

use crate::{Error, Result};

/// A grid cell `(x, y)` = (column, row), row 0 at the top.
pub type Cell = (usize, usize);

/// What a cell holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CellState {
    /// Traversable.
    Free,
    /// An obstacle.
    Occupied,
    /// Not observed (blocks planning).
    Unknown,
}

/// Which neighbours a move may reach.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Connectivity {
    /// Up, down, left, right; each step costs 1.
    Four,
    /// Also the four diagonals, at cost √2.
    #[default]
    Eight,
}

/// The heuristic of A* ([`GridAlgorithm::Astar`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Heuristic {
    /// Manhattan for 4-connected grids, octile for 8-connected ones.
    #[default]
    Auto,
    /// `|dx| + |dy|` (admissible on 4-connected grids only).
    Manhattan,
    /// `max + (√2 − 1)·min` of `|dx|, |dy|`: exact on an empty 8-connected grid.
    Octile,
    /// Straight-line distance (admissible for every move set here).
    Euclidean,
    /// No heuristic (Dijkstra).
    Zero,
}

/// Settings shared by the grid planners.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSettings {
    /// 4- or 8-connected moves (default 8).
    pub connectivity: Connectivity,
    /// Allow a diagonal step past one blocked orthogonal neighbour (default
    /// `false`: both must be free, the Moving AI rule).
    pub corner_cutting: bool,
    /// Heuristic of A* (default [`Heuristic::Auto`]).
    pub heuristic: Heuristic,
    /// Heuristic weight of A* (`f = g + weight·h`, default 1; must be ≥ 1).
    pub weight: f64,
}

impl Default for GridSettings {
    fn default() -> Self {
        GridSettings {
            connectivity: Connectivity::Eight,
            corner_cutting: false,
            heuristic: Heuristic::Auto,
            weight: 1.0,
        }
    }
}

impl GridSettings {
    /// Default settings with the given connectivity.
    pub fn with_connectivity(connectivity: Connectivity) -> Self {
        GridSettings {
            connectivity,
            ..Self::default()
        }
    }
}

/// A path on a grid.
#[derive(Debug, Clone, PartialEq)]
pub struct GridPath {
    /// Cells from start to goal, both included. Grid planners give every
    /// cell of the path; any-angle planners and [`simplify_path`] give only
    /// the turning points, joined by line-of-sight segments.
    pub cells: Vec<Cell>,
    /// Length in cells (sum of the Euclidean lengths of the segments).
    pub length: f64,
    /// Nodes expanded by the search that produced it.
    pub expansions: usize,
}

impl GridPath {
    /// Cell centres in world coordinates (metres).
    pub fn world_points(&self, grid: &OccupancyGrid) -> Vec<(f64, f64)> {
        self.cells
            .iter()
            .map(|&(x, y)| grid.cell_to_world(x, y))
            .collect()
    }
}

/// Euclidean length of a polyline through cell centres, in cells.
pub fn polyline_length(cells: &[Cell]) -> f64 {
    cells
        .windows(2)
        .map(|w| {
            let dx = w[0].0 as f64 - w[1].0 as f64;
            let dy = w[0].1 as f64 - w[1].1 as f64;
            (dx * dx + dy * dy).sqrt()
        })
        .sum()
}

/// A 2D occupancy grid with its placement in the world.
///
/// Alongside the cell states it keeps a padded passability array (one
/// blocked cell of border all round) that the planners read without bounds
/// checks; [`OccupancyGrid::set`] keeps the two in step.
#[derive(Debug, Clone, PartialEq)]
pub struct OccupancyGrid {
    width: usize,
    height: usize,
    cells: Vec<CellState>,
    resolution: f64,
    origin: [f64; 3],
    pub(crate) pass: Vec<u8>,
}

/// The most cells a grid may have (2^28): the cap on the dimensions that
/// a map or image file declares, checked before anything that size is
/// allocated.
pub const MAX_CELLS: usize = 1 << 28;

/// Fails unless `width` × `height` is at least 1 × 1 and at most
/// [`MAX_CELLS`] cells.
pub(crate) fn check_size(width: usize, height: usize) -> Result<()> {
    if width == 0 || height == 0 || width.saturating_mul(height) > MAX_CELLS {
        return Err(Error::InvalidArgument {
            what: "grid size".into(),
            value: format!("{width}x{height}"),
            reason: format!(
                "both sides must be at least 1 and the grid at most {MAX_CELLS} (2^28) cells"
            ),
        });
    }
    Ok(())
}

impl OccupancyGrid {
    /// An all-free grid. Fails when a side is zero or the grid has more than
    /// [`MAX_CELLS`] cells.
    pub fn new(width: usize, height: usize) -> Result<Self> {
        check_size(width, height)?;
        Self::from_cells(width, height, vec![CellState::Free; width * height])
    }

    /// A grid from row-major cell states (row 0 first).
    pub fn from_cells(width: usize, height: usize, cells: Vec<CellState>) -> Result<Self> {
        check_size(width, height)?;
        if cells.len() != width * height {
            return Err(Error::InvalidArgument {
                what: "grid cells".into(),
                value: cells.len().to_string(),
                reason: format!("a {width}x{height} grid needs {} cells", width * height),
            });
        }
        let pw = width + 2;
        let mut pass = vec![0u8; pw * (height + 2)];
        for y in 0..height {
            for x in 0..width {
                pass[(y + 1) * pw + x + 1] = u8::from(cells[y * width + x] == CellState::Free);
            }
        }
        Ok(OccupancyGrid {
            width,
            height,
            cells,
            resolution: 1.0,
            origin: [0.0; 3],
            pass,
        })
    }

    /// Sets the world placement: metres per cell and the pose `[x, y, yaw]`
    /// of the lower-left corner.
    pub fn with_geometry(mut self, resolution: f64, origin: [f64; 3]) -> Result<Self> {
        Error::positive("resolution", resolution, "m per cell")?;
        if origin.iter().any(|v| !v.is_finite()) {
            return Err(Error::InvalidArgument {
                what: "origin".into(),
                value: format!("{origin:?}"),
                reason: "must be finite".into(),
            });
        }
        self.resolution = resolution;
        self.origin = origin;
        Ok(self)
    }

    /// Width in cells (number of columns).
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in cells (number of rows).
    pub fn height(&self) -> usize {
        self.height
    }

    /// Metres per cell.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// World pose `[x, y, yaw]` of the lower-left corner of the grid.
    pub fn origin(&self) -> [f64; 3] {
        self.origin
    }

    /// Row-major cell states.
    pub fn cells(&self) -> &[CellState] {
        &self.cells
    }

    /// The state of a cell, `None` outside the grid.
    pub fn state(&self, x: usize, y: usize) -> Option<CellState> {
        (x < self.width && y < self.height).then(|| self.cells[y * self.width + x])
    }

    /// Whether a cell is inside the grid and free.
    pub fn is_free(&self, x: usize, y: usize) -> bool {
        self.state(x, y) == Some(CellState::Free)
    }

    /// Whether a cell (given as signed coordinates) lies inside the grid.
    pub fn contains(&self, x: i64, y: i64) -> bool {
        x >= 0 && y >= 0 && (x as u64) < self.width as u64 && (y as u64) < self.height as u64
    }

    /// Number of free cells.
    pub fn free_count(&self) -> usize {
        self.cells.iter().filter(|&&c| c == CellState::Free).count()
    }

    /// Changes one cell.
    pub fn set(&mut self, x: usize, y: usize, state: CellState) -> Result<()> {
        self.check_inside("updated", x as i64, y as i64)?;
        self.cells[y * self.width + x] = state;
        let i = self.pidx(x, y);
        self.pass[i] = u8::from(state == CellState::Free);
        Ok(())
    }

    /// The cell containing a world point (metres), `None` outside the grid.
    pub fn world_to_cell(&self, wx: f64, wy: f64) -> Option<Cell> {
        let [ox, oy, yaw] = self.origin;
        let (s, c) = yaw.sin_cos();
        let (dx, dy) = (wx - ox, wy - oy);
        let lx = (c * dx + s * dy) / self.resolution;
        let ly = (-s * dx + c * dy) / self.resolution;
        if !(lx.is_finite() && ly.is_finite()) || lx < 0.0 || ly < 0.0 {
            return None;
        }
        let (col, up) = (lx.floor() as usize, ly.floor() as usize);
        (col < self.width && up < self.height).then(|| (col, self.height - 1 - up))
    }

    /// The world position (metres) of a cell's centre.
    pub fn cell_to_world(&self, x: usize, y: usize) -> (f64, f64) {
        let [ox, oy, yaw] = self.origin;
        let lx = (x as f64 + 0.5) * self.resolution;
        let ly = (self.height as f64 - y as f64 - 0.5) * self.resolution;
        let (s, c) = yaw.sin_cos();
        (ox + c * lx - s * ly, oy + s * lx + c * ly)
    }

    /// Checks that a cell is inside the grid ([`Error::OutOfGrid`]).
    pub fn check_inside(&self, what: &'static str, x: i64, y: i64) -> Result<()> {
        if self.contains(x, y) {
            Ok(())
        } else {
            Err(Error::OutOfGrid {
                what,
                x,
                y,
                width: self.width,
                height: self.height,
            })
        }
    }

    /// Checks that a cell is inside the grid and free ([`Error::OutOfGrid`],
    /// [`Error::BlockedCell`]).
    pub fn check_free(&self, what: &'static str, cell: Cell) -> Result<()> {
        let (x, y) = cell;
        self.check_inside(what, x as i64, y as i64)?;
        if self.is_free(x, y) {
            Ok(())
        } else {
            Err(Error::BlockedCell { what, x, y })
        }
    }

    /// Padded width (width + 2).
    #[inline]
    pub(crate) fn pw(&self) -> usize {
        self.width + 2
    }

    /// Index of a cell in the padded arrays.
    #[inline]
    pub(crate) fn pidx(&self, x: usize, y: usize) -> usize {
        (y + 1) * (self.width + 2) + x + 1
    }

    /// The cell of a padded index (inside cells only).
    #[inline]
    pub(crate) fn pcell(&self, i: usize) -> Cell {
        let pw = self.width + 2;
        (i % pw - 1, i / pw - 1)
    }
}

pub(crate) const SQRT2: f64 = std::f64::consts::SQRT_2;

/// Neighbour offsets of a padded grid: `(dx, dy, cost)`, orthogonal first.
pub(crate) const DIRS: [(i32, i32, f64); 8] = [
    (1, 0, 1.0),
    (-1, 0, 1.0),
    (0, 1, 1.0),
    (0, -1, 1.0),
    (1, 1, SQRT2),
    (-1, 1, SQRT2),
    (1, -1, SQRT2),
    (-1, -1, SQRT2),
];

/// Number of entries of [`DIRS`] a connectivity uses.
#[inline]
pub(crate) fn dir_count(c: Connectivity) -> usize {
    match c {
        Connectivity::Four => 4,
        Connectivity::Eight => 8,
    }
}

/// Whether the move from padded index `u` in direction `(dx, dy)` is allowed
/// (target free; for a diagonal, the side cells per the corner rule).
#[inline]
pub(crate) fn move_ok(
    pass: &[u8],
    pw: usize,
    u: usize,
    dx: i32,
    dy: i32,
    corner_cutting: bool,
) -> bool {
    let v = (u as isize + dx as isize + dy as isize * pw as isize) as usize;
    if pass[v] == 0 {
        return false;
    }
    if dx != 0 && dy != 0 {
        let a = pass[(u as isize + dx as isize) as usize] != 0;
        let b = pass[(u as isize + dy as isize * pw as isize) as usize] != 0;
        if corner_cutting {
            a || b
        } else {
            a && b
        }
    } else {
        true
    }
}

/// One step out of a cell to a neighbour, before the move rule is applied.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Step<'a> {
    /// Padded index of the neighbour.
    pub v: usize,
    /// Cost of the move (1 or √2).
    pub cost: f64,
    pass: &'a [u8],
    pw: usize,
    u: usize,
    dx: i32,
    dy: i32,
    corner_cutting: bool,
}

impl Step<'_> {
    /// Whether the move rule allows the step ([`move_ok`]). Searches that
    /// can rule a neighbour out from their own records first ask this last.
    #[inline]
    pub fn legal(&self) -> bool {
        move_ok(
            self.pass,
            self.pw,
            self.u,
            self.dx,
            self.dy,
            self.corner_cutting,
        )
    }
}

/// The steps out of padded index `u` under `settings`' connectivity, in
/// [`DIRS`] order, legal or not.
#[inline]
pub(crate) fn steps<'a>(grid: &'a OccupancyGrid, settings: &GridSettings, u: usize) -> Steps<'a> {
    Steps {
        pass: &grid.pass,
        pw: grid.pw(),
        u,
        corner_cutting: settings.corner_cutting,
        k: 0,
        n: dir_count(settings.connectivity),
    }
}

/// The iterator of [`steps`]; [`moves`] keeps its legal steps.
pub(crate) struct Steps<'a> {
    pass: &'a [u8],
    pw: usize,
    u: usize,
    corner_cutting: bool,
    k: usize,
    n: usize,
}

impl<'a> Iterator for Steps<'a> {
    type Item = Step<'a>;

    #[inline]
    fn next(&mut self) -> Option<Step<'a>> {
        if self.k >= self.n {
            return None;
        }
        let (dx, dy, cost) = DIRS[self.k];
        self.k += 1;
        Some(Step {
            v: (self.u as isize + dx as isize + dy as isize * self.pw as isize) as usize,
            cost,
            pass: self.pass,
            pw: self.pw,
            u: self.u,
            dx,
            dy,
            corner_cutting: self.corner_cutting,
        })
    }
}

/// The legal moves out of padded index `u` under `settings`, in [`DIRS`]
/// order: `(v, cost)` with `v` the padded index reached.
#[inline]
pub(crate) fn moves<'a>(grid: &'a OccupancyGrid, settings: &GridSettings, u: usize) -> Moves<'a> {
    Moves(steps(grid, settings, u))
}

/// The iterator of [`moves`]: the legal [`steps`].
pub(crate) struct Moves<'a>(Steps<'a>);

impl Iterator for Moves<'_> {
    type Item = (usize, f64);

    #[inline]
    fn next(&mut self) -> Option<(usize, f64)> {
        let st = &mut self.0;
        while st.k < st.n {
            let (dx, dy, c) = DIRS[st.k];
            st.k += 1;
            if move_ok(st.pass, st.pw, st.u, dx, dy, st.corner_cutting) {
                let v = st.u as isize + dx as isize + dy as isize * st.pw as isize;
                return Some((v as usize, c));
            }
        }
        None
    }
}

/// The octile distance between two cells (8-connected, no obstacles).
#[inline]
pub fn octile(dx: f64, dy: f64) -> f64 {
    let (a, b) = (dx.abs(), dy.abs());
    let (hi, lo) = if a > b { (a, b) } else { (b, a) };
    hi + (SQRT2 - 1.0) * lo
}
