//! Exact Euclidean distance transform (P. F. Felzenszwalb & D. P.
//! Huttenlocher, "Distance Transforms of Sampled Functions", Theory of
//! Computing 8, 2012): the squared distance from every cell centre to the
//! nearest obstacle cell centre, in O(cells) by two passes of the 1D lower
//! envelope of parabolas (columns, then rows).
//!
//! On top of it: obstacle inflation by a robot radius
//! ([`OccupancyGrid::inflate`]) and a clearance cost map
//! ([`DistanceMap::clearance_cost`]).

use super::{CellState, OccupancyGrid};
use crate::{Error, Result};

/// 1D squared distance transform of a sampled function `f` (use
/// `f64::INFINITY` for "no site"): `d[q] = min_p (q − p)² + f[p]`.
/// `d` must be as long as `f`. All-infinite input gives all-infinite output.
///
/// ```
/// use armplan::grid::squared_distance_transform_1d;
///
/// let inf = f64::INFINITY;
/// let mut d = [0.0; 5];
/// squared_distance_transform_1d(&[inf, 0.0, inf, inf, inf], &mut d);
/// assert_eq!(d, [1.0, 0.0, 1.0, 4.0, 9.0]);
/// ```
pub fn squared_distance_transform_1d(f: &[f64], d: &mut [f64]) {
    let n = f.len().min(d.len());
    let mut v = vec![0usize; n];
    let mut z = vec![0.0f64; n + 1];
    edt_1d(&f[..n], &mut d[..n], &mut v, &mut z, None);
}

/// The lower envelope pass with caller scratch (`v`: n, `z`: n + 1). With
/// `arg`, also the minimising site of every `q` (left as it is where all of
/// `f` is infinite).
fn edt_1d(f: &[f64], d: &mut [f64], v: &mut [usize], z: &mut [f64], mut arg: Option<&mut [usize]>) {
    let n = f.len();
    // Parabolas only at finite sites.
    let mut k: isize = -1;
    for q in 0..n {
        if !f[q].is_finite() {
            continue;
        }
        loop {
            if k < 0 {
                k = 0;
                v[0] = q;
                z[0] = f64::NEG_INFINITY;
                z[1] = f64::INFINITY;
                break;
            }
            let p = v[k as usize];
            let s =
                ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q as f64 - p as f64));
            if s <= z[k as usize] {
                k -= 1;
                continue;
            }
            k += 1;
            v[k as usize] = q;
            z[k as usize] = s;
            z[k as usize + 1] = f64::INFINITY;
            break;
        }
    }
    if k < 0 {
        d.iter_mut().for_each(|x| *x = f64::INFINITY);
        return;
    }
    let mut j = 0usize;
    for (q, dq) in d.iter_mut().enumerate() {
        while z[j + 1] < q as f64 {
            j += 1;
        }
        let p = v[j];
        let dd = q as f64 - p as f64;
        *dq = dd * dd + f[p];
        if let Some(a) = arg.as_deref_mut() {
            a[q] = p;
        }
    }
}

/// The exact feature transform of a padded passability array (`pw` × `ph`,
/// row-major, 0 = blocked): for every index, the squared distance in cells²
/// to the nearest blocked cell centre and that cell's padded index. The
/// same two passes as [`DistanceMap::from_grid`] (Felzenszwalb &
/// Huttenlocher 2012), keeping the argmin of each: the column pass finds the
/// nearest blocked row in each column, the row pass the best column, so the
/// site is exact (ties broken by the lower envelope's order). The padded
/// ring is blocked, so every index has a site: the area outside the grid
/// counts as obstacle, as do unknown cells.
pub(crate) fn nearest_blocked(pass: &[u8], pw: usize, ph: usize) -> (Vec<f64>, Vec<u32>) {
    let n = pw.max(ph);
    let (mut f, mut d) = (vec![0.0; n], vec![0.0; n]);
    let (mut v, mut z) = (vec![0usize; n], vec![0.0; n + 1]);
    let mut arg = vec![0usize; n];
    let mut sq = vec![f64::INFINITY; pw * ph];
    // Nearest blocked row of each column (`row[y·pw + x]`).
    let mut row = vec![0usize; pw * ph];
    for x in 0..pw {
        for y in 0..ph {
            f[y] = if pass[y * pw + x] == 0 {
                0.0
            } else {
                f64::INFINITY
            };
        }
        edt_1d(&f[..ph], &mut d[..ph], &mut v, &mut z, Some(&mut arg[..ph]));
        for y in 0..ph {
            sq[y * pw + x] = d[y];
            row[y * pw + x] = arg[y];
        }
    }
    let mut site = vec![0u32; pw * ph];
    for y in 0..ph {
        f[..pw].copy_from_slice(&sq[y * pw..(y + 1) * pw]);
        edt_1d(&f[..pw], &mut d[..pw], &mut v, &mut z, Some(&mut arg[..pw]));
        sq[y * pw..(y + 1) * pw].copy_from_slice(&d[..pw]);
        for x in 0..pw {
            let cx = arg[x];
            site[y * pw + x] = (row[y * pw + cx] * pw + cx) as u32;
        }
    }
    (sq, site)
}

/// Distance from every cell centre to the nearest occupied cell centre.
///
/// Only [`CellState::Occupied`] cells are obstacles (unknown cells are not);
/// the area outside the grid is not an obstacle. A grid without obstacles
/// has infinite distances everywhere.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceMap {
    width: usize,
    height: usize,
    resolution: f64,
    sq: Vec<f64>,
}

impl DistanceMap {
    /// Computes the exact Euclidean distance transform of `grid`.
    ///
    /// ```
    /// use armplan::grid::{DistanceMap, OccupancyGrid};
    ///
    /// let grid = OccupancyGrid::from_ascii_str("#....\n.....\n", "<string>")?;
    /// let d = DistanceMap::from_grid(&grid);
    /// assert_eq!(d.cells(0, 0), 0.0);
    /// assert_eq!(d.cells(3, 1), 10f64.sqrt());
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub fn from_grid(grid: &OccupancyGrid) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let mut sq: Vec<f64> = grid
            .cells()
            .iter()
            .map(|&c| {
                if c == CellState::Occupied {
                    0.0
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        let n = w.max(h);
        let (mut f, mut d) = (vec![0.0; n], vec![0.0; n]);
        let (mut v, mut z) = (vec![0usize; n], vec![0.0; n + 1]);
        for x in 0..w {
            for y in 0..h {
                f[y] = sq[y * w + x];
            }
            edt_1d(&f[..h], &mut d[..h], &mut v, &mut z, None);
            for y in 0..h {
                sq[y * w + x] = d[y];
            }
        }
        for y in 0..h {
            f[..w].copy_from_slice(&sq[y * w..(y + 1) * w]);
            edt_1d(&f[..w], &mut d[..w], &mut v, &mut z, None);
            sq[y * w..(y + 1) * w].copy_from_slice(&d[..w]);
        }
        DistanceMap {
            width: w,
            height: h,
            resolution: grid.resolution(),
            sq,
        }
    }

    /// Width in cells.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in cells.
    pub fn height(&self) -> usize {
        self.height
    }

    /// Squared distance in cells² (row-major), infinite without obstacles.
    pub fn squared_cells(&self) -> &[f64] {
        &self.sq
    }

    /// Distance of a cell to the nearest obstacle, in cells (infinite outside
    /// the grid or without obstacles).
    pub fn cells(&self, x: usize, y: usize) -> f64 {
        if x < self.width && y < self.height {
            self.sq[y * self.width + x].sqrt()
        } else {
            f64::INFINITY
        }
    }

    /// Distance of a cell to the nearest obstacle, in metres.
    pub fn metres(&self, x: usize, y: usize) -> f64 {
        self.cells(x, y) * self.resolution
    }

    /// A clearance cost in `[0, 1]` for clearance-aware planning, shaped like
    /// the ROS costmap inflation layer: 1 within `radius` metres of an
    /// obstacle, then `exp(−decay · (d − radius))` with `d` in metres.
    pub fn clearance_cost(&self, x: usize, y: usize, radius: f64, decay: f64) -> f64 {
        let d = self.metres(x, y);
        if d <= radius {
            1.0
        } else {
            (-decay * (d - radius)).exp()
        }
    }
}

impl OccupancyGrid {
    /// The grid with every free cell whose centre lies within `radius`
    /// metres of an occupied cell centre marked occupied (the robot becomes
    /// a point). Unknown cells stay unknown; resolution and origin are kept.
    ///
    /// ```
    /// use armplan::grid::{CellState, OccupancyGrid};
    ///
    /// let grid = OccupancyGrid::from_ascii_str(".....\n..#..\n.....\n", "<string>")?
    ///     .with_geometry(0.1, [0.0; 3])?;
    /// let fat = grid.inflate(0.1)?; // one cell
    /// assert_eq!(fat.state(1, 1), Some(CellState::Occupied));
    /// assert_eq!(fat.state(1, 0), Some(CellState::Free)); // diagonal: √2 cells away
    /// # Ok::<(), armplan::Error>(())
    /// ```
    pub fn inflate(&self, radius: f64) -> Result<OccupancyGrid> {
        if !(radius.is_finite() && radius >= 0.0) {
            return Err(Error::InvalidArgument {
                what: "inflation radius".into(),
                value: radius.to_string(),
                reason: "must be a finite number of metres >= 0".into(),
            });
        }
        let dm = DistanceMap::from_grid(self);
        let r = radius / self.resolution();
        // Compare squared distances with a little slack for rounding.
        let r2 = r * r * (1.0 + 1e-12) + 1e-12;
        let cells = self
            .cells()
            .iter()
            .zip(dm.squared_cells())
            .map(|(&c, &d2)| {
                if c == CellState::Free && d2 <= r2 {
                    CellState::Occupied
                } else {
                    c
                }
            })
            .collect();
        OccupancyGrid::from_cells(self.width(), self.height(), cells)?
            .with_geometry(self.resolution(), self.origin())
    }
}
