//! The polygon-map planners by name, for `armplan polygon --algo`.

use super::{
    potential_descent, CellDecomposition, Point, PolygonMap, PolygonPath, VisibilityGraph,
    VoronoiRoadmap,
};
use crate::grid::LocalSettings;
use crate::{Error, Result};

/// How a polygon planner's run ended: the roadmaps always reach the goal
/// (no path is [`Error::NoPath`]); the potential field
/// ([`super::potential_descent`]) may stop short of it by its own rule.
/// The points' counterpart of [`crate::grid::Outcome`], printed the same way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PolygonOutcome {
    /// At the goal.
    Reached,
    /// A local minimum of the potential: no step lowers it.
    Stuck {
        /// Where.
        at: Point,
    },
    /// The navigation escape found no path from the minimum to the goal.
    Unreachable {
        /// Where the robot stopped.
        at: Point,
    },
    /// The step limit ([`LocalSettings::max_steps`]) ran out first.
    StepLimit {
        /// Where the robot stopped.
        at: Point,
    },
}

impl std::fmt::Display for PolygonOutcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PolygonOutcome::Reached => write!(f, "reached"),
            PolygonOutcome::Stuck { at } => {
                write!(f, "stuck (local minimum at {},{})", at.0, at.1)
            }
            PolygonOutcome::Unreachable { .. } => write!(f, "unreachable"),
            PolygonOutcome::StepLimit { at } => {
                write!(f, "step limit (stopped at {},{})", at.0, at.1)
            }
        }
    }
}

/// What [`PolygonAlgorithm::run`] returns: the path and the roadmap it
/// searched (for drawing and reports).
#[derive(Debug, Clone)]
pub struct PolygonPlan {
    /// The path: start to goal for a roadmap; for the potential field the
    /// walk so far, ending at the goal only when [`PolygonPlan::outcome`]
    /// is [`PolygonOutcome::Reached`] (`expansions`: its steps).
    pub path: PolygonPath,
    /// The roadmap's nodes (without start and goal).
    pub nodes: Vec<Point>,
    /// The roadmap's edges, each once, as end points.
    pub edges: Vec<(Point, Point)>,
    /// Cell outlines, for the cell decomposition (empty otherwise).
    pub cells: Vec<Vec<Point>>,
    /// How the run ended ([`PolygonOutcome::Reached`] for the roadmaps).
    pub outcome: PolygonOutcome,
    /// Potential field with an escape: the local minima it left.
    pub escapes: Vec<Point>,
}

/// A polygon-map planner, as `armplan polygon --algo NAME` names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PolygonAlgorithm {
    /// [`VisibilityGraph`], every edge.
    Visibility,
    /// [`VisibilityGraph`], tangent edges only.
    ReducedVisibility,
    /// [`VoronoiRoadmap`] with its default spacing.
    Voronoi,
    /// [`CellDecomposition`].
    Cells,
    /// [`potential_descent`], the artificial potential field.
    Potential,
}

impl PolygonAlgorithm {
    /// Every algorithm, in the order the command line lists them.
    pub const ALL: [PolygonAlgorithm; 5] = [
        PolygonAlgorithm::Visibility,
        PolygonAlgorithm::ReducedVisibility,
        PolygonAlgorithm::Voronoi,
        PolygonAlgorithm::Cells,
        PolygonAlgorithm::Potential,
    ];

    /// The name [`PolygonAlgorithm::from_name`] reads.
    pub fn name(self) -> &'static str {
        match self {
            PolygonAlgorithm::Visibility => "visibility",
            PolygonAlgorithm::ReducedVisibility => "reduced-visibility",
            PolygonAlgorithm::Voronoi => "voronoi",
            PolygonAlgorithm::Cells => "cells",
            PolygonAlgorithm::Potential => "potential",
        }
    }

    /// One line on what it is (the command line's help text).
    pub fn description(self) -> &'static str {
        match self {
            PolygonAlgorithm::Visibility => "Visibility graph: exact Euclidean shortest path",
            PolygonAlgorithm::ReducedVisibility => {
                "Reduced visibility graph (tangent edges only): same length, fewer edges"
            }
            PolygonAlgorithm::Voronoi => "Voronoi roadmap: paths of maximum clearance",
            PolygonAlgorithm::Cells => {
                "Trapezoidal cell decomposition, path through shared-side midpoints"
            }
            PolygonAlgorithm::Potential => {
                "Potential field: gradient descent, may stop at a local minimum"
            }
        }
    }

    /// The algorithm of a name; [`Error::InvalidArgument`] listing the valid
    /// names otherwise.
    pub fn from_name(name: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|a| a.name() == name)
            .ok_or_else(|| Error::InvalidArgument {
                what: "polygon algorithm".into(),
                value: name.into(),
                reason: format!("expected one of {}", Self::ALL.map(|a| a.name()).join(", ")),
            })
    }

    /// Plans from `start` to `goal` on `map` (already grown for the robot),
    /// the potential field with the default [`LocalSettings`].
    pub fn run(self, map: &PolygonMap, start: Point, goal: Point) -> Result<PolygonPlan> {
        self.run_with(map, start, goal, &LocalSettings::default())
    }

    /// [`PolygonAlgorithm::run`], the potential field with the gains,
    /// step limit and escape of `ls` (the roadmaps ignore it). A descent
    /// that stops short is `Ok`, with [`PolygonPlan::outcome`] saying why.
    pub fn run_with(
        self,
        map: &PolygonMap,
        start: Point,
        goal: Point,
        ls: &LocalSettings,
    ) -> Result<PolygonPlan> {
        if self == PolygonAlgorithm::Potential {
            return potential_descent(map, start, goal, ls);
        }
        let plan = |path, nodes, edges, cells| PolygonPlan {
            path,
            nodes,
            edges,
            cells,
            outcome: PolygonOutcome::Reached,
            escapes: Vec::new(),
        };
        if self == PolygonAlgorithm::Voronoi {
            let vr = VoronoiRoadmap::build(map, VoronoiRoadmap::default_spacing(map))?;
            let path = vr.query(start, goal)?;
            return Ok(plan(path, vr.nodes().to_vec(), vr.edges(), Vec::new()));
        }
        if self == PolygonAlgorithm::Cells {
            let cd = CellDecomposition::build(map);
            let path = cd.query(map, start, goal)?;
            return Ok(plan(path, cd.portals(), cd.edges(), cd.outlines()));
        }
        let vg = VisibilityGraph::build(map, self == PolygonAlgorithm::ReducedVisibility);
        let path = vg.query(start, goal)?;
        Ok(plan(path, vg.nodes().to_vec(), vg.edges(), Vec::new()))
    }
}
