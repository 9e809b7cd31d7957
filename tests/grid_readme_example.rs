//! The library example of GRID_README_SECTION.md, compiled and run.

use armplan::grid::{simplify_path, CellState, DStarLite, GridSearch, GridSettings, OccupancyGrid};

#[test]
fn readme_example() -> armplan::Result<()> {
    let grid = OccupancyGrid::from_file("scenes/maps/office.yaml")?.inflate(0.05)?;
    let start = grid.world_to_cell(-1.75, 0.55).unwrap();
    let goal = grid.world_to_cell(1.75, -0.75).unwrap();

    let mut search = GridSearch::new(); // reuse across queries
    let s = GridSettings::default(); // 8-connected, no corner cutting
    let a = search.astar(&grid, start, goal, &s)?;
    let j = search.jps(&grid, start, goal, &s)?; // same length, far fewer expansions
    assert!((a.length - j.length).abs() < 1e-9);
    let straight = simplify_path(&grid, &a); // turning points only
    let metres = a.length * grid.resolution();

    // Incremental replanning as the robot moves and senses.
    let mut d = DStarLite::new(&grid, start, goal, &s)?;
    let p = d.plan()?;
    d.move_start(p.cells[5])?;
    d.update_cells(&[((20, 12), CellState::Occupied)])?;
    let p2 = d.plan()?;
    println!(
        "{} cells, {metres} m, {} turns, replanned {}",
        a.length,
        straight.cells.len(),
        p2.length
    );
    Ok(())
}
