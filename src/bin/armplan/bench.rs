//! `armplan bench SUITE [--runs N] [--threads T] [--shard I/N] [--out DIR]
//! [--planner NAME…] [--data DIR]` runs a benchmark suite and writes one
//! JSON record per run; `armplan bench report DIR [--plots OUT_DIR]`
//! summarizes the records of a folder as a Markdown table and plots.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use armplan::bench::record::{read_records_dir, Record};
use armplan::bench::report::markdown;
use armplan::bench::runner::{check_options, parse_shard, prepare, RunOptions};
use armplan::bench::suite::Suite;
use armplan::util::AtomicFile;
use armplan::{Error, Result};

/// Arguments of `armplan bench`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    #[command(subcommand)]
    command: Option<Sub>,
    /// Suite file (TOML), e.g. scenes/bench/dof.toml.
    suite: Option<PathBuf>,
    /// Runs per (query, planner), replacing the suite's.
    #[arg(long)]
    runs: Option<usize>,
    /// Runs at once, and threads of parallel planners (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Run only shard I of N (1-based), e.g. 1/2; shards' record files concatenate.
    #[arg(long)]
    shard: Option<String>,
    /// Output folder (default: out/bench/SUITE_NAME).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Planners to run, replacing the suite's list.
    #[arg(long, num_args = 1..)]
    planner: Vec<String>,
    /// Data folder for the suite's MoveIt problem sets (e.g. ../shared/benchmarks/mbm/panda).
    #[arg(long)]
    data: Option<PathBuf>,
    /// Planning group of the SRDF, replacing every suite entry's.
    #[arg(long)]
    group: Option<String>,
    /// Also log the summary (success rate and median time per planner over DoF) to rerun.
    #[command(flatten)]
    viz: crate::viz_args::VizArgs,
}

#[derive(Debug, clap::Subcommand)]
enum Sub {
    /// Summarize the *.jsonl records of a folder: Markdown table and plots.
    Report(ReportArgs),
}

/// Arguments of `armplan bench report`.
#[derive(Debug, clap::Args)]
struct ReportArgs {
    /// Folder holding *.jsonl record files.
    dir: PathBuf,
    /// Folder for the plots (default: DIR).
    #[arg(long)]
    plots: Option<PathBuf>,
    /// Print the table only.
    #[arg(long)]
    no_plots: bool,
    /// Also log the summary to rerun.
    #[command(flatten)]
    viz: crate::viz_args::VizArgs,
}

pub fn run(a: Args) -> Result<()> {
    if let Some(Sub::Report(r)) = a.command {
        return report(r);
    }
    let Some(suite_path) = a.suite else {
        return Err(Error::InvalidArgument {
            what: "suite".into(),
            value: String::new(),
            reason: "give a suite file (armplan bench SUITE) or `armplan bench report DIR`".into(),
        });
    };
    a.viz.check_available()?;
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    let suite = Suite::load(&suite_path)?;
    let threads = a.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let opts = RunOptions {
        runs: a.runs,
        threads: Some(threads),
        shard,
        planners: a.planner,
        data: a.data,
        group: a.group,
    };
    // Every argument is checked before the suite's files are read.
    check_options(&suite, &opts)?;
    let out_dir = a
        .out
        .unwrap_or_else(|| PathBuf::from("out/bench").join(&suite.name));
    armplan::util::check_output_dir(&out_dir)?;
    let file_name = match shard {
        Some((i, n)) => format!("records-{i}of{n}.jsonl"),
        None => "records.jsonl".to_string(),
    };
    let records_path = out_dir.join(&file_name);
    armplan::util::check_output_path(&records_path)?;
    let t_load = Instant::now();
    let prepared = prepare(suite, &opts)?;
    println!("suite: {} ({})", prepared.suite.name, suite_path.display());
    println!(
        "jobs: {} of {}{}; {} cases x {} planners x {} runs; time limit {} s; {} threads",
        prepared.jobs.len(),
        prepared.total_jobs,
        shard
            .map(|(i, n)| format!(" (shard {i}/{n})"))
            .unwrap_or_default(),
        prepared.cases.len(),
        prepared.planners.len(),
        prepared.runs,
        prepared.suite.time_limit,
        threads
    );
    println!("loaded in {:.2} s", t_load.elapsed().as_secs_f64());
    // Records stream into a temporary file beside records_path, renamed over
    // it at the end; on an error it is removed (with the folder, if this
    // run created it and it is empty), so nothing is left behind.
    let mut file = AtomicFile::create(&records_path)?;
    let bar = indicatif::ProgressBar::new(prepared.jobs.len() as u64);
    if std::io::stderr().is_terminal() {
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} runs  {elapsed_precise} elapsed, ETA {eta_precise}  {msg}",
        ) {
            bar.set_style(style);
        }
    } else {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let mut records: Vec<Record> = Vec::new();
    let t_run = Instant::now();
    let result = prepared.run(threads, |rec| {
        let mut line = rec.to_json_line();
        line.push('\n');
        file.write_flushed(line.as_bytes())?;
        bar.inc(1);
        bar.set_message(format!("{} {} {}", rec.planner, rec.robot, rec.query));
        records.push(rec);
        Ok(())
    });
    bar.finish_and_clear();
    result?;
    file.commit()?;
    let ok = records.iter().filter(|r| r.success).count();
    println!(
        "records: {} ({} runs, {} successful) in {:.1} s",
        records_path.display(),
        records.len(),
        ok,
        t_run.elapsed().as_secs_f64()
    );
    println!();
    print!("{}", markdown(&records));
    println!();
    println!("plots: armplan bench report {}", out_dir.display());
    record_summary(&a.viz, &records)
}

/// Logs the per-DoF summary scalars when a recording was asked for.
#[cfg(feature = "rerun")]
fn record_summary(viz: &crate::viz_args::VizArgs, records: &[Record]) -> Result<()> {
    let Some(rec) = viz.open()? else {
        return Ok(());
    };
    // The `dof` timeline carries the serial arms (dual-arm rows are in the tables).
    let rows: Vec<_> = armplan::bench::report::summarize(records, false)
        .into_iter()
        .filter(|r| r.arms == 1)
        .collect();
    let summary: Vec<armplan::viz::BenchSummary<'_>> = rows
        .iter()
        .map(|r| armplan::viz::BenchSummary {
            planner: &r.planner,
            dof: r.dof,
            success_rate: r.success_rate(),
            median_time_s: r.time_s.map_or(f64::NAN, |t| t.0),
        })
        .collect();
    rec.log_bench_summary(&summary)?;
    rec.finish()?;
    println!("recording: {}", viz.describe());
    Ok(())
}

#[cfg(not(feature = "rerun"))]
fn record_summary(_viz: &crate::viz_args::VizArgs, _records: &[Record]) -> Result<()> {
    Ok(())
}

fn report(a: ReportArgs) -> Result<()> {
    a.viz.check_available()?;
    let records = read_records_dir(&a.dir)?;
    print!("{}", markdown(&records));
    if !a.no_plots {
        let dir = a.plots.clone().unwrap_or_else(|| a.dir.clone());
        write_plots(&records, &dir)?;
    }
    record_summary(&a.viz, &records)
}

#[cfg(feature = "plots")]
fn write_plots(records: &[Record], dir: &Path) -> Result<()> {
    let files = armplan::bench::plot::write_plots(records, dir)?;
    println!();
    for f in files {
        println!("plot: {}", f.display());
    }
    Ok(())
}

#[cfg(not(feature = "plots"))]
fn write_plots(_records: &[Record], dir: &Path) -> Result<()> {
    Err(Error::InvalidArgument {
        what: "--plots".into(),
        value: dir.display().to_string(),
        reason: "this armplan was built without the `plots` feature (use --no-plots)".into(),
    })
}
