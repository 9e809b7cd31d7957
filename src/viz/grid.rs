//! 2D occupancy grids in world coordinates: the map, explored cells, paths,
//! D* Lite replanning steps, scalar fields (potential, navigation function,
//! reaction–diffusion arrival times) and the local planners' walks.

use crate::error::Result;
use crate::grid::{Cell, CellState, GridPath, LocalRun, OccupancyGrid, Outcome};

use super::{Recorder, REPLAN_STEP, TRIAL};

/// Height of overlays above the map plane (m), so they are drawn on top.
const LIFT: f32 = 0.01;

/// One D* Lite replanning step for [`Recorder::log_dstar_step`].
#[derive(Debug, Clone, Copy)]
pub struct DStarStep<'a> {
    /// Step number on the [`REPLAN_STEP`] timeline.
    pub step: i64,
    /// Where the base is.
    pub robot: Cell,
    /// The plan from there (after repairing), if one exists.
    pub path: Option<&'a GridPath>,
    /// Cells sensed as changed at this step.
    pub changed: &'a [Cell],
}

impl Recorder {
    /// Logs `grid` at `grid/map` (static) as a rerun `GridMap`: one texel
    /// per cell, `resolution` metres wide, its lower-left corner at the
    /// map's origin and turned by its yaw (ROS `map_server` placement), in
    /// ROS occupancy colours (free, occupied, unknown).
    pub fn log_grid(&self, grid: &OccupancyGrid) -> Result<()> {
        let (w, h) = (grid.width(), grid.height());
        // Rows as in the image (row 0 on top): the viewer puts the last row
        // at the lower-left corner (checked in its web viewer against the
        // world-coordinate path and markers).
        let data: Vec<u8> = grid
            .cells()
            .iter()
            .map(|c| match c {
                CellState::Free => 0u8,
                CellState::Occupied => 100,
                CellState::Unknown => 255,
            })
            .collect();
        let [ox, oy, yaw] = grid.origin();
        let half = (yaw / 2.0) as f32;
        let map = rerun::GridMap::new(
            data,
            rerun::components::ImageFormat::from_color_model(
                [w as u32, h as u32],
                rerun::ColorModel::L,
                rerun::ChannelDatatype::U8,
            ),
            grid.resolution() as f32,
        )
        .with_translation([ox as f32, oy as f32, 0.0])
        .with_quaternion(rerun::Quaternion::from_xyzw([
            0.0,
            0.0,
            half.sin(),
            half.cos(),
        ]))
        .with_colormap(rerun::components::Colormap::RvizMap);
        self.rec
            .log_static("grid/map", &map)
            .map_err(|e| self.error(e))
    }

    /// Logs a grid query (static): the explored cells (`explored[y · width +
    /// x]`) at `grid/explored`, and the path as a line strip through cell
    /// centres at `grid/path`, with its ends at `grid/start` and `grid/goal`.
    pub fn log_grid_search(
        &self,
        grid: &OccupancyGrid,
        path: Option<&GridPath>,
        explored: &[bool],
    ) -> Result<()> {
        let w = grid.width();
        let cells: Vec<[f32; 3]> = explored
            .iter()
            .enumerate()
            .filter(|(_, &e)| e)
            .map(|(i, _)| centre(grid, (i % w, i / w)))
            .collect();
        self.rec
            .log_static(
                "grid/explored",
                &rerun::Points3D::new(cells)
                    .with_radii([(grid.resolution() * 0.3) as f32])
                    .with_colors([rerun::Rgba32::from_unmultiplied_rgba(90, 140, 255, 150)]),
            )
            .map_err(|e| self.error(e))?;
        if let Some(p) = path {
            self.log_grid_path("grid/path", grid, p, rerun::Rgba32::from_rgb(230, 40, 40))?;
            let ends = [
                ("grid/start", p.cells.first()),
                ("grid/goal", p.cells.last()),
            ];
            for ((name, cell), colour) in ends.into_iter().zip([[0, 170, 0], [0, 90, 230]]) {
                if let Some(&c) = cell {
                    self.rec
                        .log_static(
                            name,
                            &rerun::Points3D::new([centre(grid, c)])
                                .with_radii([(grid.resolution() * 0.6) as f32])
                                .with_colors([rerun::Rgba32::from(colour)]),
                        )
                        .map_err(|e| self.error(e))?;
                }
            }
        }
        Ok(())
    }

    /// Logs one D* Lite replanning step on the [`REPLAN_STEP`] timeline:
    /// the base at `grid/dstar/robot`, its current plan at
    /// `grid/dstar/path` (cleared when there is none) and the cells sensed
    /// changed at `grid/dstar/changed`.
    pub fn log_dstar_step(&self, grid: &OccupancyGrid, step: &DStarStep<'_>) -> Result<()> {
        self.rec.set_time_sequence(REPLAN_STEP, step.step);
        let result = (|| {
            self.rec
                .log(
                    "grid/dstar/robot",
                    &rerun::Points3D::new([centre(grid, step.robot)])
                        .with_radii([(grid.resolution() * 0.7) as f32])
                        .with_colors([rerun::Rgba32::from_rgb(250, 170, 0)]),
                )
                .map_err(|e| self.error(e))?;
            match step.path {
                Some(p) => self.log_grid_path_temporal(grid, p)?,
                None => self
                    .rec
                    .log("grid/dstar/path", &rerun::LineStrips3D::clear_fields())
                    .map_err(|e| self.error(e))?,
            }
            let changed: Vec<[f32; 3]> = step.changed.iter().map(|&c| centre(grid, c)).collect();
            self.rec
                .log(
                    "grid/dstar/changed",
                    &rerun::Points3D::new(changed)
                        .with_radii([(grid.resolution() * 0.5) as f32])
                        .with_colors([rerun::Rgba32::from_rgb(120, 0, 160)]),
                )
                .map_err(|e| self.error(e))
        })();
        self.rec.reset_time();
        result
    }

    fn log_grid_path(
        &self,
        path_name: &str,
        grid: &OccupancyGrid,
        p: &GridPath,
        colour: rerun::Rgba32,
    ) -> Result<()> {
        self.rec
            .log_static(path_name, &strip(grid, p, colour))
            .map_err(|e| self.error(e))
    }

    fn log_grid_path_temporal(&self, grid: &OccupancyGrid, p: &GridPath) -> Result<()> {
        self.rec
            .log(
                "grid/dstar/path",
                &strip(grid, p, rerun::Rgba32::from_rgb(250, 120, 0)),
            )
            .map_err(|e| self.error(e))
    }
}

fn strip(grid: &OccupancyGrid, p: &GridPath, colour: rerun::Rgba32) -> rerun::LineStrips3D {
    let pts = p.cells.iter().map(|&c| centre(grid, c));
    rerun::LineStrips3D::new([rerun::LineStrip3D::from_iter(pts)])
        .with_colors([colour])
        .with_radii([(grid.resolution() * 0.15) as f32])
}

/// A cell centre in world coordinates, just above the map plane.
fn centre(grid: &OccupancyGrid, (x, y): Cell) -> [f32; 3] {
    let (wx, wy) = grid.cell_to_world(x, y);
    [wx as f32, wy as f32, LIFT]
}

/// Which scalar field [`Recorder::log_grid_field`] logs, and where.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GridField {
    /// The potential field `U` (`--algo potential`), at `grid/field/potential`.
    Potential,
    /// The navigation function's cost-to-goal (`--algo nav`), at
    /// `grid/field/navigation`.
    Navigation,
    /// The reaction–diffusion front's arrival times (`--algo rd`), at
    /// `grid/field/wave`.
    Wave,
}

impl GridField {
    /// The entity path it is logged at.
    pub fn entity_path(self) -> &'static str {
        match self {
            GridField::Potential => "grid/field/potential",
            GridField::Navigation => "grid/field/navigation",
            GridField::Wave => "grid/field/wave",
        }
    }
}

impl Recorder {
    /// Logs a scalar field over the cells (`values[y · width + x]`, row-major
    /// like [`OccupancyGrid::cells`]; infinite or NaN where it is undefined:
    /// blocked cells, cells the wave never reached) at
    /// [`GridField::entity_path`] (static), as a `GridMap` placed like
    /// [`Recorder::log_grid`]'s and drawn above it: the finite values scaled
    /// linearly onto 1..=252 of rerun's `Costmap` colormap (low green, high
    /// yellow), undefined cells 0, which that colormap leaves transparent.
    ///
    /// [`Error::InvalidArgument`](crate::Error::InvalidArgument) when
    /// `values` does not hold one value per cell.
    pub fn log_grid_field(
        &self,
        grid: &OccupancyGrid,
        field: GridField,
        values: &[f64],
    ) -> Result<()> {
        let (w, h) = (grid.width(), grid.height());
        if values.len() != w * h {
            return Err(crate::Error::InvalidArgument {
                what: "grid field".into(),
                value: format!("{} values", values.len()),
                reason: format!("expected one per cell of the {w}x{h} grid"),
            });
        }
        let (lo, hi) = values
            .iter()
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        let span = if hi > lo { hi - lo } else { 1.0 };
        let data: Vec<u8> = values
            .iter()
            .map(|&v| {
                if v.is_finite() {
                    1 + ((v - lo) / span * 251.0).round() as u8
                } else {
                    0
                }
            })
            .collect();
        let [ox, oy, yaw] = grid.origin();
        let half = (yaw / 2.0) as f32;
        let map = rerun::GridMap::new(
            data,
            rerun::components::ImageFormat::from_color_model(
                [w as u32, h as u32],
                rerun::ColorModel::L,
                rerun::ChannelDatatype::U8,
            ),
            grid.resolution() as f32,
        )
        .with_translation([ox as f32, oy as f32, LIFT / 2.0])
        .with_quaternion(rerun::Quaternion::from_xyzw([
            0.0,
            0.0,
            half.sin(),
            half.cos(),
        ]))
        .with_colormap(rerun::components::Colormap::Costmap)
        .with_opacity(0.8)
        .with_draw_order(1.0);
        self.rec
            .log_static(field.entity_path(), &map)
            .map_err(|e| self.error(e))
    }

    /// Logs a local planner's run (static): the walk as a line strip at
    /// `grid/walk` (the last trial's for the real-time searches), its start
    /// at `grid/start`, `goal` at `grid/goal`, the Bug family's hit and
    /// leave points at `grid/hits` and `grid/leaves`, and, when the run did
    /// not reach the goal, where it stopped at `grid/stop`. Every trial of
    /// a real-time search goes on the [`TRIAL`] timeline (1, 2, …): its walk
    /// at `grid/trial/path` and its length at `grid/trial/length`.
    pub fn log_local_run(&self, grid: &OccupancyGrid, goal: Cell, run: &LocalRun) -> Result<()> {
        self.log_grid_path(
            "grid/walk",
            grid,
            &run.path,
            rerun::Rgba32::from_rgb(230, 40, 40),
        )?;
        let marks: [(&str, Vec<Cell>, [u8; 3], f64); 4] = [
            (
                "grid/start",
                run.path.cells.first().copied().into_iter().collect(),
                [0, 170, 0],
                0.6,
            ),
            ("grid/goal", vec![goal], [0, 90, 230], 0.6),
            ("grid/hits", run.hits.clone(), [250, 140, 0], 0.45),
            ("grid/leaves", run.leaves.clone(), [150, 40, 200], 0.45),
        ];
        for (name, cells, colour, r) in marks {
            if cells.is_empty() {
                continue;
            }
            self.log_points(name, grid, &cells, colour, r)?;
        }
        let stop = match run.outcome {
            Outcome::Reached => None,
            Outcome::Stuck { at } | Outcome::Unreachable { at } | Outcome::StepLimit { at } => {
                Some(at)
            }
        };
        if let Some(at) = stop {
            self.log_points("grid/stop", grid, &[at], [0, 0, 0], 0.7)?;
        }
        for (i, t) in run.trials.iter().enumerate() {
            self.rec.set_time_sequence(TRIAL, i as i64 + 1);
            let path = GridPath {
                cells: t.cells.clone(),
                length: t.length,
                expansions: t.expansions,
            };
            let result = self
                .rec
                .log(
                    "grid/trial/path",
                    &strip(grid, &path, rerun::Rgba32::from_rgb(250, 120, 0)),
                )
                .and_then(|()| {
                    self.rec
                        .log("grid/trial/length", &rerun::Scalars::single(t.length))
                });
            self.rec.reset_time();
            result.map_err(|e| self.error(e))?;
        }
        Ok(())
    }

    fn log_points(
        &self,
        name: &str,
        grid: &OccupancyGrid,
        cells: &[Cell],
        colour: [u8; 3],
        radius: f64,
    ) -> Result<()> {
        let pts: Vec<[f32; 3]> = cells.iter().map(|&c| centre(grid, c)).collect();
        self.rec
            .log_static(
                name,
                &rerun::Points3D::new(pts)
                    .with_radii([(grid.resolution() * radius) as f32])
                    .with_colors([rerun::Rgba32::from(colour)]),
            )
            .map_err(|e| self.error(e))
    }
}
