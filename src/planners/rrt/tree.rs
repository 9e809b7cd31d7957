//! A tree of configurations in one flat `Vec<f32>` (stride = dof) with
//! parent indices: no allocation per node beyond amortized growth.

use crate::nn::{nearest_lanes, push_lanes, LaneBlock};

/// Flat tree.
#[derive(Debug, Clone)]
pub struct Tree {
    /// Node configurations, flat (read only: [`Tree::push`] keeps the lane
    /// copy in step).
    q: Vec<f32>,
    /// Parent of each node (`u32::MAX` for the root).
    pub parent: Vec<u32>,
    /// Coordinates per node.
    pub dof: usize,
    /// The same configurations in 8-lane blocks ([`LaneBlock`]) for the
    /// nearest-neighbour scan.
    lanes: Vec<LaneBlock>,
    /// Dynamic-domain radius of each node (`f32::INFINITY` until an
    /// extension from it fails; see [`crate::planners::DynamicDomain`]).
    pub radius: Vec<f32>,
}

impl Tree {
    /// A tree with one root.
    pub fn new(root: &[f32]) -> Tree {
        let mut lanes = Vec::new();
        push_lanes(&mut lanes, 0, root);
        Tree {
            q: root.to_vec(),
            parent: vec![u32::MAX],
            dof: root.len(),
            lanes,
            radius: vec![f32::INFINITY],
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.parent.len()
    }

    /// `true` without nodes (never, after `new`).
    pub fn is_empty(&self) -> bool {
        self.parent.is_empty()
    }

    /// Every node's configuration, flat (stride [`Tree::dof`]).
    #[inline]
    pub fn configurations(&self) -> &[f32] {
        &self.q
    }

    /// Node `i`.
    #[inline]
    pub fn node(&self, i: usize) -> &[f32] {
        &self.q[i * self.dof..(i + 1) * self.dof]
    }

    /// Adds a node; returns its index.
    #[inline]
    pub fn push(&mut self, q: &[f32], parent: usize) -> usize {
        push_lanes(&mut self.lanes, self.parent.len(), q);
        self.q.extend_from_slice(q);
        self.parent.push(parent as u32);
        self.radius.push(f32::INFINITY);
        self.parent.len() - 1
    }

    /// Adds another root (a forest: a goal tree with several goals); returns its index.
    pub fn push_root(&mut self, q: &[f32]) -> usize {
        push_lanes(&mut self.lanes, self.parent.len(), q);
        self.q.extend_from_slice(q);
        self.parent.push(u32::MAX);
        self.radius.push(f32::INFINITY);
        self.parent.len() - 1
    }

    /// The root above node `i`.
    pub fn root_of(&self, i: usize) -> usize {
        let mut k = i;
        while self.parent[k] != u32::MAX {
            k = self.parent[k] as usize;
        }
        k
    }

    /// Nearest node to `q` (the first of equal distances), eight nodes per
    /// step ([`nearest_lanes`]).
    #[inline]
    pub fn nearest(&self, weights: &[f32], q: &[f32]) -> usize {
        nearest_lanes(&self.lanes, self.dof, weights, q).unwrap_or(0)
    }

    /// The configurations from the root to node `i`.
    pub fn path_to(&self, i: usize) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        let mut k = i;
        loop {
            out.push(self.node(k).iter().map(|&v| v as f64).collect());
            let p = self.parent[k];
            if p == u32::MAX {
                break;
            }
            k = p as usize;
        }
        out.reverse();
        out
    }
}
