//! The f32 rigid transforms of the fast forward kinematics: one pose
//! ([`Pose32`], 4-lane columns) and eight at once ([`Pose32x8`], one
//! configuration per SIMD lane).

use nalgebra::{Isometry3, Translation3, UnitQuaternion};

/// A rigid transform in `f32`, column-major 4×4 with padded columns:
/// `m[0..3]` are the rotation's columns `(x, y, z, 0)`, `m[3]` the
/// translation `(x, y, z, 1)`. The layout lets every product run on 4-lane
/// vectors (LLVM turns the column loops into SSE/AVX code).
///
/// Applies as `p' = m[0]·p.x + m[1]·p.y + m[2]·p.z + m[3]`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(16))]
pub struct Pose32 {
    /// Columns: rotation x, y, z axes, then translation (m).
    pub m: [[f32; 4]; 4],
}

impl Default for Pose32 {
    fn default() -> Self {
        Pose32::IDENTITY
    }
}

/// `acc += a·s`, column by column.
#[inline(always)]
pub(crate) fn axpy4(acc: &mut [f32; 4], a: &[f32; 4], s: f32) {
    for k in 0..4 {
        acc[k] = crate::math::fmadd(a[k], s, acc[k]);
    }
}

impl Pose32 {
    /// The identity transform.
    pub const IDENTITY: Pose32 = Pose32 {
        m: [
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ],
    };

    /// Converts from an `f64` isometry.
    pub fn from_isometry(iso: &Isometry3<f64>) -> Self {
        let rot = iso.rotation.to_rotation_matrix();
        let r = rot.matrix();
        let t = iso.translation.vector;
        let mut m = Pose32::IDENTITY.m;
        for j in 0..3 {
            for i in 0..3 {
                m[j][i] = r[(i, j)] as f32;
            }
            m[3][j] = t[j] as f32;
        }
        Pose32 { m }
    }

    /// Converts to an `f64` isometry (re-orthonormalizing the rotation).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let m = &self.m;
        let r = nalgebra::Matrix3::from_fn(|i, j| m[j][i] as f64);
        let rot = nalgebra::Rotation3::from_matrix(&r);
        Isometry3::from_parts(
            Translation3::new(m[3][0] as f64, m[3][1] as f64, m[3][2] as f64),
            UnitQuaternion::from_rotation_matrix(&rot),
        )
    }

    /// Rotation entry at row `i`, column `j`.
    #[inline(always)]
    pub fn rot(&self, i: usize, j: usize) -> f32 {
        self.m[j][i]
    }

    /// The translation (m).
    #[inline(always)]
    pub fn translation(&self) -> [f32; 3] {
        [self.m[3][0], self.m[3][1], self.m[3][2]]
    }

    /// `self · other`.
    #[inline(always)]
    pub fn mul(&self, o: &Pose32) -> Pose32 {
        // Rotation columns have w = 0, so they take three terms; the
        // translation column (w = 1) takes the fourth too.
        let mut out = [[0.0f32; 4]; 4];
        for (j, col) in out.iter_mut().enumerate().take(3) {
            for k in 0..3 {
                axpy4(col, &self.m[k], o.m[j][k]);
            }
        }
        out[3] = self.m[3];
        for k in 0..3 {
            axpy4(&mut out[3], &self.m[k], o.m[3][k]);
        }
        Pose32 { m: out }
    }

    /// `R·p + t`.
    #[inline(always)]
    pub fn transform_point(&self, p: [f32; 3]) -> [f32; 3] {
        let mut acc = self.m[3];
        for (col, &pk) in self.m.iter().zip(&p) {
            axpy4(&mut acc, col, pk);
        }
        [acc[0], acc[1], acc[2]]
    }
}

/// Eight poses at once, one per lane (lane k of every entry belongs to
/// configuration k): columns of the rotation and the translation, rows x, y,
/// z (the homogeneous row is implicit). The layout of [`Robot::fk32x8`].
#[derive(Debug, Clone, Copy)]
pub struct Pose32x8 {
    /// `m[j][i]`: row `i` of column `j` (columns 0–2 rotation, 3 translation).
    pub m: [[wide::f32x8; 3]; 4],
}

impl Default for Pose32x8 {
    fn default() -> Self {
        Pose32x8::IDENTITY
    }
}

impl Pose32x8 {
    /// The identity in every lane.
    pub const IDENTITY: Pose32x8 = {
        use wide::f32x8;
        let (o, z) = (f32x8::ONE, f32x8::ZERO);
        Pose32x8 {
            m: [[o, z, z], [z, o, z], [z, z, o], [z, z, z]],
        }
    };

    /// `self · o` for a pose `o` shared by all lanes, in the operation order
    /// of [`Pose32::mul`] (so each lane equals the scalar product exactly).
    #[inline(always)]
    pub fn mul_shared(&self, o: &Pose32) -> Pose32x8 {
        use wide::f32x8;
        let mut out = [[f32x8::ZERO; 3]; 4];
        for (j, col) in out.iter_mut().enumerate().take(3) {
            for k in 0..3 {
                let w = f32x8::splat(o.m[j][k]);
                for (c, &m) in col.iter_mut().zip(&self.m[k]) {
                    *c = crate::math::fmadd8(m, w, *c);
                }
            }
        }
        out[3] = self.m[3];
        for k in 0..3 {
            let w = f32x8::splat(o.m[3][k]);
            for (c, &m) in out[3].iter_mut().zip(&self.m[k]) {
                *c = crate::math::fmadd8(m, w, *c);
            }
        }
        Pose32x8 { m: out }
    }

    /// `R·p + t` for a point shared by all lanes (order of [`Pose32::transform_point`]).
    #[inline(always)]
    pub fn transform_point(&self, p: [f32; 3]) -> [wide::f32x8; 3] {
        self.transform_lanes(p.map(wide::f32x8::splat))
    }

    /// `R·p + t` lane by lane, the order of [`Pose32::transform_point`]:
    /// the translation, then each column's fused term. The one placement
    /// formula of the sphere checks (a pose's 8 lanes applied to one point,
    /// or one pose splat over 8 points).
    #[inline(always)]
    pub fn transform_lanes(&self, p: [wide::f32x8; 3]) -> [wide::f32x8; 3] {
        let mut acc = self.m[3];
        for (col, &pk) in self.m.iter().zip(&p) {
            for i in 0..3 {
                acc[i] = crate::math::fmadd8(col[i], pk, acc[i]);
            }
        }
        acc
    }

    /// The same pose in every lane.
    pub fn splat(p: &Pose32) -> Pose32x8 {
        let mut m = [[wide::f32x8::ZERO; 3]; 4];
        for (j, col) in m.iter_mut().enumerate() {
            for (i, c) in col.iter_mut().enumerate() {
                *c = wide::f32x8::splat(p.m[j][i]);
            }
        }
        Pose32x8 { m }
    }

    /// Lane `k` as a scalar pose.
    pub fn lane(&self, k: usize) -> Pose32 {
        let mut p = Pose32::IDENTITY;
        for j in 0..4 {
            for i in 0..3 {
                p.m[j][i] = self.m[j][i].to_array()[k];
            }
        }
        p
    }
}
