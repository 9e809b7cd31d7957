//! numpy in, numpy out: configurations `(dof,)`, batches `(N, dof)`, poses,
//! with `ValueError`s that name the expected shape.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};
use numpy::ndarray::Array2;
use numpy::{
    IntoPyArray, PyArray2, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::prelude::*;

use crate::errors::value_error;

/// `(7,)`, `(3, 7)`: a shape as Python writes it.
pub fn shape_str(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "object".into())
}

/// `obj` as a float64 array: float64 arrays as they are (no copy), other
/// real-valued (float, int) arrays and sequences converted. Booleans,
/// complex numbers, strings and objects are a `ValueError` saying that
/// `what` must be `expected` (a shape such as `a (7,) array`).
pub fn f64_array<'py>(
    obj: &Bound<'py, PyAny>,
    what: &str,
    expected: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return Ok(a.clone());
    }
    let bad = |detail: String| {
        value_error(format!(
            "{what} must be {expected} of real numbers (float64); got {detail}"
        ))
    };
    let np = obj.py().import("numpy")?;
    let arr = np
        .call_method1("asarray", (obj,))
        .map_err(|e| bad(format!("{} ({e})", type_name(obj))))?;
    let u = arr
        .cast::<PyUntypedArray>()
        .map_err(|_| bad(type_name(obj)))?;
    let dtype = u.dtype();
    if !matches!(dtype.kind(), b'f' | b'i' | b'u') {
        return Err(bad(format!("{} of dtype {dtype}", type_name(obj))));
    }
    let f = arr.call_method1("astype", ("float64",))?;
    Ok(f.cast_into::<PyArrayDyn<f64>>()?)
}

/// The values of a float64 array in C order.
fn values(a: &Bound<'_, PyArrayDyn<f64>>, what: &str) -> PyResult<Vec<f64>> {
    let r = a
        .try_readonly()
        .map_err(|e| value_error(format!("{what}: {e}")))?;
    Ok(match r.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => r.as_array().iter().copied().collect(),
    })
}

fn check_finite(v: &[f64], what: &str, dof: usize) -> PyResult<()> {
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        let at = if dof > 0 && v.len() > dof {
            format!("[{}, {}]", i / dof, i % dof)
        } else {
            format!("[{i}]")
        };
        return Err(value_error(format!(
            "{what}{at} is {}, expected a finite joint value (rad or m)",
            v[i]
        )));
    }
    Ok(())
}

/// One configuration of `dof` finite joint values (rad or m), shape `(dof,)`.
pub fn config(obj: &Bound<'_, PyAny>, dof: usize, what: &str) -> PyResult<Vec<f64>> {
    let expected = format!("a ({dof},) array");
    let a = f64_array(obj, what, &expected)?;
    if a.shape() != [dof] {
        return Err(value_error(format!(
            "{what} must have shape ({dof},), one value per joint (rad or m); got shape {}",
            shape_str(a.shape())
        )));
    }
    let v = values(&a, what)?;
    check_finite(&v, what, dof)?;
    Ok(v)
}

/// A batch of configurations, shape `(N, dof)`, flat in C order, and `N`.
pub fn configs(obj: &Bound<'_, PyAny>, dof: usize, what: &str) -> PyResult<(Vec<f64>, usize)> {
    let expected = format!("an (N, {dof}) array");
    let a = f64_array(obj, what, &expected)?;
    let shape = a.shape().to_vec();
    if shape.len() != 2 || shape[1] != dof {
        return Err(value_error(format!(
            "{what} must have shape (N, {dof}), one configuration per row; got shape {}",
            shape_str(&shape)
        )));
    }
    let v = values(&a, what)?;
    check_finite(&v, what, dof)?;
    Ok((v, shape[0]))
}

/// A batch `(N, dof)` converted to f32 in one pass (the 8-lane checker's
/// input), checked finite.
pub fn configs32(obj: &Bound<'_, PyAny>, dof: usize, what: &str) -> PyResult<(Vec<f32>, usize)> {
    let expected = format!("an (N, {dof}) array");
    let a = f64_array(obj, what, &expected)?;
    let shape = a.shape().to_vec();
    if shape.len() != 2 || shape[1] != dof {
        return Err(value_error(format!(
            "{what} must have shape (N, {dof}), one configuration per row; got shape {}",
            shape_str(&shape)
        )));
    }
    let r = a
        .try_readonly()
        .map_err(|e| value_error(format!("{what}: {e}")))?;
    let mut out = Vec::with_capacity(shape[0] * dof);
    let mut finite = true;
    let mut push = |x: f64| {
        finite &= x.is_finite();
        out.push(x as f32);
    };
    match r.as_slice() {
        Ok(s) => s.iter().for_each(|&x| push(x)),
        Err(_) => r.as_array().iter().for_each(|&x| push(x)),
    }
    if !finite {
        let v: Vec<f64> = r.as_array().iter().copied().collect();
        check_finite(&v, what, dof)?;
    }
    Ok((out, shape[0]))
}

/// A path: `(K, dof)` waypoints with `K ≥ 1`, as rows.
pub fn path(obj: &Bound<'_, PyAny>, dof: usize, what: &str) -> PyResult<Vec<Vec<f64>>> {
    let (flat, n) = configs(obj, dof, what)?;
    if n == 0 {
        return Err(value_error(format!(
            "{what} must hold at least one waypoint, shape (K, {dof}) with K ≥ 1; got shape (0, {dof})"
        )));
    }
    Ok(flat.chunks(dof.max(1)).map(|c| c.to_vec()).collect())
}

/// Rows of equal length as a `(K, dof)` float64 array.
pub fn rows_to_array<'py>(
    py: Python<'py>,
    rows: &[Vec<f64>],
    dof: usize,
) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.iter().flatten().copied().collect();
    let k = rows.len();
    Array2::from_shape_vec((k, dof), flat)
        .unwrap_or_else(|_| Array2::zeros((0, dof)))
        .into_pyarray(py)
}

/// A pose as a row-major 4 × 4 homogeneous matrix.
pub fn iso_to_rows(p: &Isometry3<f64>) -> [f64; 16] {
    let m = p.to_homogeneous();
    let mut out = [0.0; 16];
    for r in 0..4 {
        for c in 0..4 {
            out[r * 4 + c] = m[(r, c)];
        }
    }
    out
}

/// A 4 × 4 float64 array of a pose.
pub fn iso_to_array<'py>(py: Python<'py>, p: &Isometry3<f64>) -> Bound<'py, PyArray2<f64>> {
    Array2::from_shape_vec((4, 4), iso_to_rows(p).to_vec())
        .unwrap_or_else(|_| Array2::eye(4))
        .into_pyarray(py)
}

/// An obstacle pose: `None` (identity); a `(4, 4)` homogeneous matrix
/// (rotation orthonormal within 1e-6, last row `0 0 0 1`); or a position
/// `(3,)`, position + roll-pitch-yaw `(6,)` (rad, URDF convention), or
/// position + quaternion `x y z w` `(7,)`. Positions in metres.
pub fn pose(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Isometry3<f64>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(Isometry3::identity());
    };
    let expected = "a (4, 4) matrix or a (3,), (6,) or (7,) array";
    let a = f64_array(obj, what, expected)?;
    let shape = a.shape().to_vec();
    let v = values(&a, what)?;
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(value_error(format!(
            "{what}: value {i} is {}, expected a finite number",
            v[i]
        )));
    }
    let t = |v: &[f64]| Translation3::new(v[0], v[1], v[2]);
    match shape.as_slice() {
        [4, 4] => {
            let m = Matrix3::new(v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10]);
            let ortho = (m.transpose() * m - Matrix3::identity()).abs().max();
            if ortho > 1e-6 || (m.determinant() - 1.0).abs() > 1e-6 {
                return Err(value_error(format!(
                    "{what}: the upper-left 3 × 3 block of a (4, 4) pose must be a rotation (orthonormal, determinant 1)"
                )));
            }
            if (v[12].abs() + v[13].abs() + v[14].abs() + (v[15] - 1.0).abs()) > 1e-9 {
                return Err(value_error(format!(
                    "{what}: the last row of a (4, 4) pose must be [0, 0, 0, 1]"
                )));
            }
            let r = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
            Ok(Isometry3::from_parts(
                Translation3::new(v[3], v[7], v[11]),
                r,
            ))
        }
        [3] => Ok(Isometry3::from_parts(t(&v), UnitQuaternion::identity())),
        [6] => Ok(armplan::math::pose_rpy(
            [v[0], v[1], v[2]],
            [v[3], v[4], v[5]],
        )),
        [7] => {
            let n = (v[3] * v[3] + v[4] * v[4] + v[5] * v[5] + v[6] * v[6]).sqrt();
            if n < 1e-9 {
                return Err(value_error(format!("{what}: the quaternion is zero")));
            }
            Ok(armplan::math::pose_quat(
                [v[0], v[1], v[2]],
                [v[3], v[4], v[5], v[6]],
            ))
        }
        _ => Err(value_error(format!(
            "{what} must be {expected}; got shape {}",
            shape_str(&shape)
        ))),
    }
}

/// A 3-vector of finite numbers (a size, a scale), shape `(3,)`.
pub fn vec3(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; 3]> {
    let a = f64_array(obj, what, "a (3,) array")?;
    if a.shape() != [3] {
        return Err(value_error(format!(
            "{what} must have shape (3,); got shape {}",
            shape_str(a.shape())
        )));
    }
    let v = values(&a, what)?;
    Ok([v[0], v[1], v[2]])
}
