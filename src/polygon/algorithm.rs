//! The polygon-map planners by name, for `armplan polygon --algo`.

use super::{CellDecomposition, Point, PolygonMap, PolygonPath, VisibilityGraph, VoronoiRoadmap};
use crate::{Error, Result};

/// What [`PolygonAlgorithm::run`] returns: the path and the roadmap it
/// searched (for drawing and reports).
#[derive(Debug, Clone)]
pub struct PolygonPlan {
    /// The path.
    pub path: PolygonPath,
    /// The roadmap's nodes (without start and goal).
    pub nodes: Vec<Point>,
    /// The roadmap's edges, each once, as end points.
    pub edges: Vec<(Point, Point)>,
    /// Cell outlines, for the cell decomposition (empty otherwise).
    pub cells: Vec<Vec<Point>>,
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
}

impl PolygonAlgorithm {
    /// Every algorithm, in the order the command line lists them.
    pub const ALL: [PolygonAlgorithm; 4] = [
        PolygonAlgorithm::Visibility,
        PolygonAlgorithm::ReducedVisibility,
        PolygonAlgorithm::Voronoi,
        PolygonAlgorithm::Cells,
    ];

    /// The name [`PolygonAlgorithm::from_name`] reads.
    pub fn name(self) -> &'static str {
        match self {
            PolygonAlgorithm::Visibility => "visibility",
            PolygonAlgorithm::ReducedVisibility => "reduced-visibility",
            PolygonAlgorithm::Voronoi => "voronoi",
            PolygonAlgorithm::Cells => "cells",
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

    /// Plans from `start` to `goal` on `map` (already grown for the robot).
    pub fn run(self, map: &PolygonMap, start: Point, goal: Point) -> Result<PolygonPlan> {
        if self == PolygonAlgorithm::Voronoi {
            let vr = VoronoiRoadmap::build(map, VoronoiRoadmap::default_spacing(map))?;
            let path = vr.query(start, goal)?;
            return Ok(PolygonPlan {
                path,
                nodes: vr.nodes().to_vec(),
                edges: vr.edges(),
                cells: Vec::new(),
            });
        }
        if self == PolygonAlgorithm::Cells {
            let cd = CellDecomposition::build(map);
            let path = cd.query(map, start, goal)?;
            return Ok(PolygonPlan {
                path,
                nodes: cd.portals(),
                edges: cd.edges(),
                cells: cd.outlines(),
            });
        }
        let vg = VisibilityGraph::build(map, self == PolygonAlgorithm::ReducedVisibility);
        let path = vg.query(start, goal)?;
        Ok(PolygonPlan {
            path,
            nodes: vg.nodes().to_vec(),
            edges: vg.edges(),
            cells: Vec::new(),
        })
    }
}
