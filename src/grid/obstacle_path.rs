//! Whether two blocked cells are joined *through* blocked cells by a short
//! path: the test the Voronoi roadmap ([`super::VoronoiRoadmap`]) uses to
//! tell two cells of one stretch of wall from two sides of one obstacle
//! that bends round free space. A breadth-first search over 8-connected
//! blocked cells (Moore 1959), pruned by the Chebyshev bound `depth +
//! cheb(v, b) ≤ limit` (an A*-style bound with the exact heuristic of an
//! empty 8-connected grid).

use std::collections::VecDeque;

/// Chebyshev distance between two padded indices.
pub(crate) fn chebyshev(pw: usize, a: usize, b: usize) -> usize {
    (a % pw).abs_diff(b % pw).max((a / pw).abs_diff(b / pw))
}

/// Whether blocked padded indices `a` and `b` (of a `pw` × `ph` padded
/// passability array, 0 = blocked) are joined by an 8-connected path of
/// blocked cells of at most `limit` steps. `seen` is scratch of the
/// array's length, all `false` on entry and on return.
pub(crate) fn blocked_path_within(
    pass: &[u8],
    pw: usize,
    ph: usize,
    a: usize,
    b: usize,
    limit: usize,
    seen: &mut [bool],
) -> bool {
    let mut queue = VecDeque::from([(a, 0usize)]);
    let mut touched = vec![a];
    seen[a] = true;
    let mut found = false;
    'search: while let Some((u, depth)) = queue.pop_front() {
        let (x, y) = (u % pw, u / pw);
        for ny in y.saturating_sub(1)..=(y + 1).min(ph - 1) {
            for nx in x.saturating_sub(1)..=(x + 1).min(pw - 1) {
                let v = ny * pw + nx;
                if seen[v] || pass[v] != 0 {
                    continue;
                }
                if v == b {
                    found = true;
                    break 'search;
                }
                if depth + 1 + chebyshev(pw, v, b) > limit {
                    continue;
                }
                seen[v] = true;
                touched.push(v);
                queue.push_back((v, depth + 1));
            }
        }
    }
    for t in touched {
        seen[t] = false;
    }
    found
}
