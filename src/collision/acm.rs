//! The allowed-collision matrix: link pairs never checked against each other.
//!
//! Built from adjacency (a link and its nearest ancestor with geometry, so
//! links joined through frames without geometry count as adjacent, as in
//! MoveIt), an SRDF's `<disable_collisions link1=… link2=…/>` elements, a
//! MoveIt scene's `allowed_collision_matrix`, or sampling
//! (see [`crate::collision::CollisionChecker::sample_acm`]).

use crate::error::{Error, Result};
use crate::robot::Robot;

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

    /// Adds an SRDF's `disable_collisions` pairs. Pairs naming links the robot
    /// lacks are skipped and returned (an SRDF may describe a larger robot).
    pub fn merge_srdf_str(
        &mut self,
        robot: &Robot,
        text: &str,
        file: &str,
    ) -> Result<Vec<(String, String)>> {
        if !text.contains("<robot") {
            return Err(Error::Format {
                file: file.into(),
                message: "not an SRDF: no <robot> element".into(),
            });
        }
        let mut skipped = Vec::new();
        let mut rest = text;
        while let Some(i) = rest.find("<disable_collisions") {
            rest = &rest[i + "<disable_collisions".len()..];
            let end = rest.find('>').ok_or_else(|| Error::Format {
                file: file.into(),
                message: "unterminated <disable_collisions> element".into(),
            })?;
            let tag = &rest[..end];
            let (a, b) = match (attribute(tag, "link1"), attribute(tag, "link2")) {
                (Some(a), Some(b)) => (a, b),
                _ => {
                    return Err(Error::Format {
                        file: file.into(),
                        message: format!("<disable_collisions{tag}> lacks link1 or link2"),
                    })
                }
            };
            if !self.allow_named(robot, a, b) {
                skipped.push((a.to_string(), b.to_string()));
            }
            rest = &rest[end..];
        }
        Ok(skipped)
    }

    /// [`Self::merge_srdf_str`] on a file.
    pub fn merge_srdf_file(
        &mut self,
        robot: &Robot,
        path: &std::path::Path,
    ) -> Result<Vec<(String, String)>> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        self.merge_srdf_str(robot, &text, &path.display().to_string())
    }
}

/// The value of `name="…"` (or `'…'`) inside a tag's attribute text.
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let mut rest = tag;
    while let Some(i) = rest.find(name) {
        let before_ok = i == 0 || rest.as_bytes()[i - 1].is_ascii_whitespace();
        let after = rest[i + name.len()..].trim_start();
        if before_ok {
            if let Some(after) = after.strip_prefix('=') {
                let after = after.trim_start();
                let quote = after.chars().next()?;
                if quote == '"' || quote == '\'' {
                    let body = &after[1..];
                    return body.find(quote).map(|e| &body[..e]);
                }
            }
        }
        rest = &rest[i + name.len()..];
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attributes() {
        let t = r#" link1="a_b" link2 = 'c' reason="Never" "#;
        assert_eq!(attribute(t, "link1"), Some("a_b"));
        assert_eq!(attribute(t, "link2"), Some("c"));
        assert_eq!(attribute(t, "link3"), None);
    }
}
