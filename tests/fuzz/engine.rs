//! The fuzzing engine: a deterministic mutator and a runner that feeds each
//! mutated input to a target under `catch_unwind`, bounded in executions,
//! seconds and input size, and reports every panic, slow input and broken
//! property as a finding (the input is saved under
//! `target/fuzz-findings/<target>/`).
//!
//! Budget (per target): `ARMPLAN_FUZZ_EXECS` executions and/or
//! `ARMPLAN_FUZZ_SECS` seconds, whichever ends first; neither set: 2 s.
//! `ARMPLAN_FUZZ_SEED` changes the random stream (default 0). An execution
//! still running after 30 s aborts the process with its input saved (a hang).

use std::cell::RefCell;
use std::panic::{self, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::{Arc, Mutex, Once};
use std::time::{Duration, Instant};

/// Largest input handed to a target (bytes): bigger mutants are cut.
pub const MAX_INPUT: usize = 256 << 10;

/// An execution slower than this is a finding (a near-hang).
pub const SLOW: Duration = Duration::from_secs(1);

/// One seed file of a target.
#[derive(Clone)]
pub struct Seed {
    /// Where it came from (for messages).
    pub name: String,
    /// The bytes.
    pub bytes: Vec<u8>,
    /// File extension the input is written with (loaders that go by extension).
    pub ext: &'static str,
    /// Target-specific context key (e.g. which robot a sphere file is for).
    pub ctx: &'static str,
}

/// How an input that broke no property ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// Loaded, and the model passed its checks.
    Loaded,
    /// Refused with a typed error whose message is not empty.
    Refused,
}

/// What one execution concluded: `Err` is a broken property (or a panic).
pub type Verdict = Result<Outcome, String>;

/// A target's property: runs the loader on `(bytes, ext, ctx)`.
pub type Run = dyn Fn(&[u8], &str, &str) -> Verdict + Sync;

/// A fuzz target: seeds, a token dictionary and the property.
pub struct Target {
    /// Name (also the findings folder).
    pub name: &'static str,
    /// Valid inputs to start from.
    pub seeds: Vec<Seed>,
    /// Tokens the structure-aware mutations insert (keywords, elements).
    pub dict: Vec<&'static [u8]>,
    /// Runs the loader on `(bytes, ext, ctx)`; `Err` is a broken property.
    pub run: Box<Run>,
}

/// Hostile numbers written over numeric tokens.
pub const HOSTILE_NUMBERS: &[&str] = &[
    "NaN",
    "nan",
    "inf",
    "-inf",
    "+inf",
    "1e39",
    "-1e39",
    "1e308",
    "1.8e308",
    "-1.8e308",
    "-0",
    "-0.0",
    "0",
    "0.0",
    "1e-320",
    "-1",
    "-1e-9",
    "4294967295",
    "4294967296",
    "18446744073709551615",
    "18446744073709551616",
    "9223372036854775807",
    "-9223372036854775808",
    "2147483648",
    "65536",
    "1e4",
    "10000.0001",
    "-10000.0001",
    "1e-7",
    "999999999999999999999999",
    "1e",
    ".",
    "-",
    "0x10",
    "1_0",
    "3.4028236e38",
];

const INTERESTING_BYTES: &[u8] = b"\0\xff\x7f\x80\"'<>[]{}\n \t-.e,:=#\\/&;";

/// A small deterministic generator (SplitMix64).
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed ^ 0x9e37_79b9_7f4a_7c15)
    }

    /// The next 64 random bits.
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (`n > 0`).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    /// `true` with probability `1 / n`.
    pub fn one_in(&mut self, n: usize) -> bool {
        self.below(n) == 0
    }
}

/// Finds the numeric tokens of `b` (spans of `[-+0-9.eE]` holding a digit).
fn number_spans(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() || (b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit)) {
            let s = i;
            i += 1;
            while i < b.len() && (b[i].is_ascii_digit() || b"+-.eE".contains(&b[i])) {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

/// Spans of identifier-like words (letters, digits, `_`).
fn word_spans(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_alphabetic() || b[i] == b'_' {
            let s = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

/// Line spans (each without its `\n`).
fn line_spans(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut s = 0;
    for (i, &c) in b.iter().enumerate() {
        if c == b'\n' {
            out.push((s, i));
            s = i + 1;
        }
    }
    if s < b.len() {
        out.push((s, b.len()));
    }
    out
}

/// Applies one random mutation to `b`; `other` is another input to splice from.
pub fn mutate_once(rng: &mut Rng, b: &mut Vec<u8>, other: &[u8], dict: &[&[u8]]) {
    let pos = |rng: &mut Rng, b: &Vec<u8>| rng.below(b.len() + 1);
    match rng.below(16) {
        0 if !b.is_empty() => {
            let i = rng.below(b.len());
            b[i] ^= 1 << rng.below(8);
        }
        1 if !b.is_empty() => {
            let i = rng.below(b.len());
            b[i] = INTERESTING_BYTES[rng.below(INTERESTING_BYTES.len())];
        }
        2 => {
            let i = pos(rng, b);
            let n = 1 + rng.below(8);
            let ins: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
            b.splice(i..i, ins);
        }
        3 if !b.is_empty() => {
            let i = rng.below(b.len());
            let n = (1 + rng.below(64)).min(b.len() - i);
            b.drain(i..i + n);
        }
        4 if !b.is_empty() => {
            // Duplicate a chunk (duplicated elements, repeated keys).
            let i = rng.below(b.len());
            let n = (1 + rng.below(256)).min(b.len() - i);
            let chunk = b[i..i + n].to_vec();
            let j = pos(rng, b);
            b.splice(j..j, chunk);
        }
        5 if !other.is_empty() => {
            // Splice a chunk of another input in.
            let i = rng.below(other.len());
            let n = (1 + rng.below(512)).min(other.len() - i);
            let j = pos(rng, b);
            b.splice(j..j, other[i..i + n].iter().copied());
        }
        6 | 7 => {
            // A hostile number over a numeric token.
            let spans = number_spans(b);
            if !spans.is_empty() {
                let (s, e) = spans[rng.below(spans.len())];
                let h = HOSTILE_NUMBERS[rng.below(HOSTILE_NUMBERS.len())];
                b.splice(s..e, h.bytes());
            }
        }
        8 if !b.is_empty() => {
            let n = rng.below(b.len());
            b.truncate(n);
        }
        9 if !dict.is_empty() => {
            // Deep nesting / long runs of one token.
            let t = dict[rng.below(dict.len())];
            let cap = if rng.one_in(4) { 4000 } else { 16 };
            let reps = 1 + rng.below(cap);
            let j = pos(rng, b);
            let ins: Vec<u8> = t.iter().copied().cycle().take(t.len() * reps).collect();
            b.splice(j..j, ins);
        }
        10 | 11 if !dict.is_empty() => {
            let t = dict[rng.below(dict.len())];
            let j = pos(rng, b);
            b.splice(j..j, t.iter().copied());
        }
        12 => {
            // One word replaced by another word of the input (renames,
            // duplicate names, a joint naming the wrong link).
            let spans = word_spans(b);
            if spans.len() >= 2 {
                let (s, e) = spans[rng.below(spans.len())];
                let (s2, e2) = spans[rng.below(spans.len())];
                let w = b[s2..e2].to_vec();
                b.splice(s..e, w);
            }
        }
        13 => {
            // Duplicate or delete a line.
            let lines = line_spans(b);
            if !lines.is_empty() {
                let (s, e) = lines[rng.below(lines.len())];
                if rng.one_in(2) {
                    let mut l = b[s..e].to_vec();
                    l.push(b'\n');
                    b.splice(s..s, l);
                } else {
                    b.drain(s..(e + 1).min(b.len()));
                }
            }
        }
        14 => {
            // Swap two lines.
            let lines = line_spans(b);
            if lines.len() >= 2 {
                let a = lines[rng.below(lines.len())];
                let c = lines[rng.below(lines.len())];
                let (a, c) = if a.0 <= c.0 { (a, c) } else { (c, a) };
                if a.1 <= c.0 {
                    let la = b[a.0..a.1].to_vec();
                    let lc = b[c.0..c.1].to_vec();
                    b.splice(c.0..c.1, la);
                    b.splice(a.0..a.1, lc);
                }
            }
        }
        _ => {
            // A numeric token nudged: small integers, sign flips.
            let spans = number_spans(b);
            if !spans.is_empty() {
                let (s, e) = spans[rng.below(spans.len())];
                let v = ["0", "1", "2", "3", "-1", "7", "100", "255", "256"][rng.below(9)];
                b.splice(s..e, v.bytes());
            }
        }
    }
    b.truncate(MAX_INPUT);
}

// The message of the last caught panic on this thread, and whether the
// hook should stay quiet (inside a fuzz execution).
thread_local! {
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
    static QUIET: RefCell<bool> = const { RefCell::new(false) };
}

fn install_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let default = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if QUIET.with(|q| *q.borrow()) {
                let msg = info
                    .payload()
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| info.payload().downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                let loc = info
                    .location()
                    .map(|l| format!("{}:{}", l.file(), l.line()))
                    .unwrap_or_default();
                LAST_PANIC.with(|p| *p.borrow_mut() = Some(format!("panic at {loc}: {msg}")));
            } else {
                default(info);
            }
        }));
    });
}

/// Runs one input through a target under `catch_unwind`: `Err` for a panic
/// (its message and location) or a broken property.
pub fn execute(t: &Target, input: &[u8], ext: &str, ctx: &str) -> Verdict {
    install_hook();
    QUIET.with(|q| *q.borrow_mut() = true);
    let r = panic::catch_unwind(AssertUnwindSafe(|| (t.run)(input, ext, ctx)));
    QUIET.with(|q| *q.borrow_mut() = false);
    match r {
        Ok(v) => v,
        Err(_) => Err(LAST_PANIC
            .with(|p| p.borrow_mut().take())
            .unwrap_or_else(|| "panic".into())),
    }
}

/// The budget of one target's run.
#[derive(Debug, Clone, Copy)]
pub struct Budget {
    /// Most executions (`None`: unbounded).
    pub execs: Option<u64>,
    /// Most wall time.
    pub time: Option<Duration>,
}

impl Budget {
    /// From `ARMPLAN_FUZZ_EXECS` / `ARMPLAN_FUZZ_SECS` (neither: 2 s).
    pub fn from_env() -> Budget {
        let num = |k: &str| {
            std::env::var(k)
                .ok()
                .and_then(|v| v.trim().parse::<f64>().ok())
        };
        let execs = num("ARMPLAN_FUZZ_EXECS").map(|v| v as u64);
        let time = num("ARMPLAN_FUZZ_SECS").map(Duration::from_secs_f64);
        match (execs, time) {
            (None, None) => Budget {
                execs: None,
                time: Some(Duration::from_secs(2)),
            },
            _ => Budget { execs, time },
        }
    }
}

/// What a run did.
#[derive(Debug, Default)]
pub struct Report {
    /// Executions.
    pub execs: u64,
    /// Executions that ended in a typed error.
    pub errors: u64,
    /// Wall time.
    pub elapsed: Duration,
    /// Slowest execution.
    pub slowest: Duration,
    /// Distinct findings: (what, saved input).
    pub findings: Vec<(String, PathBuf)>,
}

fn findings_dir(target: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join("fuzz-findings")
        .join(target)
}

fn fnv(b: &[u8]) -> u64 {
    b.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &c| {
        (h ^ c as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// An execution still running after this long is a hang: the watchdog
/// saves its input and aborts the process (a test cannot stop a thread).
pub const HANG: Duration = Duration::from_secs(30);

/// What a fuzzing thread is running now: since when, and on which input.
type Slot = Arc<Mutex<Option<(Instant, String, Vec<u8>)>>>;

/// The watchdog: one thread for the process, watching every slot.
fn watch(slot: Slot) {
    static SLOTS: Mutex<Vec<Slot>> = Mutex::new(Vec::new());
    static ONCE: Once = Once::new();
    SLOTS.lock().unwrap_or_else(|e| e.into_inner()).push(slot);
    ONCE.call_once(|| {
        std::thread::spawn(|| loop {
            std::thread::sleep(Duration::from_millis(250));
            for s in SLOTS.lock().unwrap_or_else(|e| e.into_inner()).iter() {
                let cur = s.lock().unwrap_or_else(|e| e.into_inner());
                if let Some((t0, name, input)) = cur.as_ref() {
                    if t0.elapsed() > HANG {
                        let (target, ext) = name.split_once('/').unwrap_or((name, "bin"));
                        let dir = findings_dir(target);
                        std::fs::create_dir_all(&dir).ok();
                        let p = dir.join(format!("hang-{:016x}.{ext}", fnv(input)));
                        std::fs::write(&p, input).ok();
                        eprintln!(
                            "fuzz {name}: an execution ran over {} s (a hang); input saved as {}",
                            HANG.as_secs(),
                            p.display()
                        );
                        std::process::abort();
                    }
                }
            }
        });
    });
}

/// Fuzzes `t` within `budget`: mutants of its seeds (and of mutants that
/// loaded fine, kept in a small pool), 1–4 stacked mutations each.
pub fn fuzz(t: &Target, budget: Budget, seed: u64) -> Report {
    assert!(!t.seeds.is_empty(), "{}: no seeds", t.name);
    let mut rng = Rng::new(seed ^ fnv(t.name.as_bytes()));
    let mut pool: Vec<(Vec<u8>, usize)> = Vec::new();
    let mut report = Report::default();
    let mut seen = std::collections::HashSet::new();
    let start = Instant::now();
    // Every seed as it is first: a seed that fails is a finding too.
    let mut queue: Vec<(Vec<u8>, usize)> = t
        .seeds
        .iter()
        .enumerate()
        .map(|(i, s)| (s.bytes.clone(), i))
        .collect();
    queue.reverse();
    let slot: Slot = Arc::new(Mutex::new(None));
    watch(slot.clone());
    loop {
        if budget.execs.is_some_and(|n| report.execs >= n)
            || budget.time.is_some_and(|d| start.elapsed() >= d)
        {
            break;
        }
        let (input, si) = if let Some(q) = queue.pop() {
            q
        } else {
            let (base, si) = if !pool.is_empty() && rng.one_in(3) {
                pool[rng.below(pool.len())].clone()
            } else {
                let i = rng.below(t.seeds.len());
                (t.seeds[i].bytes.clone(), i)
            };
            let other = &t.seeds[rng.below(t.seeds.len())].bytes;
            let mut b = base;
            let n = 1 + [0, 0, 0, 1, 1, 2, 3][rng.below(7)];
            for _ in 0..n {
                mutate_once(&mut rng, &mut b, other, &t.dict);
            }
            (b, si)
        };
        let s = &t.seeds[si];
        let t0 = Instant::now();
        *slot.lock().unwrap_or_else(|e| e.into_inner()) =
            Some((t0, format!("{}/{}", t.name, s.ext), input.clone()));
        let verdict = execute(t, &input, s.ext, s.ctx);
        let dt = t0.elapsed();
        *slot.lock().unwrap_or_else(|e| e.into_inner()) = None;
        report.execs += 1;
        report.slowest = report.slowest.max(dt);
        let finding = match verdict {
            Ok(Outcome::Loaded) => {
                if pool.len() < 256 {
                    pool.push((input.clone(), si));
                } else if rng.one_in(8) {
                    let k = rng.below(pool.len());
                    pool[k] = (input.clone(), si);
                }
                (dt > SLOW).then(|| format!("slow: {:.2} s", dt.as_secs_f64()))
            }
            Ok(Outcome::Refused) => {
                report.errors += 1;
                (dt > SLOW).then(|| format!("slow: {:.2} s", dt.as_secs_f64()))
            }
            Err(e) => Some(e),
        };
        if let Some(what) = finding {
            // One finding per distinct message head (location of a panic).
            let key: String = what.chars().take(120).collect();
            if seen.insert(key) {
                let dir = findings_dir(t.name);
                std::fs::create_dir_all(&dir).ok();
                let p = dir.join(format!("{}-{:016x}.{}", s.ctx, fnv(&input), s.ext));
                std::fs::write(&p, &input).ok();
                report.findings.push((what, p));
            }
        }
    }
    report.elapsed = start.elapsed();
    report
}
