//! Graph search: known answers on textbook graphs and properties on random
//! graphs (every algorithm agrees with Dijkstra).

use armplan::graph::{
    astar, astar_indexed, bfs, bidirectional_dijkstra, dijkstra, dijkstra_all, dijkstra_indexed,
    weighted_astar, Graph, NamedGraph, UnionFind,
};
use armplan::Error;

/// The six-node example of Dijkstra's algorithm (Wikipedia, "Dijkstra's
/// algorithm"), nodes 1..=6 stored as 0..=5.
fn wikipedia() -> Graph {
    let mut g = Graph::undirected(6);
    for (a, b, c) in [
        (1, 2, 7.0),
        (1, 3, 9.0),
        (1, 6, 14.0),
        (2, 3, 10.0),
        (2, 4, 15.0),
        (3, 4, 11.0),
        (3, 6, 2.0),
        (4, 5, 6.0),
        (5, 6, 9.0),
    ] {
        g.add_edge(a - 1, b - 1, c).unwrap();
    }
    g
}

#[test]
fn dijkstra_textbook_distances_and_path() {
    let g = wikipedia();
    let t = g.dijkstra_all(0).unwrap();
    assert_eq!(t.dist, vec![0.0, 7.0, 9.0, 20.0, 20.0, 11.0]);
    assert_eq!(t.path_to(4), Some(vec![0, 2, 5, 4]));
    let r = g.dijkstra(0, 4).unwrap();
    assert_eq!(r.path, vec![0, 2, 5, 4]);
    assert_eq!(r.cost, 20.0);
    let b = g.bidirectional_dijkstra(0, 4).unwrap();
    assert_eq!(b.cost, 20.0);
    assert_eq!(g.path_cost(&b.path), Some(20.0));
}

fn romania() -> NamedGraph {
    NamedGraph::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/graphs/romania.toml"
    ))
    .unwrap()
}

#[test]
fn astar_romania_with_straight_line_heuristic() {
    // Russell & Norvig's A* example: Arad → Bucharest is 418 km through
    // Sibiu, Rimnicu Vilcea and Pitesti (not the 450 km via Fagaras).
    let g = romania();
    let r = g.astar("Arad", "Bucharest").unwrap();
    assert_eq!(
        g.path_names(&r.path),
        vec!["Arad", "Sibiu", "Rimnicu_Vilcea", "Pitesti", "Bucharest"]
    );
    assert_eq!(r.cost, 418.0);
    let d = g.dijkstra("Arad", "Bucharest").unwrap();
    assert_eq!(d.cost, 418.0);
    // The heuristic prunes: A* expands fewer nodes than Dijkstra.
    assert!(
        r.expansions < d.expansions,
        "{} vs {}",
        r.expansions,
        d.expansions
    );
    // Weighted A* with weight 2 goes greedy and takes Fagaras (450 ≤ 2·418).
    let (a, b) = (g.node("Arad").unwrap(), g.node("Bucharest").unwrap());
    let h = g.heuristic_to(b);
    let w = g.graph.weighted_astar(a, b, |u| h[u], 2.0).unwrap();
    assert_eq!(w.cost, 450.0);
    assert!(w.cost <= 2.0 * 418.0);
}

#[test]
fn example_file_answer_and_bfs() {
    let g = NamedGraph::from_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/graphs/example.toml"
    ))
    .unwrap();
    for r in [g.dijkstra("A", "Z").unwrap(), g.astar("A", "Z").unwrap()] {
        assert_eq!(g.path_names(&r.path), vec!["A", "C", "B", "D", "Z"]);
        assert_eq!(r.cost, 14.0);
    }
    // Fewest edges: three (A-B-D-Z, A-C-D-Z and A-C-E-Z all have three);
    // BFS returns one of them, and its cost is that path's weight.
    let b = g.bfs("A", "Z").unwrap();
    assert_eq!(b.path.len(), 4);
    assert_eq!(g.graph.path_cost(&b.path), Some(b.cost));
}

#[test]
fn directed_edges_are_one_way() {
    let mut g = Graph::directed(3);
    g.add_edge(0, 1, 1.0).unwrap();
    g.add_edge(1, 2, 1.0).unwrap();
    assert_eq!(g.dijkstra(0, 2).unwrap().cost, 2.0);
    assert!(matches!(g.dijkstra(2, 0), Err(Error::NoPath { .. })));
    assert!(matches!(
        g.bidirectional_dijkstra(2, 0),
        Err(Error::NoPath { .. })
    ));
    assert!(matches!(g.bfs(2, 0), Err(Error::NoPath { .. })));
    assert_eq!(g.bidirectional_dijkstra(0, 2).unwrap().path, vec![0, 1, 2]);
}

#[test]
fn bad_graph_arguments_are_errors() {
    let mut g = Graph::undirected(2);
    assert!(matches!(
        g.add_edge(0, 5, 1.0),
        Err(Error::IndexOutOfRange { index: 5, .. })
    ));
    assert!(matches!(
        g.add_edge(0, 1, -1.0),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        g.add_edge(0, 1, f64::NAN),
        Err(Error::InvalidArgument { .. })
    ));
    assert!(matches!(
        g.dijkstra(0, 9),
        Err(Error::IndexOutOfRange { index: 9, .. })
    ));
    assert!(matches!(
        g.weighted_astar(0, 1, |_| 0.0, 0.5),
        Err(Error::InvalidArgument { .. })
    ));
    let named = romania();
    assert!(matches!(
        named.dijkstra("Arad", "Paris"),
        Err(Error::UnknownNode { .. })
    ));
    for bad in [
        "[[edges]]\nfrom = \"A\"\n",                                   // no `to`
        "[[edges]]\nfrom = \"A\"\nto = \"B\"\ncost = -2.0\n",          // negative
        "[[edges]]\nfrom = \"A\"\nto = \"B\"\n[heuristic]\nQ = 1.0\n", // unknown node
        "directed = maybe\n",
    ] {
        assert!(
            matches!(
                NamedGraph::from_toml_str(bad, "<t>"),
                Err(Error::Format { .. })
            ),
            "{bad}"
        );
    }
    let j =
        NamedGraph::from_json_str(r#"{"edges":[{"from":"A","to":"B","cost":3}]}"#, "<j>").unwrap();
    assert_eq!(j.dijkstra("A", "B").unwrap().cost, 3.0);
}

#[test]
fn closure_searches_known_answers() {
    // Integer line with steps +1 (cost 1) and +3 (cost 2).
    let succ = |n: i32| [(n + 1, 1.0), (n + 3, 2.0)];
    let h = |n: i32| (10 - n).max(0) as f64 * 2.0 / 3.0;
    let a = astar(0, succ, h, |n| n == 10).unwrap();
    let d = dijkstra(
        0,
        |n: i32| if n <= 12 { succ(n).to_vec() } else { vec![] },
        |n| n == 10,
    )
    .unwrap();
    assert_eq!(a.cost, 7.0); // 3+3+3+1
    assert_eq!(d.cost, 7.0);
    assert!(a.expansions <= d.expansions);
    let w = weighted_astar(0, succ, h, 3.0, |n| n == 10).unwrap();
    assert!(w.cost >= 7.0 && w.cost <= 21.0);
    let b = bfs(0, |n: i32| [n + 1, n + 3], |n| n == 10).unwrap();
    assert_eq!(b.cost, 4.0);
    let all = dijkstra_all(0, |n: i32| if n < 9 { succ(n).to_vec() } else { vec![] });
    assert_eq!(all.dist[&9], 6.0);
    assert_eq!(all.path_to(9), Some(vec![0, 3, 6, 9]));
}

/// A small deterministic PRNG for the property tests.
struct SplitMix(u64);
impl SplitMix {
    fn next(&mut self) -> u64 {
        // splitmix64: advance the state, mix it.
        self.0 = self.0.wrapping_add(armplan::util::mix::GOLDEN_GAMMA);
        armplan::util::mix64(self.0)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

#[test]
fn random_graphs_all_algorithms_agree_with_dijkstra() {
    let mut rng = SplitMix(7);
    for trial in 0..200 {
        let n = 2 + rng.below(40) as usize;
        let directed = trial % 2 == 0;
        let mut g = Graph::with_nodes(n, directed);
        // Points in the plane; edge cost ≥ Euclidean distance so that the
        // Euclidean heuristic is admissible and consistent.
        let pts: Vec<(f64, f64)> = (0..n)
            .map(|_| (rng.below(100) as f64, rng.below(100) as f64))
            .collect();
        let dist = |a: usize, b: usize| {
            ((pts[a].0 - pts[b].0).powi(2) + (pts[a].1 - pts[b].1).powi(2)).sqrt()
        };
        for _ in 0..(n * 3) {
            let (a, b) = (rng.below(n as u64) as usize, rng.below(n as u64) as usize);
            g.add_edge(a, b, dist(a, b) * (1.0 + rng.below(100) as f64 / 100.0))
                .unwrap();
        }
        let (s, t) = (rng.below(n as u64) as usize, rng.below(n as u64) as usize);
        let tree = g.dijkstra_all(s).unwrap();
        let idx = dijkstra_indexed(n, s, |u| g.successors(u).to_vec());
        assert_eq!(tree.dist, idx.dist);
        let want = tree.dist[t];
        let results = [
            g.dijkstra(s, t),
            g.astar(s, t, |u| dist(u, t)),
            g.bidirectional_dijkstra(s, t),
            astar_indexed(
                n,
                s,
                |u| g.successors(u).to_vec(),
                |u| dist(u, t),
                |u| u == t,
            )
            .ok_or(Error::NoPath {
                from: String::new(),
                to: String::new(),
            }),
            bidirectional_dijkstra(
                s,
                t,
                |u| g.successors(u).to_vec(),
                |u| g.predecessors(u).to_vec(),
            )
            .ok_or(Error::NoPath {
                from: String::new(),
                to: String::new(),
            }),
        ];
        for (k, r) in results.into_iter().enumerate() {
            match r {
                Ok(r) => {
                    assert!(
                        (r.cost - want).abs() < 1e-9,
                        "trial {trial} algo {k}: {} vs {want}",
                        r.cost
                    );
                    assert_eq!(r.path[0], s);
                    assert_eq!(*r.path.last().unwrap(), t);
                    let pc = g.path_cost(&r.path).unwrap();
                    assert!(
                        (pc - want).abs() < 1e-9,
                        "trial {trial} algo {k}: path cost {pc}"
                    );
                }
                Err(Error::NoPath { .. }) => assert!(want.is_infinite(), "trial {trial} algo {k}"),
                Err(e) => panic!("{e}"),
            }
        }
        // Weighted A* stays within its factor.
        if want.is_finite() {
            let w = g.weighted_astar(s, t, |u| dist(u, t), 1.5).unwrap();
            assert!(w.cost <= 1.5 * want + 1e-9 && w.cost >= want - 1e-9);
        }
    }
}

#[test]
fn union_find_matches_graph_reachability() {
    let mut rng = SplitMix(99);
    for _ in 0..50 {
        let n = 1 + rng.below(60) as usize;
        let mut g = Graph::undirected(n);
        let mut uf = UnionFind::new(n);
        for _ in 0..rng.below(2 * n as u64) {
            let (a, b) = (rng.below(n as u64) as usize, rng.below(n as u64) as usize);
            g.add_edge(a, b, 1.0).unwrap();
            uf.union(a, b);
        }
        let mut comps = 0;
        let mut seen = vec![false; n];
        for s in 0..n {
            let t = g.dijkstra_all(s).unwrap();
            if !seen[s] {
                comps += 1;
                for (v, d) in t.dist.iter().enumerate() {
                    if d.is_finite() {
                        seen[v] = true;
                    }
                }
            }
            for v in 0..n {
                assert_eq!(uf.connected(s, v), t.dist[v].is_finite());
            }
        }
        assert_eq!(uf.components(), comps);
    }
    let mut uf = UnionFind::new(2);
    assert_eq!(uf.find(5), None);
    assert!(!uf.union(0, 7));
    let c = uf.push();
    assert!(uf.union(c, 0) && uf.components() == 2 && uf.len() == 3);
}
