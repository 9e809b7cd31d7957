//! `armplan graph GRAPH.toml --from A --to Z [--algo dijkstra|astar|bfs|bidirectional]`.
//!
//! Prints `path: A C B D Z`, `cost: 14` and `expansions: N`, one per line.
//! Costs print without a trailing `.0` when integral, else as the shortest
//! float that round-trips.

use std::path::PathBuf;

use armplan::graph::NamedGraph;
use armplan::Result;

/// The searches `--algo` selects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Algo {
    /// Dijkstra.
    Dijkstra,
    /// A* with the file's heuristic (or node coordinates).
    Astar,
    /// Breadth-first (fewest edges); the cost is that path's weight.
    Bfs,
    /// Bidirectional Dijkstra.
    Bidirectional,
}

/// Arguments of `armplan graph`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The graph file (TOML, or JSON by extension).
    graph: PathBuf,
    /// Start node.
    #[arg(long)]
    from: String,
    /// Goal node.
    #[arg(long)]
    to: String,
    /// Search.
    #[arg(long, value_enum, default_value = "dijkstra")]
    algo: Algo,
}

pub fn run(a: Args) -> Result<()> {
    let g = NamedGraph::from_file(&a.graph)?;
    let r = match a.algo {
        Algo::Dijkstra => g.dijkstra(&a.from, &a.to)?,
        Algo::Astar => g.astar(&a.from, &a.to)?,
        Algo::Bfs => g.bfs(&a.from, &a.to)?,
        Algo::Bidirectional => g.bidirectional_dijkstra(&a.from, &a.to)?,
    };
    println!("path: {}", g.path_names(&r.path).join(" "));
    println!("cost: {}", r.cost);
    println!("expansions: {}", r.expansions);
    Ok(())
}
