//! Polygon maps in their own plane coordinates (z = 0): the box, the
//! obstacles as read and grown by the robot's radius, the roadmap or cell
//! decomposition a planner searched, and its path.

use crate::error::Result;
use crate::polygon::{Point, PolygonMap, PolygonPlan};

use super::Recorder;

/// Height of the roadmap and path above the obstacles' plane, so they are
/// drawn on top.
const LIFT: f32 = 0.01;

impl Recorder {
    /// Logs a polygon map (static): its box at `polygon/bounds`, the
    /// obstacles' rings as closed line strips at `polygon/obstacles`, and,
    /// when `grown` is given (the map a disc robot sees,
    /// [`PolygonMap::grown`]), the grown obstacles at `polygon/grown` and
    /// its shrunk box at `polygon/grown_bounds`.
    pub fn log_polygon_map(&self, map: &PolygonMap, grown: Option<&PolygonMap>) -> Result<()> {
        self.log_strips(
            "polygon/bounds",
            vec![box_ring(map.bounds())],
            [120, 120, 120],
            0.0,
        )?;
        self.log_strips("polygon/obstacles", rings(map), [40, 40, 40], 0.0)?;
        if let Some(g) = grown {
            self.log_strips("polygon/grown", rings(g), [150, 150, 150], 0.0)?;
            self.log_strips(
                "polygon/grown_bounds",
                vec![box_ring(g.bounds())],
                [170, 170, 170],
                0.0,
            )?;
        }
        Ok(())
    }

    /// Logs what a polygon planner searched and found (static): the
    /// roadmap's edges (visibility or Voronoi edges, the cell
    /// decomposition's portal graph) as line strips at `polygon/roadmap/edges`,
    /// its nodes at `polygon/roadmap/nodes`, the cells' outlines (trapezoids,
    /// for the cell decomposition) at `polygon/cells`, the path at
    /// `polygon/path` and its ends at `polygon/start` and `polygon/goal`.
    /// Empty parts are not logged.
    pub fn log_polygon_plan(&self, plan: &PolygonPlan) -> Result<()> {
        let closed = |c: &Vec<Point>| {
            let mut r = c.clone();
            if let Some(&p) = c.first() {
                r.push(p);
            }
            r
        };
        self.log_strips(
            "polygon/cells",
            plan.cells.iter().map(closed).collect(),
            [120, 200, 120],
            LIFT / 2.0,
        )?;
        self.log_strips(
            "polygon/roadmap/edges",
            plan.edges.iter().map(|&(a, b)| vec![a, b]).collect(),
            [110, 160, 255],
            LIFT,
        )?;
        if !plan.nodes.is_empty() {
            self.log_plane_points("polygon/roadmap/nodes", &plan.nodes, [60, 110, 220], 2.5)?;
        }
        let path = &plan.path.points;
        self.log_strips(
            "polygon/path",
            vec![path.clone()],
            [230, 40, 40],
            2.0 * LIFT,
        )?;
        if let (Some(&s), Some(&g)) = (path.first(), path.last()) {
            self.log_plane_points("polygon/start", &[s], [0, 170, 0], 6.0)?;
            self.log_plane_points("polygon/goal", &[g], [0, 90, 230], 6.0)?;
        }
        Ok(())
    }

    fn log_strips(
        &self,
        name: &str,
        strips: Vec<Vec<Point>>,
        colour: [u8; 3],
        z: f32,
    ) -> Result<()> {
        if strips.iter().all(|s| s.len() < 2) {
            return Ok(());
        }
        let strips = strips.into_iter().filter(|s| s.len() >= 2).map(|s| {
            rerun::LineStrip3D::from_iter(s.into_iter().map(|p| [p.0 as f32, p.1 as f32, z]))
        });
        self.rec
            .log_static(
                name,
                &rerun::LineStrips3D::new(strips)
                    .with_colors([rerun::Rgba32::from(colour)])
                    .with_radii([rerun::Radius::new_ui_points(1.5)]),
            )
            .map_err(|e| self.error(e))
    }

    fn log_plane_points(
        &self,
        name: &str,
        pts: &[Point],
        colour: [u8; 3],
        ui_radius: f32,
    ) -> Result<()> {
        let pts: Vec<[f32; 3]> = pts
            .iter()
            .map(|p| [p.0 as f32, p.1 as f32, 2.0 * LIFT])
            .collect();
        self.rec
            .log_static(
                name,
                &rerun::Points3D::new(pts)
                    .with_radii([rerun::Radius::new_ui_points(ui_radius)])
                    .with_colors([rerun::Rgba32::from(colour)]),
            )
            .map_err(|e| self.error(e))
    }
}

/// Every ring of every obstacle, closed.
fn rings(map: &PolygonMap) -> Vec<Vec<Point>> {
    map.obstacles()
        .iter()
        .flat_map(|o| o.rings())
        .map(|r| {
            let mut r = r.clone();
            r.push(r[0]);
            r
        })
        .collect()
}

fn box_ring([x0, y0, x1, y1]: [f64; 4]) -> Vec<Point> {
    vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]
}
