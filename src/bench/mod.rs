//! The benchmark harness behind `armplan bench`: suites ([`suite`]), runs
//! ([`runner`]), one JSON line per run ([`record`]), summaries from the
//! records alone ([`report`]), plots ([`plot`], feature `plots`).
//!
//! ```no_run
//! use armplan::bench::{runner::{prepare, RunOptions}, suite::Suite, report};
//! let suite = Suite::load("scenes/bench/panda.toml")?;
//! let prepared = prepare(suite, &RunOptions { runs: Some(2), ..Default::default() })?;
//! let mut records = Vec::new();
//! prepared.run(2, |r| { records.push(r); Ok(()) })?;
//! println!("{}", report::markdown(&records));
//! # Ok::<(), armplan::Error>(())
//! ```

#[cfg(feature = "plots")]
pub mod plot;
pub mod record;
pub mod report;
pub mod runner;
pub mod suite;
