//! Min-heap entries shared by the graph searches.

use std::cmp::Ordering;

/// A heap entry ordered so that `BinaryHeap` pops the smallest `f` first and,
/// among equal `f`, the largest `g` (deeper nodes first: fewer expansions).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Entry {
    pub f: f64,
    pub g: f64,
    pub node: usize,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f)
            .then_with(|| self.g.total_cmp(&o.g))
            .then_with(|| o.node.cmp(&self.node))
    }
}
