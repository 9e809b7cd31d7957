//! The grid planners by name: one enum for the command line, the Moving AI
//! runner and anything else that picks a planner at run time.

use super::local::{LocalRun, LocalSettings, Outcome};
use super::search::Query;
use super::{
    Cell, DStarLite, GridPath, GridSearch, GridSettings, NavigationFunction, OccupancyGrid,
    VoronoiRoadmap,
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
    /// [`super::potential_descent`]: may stop at a local minimum.
    Potential,
    /// The navigation function (wavefront, [`NavigationFunction`]) walked
    /// as a local planner: the minimum-free comparison for `Potential`.
    Nav,
    /// [`super::bug1`].
    Bug1,
    /// [`super::bug2`].
    Bug2,
    /// [`super::distbug`].
    DistBug,
    /// [`super::wander`] (wandering standpoint).
    Wander,
    /// [`super::lrta_star`].
    Lrta,
    /// [`super::rtaa_star`].
    Rtaa,
    /// [`super::reaction_diffusion`] (FitzHugh–Nagumo wave).
    Rd,
    /// [`VoronoiRoadmap`]: retraction onto the grid's Voronoi skeleton, the
    /// widest then shortest skeleton path (Choset et al. 2005, §5.2).
    Voronoi,
}

impl GridAlgorithm {
    /// Every algorithm, in the order the command line lists them.
    pub const ALL: [GridAlgorithm; 18] = [
        GridAlgorithm::Astar,
        GridAlgorithm::Dijkstra,
        GridAlgorithm::Bfs,
        GridAlgorithm::Jps,
        GridAlgorithm::Theta,
        GridAlgorithm::LazyTheta,
        GridAlgorithm::Dt,
        GridAlgorithm::DstarLite,
        GridAlgorithm::Potential,
        GridAlgorithm::Nav,
        GridAlgorithm::Bug1,
        GridAlgorithm::Bug2,
        GridAlgorithm::DistBug,
        GridAlgorithm::Wander,
        GridAlgorithm::Lrta,
        GridAlgorithm::Rtaa,
        GridAlgorithm::Rd,
        GridAlgorithm::Voronoi,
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
            GridAlgorithm::Potential => "potential",
            GridAlgorithm::Nav => "nav",
            GridAlgorithm::Bug1 => "bug1",
            GridAlgorithm::Bug2 => "bug2",
            GridAlgorithm::DistBug => "distbug",
            GridAlgorithm::Wander => "wander",
            GridAlgorithm::Lrta => "lrta",
            GridAlgorithm::Rtaa => "rtaa",
            GridAlgorithm::Rd => "rd",
            GridAlgorithm::Voronoi => "voronoi",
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
            GridAlgorithm::Potential => {
                "Potential field (attractive + repulsive) descent; reports local minima"
            }
            GridAlgorithm::Nav => "Navigation function (wavefront) descent: no local minima",
            GridAlgorithm::Bug1 => {
                "Bug1: circle each obstacle, leave at its point nearest the goal"
            }
            GridAlgorithm::Bug2 => "Bug2: follow obstacles until back on the start-goal line",
            GridAlgorithm::DistBug => {
                "DistBug (Kamon & Rivlin): leave by the range sensor's free distance"
            }
            GridAlgorithm::Wander => {
                "Wandering standpoint: follow until the goal direction is clear"
            }
            GridAlgorithm::Lrta => "LRTA* (LSS-LRTA*): real-time search, --lookahead K --trials N",
            GridAlgorithm::Rtaa => {
                "RTAA* (Koenig & Likhachev): real-time search, --lookahead K --trials N"
            }
            GridAlgorithm::Rd => {
                "Reaction-diffusion (FitzHugh-Nagumo wave), path down its arrival times"
            }
            GridAlgorithm::Voronoi => {
                "Voronoi roadmap: retract onto the EDT skeleton, widest then shortest path on it"
            }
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
    /// jump points for JPS, the cells the wave reached for `Dt`, the
    /// skeleton for `Voronoi`; D* Lite marks nothing (it leaves `explored`
    /// as it is).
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
            GridAlgorithm::Voronoi => {
                let query = ws.open(grid, start, goal, s)?;
                let roadmap = VoronoiRoadmap::new(grid);
                let path = roadmap.plan_query(ws, &query);
                if let (Some(explored), Ok(_)) = (explored, &path) {
                    for (e, k) in explored.iter_mut().zip(roadmap.skeleton()) {
                        *e = k;
                    }
                }
                return path;
            }
            GridAlgorithm::Rd => {
                let r = super::reaction_diffusion(grid, start, goal, s, &Default::default())?;
                if let Some(explored) = explored {
                    for (e, a) in explored.iter_mut().zip(&r.arrival) {
                        *e = a.is_finite();
                    }
                }
                return Ok(r.path);
            }
            _ => {
                let run = self.run_local(grid, start, goal, s, &LocalSettings::default())?;
                return match run.outcome {
                    Outcome::Reached => Ok(run.path),
                    o => Err(Error::NotReached {
                        algorithm: self.name(),
                        outcome: o.to_string(),
                    }),
                };
            }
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

    /// Whether this is a local planner (one that walks a robot and may stop
    /// short of the goal by its own rule): those [`GridAlgorithm::run_local`]
    /// reports in full.
    pub fn is_local(self) -> bool {
        matches!(
            self,
            GridAlgorithm::Potential
                | GridAlgorithm::Nav
                | GridAlgorithm::Bug1
                | GridAlgorithm::Bug2
                | GridAlgorithm::DistBug
                | GridAlgorithm::Wander
                | GridAlgorithm::Lrta
                | GridAlgorithm::Rtaa
        )
    }

    /// Runs a local planner with its settings `ls`: how it ended, the walk,
    /// hit and leave points, trials. A search algorithm
    /// ([`GridAlgorithm::is_local`] false) runs as [`GridAlgorithm::run`]
    /// and is `Reached` when it finds a path.
    pub fn run_local(
        self,
        grid: &OccupancyGrid,
        start: Cell,
        goal: Cell,
        s: &GridSettings,
        ls: &LocalSettings,
    ) -> Result<LocalRun> {
        ls.validate()?;
        match self {
            GridAlgorithm::Potential => super::potential_descent(grid, start, goal, s, ls),
            GridAlgorithm::Bug1 => super::bug1(grid, start, goal, ls),
            GridAlgorithm::Bug2 => super::bug2(grid, start, goal, ls),
            GridAlgorithm::DistBug => super::distbug(grid, start, goal, ls),
            GridAlgorithm::Wander => super::wander(grid, start, goal, ls),
            GridAlgorithm::Lrta => super::lrta_star(grid, start, goal, s, ls),
            GridAlgorithm::Rtaa => super::rtaa_star(grid, start, goal, s, ls),
            GridAlgorithm::Nav => {
                grid.check_free("start", start)?;
                let nav = NavigationFunction::compute(grid, goal, s)?;
                let p = nav.descend(grid, start)?;
                let mut run = LocalRun::walk(Outcome::Reached, p.cells, p.expansions);
                run.path.length = p.length;
                Ok(run)
            }
            _ => {
                let p = self.run(&mut GridSearch::new(), grid, start, goal, s, None)?;
                let mut run = LocalRun::walk(Outcome::Reached, p.cells, p.expansions);
                run.path.length = p.length;
                Ok(run)
            }
        }
    }
}
