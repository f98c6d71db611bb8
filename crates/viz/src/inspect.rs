//! Reads an `.rrd` back with Rerun's own decoder (`re_log_encoding`), for tests and checks:
//! rows per entity, the timelines, the recording properties, text entries, and the newest line
//! strip of each path.

use super::VizError;
use rerun::external::arrow::array::Array as _;
use rerun::external::arrow::datatypes::DataType;
use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use std::collections::{BTreeMap, BTreeSet};
use std::io::BufReader;
use std::path::Path;

/// What an `.rrd` holds, per entity path (written without the leading `/`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RrdSummary {
    /// Rows of temporal data per entity.
    pub temporal_rows: BTreeMap<String, usize>,
    /// Entities with static data.
    pub static_entities: BTreeSet<String>,
    /// Timelines used by temporal data.
    pub timelines: BTreeSet<String>,
    /// Recording properties: `"<property>/<field>"` → text.
    pub properties: BTreeMap<String, String>,
    /// Text log entries per entity, in time order (a tick's in file order).
    pub texts: BTreeMap<String, Vec<String>>,
    /// State changes per entity (a state timeline's lane), in time order.
    pub states: BTreeMap<String, Vec<String>>,
    /// Per entity with line strips: (tick, the last strip's vertices) at the greatest tick.
    pub last_strip: BTreeMap<String, (i64, Vec<[f32; 3]>)>,
    /// Whether a blueprint was stored alongside the recording.
    pub has_blueprint: bool,
    /// The text entries and the state changes with their ticks.
    timed_texts: BTreeMap<String, Vec<(i64, String)>>,
    timed_states: BTreeMap<String, Vec<(i64, String)>>,
}

fn name(chunk: &Chunk) -> String {
    chunk
        .entity_path()
        .to_string()
        .trim_start_matches('/')
        .to_owned()
}

impl RrdSummary {
    fn add(&mut self, chunk: &Chunk) {
        let entity = name(chunk);
        let texts = chunk
            .iter_component::<rerun::components::Text>(rerun::TextLog::descriptor_text().component)
            .flat_map(|batch| {
                batch
                    .iter()
                    .map(|t| t.as_str().to_owned())
                    .collect::<Vec<_>>()
            });
        if chunk.is_static() {
            if let Some(prop) = entity.strip_prefix("__properties") {
                let prop = prop.trim_start_matches('/');
                for d in chunk.component_descriptors() {
                    // Rerun's own properties (e.g. the start time) are not text: reading them
                    // as Text would be a deserialization error (a debug-build panic in re_chunk).
                    let is_text = chunk.raw_component_array(d.component).is_some_and(|a| {
                        matches!(a.data_type(), DataType::Utf8 | DataType::LargeUtf8)
                    });
                    if !is_text {
                        continue;
                    }
                    let values: Vec<String> = chunk
                        .iter_component::<rerun::components::Text>(d.component)
                        .flat_map(|b| b.iter().map(|t| t.as_str().to_owned()).collect::<Vec<_>>())
                        .collect();
                    if let Some(v) = values.last() {
                        self.properties
                            .insert(format!("{prop}/{}", d.component), v.clone());
                    }
                }
            }
            self.static_entities.insert(entity);
            return;
        }
        let ticks = chunk
            .timelines()
            .iter()
            .find(|(n, _)| n.as_str() == super::paths::TICK)
            .map(|(_, c)| c.times_raw().to_vec())
            .unwrap_or_default();
        let texts: Vec<(i64, String)> = ticks.iter().copied().zip(texts).collect();
        if !texts.is_empty() {
            merge(&mut self.timed_texts, &mut self.texts, &entity, texts);
        }
        self.add_states(chunk, &entity, &ticks);
        *self.temporal_rows.entry(entity.clone()).or_default() += chunk.num_rows();
        self.timelines
            .extend(chunk.timelines().keys().map(|t| t.as_str().to_owned()));
        let strips = chunk.iter_component::<rerun::components::LineStrip3D>(
            rerun::LineStrips3D::descriptor_strips().component,
        );
        for (tick, batch) in ticks.iter().zip(strips) {
            let Some(strip) = batch.last() else { continue };
            let newer = self
                .last_strip
                .get(&entity)
                .is_none_or(|(t, _)| *tick >= *t);
            if newer {
                let points = strip.0.iter().map(|v| v.0).collect();
                self.last_strip.insert(entity.clone(), (*tick, points));
            }
        }
    }
}

impl RrdSummary {
    /// The chunk's state changes, merged into the entity's by time (chunks may come out of
    /// order: a lane's state can be logged from an event before the records of its tick).
    fn add_states(&mut self, chunk: &Chunk, entity: &str, ticks: &[i64]) {
        let component = rerun::StateChange::descriptor_state().component;
        let found: Vec<(i64, String)> = ticks
            .iter()
            .zip(chunk.iter_component::<rerun::components::Text>(component))
            .flat_map(|(t, b)| {
                b.iter()
                    .map(|s| (*t, s.as_str().to_owned()))
                    .collect::<Vec<_>>()
            })
            .collect();
        if !found.is_empty() {
            merge(&mut self.timed_states, &mut self.states, entity, found);
        }
    }
}

/// Adds `found` to `entity`'s timed entries, and sets its entries in time order (a tick's in
/// file order).
fn merge(
    timed: &mut BTreeMap<String, Vec<(i64, String)>>,
    ordered: &mut BTreeMap<String, Vec<String>>,
    entity: &str,
    found: Vec<(i64, String)>,
) {
    let all = timed.entry(entity.to_owned()).or_default();
    all.extend(found);
    all.sort_by_key(|(t, _)| *t);
    ordered.insert(
        entity.to_owned(),
        all.iter().map(|(_, s)| s.clone()).collect(),
    );
}

/// Decodes `path`.
///
/// # Errors
/// [`VizError::Decode`] for I/O, a file that is not an `.rrd`, or a damaged one.
pub fn read_rrd(path: &Path) -> Result<RrdSummary, VizError> {
    let fail = |reason: String| VizError::Decode {
        path: path.to_owned(),
        reason,
    };
    let file = std::fs::File::open(path).map_err(|e| fail(e.to_string()))?;
    let mut summary = RrdSummary::default();
    for msg in DecoderApp::decode_lazy(BufReader::new(file)) {
        match msg.map_err(|e| fail(e.to_string()))? {
            LogMsg::ArrowMsg(store, arrow) => {
                if store.is_blueprint() {
                    summary.has_blueprint = true;
                    continue;
                }
                let chunk = Chunk::from_arrow_msg(&arrow).map_err(|e| fail(e.to_string()))?;
                summary.add(&chunk);
            }
            LogMsg::SetStoreInfo(_) | LogMsg::BlueprintActivationCommand(_) => {}
        }
    }
    Ok(summary)
}
