//! Fuzzing harness on stable Rust (issue #15): one test per loader, each
//! feeding deterministic mutants of the valid files under robots/, scenes/
//! and ../shared to the loader in-process, under `catch_unwind`. The
//! property: a typed error with a message, or a model whose invariants hold
//! (see `targets.rs`). A panic, a broken invariant or an execution over 1 s
//! fails the test; the input is saved under `target/fuzz-findings/<target>/`.
//!
//! Budget per target: `ARMPLAN_FUZZ_SECS` (default 2) or
//! `ARMPLAN_FUZZ_EXECS`; `ARMPLAN_FUZZ_SEED` picks another stream.
//! See docs/fuzzing.md. The seeds and the models the targets check against
//! include the shared data (`ARMPLAN_DATA`, default ../shared): without it
//! every test here says so and skips.
//!
//! `regressions` holds the saved inputs of the defects the harness found.
//! The harness stays a binary of its own: a hung execution aborts the
//! process (the watchdog), and its budget comes from `ARMPLAN_FUZZ_*`.

#[allow(dead_code)]
#[path = "../common/mod.rs"]
mod common;
mod engine;
mod regressions;
mod targets;

use engine::{execute, fuzz, Budget, Outcome};

fn run(name: &str) {
    let Some(_) = common::data("") else { return };
    let t = targets::target(name);
    let seed = std::env::var("ARMPLAN_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let r = fuzz(&t, Budget::from_env(), seed);
    targets::remove_temp(name);
    // One line per target for the README figures (shown with --nocapture).
    println!(
        "fuzz {name}: {} execs in {:.1} s ({:.0}/s), {} refused, slowest {:.3} s, {} seeds, {} findings",
        r.execs,
        r.elapsed.as_secs_f64(),
        r.execs as f64 / r.elapsed.as_secs_f64().max(1e-9),
        r.errors,
        r.slowest.as_secs_f64(),
        t.seeds.len(),
        r.findings.len()
    );
    let msg: Vec<String> = r
        .findings
        .iter()
        .map(|(w, p)| format!("  {w}\n    input: {}", p.display()))
        .collect();
    assert!(msg.is_empty(), "fuzz {name}: findings:\n{}", msg.join("\n"));
}

/// Every seed is valid: it loads and passes the target's checks.
#[test]
fn seeds_load() {
    let Some(_) = common::data("") else { return };
    let mut bad = Vec::new();
    for name in targets::TARGETS {
        let t = targets::target(name);
        assert!(!t.seeds.is_empty(), "{name}: no seeds");
        for s in &t.seeds {
            let v = execute(&t, &s.bytes, s.ext, s.ctx);
            if v != Ok(Outcome::Loaded) {
                bad.push(format!(
                    "{name}: seed {}: {v:?} ({})",
                    s.name,
                    targets::last_error()
                ));
            }
        }
    }
    for name in targets::TARGETS {
        targets::remove_temp(name);
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

macro_rules! fuzz_targets {
    ($($name:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                run(stringify!($name));
            }
        )*
    };
}

fuzz_targets!(
    urdf,
    srdf,
    spheres,
    scene,
    moveit_scene,
    moveit_request,
    mesh,
    image,
    ros_map,
    movingai_map,
    movingai_scen,
    graph,
    bench_suite,
    roadmap,
    records,
    ascii_grid,
);
