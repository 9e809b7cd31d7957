//! Querying a roadmap: start and goal joined to their nearest nodes, A*
//! over the roadmap, and (lazy roadmaps) the path's edges checked on use.

use std::collections::HashMap;

use crate::collision::CollisionChecker;
use crate::error::{Error, Result};
use crate::graph::astar_indexed;
use crate::nn::distance2;
use crate::planners::{Stop, Termination};

use super::{EdgeState, Roadmap};

/// Edge checks already done from a query's start and goal, kept across the
/// growth rounds of one `solve`.
#[derive(Debug, Default)]
pub(crate) struct QueryCache {
    checked: [HashMap<u32, bool>; 2],
}

/// How a query ended.
#[derive(Debug)]
pub(crate) enum QueryOutcome {
    /// A path (f64, endpoints exactly the query's).
    Found(Vec<Vec<f64>>),
    /// Start and goal are not connected (yet).
    NotConnected,
    /// The stop fired.
    Stopped(Termination),
}

impl Roadmap {
    fn check_config(&self, which: &'static str, q: &[f64]) -> Result<Vec<f32>> {
        if q.len() != self.dof {
            return Err(Error::WrongJointCount {
                expected: self.dof,
                got: q.len(),
            });
        }
        if let Some((i, v)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::InvalidArgument {
                what: format!("roadmap query {which}"),
                value: v.to_string(),
                reason: format!("joint {i} is not finite"),
            });
        }
        Ok(q.iter().map(|&v| v as f32).collect())
    }

    /// Shortest roadmap path from `start` to `goal` (f64, endpoints exactly
    /// as given), `None` when they do not connect. Start and goal are joined
    /// to their `k` nearest nodes by checked edges, the roadmap itself is not
    /// changed by an eager query. On a lazy roadmap the edges the search
    /// uses are checked and the invalid ones removed for good (`&mut self`).
    pub fn query(
        &mut self,
        checker: &CollisionChecker,
        start: &[f64],
        goal: &[f64],
    ) -> Result<Option<Vec<Vec<f64>>>> {
        let s = self.check_config("start", start)?;
        let g = self.check_config("goal", goal)?;
        let mut scratch = checker.scratch();
        for (which, q) in [("start", &s), ("goal", &g)] {
            if !checker.is_valid32(q, &mut scratch) {
                return Err(Error::InvalidArgument {
                    what: format!("roadmap query {which}"),
                    value: format!("{q:?}"),
                    reason: "in collision or outside the joint limits".into(),
                });
            }
        }
        let mut cache = QueryCache::default();
        match self.query_cached(checker, start, goal, &mut cache, &Stop::never()) {
            QueryOutcome::Found(p) => Ok(Some(p)),
            _ => Ok(None),
        }
    }

    /// The query of [`Roadmap::query`] without input checks, reusing `cache`.
    pub(crate) fn query_cached(
        &mut self,
        checker: &CollisionChecker,
        start: &[f64],
        goal: &[f64],
        cache: &mut QueryCache,
        stop: &Stop,
    ) -> QueryOutcome {
        let dof = self.dof;
        let s32: Vec<f32> = start.iter().map(|&v| v as f32).collect();
        let g32: Vec<f32> = goal.iter().map(|&v| v as f32).collect();
        if s32 == g32 {
            return QueryOutcome::Found(vec![start.to_vec(), goal.to_vec()]);
        }
        let n = self.len();
        if n == 0 {
            return QueryOutcome::NotConnected;
        }
        let k = self.connection.k(n, dof).min(n);
        let mut scratch = checker.scratch();
        let mut tmp = vec![0.0f32; dof];
        // Links start → node and goal → node: (node, length); eager ones checked now.
        let mut links: [Vec<(u32, f32)>; 2] = [Vec::new(), Vec::new()];
        for (w, q) in [&s32, &g32].into_iter().enumerate() {
            for (d2, o) in self.tree.knn(q, k) {
                let ok = match cache.checked[w].get(&o) {
                    Some(&ok) => ok,
                    None if self.lazy => true,
                    None => {
                        if stop.reason(self.attempts).is_some() {
                            return QueryOutcome::Stopped(
                                stop.reason(self.attempts).unwrap_or(Termination::Timeout),
                            );
                        }
                        let ok = checker.is_motion_valid32(
                            q,
                            self.node(o as usize),
                            &mut scratch,
                            &mut tmp,
                        );
                        cache.checked[w].insert(o, ok);
                        ok
                    }
                };
                if ok {
                    links[w].push((o, d2.sqrt()));
                }
            }
        }
        let direct = distance2(&s32, &g32, self.space.weights()).sqrt();
        loop {
            // Union-find (over unchecked edges too: a superset) rules out
            // searches that cannot succeed.
            let uf = &mut self.uf;
            let roots: Vec<usize> = links[1]
                .iter()
                .filter_map(|&(o, _)| uf.find(o as usize))
                .collect();
            let connected = links[0]
                .iter()
                .filter_map(|&(o, _)| uf.find(o as usize))
                .any(|r| roots.contains(&r));
            if !connected {
                return QueryOutcome::NotConnected;
            }
            let (sv, gv) = (n, n + 1);
            let goal_links: HashMap<u32, f32> = links[1].iter().copied().collect();
            let this = &*self;
            let mut aborted = None;
            // The shared A* of `crate::graph`; a stop is seen through the
            // goal test (polled every 256 expansions), its "path" discarded.
            let mut polls = 0u32;
            let found = astar_indexed(
                n + 2,
                sv,
                |u| {
                    let mut out: Vec<(usize, f64)> = Vec::new();
                    if u == sv {
                        out.extend(links[0].iter().map(|&(o, l)| (o as usize, l as f64)));
                    } else if u < n {
                        for (e, o) in this.incident(u) {
                            out.push((o as usize, this.edges[e as usize].len as f64));
                        }
                        if let Some(&l) = goal_links.get(&(u as u32)) {
                            out.push((gv, l as f64));
                        }
                    }
                    out
                },
                |v| {
                    if v == gv {
                        0.0
                    } else if v == sv {
                        direct as f64
                    } else {
                        distance2(this.node(v), &g32, this.space.weights()).sqrt() as f64
                    }
                },
                |u| {
                    polls += 1;
                    if polls.is_multiple_of(256) {
                        aborted = stop.reason(this.attempts);
                    }
                    u == gv || aborted.is_some()
                },
            )
            .map(|r| r.path);
            if let Some(t) = aborted {
                return QueryOutcome::Stopped(t);
            }
            let Some(path) = found else {
                return QueryOutcome::NotConnected;
            };
            if self.lazy {
                // Check the path's unchecked edges in order; drop the first
                // invalid one and search again.
                let mut invalid = false;
                for w in path.windows(2) {
                    if let Some(t) = stop.reason(self.attempts) {
                        return QueryOutcome::Stopped(t);
                    }
                    let (u, v) = (w[0], w[1]);
                    if u == sv || v == gv {
                        let (side, o, q) = if u == sv { (0, v, &s32) } else { (1, u, &g32) };
                        if cache.checked[side].contains_key(&(o as u32)) {
                            continue;
                        }
                        let ok = checker.is_motion_valid32(q, self.node(o), &mut scratch, &mut tmp);
                        cache.checked[side].insert(o as u32, ok);
                        if !ok {
                            links[side].retain(|&(x, _)| x as usize != o);
                            invalid = true;
                            break;
                        }
                        continue;
                    }
                    let id = self
                        .incident(u)
                        .find(|&(_, o)| o as usize == v)
                        .map(|(e, _)| e);
                    let Some(id) = id else { continue };
                    if self.edges[id as usize].state == EdgeState::Unchecked {
                        let (a, b) = (u.min(v), u.max(v));
                        let ok = checker.is_motion_valid32(
                            &self.nodes[a * dof..(a + 1) * dof],
                            &self.nodes[b * dof..(b + 1) * dof],
                            &mut scratch,
                            &mut tmp,
                        );
                        if ok {
                            self.edges[id as usize].state = EdgeState::Valid;
                        } else {
                            self.remove_edge(id);
                            invalid = true;
                            break;
                        }
                    }
                }
                if invalid {
                    continue;
                }
            }
            let mut out = Vec::with_capacity(path.len());
            for &v in &path {
                if v == sv {
                    out.push(start.to_vec());
                } else if v == gv {
                    out.push(goal.to_vec());
                } else {
                    out.push(self.node(v).iter().map(|&x| x as f64).collect());
                }
            }
            return QueryOutcome::Found(out);
        }
    }
}
