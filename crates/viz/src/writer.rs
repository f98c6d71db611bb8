//! The logging thread: collects ticks from the queue into columns and sends each series as one
//! chunk per batch (`send_columns`); the 3-D paths as growing line strips, refreshed once per
//! simulated second and at the end.

use super::path3d::Trace;
use super::sink::Opened;
use super::{Msg, VizError, VizReport, paths};
use plant::model::ix;
use record::TickRecord;
use rerun::{LineStrips3D, Points3D, RecordingStream, RecordingStreamError, Scalars, TimeColumn};
use std::sync::mpsc::{Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};

/// To a viewer, a batch is sent at least this often (wall time), so the view lags by no more.
const VIEWER_FLUSH_EVERY: Duration = Duration::from_millis(200);
/// To a file, batches are larger: every chunk carries its own schema, so small ones bloat it.
const FILE_FLUSH_EVERY: Duration = Duration::from_secs(5);
/// A batch is sent when it holds this many ticks.
const MAX_BATCH: usize = 1000;
/// The 3-D paths are re-sent every this many ticks.
const PATH_EVERY_TICKS: u64 = 100;
fn f32x3(v: [f64; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}

/// The logging thread's state.
struct Writer {
    rec: RecordingStream,
    batch: Vec<TickRecord>,
    reference: Trace,
    vehicle: Trace,
    misses: u64,
    ticks: u64,
    last: Option<(u64, f64)>,
    paths_sent_at: Option<u64>,
}

impl Writer {
    fn time(&self, tick: u64, sim_time_s: f64) {
        self.rec.set_duration_secs(paths::SIM_TIME, sim_time_s);
        self.rec.set_time_sequence(paths::TICK, tick as i64);
    }

    fn column(
        &self,
        path: &str,
        index: &[TimeColumn; 2],
        values: Vec<f64>,
    ) -> Result<(), RecordingStreamError> {
        self.rec.send_columns(
            path,
            index.clone(),
            Scalars::new(values).columns_of_unit_batches()?,
        )
    }

    fn flush(&mut self) -> Result<(), RecordingStreamError> {
        if self.batch.is_empty() {
            return Ok(());
        }
        let b = std::mem::take(&mut self.batch);
        let index = [
            TimeColumn::new_duration_secs(paths::SIM_TIME, b.iter().map(|r| r.sim_time_s)),
            TimeColumn::new_sequence(paths::TICK, b.iter().map(|r| r.tick as i64)),
        ];
        self.send_velocities(&b, &index)?;
        self.send_tracking(&b, &index)?;
        self.send_inputs(&b, &index)?;
        self.send_timing(&b, &index)?;
        self.send_positions(&b, &index)?;
        self.batch = b;
        self.batch.clear();
        Ok(())
    }

    /// The velocity plots: reference, true, measured and estimated, and the estimator's error.
    fn send_velocities(
        &mut self,
        b: &[TickRecord],
        index: &[TimeColumn; 2],
    ) -> Result<(), RecordingStreamError> {
        let col = |f: &dyn Fn(&TickRecord) -> f64| b.iter().map(f).collect::<Vec<f64>>();
        for (a, axis) in paths::AXES.iter().enumerate() {
            let state = [ix::U, ix::V, ix::W][a];
            self.column(
                &paths::velocity(axis, "reference"),
                index,
                col(&|r| r.reference_ftps[a]),
            )?;
            self.column(
                &paths::velocity(axis, "true"),
                index,
                col(&|r| r.true_state[state]),
            )?;
            self.column(
                &paths::velocity(axis, "measured"),
                index,
                col(&|r| r.measured_ftps[a]),
            )?;
            self.column(
                &paths::velocity(axis, "estimate"),
                index,
                col(&|r| r.estimate[state]),
            )?;
            self.column(
                &paths::estimator_error(axis),
                index,
                col(&|r| r.estimate[state] - r.true_state[state]),
            )?;
        }
        Ok(())
    }

    /// The world-frame position error and the heading.
    fn send_tracking(
        &mut self,
        b: &[TickRecord],
        index: &[TimeColumn; 2],
    ) -> Result<(), RecordingStreamError> {
        let col = |f: &dyn Fn(&TickRecord) -> f64| b.iter().map(f).collect::<Vec<f64>>();
        for (a, axis) in paths::POSITION_AXES.iter().enumerate() {
            self.column(
                &paths::position_error(axis),
                index,
                col(&|r| r.position_world_ft[a] - r.target_world_ft[a]),
            )?;
        }
        self.column(
            paths::HEADING,
            index,
            col(&|r| r.attitude_rad[2].to_degrees()),
        )?;
        Ok(())
    }

    /// The applied inputs with their ±30° limits.
    fn send_inputs(
        &mut self,
        b: &[TickRecord],
        index: &[TimeColumn; 2],
    ) -> Result<(), RecordingStreamError> {
        let col = |f: &dyn Fn(&TickRecord) -> f64| b.iter().map(f).collect::<Vec<f64>>();
        let limit = paths::INPUT_LIMIT_DEG;
        for (i, input) in paths::INPUTS.iter().enumerate() {
            self.column(
                &paths::control(input),
                index,
                col(&|r| r.applied_rad[i].to_degrees()),
            )?;
            self.column(
                &paths::control_limit(input, true),
                index,
                vec![limit; b.len()],
            )?;
            self.column(
                &paths::control_limit(input, false),
                index,
                vec![-limit; b.len()],
            )?;
        }
        Ok(())
    }

    /// Loop latency, tick jitter and the running count of deadline misses.
    fn send_timing(
        &mut self,
        b: &[TickRecord],
        index: &[TimeColumn; 2],
    ) -> Result<(), RecordingStreamError> {
        let col = |f: &dyn Fn(&TickRecord) -> f64| b.iter().map(f).collect::<Vec<f64>>();
        self.column(
            &paths::timing("loop_latency_us"),
            index,
            col(&|r| r.loop_latency_us),
        )?;
        self.column(
            &paths::timing("tick_jitter_us"),
            index,
            col(&|r| r.tick_jitter_us),
        )?;
        let mut misses = self.misses;
        let cumulative: Vec<f64> = b
            .iter()
            .map(|r| {
                misses += u64::from(r.held);
                misses as f64
            })
            .collect();
        self.misses = misses;
        self.column(&paths::timing("deadline_misses"), index, cumulative)?;
        Ok(())
    }

    /// The vehicle and the target in 3-D, and every `PATH_EVERY_TICKS` ticks the paths.
    fn send_positions(
        &mut self,
        b: &[TickRecord],
        index: &[TimeColumn; 2],
    ) -> Result<(), RecordingStreamError> {
        let positions = b.iter().map(|r| f32x3(r.position_world_ft));
        self.rec.send_columns(
            paths::VEHICLE,
            index.clone(),
            Points3D::new(positions).columns_of_unit_batches()?,
        )?;
        let targets = b.iter().map(|r| f32x3(r.target_world_ft));
        self.rec.send_columns(
            paths::TARGET,
            index.clone(),
            Points3D::new(targets).columns_of_unit_batches()?,
        )?;
        for r in b {
            self.reference.push(r.tick, f32x3(r.target_world_ft));
            self.vehicle.push(r.tick, f32x3(r.position_world_ft));
            self.ticks += 1;
            self.last = Some((r.tick, r.sim_time_s));
            if r.tick.is_multiple_of(PATH_EVERY_TICKS) {
                self.send_paths(r.tick, r.sim_time_s)?;
            }
        }
        Ok(())
    }

    fn send_paths(&mut self, tick: u64, sim_time_s: f64) -> Result<(), RecordingStreamError> {
        self.time(tick, sim_time_s);
        self.rec.log(
            paths::REFERENCE_PATH,
            &LineStrips3D::new([self.reference.strip()]),
        )?;
        self.rec.log(
            paths::VEHICLE_PATH,
            &LineStrips3D::new([self.vehicle.strip()]),
        )?;
        self.paths_sent_at = Some(tick);
        Ok(())
    }

    fn event(
        &mut self,
        sim_time_s: f64,
        tick: u64,
        kind: record::EventKind,
        text: &str,
    ) -> Result<(), RecordingStreamError> {
        use record::EventKind;
        // Not a flush of the batch: an event has its own time stamps, and a flush here put a
        // burst of encoding on the tick of every swap and fault.
        self.time(tick, sim_time_s);
        let level = match kind {
            EventKind::Fault | EventKind::Death | EventKind::Safety => rerun::TextLogLevel::WARN,
            EventKind::Run | EventKind::Swap | EventKind::Note => rerun::TextLogLevel::INFO,
        };
        let path = if kind == EventKind::Safety {
            paths::SAFETY_EVENTS
        } else {
            paths::EVENTS
        };
        self.rec
            .log(path, &rerun::TextLog::new(text).with_level(level))
    }

    fn finish(&mut self, dropped: u64) -> Result<(), RecordingStreamError> {
        self.flush()?;
        if let Some((tick, t)) = self.last
            && self.paths_sent_at != Some(tick)
        {
            self.send_paths(tick, t)?;
        }
        let props = rerun::AnyValues::default()
            .with_component::<rerun::components::Text>("ticks", [self.ticks.to_string()])
            .with_component::<rerun::components::Text>("dropped_samples", [dropped.to_string()]);
        self.rec.send_property("helirig_stream", &props)
    }
}

/// The thread's body: until `Finish` or until the sender is gone.
pub(super) fn run(opened: Opened, rx: &Receiver<Msg>) -> Result<VizReport, VizError> {
    let mut w = Writer {
        rec: opened.rec.clone(),
        batch: Vec::with_capacity(MAX_BATCH),
        reference: Trace::default(),
        vehicle: Trace::default(),
        misses: 0,
        ticks: 0,
        last: None,
        paths_sent_at: None,
    };
    let every = if opened.saved_to.is_some() {
        FILE_FLUSH_EVERY
    } else {
        VIEWER_FLUSH_EVERY
    };
    let mut deadline = Instant::now() + every;
    let mut dropped = 0;
    let result = loop {
        let step = match rx.recv_timeout(deadline.saturating_duration_since(Instant::now())) {
            Ok(Msg::Tick(r)) => {
                w.batch.push(r);
                if w.batch.len() >= MAX_BATCH {
                    w.flush()
                } else {
                    Ok(())
                }
            }
            Ok(Msg::Event {
                sim_time_s,
                tick,
                kind,
                text,
            }) => w.event(sim_time_s, tick, kind, &text),
            Ok(Msg::Finish { dropped: d }) => {
                dropped = d;
                break Ok(());
            }
            Err(RecvTimeoutError::Timeout) => {
                deadline = Instant::now() + every;
                w.flush()
            }
            Err(RecvTimeoutError::Disconnected) => break Ok(()),
        };
        if let Err(e) = step {
            break Err(e);
        }
    };
    let result = result.and_then(|()| w.finish(dropped));
    let flushed = opened.rec.flush_with_timeout(Duration::from_secs(10));
    let report = VizReport {
        dropped,
        ticks: w.ticks,
        saved_to: opened.saved_to.clone(),
        target: opened.target.clone(),
        warning: None,
    };
    let error = result.err().map(|e| opened.error(e));
    // The last handles: dropping them closes the sink (a file gets its footer).
    drop(w);
    let Opened {
        rec,
        target,
        saved_to,
    } = opened;
    drop(rec);
    if let Some(e) = error {
        return Err(e);
    }
    match flushed {
        Ok(()) => Ok(report),
        Err(e) if saved_to.is_some() => Err(VizError::Flush {
            target,
            reason: e.to_string(),
        }),
        Err(e) => Ok(VizReport {
            warning: Some(format!("{target}: not all data reached the viewer: {e}")),
            ..report
        }),
    }
}
