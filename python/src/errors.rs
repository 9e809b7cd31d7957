//! armplan's typed errors as Python exceptions, with the same messages.
//!
//! | armplan error (under any context layer) | Python exception |
//! |---|---|
//! | `Io` of a missing file, `MeshNotFound` | `FileNotFoundError` |
//! | other `Io` | `OSError` |
//! | `InCollision`, `OutOfLimits` (start or goal), `NoPath` | `armplan.PlanningError` |
//! | everything else (bad input, malformed files) | `ValueError` |

use pyo3::exceptions::{PyException, PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::{create_exception, PyErr};

create_exception!(
    armplan,
    PlanningError,
    PyException,
    "Planning failed: the start or goal is in collision or outside the joint limits, or no path was found before the time limit."
);

/// The Python exception for `e`, its message `e`'s `Display`.
pub fn to_py(e: armplan::Error) -> PyErr {
    let msg = e.to_string();
    match e.root() {
        armplan::Error::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(msg)
        }
        armplan::Error::MeshNotFound { .. } => PyFileNotFoundError::new_err(msg),
        armplan::Error::Io { .. } => PyOSError::new_err(msg),
        armplan::Error::InCollision { .. }
        | armplan::Error::OutOfLimits { .. }
        | armplan::Error::NoPath { .. } => PlanningError::new_err(msg),
        _ => PyValueError::new_err(msg),
    }
}

/// `?` on an armplan result inside a Python function.
pub trait OrPy<T> {
    /// The value, or the Python exception of the error.
    fn py(self) -> pyo3::PyResult<T>;
}

impl<T> OrPy<T> for armplan::Result<T> {
    fn py(self) -> pyo3::PyResult<T> {
        self.map_err(to_py)
    }
}

/// A `ValueError` with `msg`.
pub fn value_error(msg: impl Into<String>) -> PyErr {
    PyValueError::new_err(msg.into())
}
