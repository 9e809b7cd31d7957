//! Reading input files with bounded resources: only regular files (no
//! directories, devices or FIFOs: `/dev/zero` as a mesh would never end),
//! at most [`max_file_bytes`] bytes, checked before anything is read.

use std::path::Path;

use crate::error::{Error, Result};

/// Default cap on an input file's size: 1 GiB.
pub const DEFAULT_MAX_FILE_BYTES: u64 = 1 << 30;

/// The size cap in force: `ARMPLAN_MAX_FILE` (bytes) when set to a number,
/// else [`DEFAULT_MAX_FILE_BYTES`].
pub fn max_file_bytes() -> u64 {
    std::env::var("ARMPLAN_MAX_FILE")
        .ok()
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(DEFAULT_MAX_FILE_BYTES)
}

/// Checks that `path` is a regular file within the size cap; returns its size.
pub fn check_input_file(path: &Path) -> Result<u64> {
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    if !meta.is_file() {
        let kind = if meta.is_dir() {
            "a directory"
        } else {
            "not a regular file (a device, FIFO or socket)"
        };
        return Err(Error::Format {
            file: path.display().to_string(),
            message: format!("is {kind}; expected a regular file"),
        });
    }
    let cap = max_file_bytes();
    if meta.len() > cap {
        return Err(Error::Format {
            file: path.display().to_string(),
            message: format!(
                "{} bytes, more than the {cap} accepted (ARMPLAN_MAX_FILE)",
                meta.len()
            ),
        });
    }
    Ok(meta.len())
}

/// [`std::fs::read_to_string`] after [`check_input_file`].
pub fn read_text(path: &Path) -> Result<String> {
    check_input_file(path)?;
    std::fs::read_to_string(path).map_err(|e| Error::io(path, e))
}

/// [`std::fs::read`] after [`check_input_file`].
pub fn read_bytes(path: &Path) -> Result<Vec<u8>> {
    check_input_file(path)?;
    std::fs::read(path).map_err(|e| Error::io(path, e))
}

/// Largest magnitude accepted for a length, position or joint limit in any
/// input file (m, rad): 1e4. Beyond it f32 sphere arithmetic loses the
/// millimetre, and values near the f32 range overflow outright.
pub const MAX_MAGNITUDE: f64 = 1e4;

/// `v` is finite and `|v| ≤` [`MAX_MAGNITUDE`], else [`Error::NonFinite`] /
/// [`Error::OutOfRange`] naming `file`, `element` and `field`.
pub fn check_magnitude(file: &str, element: &str, field: &str, v: f64) -> Result<()> {
    if !v.is_finite() {
        return Err(Error::NonFinite {
            file: file.into(),
            element: element.into(),
            field: field.into(),
            value: v,
        });
    }
    if v.abs() > MAX_MAGNITUDE {
        return Err(Error::OutOfRange {
            file: file.into(),
            element: element.into(),
            field: field.into(),
            value: v,
            limit: MAX_MAGNITUDE,
        });
    }
    Ok(())
}
