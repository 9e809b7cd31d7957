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

/// Appends `` (did you mean `KNOWN`?)`` to a serde message about an unknown
/// field or variant — ``unknown field `resolutoin`, expected one of
/// `resolution`, …`` — naming the known name closest to the one given (edit
/// distance at most a third of its length, at least 1); other messages are
/// returned unchanged.
///
/// ```
/// let m = armplan::fileio::with_suggestion(
///     "unknown field `spherse`, expected one of `urdf`, `spheres`, `srdf`".into(),
/// );
/// assert!(m.ends_with("(did you mean `spheres`?)"), "{m}");
/// ```
pub fn with_suggestion(message: String) -> String {
    let Some(at) = message
        .find("unknown field `")
        .map(|i| i + "unknown field `".len())
        .or_else(|| {
            message
                .find("unknown variant `")
                .map(|i| i + "unknown variant `".len())
        })
    else {
        return message;
    };
    let Some(len) = message[at..].find('`') else {
        return message;
    };
    let given = &message[at..at + len];
    let rest = &message[at + len + 1..];
    let line_end = rest.find('\n').unwrap_or(rest.len());
    let known: Vec<&str> = rest[..line_end].split('`').skip(1).step_by(2).collect();
    match closest(given, known) {
        Some(k) => format!("{} (did you mean `{k}`?)", message.trim_end()),
        None => message,
    }
}

/// The one of `known` nearest to `given` by edit distance, when it is near
/// enough to be a typo (at most a third of `given`'s characters differ) and
/// not `given` itself.
///
/// ```
/// assert_eq!(armplan::fileio::closest("rrt-conect", ["rrt", "rrt-connect"]), Some("rrt-connect"));
/// assert_eq!(armplan::fileio::closest("prm", ["rrt-connect"]), None);
/// ```
pub fn closest<'a>(given: &str, known: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    known
        .into_iter()
        .map(|k| (edit_distance(given, k), k))
        .min_by_key(|(d, _)| *d)
        .filter(|&(d, _)| d > 0 && d <= (given.chars().count() / 3).max(1))
        .map(|(_, k)| k)
}

/// The extension of `path`, lower-cased (`""` when it has none): what
/// chooses a file's format.
///
/// ```
/// use std::path::Path;
/// assert_eq!(armplan::fileio::extension(Path::new("maps/Berlin.MAP")), "map");
/// assert_eq!(armplan::fileio::extension(Path::new("README")), "");
/// ```
pub fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

/// Levenshtein distance (insertions, deletions, substitutions) in chars.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::with_suggestion;

    #[test]
    fn suggests_the_closest_known_key_only_when_close() {
        let m = |s: &str| with_suggestion(s.to_string());
        assert!(
            m("unknown field `resolutoin`, expected one of `resolution`, `seed`")
                .ends_with("(did you mean `resolution`?)")
        );
        assert!(
            m("unknown variant `cuboidd`, expected one of `sphere`, `cuboid`")
                .ends_with("(did you mean `cuboid`?)")
        );
        // serde's two-name form.
        assert!(m("unknown field `raduis`, expected `radius` or `length`")
            .ends_with("(did you mean `radius`?)"));
        // Nothing close: the message as it was.
        let far = "unknown field `zzzzzz`, expected one of `urdf`, `spheres`";
        assert_eq!(m(far), far);
        assert_eq!(m("missing field `urdf`"), "missing field `urdf`");
    }
}
