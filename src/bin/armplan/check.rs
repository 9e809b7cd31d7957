//! `armplan check [--robot URDF] [--srdf FILE] [--spheres FILE] SCENE
//! [--request REQUEST.yaml] [--query NAME] [--q a,b,…] [--exact] [--sample N]`.
//!
//! One line per configuration, exactly `LABEL: valid`,
//! `LABEL: in collision (A <-> B, …)` or
//! `LABEL: outside joint limits (JOINT = V not in [LO, HI], …)`.

use std::path::PathBuf;
use std::time::Instant;

use armplan::collision::{Contact, ExactChecker, StateChecker};
use armplan::scene::Setup;
use armplan::space::{ConfigSpace, JointSpace};

/// Arguments of `armplan check`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scene file (TOML/JSON, or a MoveIt PlanningScene YAML).
    scene: PathBuf,
    #[command(flatten)]
    with: crate::scene_args::SceneArgs,
    /// Query of the scene to check (default: the first).
    #[arg(long)]
    query: Option<String>,
    /// A configuration to check, comma-separated.
    #[arg(long, allow_hyphen_values = true)]
    q: Option<String>,
    /// Decide with the exact parry3d checker on the link geometry.
    #[arg(long)]
    exact: bool,
    /// Sample N uniform configurations: valid fraction and checks per second.
    #[arg(long)]
    sample: Option<usize>,
    /// Seed for --sample.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

pub fn run(a: Args) -> armplan::Result<()> {
    let setup = a.with.setup(&a.scene)?;
    let exact = if a.exact { Some(setup.exact()?) } else { None };
    let mut configs: Vec<(String, Vec<f64>)> = Vec::new();
    if let Some(s) = &a.q {
        let q = crate::parse_list(s, "--q")?;
        setup.robot.check_configuration(&q)?;
        configs.push(("q".into(), q));
    } else if let Some(query) = a.with.request_query(&setup)? {
        configs.push(("start".into(), query.start));
        configs.push(("goal".into(), query.goal));
    } else if !setup.scene.queries.is_empty() {
        let query = setup.scene.query(a.query.as_deref())?;
        configs.push(("start".into(), query.start.clone()));
        configs.push(("goal".into(), query.goal.clone()));
    }
    for (label, q) in &configs {
        setup.robot.check_configuration(q)?;
        println!("{label}: {}", verdict(&setup, exact.as_ref(), q)?);
    }
    if let Some(n) = a.sample {
        sample(&setup, n, a.seed);
    } else if configs.is_empty() {
        return Err(armplan::Error::InvalidArgument {
            what: "configuration".into(),
            value: a.scene.display().to_string(),
            reason: "the scene has no queries: give --q, --request or --sample".into(),
        });
    }
    Ok(())
}

fn verdict(setup: &Setup, exact: Option<&ExactChecker>, q: &[f64]) -> armplan::Result<String> {
    let out = setup.checker.limit_violations(q)?;
    if !out.is_empty() {
        let list: Vec<String> = out
            .iter()
            .map(|(j, v, lo, hi)| format!("{j} = {v} not in [{lo}, {hi}]"))
            .collect();
        return Ok(format!("outside joint limits ({})", list.join(", ")));
    }
    let contacts: Vec<Contact> = match exact {
        Some(e) => e.contacts(q)?,
        None => setup.checker.contacts(q)?,
    };
    if contacts.is_empty() {
        Ok("valid".into())
    } else {
        let list: Vec<String> = contacts.iter().map(|c| c.to_string()).collect();
        Ok(format!("in collision ({})", list.join(", ")))
    }
}

fn sample(setup: &Setup, n: usize, seed: u64) {
    use rand::SeedableRng;
    let space = JointSpace::of_robot(&setup.robot);
    let dim = space.dim().max(1);
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
    // Sample in chunks (memory stays bounded for any N); only checks are timed.
    let chunk = 4096;
    let mut qs = vec![0.0; chunk * dim];
    let (mut valid, mut done, mut secs) = (0usize, 0usize, 0.0f64);
    while done < n {
        let m = chunk.min(n - done);
        for q in qs.chunks_mut(dim).take(m) {
            space.sample(&mut rng, q);
        }
        let t = Instant::now();
        valid += qs
            .chunks(dim)
            .take(m)
            .filter(|q| setup.checker.is_valid(q))
            .count();
        secs += t.elapsed().as_secs_f64();
        done += m;
    }
    let secs = secs.max(1e-12);
    println!(
        "sampled: {valid}/{n} valid ({:.1}%), {:.0} checks per second ({:.0} ns per check)",
        100.0 * valid as f64 / n.max(1) as f64,
        n as f64 / secs,
        secs * 1e9 / n.max(1) as f64
    );
}
