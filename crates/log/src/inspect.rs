//! Reading a recording back without a viewer: rows per entity path, for tests and quick checks.

use std::collections::BTreeMap;

use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};

use super::LogError;

/// Summed rows per entity path of a recording, split into static and temporal rows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RowCounts {
    /// Rows logged with `log_static`.
    pub static_rows: BTreeMap<String, usize>,
    /// Rows on a timeline.
    pub temporal_rows: BTreeMap<String, usize>,
    /// Rows of the blueprint (viewer layout) sent with the recording, all entities together.
    pub blueprint_rows: usize,
    /// The earliest time of each entity's rows on the `sim_time` timeline (s).
    pub first_sim_time_s: BTreeMap<String, f64>,
    /// Every value of each time series (the `Scalars` rows), in logging order.
    pub scalars: BTreeMap<String, Vec<f64>>,
}

impl RowCounts {
    /// Temporal rows of `path` (0 if never logged).
    pub fn temporal(&self, path: &str) -> usize {
        self.temporal_rows.get(path).copied().unwrap_or(0)
    }

    /// Static rows of `path` (0 if never logged).
    pub fn static_(&self, path: &str) -> usize {
        self.static_rows.get(path).copied().unwrap_or(0)
    }

    /// Every entity path that has any row.
    pub fn paths(&self) -> Vec<String> {
        let mut all: Vec<String> = self
            .static_rows
            .keys()
            .chain(self.temporal_rows.keys())
            .cloned()
            .collect();
        all.sort();
        all.dedup();
        all
    }
}

/// Decodes `.rrd` bytes (a file, or a memory sink's `drain_as_bytes()`) and sums the rows per
/// entity path of the recording; the blueprint's entities (`/viewport`, `/view/...`,
/// `/container/...`) are left out. Paths are written without the leading `/` (`world/frame_o`), as
/// they are logged.
pub fn rows_per_entity(rrd: &[u8]) -> Result<RowCounts, LogError> {
    let decoder =
        DecoderApp::decode_eager(std::io::BufReader::new(rrd)).map_err(|e| LogError::Decode {
            reason: e.to_string(),
        })?;
    let mut counts = RowCounts::default();
    for msg in decoder {
        let msg = msg.map_err(|e| LogError::Decode {
            reason: e.to_string(),
        })?;
        let LogMsg::ArrowMsg(store_id, arrow) = msg else {
            continue;
        };
        let chunk = Chunk::from_arrow_msg(&arrow).map_err(|e| LogError::Decode {
            reason: e.to_string(),
        })?;
        if store_id.kind() != rerun::StoreKind::Recording {
            counts.blueprint_rows += chunk.num_rows();
            continue;
        }
        let path = chunk.entity_path().to_string();
        let path = path.trim_start_matches('/').to_string();
        for column in chunk.timelines().values() {
            if column.name() == "sim_time" {
                let t = column.time_range().min().as_i64() as f64 * 1e-9;
                let first = counts.first_sim_time_s.entry(path.clone()).or_insert(t);
                *first = first.min(t);
            }
        }
        for id in chunk.components_identifiers() {
            if id.as_str().ends_with("scalars") {
                let values = counts.scalars.entry(path.clone()).or_default();
                for slice in chunk.iter_slices::<f64>(id) {
                    values.extend_from_slice(slice);
                }
            }
        }
        let map = if chunk.is_static() {
            &mut counts.static_rows
        } else {
            &mut counts.temporal_rows
        };
        *map.entry(path).or_default() += chunk.num_rows();
    }
    Ok(counts)
}
