//! Summaries computed from benchmark records alone.
//!
//! Per suite × planner × DoF (and per problem set where a suite has several):
//! runs, successes, median / mean / p95 planning time over the successful
//! runs, median final path length and median validity checks. Percentiles
//! are nearest-rank (p95 = the ⌈0.95 n⌉-th smallest); the median of an even
//! count is the mean of the two middle values.

use std::collections::BTreeMap;

use crate::bench::record::Record;
use crate::planners::PLANNERS;

/// One row of a summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Suite.
    pub suite: String,
    /// Problem set (`None` in the per-DoF table).
    pub set: Option<String>,
    /// Planner.
    pub planner: String,
    /// DoF.
    pub dof: usize,
    /// Arms of the robot (1: a serial arm; 2: a dual arm, `dof` over both).
    pub arms: usize,
    /// Records.
    pub runs: usize,
    /// Successful records.
    pub successes: usize,
    /// Records whose problem was invalid (start or goal in collision or outside the limits).
    pub invalid: usize,
    /// Planning time over successful runs (s): median, mean, p95.
    pub time_s: Option<(f64, f64, f64)>,
    /// Median final path length over successful runs.
    pub median_length: Option<f64>,
    /// Median validity checks over successful runs.
    pub median_checks: Option<f64>,
}

impl Summary {
    /// The DoF column: `7`, or `2x7` for two arms of 7 joints.
    pub fn dof_label(&self) -> String {
        if self.arms > 1 {
            format!("{}x{}", self.arms, self.dof / self.arms)
        } else {
            self.dof.to_string()
        }
    }

    /// Successes / runs (0 when there are no runs).
    pub fn success_rate(&self) -> f64 {
        if self.runs == 0 {
            0.0
        } else {
            self.successes as f64 / self.runs as f64
        }
    }
}

/// The median of `v` (sorted in place); `None` when empty.
pub fn median(v: &mut [f64]) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(v[n / 2]),
        _ => Some(0.5 * (v[n / 2 - 1] + v[n / 2])),
    }
}

/// The nearest-rank `p`-th percentile (0 < p ≤ 100) of `v` (sorted in place).
pub fn percentile(v: &mut [f64], p: f64) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return None;
    }
    let rank = ((p / 100.0) * v.len() as f64).ceil() as usize;
    Some(v[rank.clamp(1, v.len()) - 1])
}

/// The one-line MotionBenchMaker summary that `examples/mbm.rs` prints last
/// and other tools parse, in exactly this form (times in µs, one decimal):
///
/// `mbm: solved 699/699 planning_median_us 34.1 planning_p95_us 320.5 simplify_median_us 55.0`
///
/// `planning_us` and `simplify_us` hold one time per solved problem (sorted
/// here); medians as [`median`], the 95th percentile as [`percentile`];
/// `NaN` when nothing was solved.
pub fn mbm_line(
    solved: usize,
    valid: usize,
    planning_us: &mut [f64],
    simplify_us: &mut [f64],
) -> String {
    let med = |v: &mut [f64]| median(v).unwrap_or(f64::NAN);
    let p95 = percentile(planning_us, 95.0).unwrap_or(f64::NAN);
    format!(
        "mbm: solved {solved}/{valid} planning_median_us {:.1} planning_p95_us {p95:.1} simplify_median_us {:.1}",
        med(planning_us),
        med(simplify_us)
    )
}

fn planner_rank(name: &str) -> usize {
    PLANNERS
        .iter()
        .position(|p| *p == name)
        .unwrap_or(PLANNERS.len())
}

type Key = (String, Option<String>, usize, String, usize, usize);

/// Summaries grouped by suite × planner × arms × DoF, or by suite × set ×
/// planner × arms × DoF with `by_set` (a dual arm of 14 joints is its own
/// row, not merged with a 14-joint serial arm); rows sorted by suite, set, planner (in [`PLANNERS`]
/// order), DoF.
pub fn summarize(records: &[Record], by_set: bool) -> Vec<Summary> {
    let mut groups: BTreeMap<Key, Vec<&Record>> = BTreeMap::new();
    for r in records {
        let set = by_set.then(|| r.set.clone());
        let key = (
            r.suite.clone(),
            set,
            planner_rank(&r.planner),
            r.planner.clone(),
            r.arms,
            r.dof,
        );
        groups.entry(key).or_default().push(r);
    }
    let mut rows: Vec<Summary> = groups
        .into_iter()
        .map(|((suite, set, _, planner, arms, dof), rs)| {
            let ok: Vec<&&Record> = rs.iter().filter(|r| r.success).collect();
            let mut times: Vec<f64> = ok.iter().map(|r| r.time_s).collect();
            let mut lengths: Vec<f64> = ok.iter().filter_map(|r| r.path_length).collect();
            let mut checks: Vec<f64> = ok.iter().map(|r| r.validity_checks as f64).collect();
            let time_s = median(&mut times).map(|m| {
                let mean = times.iter().sum::<f64>() / times.len() as f64;
                (m, mean, percentile(&mut times, 95.0).unwrap_or(m))
            });
            Summary {
                suite,
                set,
                planner,
                dof,
                arms,
                runs: rs.len(),
                successes: ok.len(),
                invalid: rs
                    .iter()
                    .filter(|r| r.termination == "invalid_problem")
                    .count(),
                time_s,
                median_length: median(&mut lengths),
                median_checks: median(&mut checks),
            }
        })
        .collect();
    rows.sort_by(|a, b| {
        (
            &a.suite,
            &a.set,
            planner_rank(&a.planner),
            &a.planner,
            a.arms,
            a.dof,
        )
            .cmp(&(
                &b.suite,
                &b.set,
                planner_rank(&b.planner),
                &b.planner,
                b.arms,
                b.dof,
            ))
    });
    rows
}

/// Suites whose records span more than one problem set.
pub fn suites_with_sets(records: &[Record]) -> Vec<String> {
    let mut sets: BTreeMap<&str, std::collections::BTreeSet<&str>> = BTreeMap::new();
    for r in records {
        sets.entry(&r.suite).or_default().insert(&r.set);
    }
    sets.into_iter()
        .filter(|(_, s)| s.len() > 1)
        .map(|(k, _)| k.to_string())
        .collect()
}

fn ms(t: Option<f64>) -> String {
    match t {
        Some(t) => format!("{:.3}", t * 1e3),
        None => "–".into(),
    }
}

fn num(x: Option<f64>, digits: usize) -> String {
    match x {
        Some(x) => format!("{x:.digits$}"),
        None => "–".into(),
    }
}

fn success_cell(s: &Summary) -> String {
    let mut c = format!(
        "{}/{} ({:.1}%)",
        s.successes,
        s.runs,
        100.0 * s.success_rate()
    );
    if s.invalid > 0 {
        c.push_str(&format!(", {} invalid", s.invalid));
    }
    c
}

fn table(rows: &[Summary], with_set: bool) -> String {
    let mut out = String::new();
    if with_set {
        out.push_str("| suite | set | planner | dof | success | median ms | mean ms | p95 ms | median length | median checks |\n");
        out.push_str("|---|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
    } else {
        out.push_str("| suite | planner | dof | success | median ms | mean ms | p95 ms | median length | median checks |\n");
        out.push_str("|---|---|---:|---:|---:|---:|---:|---:|---:|\n");
    }
    for s in rows {
        let set = match (&s.set, with_set) {
            (Some(set), true) => format!(" {set} |"),
            _ => String::new(),
        };
        out.push_str(&format!(
            "| {} |{set} {} | {} | {} | {} | {} | {} | {} | {} |\n",
            s.suite,
            s.planner,
            s.dof_label(),
            success_cell(s),
            ms(s.time_s.map(|t| t.0)),
            ms(s.time_s.map(|t| t.1)),
            ms(s.time_s.map(|t| t.2)),
            num(s.median_length, 3),
            num(s.median_checks, 0),
        ));
    }
    out
}

/// The Markdown report: the per-DoF table, then a per-set table for the
/// suites with several sets. Times are over successful runs.
pub fn markdown(records: &[Record]) -> String {
    let mut out = table(&summarize(records, false), false);
    let with_sets = suites_with_sets(records);
    if !with_sets.is_empty() {
        let rows: Vec<Summary> = summarize(records, true)
            .into_iter()
            .filter(|s| with_sets.contains(&s.suite))
            .collect();
        out.push('\n');
        out.push_str(&table(&rows, true));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mbm_line_has_the_parsed_form() {
        let mut plan = vec![40.0, 30.0, 34.1, 320.54, 20.0];
        let mut simp = vec![55.0, 60.0, 50.0, 54.0, 56.0];
        assert_eq!(
            mbm_line(5, 5, &mut plan, &mut simp),
            "mbm: solved 5/5 planning_median_us 34.1 planning_p95_us 320.5 simplify_median_us 55.0"
        );
        assert_eq!(
            mbm_line(0, 3, &mut [], &mut []),
            "mbm: solved 0/3 planning_median_us NaN planning_p95_us NaN simplify_median_us NaN"
        );
    }
}
