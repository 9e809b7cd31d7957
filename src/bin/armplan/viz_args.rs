//! `--rrd FILE` / `--spawn`: where a subcommand sends its rerun recording.

use std::path::PathBuf;

/// Recording options shared by `plan`, `grid` and `view`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct VizArgs {
    /// Write a rerun recording to FILE (.rrd; needs armplan built with `--features rerun`).
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<PathBuf>,
    /// Stream the recording to a rerun viewer (`rerun` on PATH; started if none is running).
    #[arg(long, conflicts_with = "rrd")]
    pub spawn: bool,
}

impl VizArgs {
    /// `true` when a recording was asked for.
    pub fn wanted(&self) -> bool {
        self.rrd.is_some() || self.spawn
    }

    /// Fails early, before any work, when a recording is asked for but
    /// armplan was built without the `rerun` feature.
    pub fn check_available(&self) -> armplan::Result<()> {
        if self.wanted() && !cfg!(feature = "rerun") {
            return Err(armplan::Error::Recording {
                target: self.describe(),
                message: "armplan was built without the `rerun` feature \
                          (build with `cargo build --release --features rerun`)"
                    .into(),
            });
        }
        Ok(())
    }

    /// The file name, or `viewer`.
    pub fn describe(&self) -> String {
        match &self.rrd {
            Some(p) => p.display().to_string(),
            None => "viewer".into(),
        }
    }

    /// Opens the recorder asked for (`None` when none was).
    #[cfg(feature = "rerun")]
    pub fn open(&self) -> armplan::Result<Option<armplan::viz::Recorder>> {
        use armplan::viz::Recorder;
        match (&self.rrd, self.spawn) {
            (Some(p), _) => Recorder::save(p).map(Some),
            (None, true) => Recorder::spawn().map(Some),
            (None, false) => Ok(None),
        }
    }
}
