//! Small shared helpers: writing output files under one rule (this file;
//! reading is [`crate::fileio`]'s) and the crate's seed mixer ([`mix`]).
//!
//! [`write_file`] and [`AtomicFile`] put the bytes in a temporary
//! file in the target's folder, which is renamed over the target only once
//! everything is written, so readers see the old file or the whole new one.
//! A target that is a directory (or names one with a trailing `/`) or is
//! not a regular file is refused ([`check_output_path`]); on any error the
//! temporary file, and any folder created for it, is removed: nothing is
//! left behind.

use std::ffi::OsString;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::{Error, Result};

pub mod mix;
pub use mix::{mix64, splitmix64};

/// What a path that is not a regular file is, for messages.
fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// Whether `path` can be the target of [`write_file`]: it must name a file
/// (not end in `/`, not be `..` or a root) and, if it exists, be a regular
/// file. A missing parent folder is fine (it is created on writing).
/// Commands call this for every output before doing any work.
pub fn check_output_path(path: impl AsRef<Path>) -> Result<()> {
    let path = path.as_ref();
    let refuse = |why: String| Error::InvalidArgument {
        what: "output file".into(),
        value: path.display().to_string(),
        reason: why,
    };
    let text = path.as_os_str().to_string_lossy();
    if text.is_empty() {
        return Err(refuse("empty path".into()));
    }
    if text.ends_with('/')
        || text.ends_with(std::path::MAIN_SEPARATOR)
        || path.file_name().is_none()
    {
        return Err(refuse("names a directory; give a file name".into()));
    }
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(refuse("is a directory; give a file name inside it".into())),
        Ok(m) if !m.is_file() => Err(refuse(format!(
            "is {}; armplan writes only regular files",
            kind_of(&m)
        ))),
        _ => Ok(()),
    }
}

/// Whether `dir` can be an output folder: missing (it is created) or a directory.
pub fn check_output_dir(dir: impl AsRef<Path>) -> Result<()> {
    let dir = dir.as_ref();
    match std::fs::metadata(dir) {
        Ok(m) if !m.is_dir() => Err(Error::InvalidArgument {
            what: "output folder".into(),
            value: dir.display().to_string(),
            reason: "exists and is not a directory".into(),
        }),
        _ => Ok(()),
    }
}

/// A file being written beside its target, renamed over it by
/// [`AtomicFile::commit`]. Dropped without a commit (an error, a panic), it
/// removes its temporary file and the folders it created.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    tmp: PathBuf,
    writer: Option<BufWriter<File>>,
    /// Folders created for the target, deepest first.
    created: Vec<PathBuf>,
}

static COUNTER: AtomicUsize = AtomicUsize::new(0);

impl AtomicFile {
    /// Checks `target` ([`check_output_path`]), creates its missing parent
    /// folders and opens a fresh temporary file beside it.
    pub fn create(target: impl AsRef<Path>) -> Result<Self> {
        let target = target.as_ref().to_path_buf();
        check_output_path(&target)?;
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let mut created = Vec::new();
        let mut missing = Some(dir.as_path());
        while let Some(d) = missing {
            if d.as_os_str().is_empty() || d.exists() {
                break;
            }
            created.push(d.to_path_buf());
            missing = d.parent();
        }
        let mut file = AtomicFile {
            target: target.clone(),
            tmp: PathBuf::new(),
            writer: None,
            created,
        };
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        let mut name = OsString::from(".");
        name.push(target.file_name().unwrap_or_default());
        name.push(format!(
            ".tmp-{}-{}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let tmp = dir.join(name);
        let f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
            .map_err(|e| Error::io(&tmp, e))?;
        file.tmp = tmp;
        file.writer = Some(BufWriter::new(f));
        Ok(file)
    }

    /// The file that [`AtomicFile::commit`] replaces.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Writes all of `bytes`; errors name the target.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<()> {
        let target = &self.target;
        match self.writer.as_mut() {
            Some(w) => w.write_all(bytes).map_err(|e| Error::io(target, e)),
            None => Ok(()),
        }
    }

    /// Writes `bytes` and flushes them to the temporary file (for records
    /// that should reach the disk one by one).
    pub fn write_flushed(&mut self, bytes: &[u8]) -> Result<()> {
        self.write_all(bytes)?;
        let target = &self.target;
        match self.writer.as_mut() {
            Some(w) => w.flush().map_err(|e| Error::io(target, e)),
            None => Ok(()),
        }
    }

    /// Flushes the file and renames it over the target.
    pub fn commit(mut self) -> Result<()> {
        let target = self.target.clone();
        if let Some(w) = self.writer.take() {
            let f = w
                .into_inner()
                .map_err(|e| Error::io(&target, e.into_error()))?;
            f.sync_all().map_err(|e| Error::io(&target, e))?;
        }
        std::fs::rename(&self.tmp, &target).map_err(|e| Error::io(&target, e))?;
        self.tmp = PathBuf::new();
        self.created.clear();
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        drop(self.writer.take());
        if !self.tmp.as_os_str().is_empty() {
            let _ = std::fs::remove_file(&self.tmp);
        }
        for d in &self.created {
            // Only removes empty folders: never anything of the user's.
            let _ = std::fs::remove_dir(d);
        }
    }
}

/// Writes `bytes` to `path` by way of a temporary file beside it
/// ([`AtomicFile`]): all or nothing.
///
/// ```
/// let dir = std::env::temp_dir().join(format!("armplan-util-doc-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// let err = armplan::util::write_file(&dir, "x").unwrap_err().to_string();
/// assert!(err.contains("is a directory"), "{err}");
/// armplan::util::write_file(dir.join("a.txt"), "hello").unwrap();
/// assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_file(path: impl AsRef<Path>, bytes: impl AsRef<[u8]>) -> Result<()> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes.as_ref())?;
    f.commit()
}
