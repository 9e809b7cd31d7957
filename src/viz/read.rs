//! Reading a recording back with rerun's own decoder: which entities it
//! holds, their components, static rows and logged times per timeline.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};

use crate::error::{Error, Result};

/// What one entity of a recording holds.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EntitySummary {
    /// Rows logged as static data.
    pub static_rows: usize,
    /// Rows logged on each timeline.
    pub temporal_rows: BTreeMap<String, usize>,
    /// Distinct time values per timeline (raw: nanoseconds for durations,
    /// the number for sequences).
    pub times: BTreeMap<String, BTreeSet<i64>>,
    /// Component names (`Transform3D:translation`, `Mesh3D:vertex_positions`, …).
    pub components: BTreeSet<String>,
}

impl EntitySummary {
    /// Number of distinct times logged on `timeline` (0 when none).
    pub fn frames(&self, timeline: &str) -> usize {
        self.times.get(timeline).map_or(0, BTreeSet::len)
    }
}

/// The entities of a recording, by path (`/world/robot/panda_link1`, …).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RecordingSummary {
    /// Per entity path.
    pub entities: BTreeMap<String, EntitySummary>,
    /// Data messages (chunks) decoded.
    pub chunks: usize,
}

impl RecordingSummary {
    /// The entity at `path` (with or without the leading `/`).
    pub fn entity(&self, path: &str) -> Option<&EntitySummary> {
        let key = if path.starts_with('/') {
            path.to_string()
        } else {
            format!("/{path}")
        };
        self.entities.get(&key)
    }

    /// Entity paths starting with `prefix` (with or without the leading `/`).
    pub fn paths_under<'a>(&'a self, prefix: &str) -> impl Iterator<Item = &'a str> + 'a {
        let p = if prefix.starts_with('/') {
            prefix.to_string()
        } else {
            format!("/{prefix}")
        };
        self.entities
            .keys()
            .filter(move |k| k.starts_with(&p))
            .map(String::as_str)
    }
}

/// Decodes the `.rrd` file at `path` ([`Error::Recording`] if it is not one).
pub fn read_recording(path: impl AsRef<Path>) -> Result<RecordingSummary> {
    let path = path.as_ref();
    let target = path.display().to_string();
    let err = |e: &dyn std::fmt::Display| Error::Recording {
        target: target.clone(),
        message: e.to_string(),
    };
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let decoder = DecoderApp::decode_eager(std::io::BufReader::new(file)).map_err(|e| err(&e))?;
    let mut summary = RecordingSummary::default();
    for msg in decoder {
        let msg = msg.map_err(|e| err(&e))?;
        let LogMsg::ArrowMsg(_, arrow) = msg else {
            continue;
        };
        let chunk = Chunk::from_arrow_msg(&arrow).map_err(|e| err(&e))?;
        summary.chunks += 1;
        let e = summary
            .entities
            .entry(chunk.entity_path().to_string())
            .or_default();
        for d in chunk.components().component_descriptors() {
            e.components.insert(d.display_name().to_string());
        }
        if chunk.is_static() {
            e.static_rows += chunk.num_rows();
        }
        for (name, col) in chunk.timelines() {
            *e.temporal_rows.entry(name.to_string()).or_default() += col.num_rows();
            e.times
                .entry(name.to_string())
                .or_default()
                .extend(col.times_raw().iter().copied());
        }
    }
    Ok(summary)
}
