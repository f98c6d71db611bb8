//! `helirig replay FILE.bin`: re-streams a `--record` file to Rerun with the same entity paths,
//! timelines and properties as the live run.

use super::{RerunProperties, Sink, Viz, VizError, VizReport};
use record::file as record_file;
use std::path::Path;

/// Re-streams the recording at `file` to the sink that `sink` chooses for the run's scenario,
/// one record at a time. A file that ends inside a record (a run killed while writing) replays
/// the records before and reports where it was cut.
///
/// # Errors
/// [`VizError`] if the file cannot be read or is not a recording, or the sink cannot be opened.
pub fn replay(
    file: &Path,
    sink: impl FnOnce(&str) -> Sink,
) -> Result<(VizReport, Option<record_file::Cut>), VizError> {
    let (header, mut reader) = record_file::Reader::open(file)?;
    let config = header.config().map_err(|e| VizError::Decode {
        path: file.to_owned(),
        reason: format!("the recording's configuration: {e}"),
    })?;
    let info = RerunProperties {
        model: config.model.clone(),
        model_source: header.model_source.clone(),
        scenario: config.scenario.clone(),
        controller: config.controller.kind.name().to_owned(),
        seed: config.seed,
        run_id: header.run_id.clone(),
    };
    let mut viz = Viz::start(sink(&info.scenario), &info)?;
    let mut first = true;
    let mut last = (0.0, 0);
    let mut count = 0u64;
    let cut = loop {
        match reader.next_record()? {
            Ok(Some(r)) => {
                if first {
                    viz.event(
                        r.sim_time_s,
                        r.tick,
                        record::EventKind::Run,
                        &format!("start (replay of {})", file.display()),
                    );
                    first = false;
                }
                last = (r.sim_time_s, r.tick);
                count += 1;
                viz.record_blocking(&r);
            }
            Ok(None) => break None,
            Err(cut) => break Some(cut),
        }
    };
    let end = match &cut {
        Some(c) => format!("stop: {count} ticks replayed, the file is {c}"),
        None => format!("stop: {count} ticks replayed"),
    };
    viz.event(last.0, last.1, record::EventKind::Run, &end);
    Ok((viz.finish()?, cut))
}
