//! `helirig replay FILE.bin`: re-streams a `--record` file to Rerun with the same entity paths,
//! timelines and properties as the live run.

use super::{RecordingInfo, Sink, Viz, VizError, VizReport};
use crate::recording;
use std::path::Path;

/// Re-streams the recording at `file` to the sink that `sink` chooses for the run's scenario.
///
/// # Errors
/// [`VizError`] if the file cannot be read or the sink cannot be opened.
pub fn replay(file: &Path, sink: impl FnOnce(&str) -> Sink) -> Result<VizReport, VizError> {
    let (header, records) = recording::read(file)?;
    let config = header.config().map_err(|e| VizError::Decode {
        path: file.to_owned(),
        reason: format!("the recording's configuration: {e}"),
    })?;
    let info = RecordingInfo {
        model: config.model.clone(),
        model_source: header.model_source.clone(),
        scenario: config.scenario.clone(),
        controller: config.controller.kind.name().to_owned(),
        seed: config.seed,
        run_id: header.run_id.clone(),
    };
    let mut viz = Viz::start(sink(&info.scenario), &info)?;
    let (t0, k0) = records.first().map_or((0.0, 0), |r| (r.sim_time_s, r.tick));
    viz.event(t0, k0, &format!("start (replay of {})", file.display()));
    for r in &records {
        viz.record_blocking(r);
    }
    let (t1, k1) = records.last().map_or((0.0, 0), |r| (r.sim_time_s, r.tick));
    viz.event(t1, k1, &format!("stop: {} ticks replayed", records.len()));
    viz.finish()
}
