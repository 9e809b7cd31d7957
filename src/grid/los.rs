//! Line of sight between cell centres by supercover traversal: every cell the
//! segment passes through must be free, and where it passes exactly through
//! a cell corner both cells beside the corner must be free too — the same
//! rule as a diagonal move without corner cutting, so an any-angle path never
//! squeezes between two diagonal obstacles.
//!
//! Integer-only: the segment from `(x0, y0)` to `(x1, y1)` leaves the current
//! cell through a vertical side after `(2i + 1)·|dy|` and through a horizontal
//! side after `(2j + 1)·|dx|` (both scaled by `2·|dx|·|dy|`), and whichever is
//! smaller comes first; equality is a corner. (The supercover form of
//! Bresenham's line, J. E. Bresenham, IBM Systems Journal 4(1), 1965.)

use super::{Cell, OccupancyGrid};

/// Whether the straight segment between the centres of `a` and `b` crosses
/// only free cells (see the module notes for corners). Cells outside the grid
/// block.
///
/// ```
/// use armplan::grid::{line_of_sight, OccupancyGrid};
///
/// let grid = OccupancyGrid::from_ascii_str("....\n.#..\n....\n", "<string>")?;
/// assert!(line_of_sight(&grid, (0, 0), (3, 0)));
/// assert!(!line_of_sight(&grid, (0, 1), (3, 1)));
/// assert!(!line_of_sight(&grid, (0, 0), (2, 2))); // through the corner of the block
/// # Ok::<(), armplan::Error>(())
/// ```
pub fn line_of_sight(grid: &OccupancyGrid, a: Cell, b: Cell) -> bool {
    if a.0 >= grid.width() || a.1 >= grid.height() || b.0 >= grid.width() || b.1 >= grid.height() {
        return false;
    }
    let pw = grid.pw();
    los_padded(&grid.pass, pw, grid.pidx(a.0, a.1), grid.pidx(b.0, b.1))
}

/// Line of sight between two padded indices.
#[inline]
pub(crate) fn los_padded(pass: &[u8], pw: usize, a: usize, b: usize) -> bool {
    let (x0, y0) = ((a % pw) as i64, (a / pw) as i64);
    let (x1, y1) = ((b % pw) as i64, (b / pw) as i64);
    let (dx, dy) = ((x1 - x0).abs(), (y1 - y0).abs());
    let sx: isize = if x1 > x0 { 1 } else { -1 };
    let sy: isize = if y1 > y0 { pw as isize } else { -(pw as isize) };
    let mut i = a as isize;
    if pass[a] == 0 {
        return false;
    }
    let (mut ix, mut iy) = (0i64, 0i64);
    while ix < dx || iy < dy {
        let tx = (2 * ix + 1) * dy;
        let ty = (2 * iy + 1) * dx;
        if tx == ty {
            if pass[(i + sx) as usize] == 0 || pass[(i + sy) as usize] == 0 {
                return false;
            }
            i += sx + sy;
            ix += 1;
            iy += 1;
        } else if tx < ty {
            i += sx;
            ix += 1;
        } else {
            i += sy;
            iy += 1;
        }
        if pass[i as usize] == 0 {
            return false;
        }
    }
    true
}
