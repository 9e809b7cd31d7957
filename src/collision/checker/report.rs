//! The complete (no early exit) forms for reports and set-up: every
//! contact, every sphere's position, colliding link pairs, pair statistics.

use super::{always_count, CheckScratch, CollisionChecker, Contact};
use crate::collision::kernels::Real;
use crate::error::Result;

impl CollisionChecker {
    pub(super) fn link_pair_hits(&self, s: &CheckScratch, a: usize, b: usize) -> bool {
        let m = &self.m.spheres;
        let (ra, rb) = (m.ranges[a].clone(), m.ranges[b].clone());
        let (bx, by, bz, br) = (
            &s.wx[rb.clone()],
            &s.wy[rb.clone()],
            &s.wz[rb.clone()],
            &m.r[rb],
        );
        let (ax, ay, az, ar) = (
            &s.wx[ra.clone()],
            &s.wy[ra.clone()],
            &s.wz[ra.clone()],
            &m.r[ra],
        );
        for i in 0..ax.len() {
            let (x, y, z, r) = (ax[i], ay[i], az[i], ar[i]);
            let mut hit = false;
            for j in 0..bx.len() {
                let (dx, dy, dz) = (bx[j] - x, by[j] - y, bz[j] - z);
                let rr = br[j] + r;
                hit |= f32::dot3([dx, dy, dz], [dx, dy, dz]) <= rr * rr;
            }
            if hit {
                return true;
            }
        }
        false
    }

    /// Joints of `q` outside their limits: `(joint, value, lower, upper)`.
    pub fn limit_violations(&self, q: &[f64]) -> Result<Vec<(String, f64, f64, f64)>> {
        self.m.robot.check_configuration(q)?;
        Ok(self
            .m
            .robot
            .active_joints()
            .enumerate()
            .filter(|(i, _)| {
                self.m.bounded[*i] && !(q[*i] >= self.m.lower[*i] && q[*i] <= self.m.upper[*i])
            })
            .map(|(i, j)| (j.name.clone(), q[i], self.m.lower[i], self.m.upper[i]))
            .collect())
    }

    /// Every contact at `q` (all colliding link–obstacle and link–link pairs,
    /// sorted), ignoring joint limits. The slow, complete form for reports.
    pub fn contacts(&self, q: &[f64]) -> Result<Vec<Contact>> {
        let s = self.placed_at(q)?;
        let m = &self.m.spheres;
        let links = self.m.robot.links();
        let mut out = std::collections::BTreeSet::new();
        for &l in &self.m.env_links {
            for i in m.ranges[l].clone() {
                for o in self.m.world.all_hits([s.wx[i], s.wy[i], s.wz[i]], m.r[i]) {
                    out.insert(Contact::World {
                        link: links[l].name.clone(),
                        obstacle: self.m.world.obstacles()[o].name.clone(),
                    });
                }
            }
        }
        for &(a, b) in self.all_pairs() {
            if self.link_pair_hits(&s, a, b) {
                out.insert(Contact::SelfCollision {
                    a: links[a].name.clone(),
                    b: links[b].name.clone(),
                });
            }
        }
        Ok(out.into_iter().collect())
    }

    /// A scratch holding every sphere and link bound placed at `q` (checked
    /// for length and finiteness; limits ignored).
    fn placed_at(&self, q: &[f64]) -> Result<CheckScratch> {
        self.m.robot.check_configuration(q)?;
        let mut s = self.scratch();
        let q32: Vec<f32> = q.iter().map(|&v| v as f32).collect();
        self.m.robot.fk32(&q32, &mut s.frames);
        self.place_all_spheres(&mut s);
        Ok(s)
    }

    /// World positions of every sphere and link bound from `s.frames`
    /// (no collision test, no early exit).
    pub(super) fn place_all_spheres(&self, s: &mut CheckScratch) {
        let m = &self.m.spheres;
        for &l in &self.m.env_links {
            let t = s.frames[l];
            s.bounds[l] = self.link_bound(&t, l);
            for i in m.ranges[l].clone() {
                let p = t.transform_point([m.x[i], m.y[i], m.z[i]]);
                s.wx[i] = p[0];
                s.wy[i] = p[1];
                s.wz[i] = p[2];
            }
        }
    }

    /// World positions of every sphere at `q` (centre, radius), for drawing and tests.
    pub fn world_spheres(&self, q: &[f64]) -> Result<Vec<(usize, [f32; 3], f32)>> {
        let s = self.placed_at(q)?;
        let m = &self.m.spheres;
        Ok((0..m.len())
            .map(|i| (m.link_of[i] as usize, [s.wx[i], s.wy[i], s.wz[i]], m.r[i]))
            .collect())
    }

    /// Link pairs in collision at configuration `q` (MoveIt's "Default"
    /// reason when `q` is the robot's default pose).
    pub fn colliding_pairs(&self, q: &[f64]) -> Result<Vec<(usize, usize)>> {
        let s = self.placed_at(q)?;
        Ok(self
            .all_pairs()
            .copied()
            .filter(|&(a, b)| self.link_pair_hits(&s, a, b))
            .collect())
    }

    /// Finds never- and always-colliding link pairs by sampling `samples`
    /// uniform configurations (the method of MoveIt's setup assistant):
    /// returns `(a, b, colliding samples)` for pairs colliding in none, or in
    /// at least [`ALWAYS_FRACTION`] of them (the assistant's "Always").
    pub fn sample_acm(&self, samples: usize, seed: u64) -> Vec<(usize, usize, usize)> {
        let always = always_count(samples);
        self.pair_collision_counts(samples, seed)
            .into_iter()
            .filter(|&(_, _, c)| c == 0 || c >= always)
            .collect()
    }

    /// For every checked link pair (moving and static), in how many of
    /// `samples` seeded uniform configurations (within the limits) its
    /// spheres touch: `(a, b, colliding samples)`. Bounding spheres first, so
    /// pairs far apart cost one test each.
    pub fn pair_collision_counts(&self, samples: usize, seed: u64) -> Vec<(usize, usize, usize)> {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        let pairs: Vec<(usize, usize)> = self.all_pairs().copied().collect();
        let mut counts = vec![0usize; pairs.len()];
        let mut s = self.scratch();
        let mut q = vec![0f32; self.m.lower.len()];
        for _ in 0..samples {
            for (i, v) in q.iter_mut().enumerate() {
                *v = rng.random_range(self.m.lower32[i]..=self.m.upper32[i]);
            }
            self.m.robot.fk32(&q, &mut s.frames);
            self.place_all_spheres(&mut s);
            for (k, &(a, b)) in pairs.iter().enumerate() {
                let (ba, bb) = (s.bounds[a], s.bounds[b]);
                let d = [ba[0] - bb[0], ba[1] - bb[1], ba[2] - bb[2]];
                let rr = ba[3] + bb[3];
                if f32::dot3(d, d) <= rr * rr && self.link_pair_hits(&s, a, b) {
                    counts[k] += 1;
                }
            }
        }
        pairs
            .into_iter()
            .zip(counts)
            .map(|((a, b), c)| (a, b, c))
            .collect()
    }
}
