//! `armplan.grid`: 2D occupancy grids and their planners (A*, Dijkstra,
//! BFS, JPS, Theta*, Lazy Theta*, distance transform, D* Lite), Moving AI
//! maps and scenarios.

use std::path::PathBuf;

use armplan::grid::{
    CellState, Connectivity, GridAlgorithm, GridSearch, GridSettings, OccupancyGrid,
};
use numpy::ndarray::Array2;
use numpy::{
    IntoPyArray, PyArray2, PyArrayDescrMethods, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::shape_str;
use crate::errors::{value_error, OrPy};

/// A 2D occupancy grid: cell `(x, y)` is column x, row y (row 0 at the
/// top), `occupancy[y, x]` True when blocked. Unknown cells of map files
/// block too.
#[pyclass(module = "armplan.grid", name = "Grid", frozen)]
pub struct Grid {
    grid: OccupancyGrid,
}

fn occupancy_grid(obj: &Bound<'_, PyAny>) -> PyResult<OccupancyGrid> {
    let np = obj.py().import("numpy")?;
    let arr = np.call_method1("asarray", (obj,))?;
    let u = arr
        .cast::<PyUntypedArray>()
        .map_err(|_| value_error("occupancy must be an (H, W) bool array (True = blocked)"))?;
    let shape = u.shape().to_vec();
    if shape.len() != 2 {
        return Err(value_error(format!(
            "occupancy must have shape (H, W) (True = blocked); got shape {}",
            shape_str(&shape)
        )));
    }
    if !matches!(u.dtype().kind(), b'b' | b'i' | b'u' | b'f') {
        return Err(value_error(format!(
            "occupancy must be an (H, W) bool array (True = blocked); got dtype {}",
            u.dtype()
        )));
    }
    let b = arr
        .call_method1("astype", ("bool",))?
        .cast_into::<numpy::PyArray2<bool>>()?;
    let r = b.try_readonly().map_err(|e| value_error(e.to_string()))?;
    let (h, w) = (shape[0], shape[1]);
    let cells: Vec<CellState> = r
        .as_array()
        .iter()
        .map(|&o| {
            if o {
                CellState::Occupied
            } else {
                CellState::Free
            }
        })
        .collect();
    OccupancyGrid::from_cells(w, h, cells).py()
}

fn cell(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(usize, usize)> {
    let (x, y): (i64, i64) = obj.extract().map_err(|_| {
        value_error(format!(
            "{what} must be a cell (x, y) of two integers (column, row)"
        ))
    })?;
    if x < 0 || y < 0 {
        return Err(value_error(format!(
            "{what} cell ({x}, {y}) has a negative coordinate"
        )));
    }
    Ok((x as usize, y as usize))
}

pub fn settings(connectivity: u8, corner_cutting: bool, weight: f64) -> PyResult<GridSettings> {
    let connectivity = match connectivity {
        4 => Connectivity::Four,
        8 => Connectivity::Eight,
        other => {
            return Err(value_error(format!(
                "invalid connectivity: {other} (expected 4 or 8)"
            )))
        }
    };
    if !(weight.is_finite() && weight >= 1.0) {
        return Err(value_error(format!(
            "invalid weight: {weight} (must be a finite number ≥ 1)"
        )));
    }
    Ok(GridSettings {
        connectivity,
        corner_cutting,
        weight,
        ..GridSettings::default()
    })
}

#[pymethods]
impl Grid {
    /// A grid from an `(H, W)` array, True (nonzero) = blocked.
    #[new]
    fn new(occupancy: &Bound<'_, PyAny>) -> PyResult<Grid> {
        Ok(Grid {
            grid: occupancy_grid(occupancy)?,
        })
    }

    /// Loads a map by extension: `.map` (Moving AI), `.yaml` (ROS
    /// map_server), `.pgm` / `.png` (image), anything else ASCII (`.` free,
    /// `#` blocked).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Grid> {
        let grid = py.detach(|| OccupancyGrid::from_file(&path)).py()?;
        Ok(Grid { grid })
    }

    /// The occupancy, an `(H, W)` bool array (True = blocked or unknown).
    #[getter]
    fn occupancy<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<bool>> {
        let v: Vec<bool> = self
            .grid
            .cells()
            .iter()
            .map(|&c| c != CellState::Free)
            .collect();
        Array2::from_shape_vec((self.grid.height(), self.grid.width()), v)
            .unwrap_or_else(|_| Array2::from_elem((0, 0), false))
            .into_pyarray(py)
    }

    /// Columns.
    #[getter]
    fn width(&self) -> usize {
        self.grid.width()
    }

    /// Rows.
    #[getter]
    fn height(&self) -> usize {
        self.grid.height()
    }

    /// Metres per cell (1 unless the map file says otherwise).
    #[getter]
    fn resolution(&self) -> f64 {
        self.grid.resolution()
    }

    /// Pose `[x, y, yaw]` of the lower-left corner in the world (m, rad).
    #[getter]
    fn origin(&self) -> [f64; 3] {
        self.grid.origin()
    }

    /// Plans from cell `start` to cell `goal` (each `(x, y)`): returns the
    /// path, an `(K, 2)` int array of cells `(x, y)` from start to goal
    /// (any-angle planners give the turning points), and its length in cells.
    /// `algo`: one of `armplan.grid.ALGORITHMS`; `connectivity` 4 or 8;
    /// `corner_cutting` lets a diagonal pass one blocked neighbour; `weight`
    /// ≥ 1 weights A*'s heuristic. Raises `PlanningError` when there is no
    /// path, `ValueError` for a start or goal outside or blocked.
    #[pyo3(signature = (start, goal, algo="astar", connectivity=8, corner_cutting=false, weight=1.0))]
    #[allow(clippy::too_many_arguments)]
    fn plan<'py>(
        &self,
        py: Python<'py>,
        start: &Bound<'py, PyAny>,
        goal: &Bound<'py, PyAny>,
        algo: &str,
        connectivity: u8,
        corner_cutting: bool,
        weight: f64,
    ) -> PyResult<(Bound<'py, PyArray2<i64>>, f64)> {
        let algo = GridAlgorithm::from_name(algo).py()?;
        let s = settings(connectivity, corner_cutting, weight)?;
        let start = cell(start, "start")?;
        let goal = cell(goal, "goal")?;
        let g = &self.grid;
        let p = py
            .detach(|| algo.run(&mut GridSearch::new(), g, start, goal, &s, None))
            .py()?;
        let flat: Vec<i64> = p
            .cells
            .iter()
            .flat_map(|&(x, y)| [x as i64, y as i64])
            .collect();
        let a = Array2::from_shape_vec((p.cells.len(), 2), flat)
            .unwrap_or_else(|_| Array2::zeros((0, 2)))
            .into_pyarray(py);
        Ok((a, p.length))
    }

    fn __repr__(&self) -> String {
        format!(
            "Grid({}x{}, {} free cells)",
            self.grid.width(),
            self.grid.height(),
            self.grid.free_count()
        )
    }
}

/// The grid algorithms' names.
#[pyfunction]
pub fn grid_algorithms() -> Vec<&'static str> {
    GridAlgorithm::ALL.iter().map(|a| a.name()).collect()
}

/// The rows of a Moving AI `.scen` file, as dicts: bucket, map, width,
/// height, start (x, y), goal (x, y), optimal_length (cells; 0 between
/// distinct cells means no path).
#[pyfunction]
pub fn load_scenarios<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let rows = py
        .detach(|| armplan::grid::movingai::load_scenarios(&path))
        .py()?;
    rows.into_iter()
        .map(|r| {
            let d = PyDict::new(py);
            d.set_item("bucket", r.bucket)?;
            d.set_item("map", r.map)?;
            d.set_item("width", r.width)?;
            d.set_item("height", r.height)?;
            d.set_item("start", r.start)?;
            d.set_item("goal", r.goal)?;
            d.set_item("optimal_length", r.optimal_length)?;
            Ok(d)
        })
        .collect()
}
