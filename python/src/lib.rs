//! The Python extension `armplan._armplan` (pyo3): the armplan library with
//! numpy in and out. The Python package `armplan` (`python/armplan/`)
//! re-exports it; `python/armplan/_armplan.pyi` holds the types.
//!
//! Every long call (checks of batches, planning, roadmaps, benchmarks) runs
//! without the GIL; planning and roadmaps stop on Ctrl-C (`interrupt`).

use pyo3::prelude::*;

mod bench;
mod checker;
mod convert;
mod errors;
mod grid;
mod interrupt;
mod plan;
mod roadmap;
mod robot;
mod scene;
mod world;

#[pymodule]
fn _armplan(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    interrupt::init(py)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("PlanningError", py.get_type::<errors::PlanningError>())?;
    m.add("PLANNERS", armplan::planners::PLANNERS.to_vec())?;
    // The repository's bundled scene (where the package was built from).
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap_or(std::path::Path::new("."));
    m.add(
        "DEFAULT_SCENE",
        repo.join("scenes").join("panda_table.toml"),
    )?;
    m.add("PARALLEL_MIN", checker::PARALLEL_MIN)?;
    m.add_class::<robot::Robot>()?;
    m.add_class::<world::World>()?;
    m.add_class::<checker::Checker>()?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<scene::Query>()?;
    m.add_class::<plan::Plan>()?;
    m.add_class::<plan::PyTrajectory>()?;
    m.add_class::<plan::Solution>()?;
    m.add_class::<roadmap::Roadmap>()?;
    m.add_class::<grid::Grid>()?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(plan::solve, m)?)?;
    m.add_function(wrap_pyfunction!(plan::postprocess_path, m)?)?;
    m.add_function(wrap_pyfunction!(plan::_time_plan_rust, m)?)?;
    m.add_function(wrap_pyfunction!(plan::_time_valid_batch_rust, m)?)?;
    m.add_function(wrap_pyfunction!(grid::grid_algorithms, m)?)?;
    m.add_function(wrap_pyfunction!(grid::load_scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(bench::bench_run, m)?)?;
    Ok(())
}
