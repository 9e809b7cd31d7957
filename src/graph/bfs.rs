//! Breadth-first search (E. F. Moore, "The shortest path through a maze",
//! 1959): the path with the fewest edges.

use std::collections::{HashMap, VecDeque};
use std::hash::Hash;

use super::SearchResult;

/// Fewest-edges path from `start` to the first node where `is_goal` holds;
/// `cost` is the number of edges. `None` when unreachable.
///
/// ```
/// use armplan::graph::bfs;
///
/// let r = bfs(1u32, |n| [n * 2, n + 1], |n| n == 10).unwrap();
/// assert_eq!(r.path, vec![1, 2, 4, 5, 10]);
/// assert_eq!(r.cost, 4.0);
/// ```
pub fn bfs<N, FS, IS, FG>(start: N, mut successors: FS, mut is_goal: FG) -> Option<SearchResult<N>>
where
    N: Copy + Eq + Hash,
    FS: FnMut(N) -> IS,
    IS: IntoIterator<Item = N>,
    FG: FnMut(N) -> bool,
{
    let mut parent: HashMap<N, Option<N>> = HashMap::from([(start, None)]);
    let mut queue = VecDeque::from([start]);
    let mut expansions = 0;
    while let Some(n) = queue.pop_front() {
        if is_goal(n) {
            let mut path = vec![n];
            let mut k = n;
            while let Some(Some(p)) = parent.get(&k) {
                path.push(*p);
                k = *p;
            }
            path.reverse();
            let cost = (path.len() - 1) as f64;
            return Some(SearchResult {
                path,
                cost,
                expansions,
            });
        }
        expansions += 1;
        for m in successors(n) {
            if let std::collections::hash_map::Entry::Vacant(e) = parent.entry(m) {
                e.insert(Some(n));
                queue.push_back(m);
            }
        }
    }
    None
}
