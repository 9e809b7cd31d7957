//! The grid planners by name: one enum for the command line, the Moving AI
//! runner and anything else that picks a planner at run time.

use super::search::Query;
use super::{
    Cell, DStarLite, GridPath, GridSearch, GridSettings, NavigationFunction, OccupancyGrid,
};
use crate::{Error, Result};

/// A grid planner, as `armplan grid --algo NAME` names it.
///
/// ```
/// use armplan::grid::{GridAlgorithm, GridSearch, GridSettings, OccupancyGrid};
///
/// let grid = OccupancyGrid::new(10, 10)?;
/// let algo = GridAlgorithm::from_name("jps")?;
/// let p = algo.run(&mut GridSearch::new(), &grid, (0, 0), (9, 3), &GridSettings::default(), None)?;
/// assert!((p.length - (6.0 + 3.0 * 2f64.sqrt())).abs() < 1e-9);
/// assert!(GridAlgorithm::from_name("a-star").is_err());
/// # Ok::<(), armplan::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum GridAlgorithm {
    /// A* with the settings' heuristic and weight (weighted A* above 1;
    /// Hart, Nilsson & Raphael 1968; Pohl 1970).
    Astar,
    /// Dijkstra (A* without heuristic).
    Dijkstra,
    /// Breadth-first search: fewest moves (Moore 1959).
    Bfs,
    /// Jump Point Search (Harabor & Grastien 2011), 8-connected without
    /// corner cutting.
    Jps,
    /// Theta* (any-angle; Nash et al. 2007); `cells` are the turning points.
    Theta,
    /// Lazy Theta* (any-angle; Nash, Koenig & Tovey 2010).
    LazyTheta,
    /// [`NavigationFunction::compute`] from the goal, then
    /// [`NavigationFunction::descend`] from the start.
    Dt,
    /// The first [`DStarLite::plan`].
    DstarLite,
}

impl GridAlgorithm {
    /// Every algorithm, in the order the command line lists them.
    pub const ALL: [GridAlgorithm; 8] = [
        GridAlgorithm::Astar,
        GridAlgorithm::Dijkstra,
        GridAlgorithm::Bfs,
        GridAlgorithm::Jps,
        GridAlgorithm::Theta,
        GridAlgorithm::LazyTheta,
        GridAlgorithm::Dt,
        GridAlgorithm::DstarLite,
    ];

    /// The name [`GridAlgorithm::from_name`] reads (`astar`, `lazy-theta`, …).
    pub fn name(self) -> &'static str {
        match self {
            GridAlgorithm::Astar => "astar",
            GridAlgorithm::Dijkstra => "dijkstra",
            GridAlgorithm::Bfs => "bfs",
            GridAlgorithm::Jps => "jps",
            GridAlgorithm::Theta => "theta",
            GridAlgorithm::LazyTheta => "lazy-theta",
            GridAlgorithm::Dt => "dt",
            GridAlgorithm::DstarLite => "dstar-lite",
        }
    }

    /// One line on what it is (the command line's help text).
    pub fn description(self) -> &'static str {
        match self {
            GridAlgorithm::Astar => {
                "A* (octile heuristic on 8-connected grids, Manhattan on 4-connected)"
            }
            GridAlgorithm::Dijkstra => "Dijkstra",
            GridAlgorithm::Bfs => "Breadth-first search (fewest moves)",
            GridAlgorithm::Jps => "Jump Point Search (8-connected only)",
            GridAlgorithm::Theta => "Theta* (any-angle)",
            GridAlgorithm::LazyTheta => "Lazy Theta* (any-angle)",
            GridAlgorithm::Dt => {
                "Distance-transform (wavefront) navigation function + steepest descent"
            }
            GridAlgorithm::DstarLite => "D* Lite (first plan of the incremental planner)",
        }
    }

    /// The algorithm of a [`GridAlgorithm::name`]; [`Error::InvalidArgument`]
    /// naming the value and the valid names otherwise.
    pub fn from_name(name: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|a| a.name() == name)
            .ok_or_else(|| {
                Error::unknown_name("", "grid algorithm", name, Self::ALL.map(|a| a.name()))
            })
    }

    /// Plans from `start` to `goal` with settings `s`. `ws` is the reusable
    /// workspace of the [`GridSearch`] planners (the others build their own
    /// state).
    ///
    /// With `explored`, one entry per cell (row-major: `y · width + x`),
    /// a run that finds a path also marks the cells the planner expanded:
    /// jump points for JPS, the cells the wave reached for `Dt`; D* Lite
    /// marks nothing (it leaves `explored` as it is).
    pub fn run(
        self,
        ws: &mut GridSearch,
        grid: &OccupancyGrid,
        start: Cell,
        goal: Cell,
        s: &GridSettings,
        explored: Option<&mut [bool]>,
    ) -> Result<GridPath> {
        let search: fn(&mut GridSearch, &Query<'_>) -> Result<GridPath> = match self {
            GridAlgorithm::Astar => GridSearch::astar,
            GridAlgorithm::Dijkstra => GridSearch::dijkstra,
            GridAlgorithm::Bfs => GridSearch::bfs,
            GridAlgorithm::Jps => GridSearch::jps,
            GridAlgorithm::Theta => GridSearch::theta_star,
            GridAlgorithm::LazyTheta => GridSearch::lazy_theta_star,
            GridAlgorithm::Dt => {
                grid.check_free("start", start)?;
                let nav = NavigationFunction::compute(grid, goal, s)?;
                if let Some(explored) = explored {
                    for (e, c) in explored.iter_mut().zip(nav.costs()) {
                        *e = c.is_finite();
                    }
                }
                return nav.descend(grid, start);
            }
            GridAlgorithm::DstarLite => return DStarLite::new(grid, start, goal, s)?.plan(),
        };
        let query = ws.open(grid, start, goal, s)?;
        let path = search(ws, &query);
        if let (Some(explored), Ok(_)) = (explored, &path) {
            for y in 0..grid.height() {
                for x in 0..grid.width() {
                    explored[y * grid.width() + x] = ws.was_expanded(grid, x, y);
                }
            }
        }
        path
    }
}
