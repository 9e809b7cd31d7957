//! `armplan.bench.run`: a benchmark suite's records, as `armplan bench`
//! writes them.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use armplan::bench::runner::{check_options, parse_shard, prepare, RunOptions};
use armplan::bench::suite::Suite;
use pyo3::prelude::*;

use crate::errors::OrPy;

/// Runs the suite at `suite_path` and returns each run's record as a JSON
/// line (the Python wrapper parses them).
#[pyfunction]
#[pyo3(signature = (suite_path, runs=None, threads=None, planners=None, data=None, group=None, shard=None))]
#[allow(clippy::too_many_arguments)]
pub fn bench_run(
    py: Python<'_>,
    suite_path: PathBuf,
    runs: Option<usize>,
    threads: Option<usize>,
    planners: Option<Vec<String>>,
    data: Option<PathBuf>,
    group: Option<String>,
    shard: Option<String>,
) -> PyResult<Vec<String>> {
    let shard = shard.as_deref().map(parse_shard).transpose().py()?;
    let threads = threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let opts = RunOptions {
        runs,
        threads: Some(threads),
        shard,
        planners: planners.unwrap_or_default(),
        data,
        group,
    };
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = cancel.clone();
    let out = crate::interrupt::run(py, &cancel, move || -> armplan::Result<Vec<String>> {
        let suite = Suite::load(&suite_path)?;
        check_options(&suite, &opts)?;
        let prepared = prepare(suite, &opts)?;
        let mut lines = Vec::new();
        prepared.run(threads, |rec| {
            if flag.load(Ordering::Relaxed) {
                return Err(armplan::Error::InvalidArgument {
                    what: "benchmark".into(),
                    value: String::new(),
                    reason: "interrupted".into(),
                });
            }
            lines.push(rec.to_json_line());
            Ok(())
        })?;
        Ok(lines)
    })?;
    out.py()
}
