//! 2D grids.
