//! What the local, sensor-based and real-time grid planners share: their
//! settings ([`LocalSettings`]), their answer ([`LocalRun`]) and how a run
//! ends ([`Outcome`]).
//!
//! Unlike the searches, these planners move a robot cell by cell and may
//! stop short of the goal by their own rule: a potential field at a local
//! minimum, a Bug algorithm that proves the goal unreachable. That is an
//! answer, not an error: [`Outcome`] says which, and [`LocalRun::path`] is
//! the walk so far. [`super::GridAlgorithm::run`] turns a run that did not
//! reach the goal into [`crate::Error::NotReached`].

use super::{Cell, GridPath};
use crate::{Error, Result};

/// How a local planner's run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// At the goal.
    Reached,
    /// A potential field's local minimum: no neighbour is lower.
    Stuck {
        /// The cell of the minimum.
        at: Cell,
    },
    /// The planner's own termination rule proved the goal unreachable
    /// (Bug1 at its leave point, Bug2 and DistBug back at the hit point),
    /// or, for the wandering standpoint, a repeated state (it would loop).
    Unreachable {
        /// Where the robot stopped.
        at: Cell,
    },
    /// The step limit ([`LocalSettings::max_steps`]) ran out first.
    StepLimit {
        /// Where the robot stopped.
        at: Cell,
    },
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::Reached => write!(f, "reached"),
            Outcome::Stuck { at } => write!(f, "stuck (local minimum at {},{})", at.0, at.1),
            Outcome::Unreachable { .. } => write!(f, "unreachable"),
            Outcome::StepLimit { at } => {
                write!(f, "step limit (stopped at {},{})", at.0, at.1)
            }
        }
    }
}

/// What a potential-field descent does at a local minimum
/// ([`super::potential_descent`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Escape {
    /// Stop there and report it ([`Outcome::Stuck`]): the plain field.
    #[default]
    None,
    /// A random walk of `steps` legal moves from the minimum (seeded by
    /// `seed`), then descend again; at most `tries` walks in a run (the
    /// escape of Barraquand & Latombe's randomized path planner, IJRR
    /// 10(6), 1991). Still [`Outcome::Stuck`] when the tries run out.
    RandomWalk {
        /// Moves per walk.
        steps: usize,
        /// Walks per run.
        tries: usize,
        /// Seed of the walks.
        seed: u64,
    },
    /// Finish on the navigation function (the wavefront,
    /// [`super::NavigationFunction`]), whose only minimum is the goal:
    /// reaches the goal whenever it is reachable.
    Navigation,
}

/// One trial of a real-time search.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Length of the walk from start to goal, in cells.
    pub length: f64,
    /// Moves made.
    pub steps: usize,
    /// States expanded by its lookahead searches.
    pub expansions: usize,
    /// The walk, every cell from the start (one more than `steps`).
    pub cells: Vec<Cell>,
}

/// The answer of a local planner.
#[derive(Debug, Clone, PartialEq)]
pub struct LocalRun {
    /// How it ended.
    pub outcome: Outcome,
    /// The walk, every cell from the start (the last trial's, for the
    /// real-time searches), with its length.
    pub path: GridPath,
    /// Bug family: where the robot met an obstacle and began to follow it.
    pub hits: Vec<Cell>,
    /// Bug family: where it left the boundary toward the goal.
    pub leaves: Vec<Cell>,
    /// Real-time searches: one entry per trial.
    pub trials: Vec<Trial>,
    /// Potential field with an [`Escape`]: the local minima it escaped from.
    pub escapes: Vec<Cell>,
}

impl LocalRun {
    pub(crate) fn walk(outcome: Outcome, cells: Vec<Cell>, expansions: usize) -> Self {
        LocalRun {
            outcome,
            path: GridPath {
                length: super::polyline_length(&cells),
                cells,
                expansions,
            },
            hits: Vec::new(),
            leaves: Vec::new(),
            trials: Vec::new(),
            escapes: Vec::new(),
        }
    }
}

/// Settings of the local planners (the grid's moves come from
/// [`super::GridSettings`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalSettings {
    /// Potential field: attractive gain ζ (default 1).
    pub attractive_gain: f64,
    /// Potential field: distance d* (cells) beyond which the attraction is
    /// conic instead of quadratic (default 5).
    pub conic_distance: f64,
    /// Potential field: repulsive gain η (default 20).
    pub repulsive_gain: f64,
    /// Potential field: influence distance Q* (cells) of the repulsion
    /// (default 3).
    pub influence: f64,
    /// Range sensor: range in cells (default 5).
    pub sensor_range: f64,
    /// Range sensor: angle between rays, in degrees (default 5).
    pub sensor_resolution_deg: f64,
    /// Real-time search: states expanded per lookahead search (default 1).
    pub lookahead: usize,
    /// Real-time search: trials from the start, learning kept (default 1).
    pub trials: usize,
    /// Largest number of moves in one run or trial (default: 0, meaning
    /// 16 × the number of cells, at least 10 000).
    pub max_steps: usize,
    /// Potential field: what to do at a local minimum (default: report it).
    pub escape: Escape,
    /// Real-time search: `None` (default) when the map is known; `Some(r)`
    /// when the robot sees only cells within `r` cells (≥ 1.5) of where it
    /// has been and assumes the rest free ([`super::lrta_star`]).
    pub reveal: Option<f64>,
}

impl Default for LocalSettings {
    fn default() -> Self {
        LocalSettings {
            attractive_gain: 1.0,
            conic_distance: 5.0,
            repulsive_gain: 20.0,
            influence: 3.0,
            sensor_range: 5.0,
            sensor_resolution_deg: 5.0,
            lookahead: 1,
            trials: 1,
            max_steps: 0,
            escape: Escape::None,
            reveal: None,
        }
    }
}

impl LocalSettings {
    /// The range sensor these settings describe.
    pub fn sensor(&self) -> super::sensor::RangeSensor {
        super::sensor::RangeSensor {
            range: self.sensor_range,
            resolution_deg: self.sensor_resolution_deg,
        }
    }

    /// Checks every field: [`Error::InvalidArgument`] naming it.
    pub fn validate(&self) -> Result<()> {
        let bad = |what: &str, v: f64, reason: &str| Error::InvalidArgument {
            what: what.into(),
            value: v.to_string(),
            reason: reason.into(),
        };
        for (what, v) in [
            ("attractive gain", self.attractive_gain),
            ("conic distance", self.conic_distance),
            ("sensor range", self.sensor_range),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(what, v, "must be a positive number"));
            }
        }
        for (what, v) in [
            ("repulsive gain", self.repulsive_gain),
            ("influence distance", self.influence),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(what, v, "must be a finite number ≥ 0"));
            }
        }
        let r = self.sensor_resolution_deg;
        if !(r.is_finite() && r > 0.0 && r <= 90.0) {
            return Err(bad("sensor resolution", r, "must be in (0, 90] degrees"));
        }
        if let Some(r) = self.reveal {
            if !(r.is_finite() && r >= 1.5) {
                return Err(bad(
                    "sensing radius",
                    r,
                    "must be at least 1.5 cells (every neighbour seen before a move)",
                ));
            }
        }
        if let Escape::RandomWalk { steps: 0, .. } = self.escape {
            return Err(Error::InvalidArgument {
                what: "random-walk escape steps".into(),
                value: "0".into(),
                reason: "a walk needs at least one move".into(),
            });
        }
        if self.lookahead == 0 {
            return Err(bad("lookahead", 0.0, "must be at least 1"));
        }
        if self.trials == 0 {
            return Err(bad("trials", 0.0, "must be at least 1"));
        }
        Ok(())
    }

    /// The step limit for a grid of `cells` cells.
    pub(crate) fn step_limit(&self, cells: usize) -> usize {
        if self.max_steps > 0 {
            self.max_steps
        } else {
            cells.saturating_mul(16).max(10_000)
        }
    }
}
