//! The allowed-collision matrix: link pairs never checked against each other.
//!
//! Built from adjacency (a link and its nearest ancestor with geometry, so
//! links joined through frames without geometry count as adjacent, as in
//! MoveIt), an SRDF's `<disable_collisions link1=… link2=…/>` elements, a
//! MoveIt scene's `allowed_collision_matrix`, or sampling
//! (see [`crate::collision::CollisionChecker::sample_acm`]).

use crate::error::Result;
use crate::robot::{Robot, Srdf};

/// A symmetric boolean matrix over the robot's links.
#[derive(Debug, Clone, PartialEq)]
pub struct AllowedCollisionMatrix {
    n: usize,
    allowed: Vec<bool>,
}

impl AllowedCollisionMatrix {
    /// No pair allowed.
    pub fn none(n_links: usize) -> Self {
        AllowedCollisionMatrix {
            n: n_links,
            allowed: vec![false; n_links * n_links],
        }
    }

    /// Adjacent links allowed: each link with `has_geometry` and its nearest
    /// ancestor with geometry.
    pub fn adjacent(robot: &Robot, has_geometry: impl Fn(usize) -> bool) -> Self {
        let mut m = Self::none(robot.links().len());
        for l in 0..robot.links().len() {
            if !has_geometry(l) {
                continue;
            }
            let mut p = l;
            while let Some(j) = robot.links()[p].parent_joint {
                p = robot.joints()[j].parent;
                if has_geometry(p) {
                    m.allow(l, p);
                    break;
                }
            }
        }
        m
    }

    /// Number of links the matrix covers.
    pub fn len(&self) -> usize {
        self.n
    }

    /// `true` for a robot without links.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Allows the pair `(a, b)`.
    pub fn allow(&mut self, a: usize, b: usize) {
        self.allowed[a * self.n + b] = true;
        self.allowed[b * self.n + a] = true;
    }

    /// `true` when `(a, b)` is never checked (a link with itself always is).
    pub fn is_allowed(&self, a: usize, b: usize) -> bool {
        a == b || self.allowed[a * self.n + b]
    }

    /// Allows a pair by link names; returns `false` (and changes nothing) when
    /// either name is not a link of `robot`.
    pub fn allow_named(&mut self, robot: &Robot, a: &str, b: &str) -> bool {
        match (robot.link_index(a), robot.link_index(b)) {
            (Some(x), Some(y)) => {
                self.allow(x, y);
                true
            }
            _ => false,
        }
    }

    /// Allowed pairs `(a, b)` with `a < b`.
    pub fn pairs(&self) -> Vec<(usize, usize)> {
        let mut v = Vec::new();
        for a in 0..self.n {
            for b in a + 1..self.n {
                if self.allowed[a * self.n + b] {
                    v.push((a, b));
                }
            }
        }
        v
    }

    /// Adds the `disable_collisions` pairs of a parsed SRDF. Pairs naming
    /// links the robot lacks are skipped and returned (an SRDF may describe
    /// a larger robot).
    pub fn merge_srdf(&mut self, robot: &Robot, srdf: &Srdf) -> Vec<(String, String)> {
        let mut skipped = Vec::new();
        for p in &srdf.disabled {
            if !self.allow_named(robot, &p.link1, &p.link2) {
                skipped.push((p.link1.clone(), p.link2.clone()));
            }
        }
        skipped
    }

    /// [`Self::merge_srdf`] on SRDF text (parsed as XML; `file` names it in errors).
    pub fn merge_srdf_str(
        &mut self,
        robot: &Robot,
        text: &str,
        file: &str,
    ) -> Result<Vec<(String, String)>> {
        Ok(self.merge_srdf(robot, &Srdf::parse(text, file)?))
    }

    /// [`Self::merge_srdf`] on an SRDF file.
    pub fn merge_srdf_file(
        &mut self,
        robot: &Robot,
        path: &std::path::Path,
    ) -> Result<Vec<(String, String)>> {
        Ok(self.merge_srdf(robot, &Srdf::load(path)?))
    }
}
