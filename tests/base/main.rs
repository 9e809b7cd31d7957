//! The mobile-base tests in one binary: occupancy grids, their planners and
//! the Moving AI benchmarks, graph search, nearest neighbours.

#[allow(dead_code)]
#[path = "../common/mod.rs"]
mod common;

mod graph_search;
mod grid_dstar_lite;
mod grid_errors;
mod grid_local;
mod grid_movingai;
mod grid_planners;
mod grid_voronoi;
mod nn;
mod polygon;
mod polygon_coverage;
mod polygon_potential;
mod polygon_simplify;
