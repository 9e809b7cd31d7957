//! What a planner searched, kept in the
//! [`Solution`](crate::planners::Solution) for visualization and analysis
//! (`armplan::viz` draws it).
//!
//! A planner moves its trees or roadmap into a [`SearchRecord`] when it
//! returns: nothing is copied or built at the end of `solve` (so the stop's
//! deadline is met as before), and the memory is freed when the solution is
//! dropped. [`SearchRecord::trace`] flattens it into one graph on demand.

use crate::graph::UnionFind;
use crate::planners::prm::Roadmap;
use crate::planners::rrt::tree::Tree;

/// Whether the graph is a set of trees or a roadmap.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SearchKind {
    /// Trees (RRT family): edges run parent → child; `groups` are tree indices.
    #[default]
    Trees,
    /// A roadmap (PRM family): undirected edges; `groups` are connected components.
    Roadmap,
}

/// The trees or roadmap of a search, as the planner built them.
#[derive(Debug, Clone)]
pub enum SearchGraph {
    /// RRT family: RRT-Connect's start tree, then its goal tree (parallel
    /// RRT-Connect: those of search 0, then search 1, …); RRT and RRT* have one.
    Trees(Vec<Tree>),
    /// PRM family: the roadmap (without the query's start and goal).
    Roadmap(Box<Roadmap>),
}

/// What a planner searched, and how its validity checks grew.
#[derive(Debug, Clone)]
pub struct SearchRecord {
    /// The trees or roadmap.
    pub graph: SearchGraph,
    /// `(time s, validity checks so far)` samples: at every cost improvement
    /// for RRT*, and the total at the end of the search for every planner.
    pub checks_over_time: Vec<(f64, u64)>,
}

impl SearchRecord {
    /// A record of `graph` with one final `(time s, validity checks)` sample.
    pub(crate) fn new(graph: SearchGraph, time_s: f64, checks: u64) -> SearchRecord {
        SearchRecord {
            graph,
            checks_over_time: vec![(time_s, checks)],
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        match &self.graph {
            SearchGraph::Trees(t) => t.iter().map(Tree::len).sum(),
            SearchGraph::Roadmap(r) => r.len(),
        }
    }

    /// `true` without nodes.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The search as one flat graph (allocates; for drawing and analysis).
    pub fn trace(&self) -> SearchTrace {
        match &self.graph {
            SearchGraph::Trees(t) => SearchTrace::from_trees(t),
            SearchGraph::Roadmap(r) => SearchTrace::from_roadmap(r),
        }
    }
}

/// The nodes and edges a planner explored, flattened into one graph.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SearchTrace {
    /// Trees or roadmap.
    pub kind: SearchKind,
    /// Coordinates per node (the robot's active joints).
    pub dof: usize,
    /// Node configurations, flat with stride `dof` (f32, as searched).
    pub nodes: Vec<f32>,
    /// Edges as node index pairs (trees: `[parent, child]`).
    pub edges: Vec<[u32; 2]>,
    /// Group of every node. Trees: the tree it belongs to — RRT-Connect's
    /// start tree is 0 and its goal tree 1; parallel RRT-Connect's search `i`
    /// has trees `2i` (start) and `2i + 1` (goal). Roadmaps: the connected
    /// component, numbered by first node (component 0 holds node 0).
    pub groups: Vec<u32>,
}

impl SearchTrace {
    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.groups.len()
    }

    /// `true` without nodes.
    pub fn is_empty(&self) -> bool {
        self.groups.is_empty()
    }

    /// Node `i` (panics when out of range).
    pub fn node(&self, i: usize) -> &[f32] {
        &self.nodes[i * self.dof..(i + 1) * self.dof]
    }

    /// Number of groups (trees or components): one more than the largest group.
    pub fn group_count(&self) -> usize {
        self.groups.iter().max().map_or(0, |&g| g as usize + 1)
    }

    /// Appends a flat tree as group `group`.
    fn push_tree(&mut self, nodes: &[f32], parents: &[u32], group: u32) {
        let base = self.len() as u32;
        self.nodes.extend_from_slice(nodes);
        for (i, &p) in parents.iter().enumerate() {
            if p != u32::MAX {
                self.edges.push([base + p, base + i as u32]);
            }
        }
        self.groups
            .extend(std::iter::repeat_n(group, parents.len()));
    }

    /// The trace of RRT-family trees, in group order.
    pub fn from_trees(trees: &[Tree]) -> SearchTrace {
        let mut s = SearchTrace {
            kind: SearchKind::Trees,
            dof: trees.first().map_or(0, |t| t.dof),
            ..SearchTrace::default()
        };
        for (g, t) in trees.iter().enumerate() {
            s.push_tree(t.configurations(), &t.parent, g as u32);
        }
        s
    }

    /// The trace of a roadmap: its nodes, live edges and components.
    pub fn from_roadmap(r: &Roadmap) -> SearchTrace {
        let n = r.len();
        let edges: Vec<[u32; 2]> = r.edges().into_iter().map(|(a, b, _)| [a, b]).collect();
        let mut uf = UnionFind::new(n);
        for &[a, b] in &edges {
            uf.union(a as usize, b as usize);
        }
        // Number components in order of their first node.
        let mut label = vec![u32::MAX; n];
        let mut next = 0u32;
        let groups = (0..n)
            .map(|i| {
                let root = uf.find(i).unwrap_or(i);
                if label[root] == u32::MAX {
                    label[root] = next;
                    next += 1;
                }
                label[root]
            })
            .collect();
        SearchTrace {
            kind: SearchKind::Roadmap,
            dof: r.dof(),
            nodes: r.nodes().to_vec(),
            edges,
            groups,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trees_become_parent_child_edges_with_offsets() {
        let mut a = Tree::new(&[0.0, 0.0]);
        a.push(&[1.0, 0.0], 0);
        a.push(&[1.0, 1.0], 1);
        let mut b = Tree::new(&[5.0, 5.0]);
        b.push(&[4.0, 5.0], 0);
        let r = SearchRecord::new(SearchGraph::Trees(vec![a, b]), 0.5, 9);
        assert_eq!(r.len(), 5);
        let s = r.trace();
        assert_eq!(s.len(), 5);
        assert_eq!(s.edges, vec![[0, 1], [1, 2], [3, 4]]);
        assert_eq!(s.groups, vec![0, 0, 0, 1, 1]);
        assert_eq!(s.group_count(), 2);
        assert_eq!(s.node(4), &[4.0, 5.0]);
        assert_eq!(r.checks_over_time, vec![(0.5, 9)]);
    }
}
