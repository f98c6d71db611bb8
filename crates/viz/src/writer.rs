//! The logging thread: collects ticks from the queue into batches and sends each batch's time
//! series as columns ([`crate::columns`]); the 3-D paths as growing line strips, refreshed once
//! per simulated second and at the end; the events, the state lanes and the markers
//! ([`crate::timeline`]) as they come.

use super::columns::Columns;
use super::path3d::Trace;
use super::paths::{self, Mark};
use super::sink::Opened;
use super::timeline::{self, ControllerLane, Dropouts};
use super::{Msg, VizError, VizReport, style};
use record::{EventKind, TickRecord};
use rerun::{
    LineStrips3D, Points3D, RecordingStream, RecordingStreamError, Scalars, StateChange,
    TextLogLevel,
};
use std::collections::BTreeSet;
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

type Sent = Result<(), RecordingStreamError>;

/// An event waiting for its tick's record: events come before the records of their tick are
/// complete, and the lane and the markers need the records up to it (which controller flies,
/// where the reference and the inputs are).
#[derive(Debug, Clone)]
struct Pending {
    tick: u64,
    sim_time_s: f64,
    kind: EventKind,
    text: String,
}

/// The logging thread's state.
struct Writer {
    rec: RecordingStream,
    batch: Vec<TickRecord>,
    columns: Columns,
    reference: Trace,
    vehicle: Trace,
    ticks: u64,
    last: Option<TickRecord>,
    paths_sent_at: Option<u64>,
    lane: ControllerLane,
    dropouts: Dropouts,
    pending: Vec<Pending>,
    styled_marks: BTreeSet<String>,
}

impl Writer {
    fn new(rec: RecordingStream, controller: &str) -> Self {
        Self {
            rec,
            batch: Vec::with_capacity(MAX_BATCH),
            columns: Columns::default(),
            reference: Trace::default(),
            vehicle: Trace::default(),
            ticks: 0,
            last: None,
            paths_sent_at: None,
            lane: ControllerLane::new(controller),
            dropouts: Dropouts::default(),
            pending: Vec::new(),
            styled_marks: BTreeSet::new(),
        }
    }

    fn time(&self, tick: u64, sim_time_s: f64) {
        self.rec.set_duration_secs(paths::SIM_TIME, sim_time_s);
        self.rec.set_time_sequence(paths::TICK, tick as i64);
    }

    fn flush(&mut self) -> Sent {
        if self.batch.is_empty() {
            return Ok(());
        }
        let b = std::mem::take(&mut self.batch);
        self.columns.send(&self.rec, &b)?;
        self.send_positions(&b)?;
        for r in &b {
            self.follow(r)?;
            self.apply_pending(r, false)?;
        }
        self.last = b.last().cloned();
        self.batch = b;
        self.batch.clear();
        Ok(())
    }

    /// The lanes and the dropouts' events and markers at record `r`.
    fn follow(&mut self, r: &TickRecord) -> Sent {
        if let Some(name) = self.lane.on_record(r.controller_id) {
            self.state(paths::CONTROLLER_ACTIVE, r.tick, r.sim_time_s, &name)?;
        }
        if let Some(change) = self.dropouts.on_record(r.sim_time_s, r.dropped_mask) {
            self.state(paths::SENSORS_DROPOUT, r.tick, r.sim_time_s, &change.state)?;
            for text in &change.texts {
                self.text(
                    paths::EVENTS,
                    r.tick,
                    r.sim_time_s,
                    text,
                    TextLogLevel::WARN,
                )?;
            }
            if !change.texts.is_empty() {
                self.marks(r, Mark::Dropout)?;
            }
        }
        Ok(())
    }

    /// The events up to record `r`'s tick (`all`: every event left, at the end of the run):
    /// their lane states, and their markers placed on `r`.
    fn apply_pending(&mut self, r: &TickRecord, all: bool) -> Sent {
        let due = self
            .pending
            .iter()
            .take_while(|p| all || p.tick <= r.tick)
            .count();
        for p in self.pending.drain(..due).collect::<Vec<_>>() {
            if let Some(state) = self.lane.on_event(&p.text) {
                self.state(paths::CONTROLLER_ACTIVE, p.tick, p.sim_time_s, &state)?;
            }
            if let Some(kind) = timeline::mark_of(p.kind, &p.text) {
                self.marks(r, kind)?;
            }
        }
        Ok(())
    }

    /// A marker of `kind` on every tracking plot (at the reference) and input plot (at the
    /// applied input), at record `r`'s tick.
    fn marks(&mut self, r: &TickRecord, kind: Mark) -> Sent {
        self.time(r.tick, r.sim_time_s);
        let mut at = r.reference_ftps.to_vec();
        at.extend(r.applied_rad.iter().map(|u| u.to_degrees()));
        for (plot, y) in paths::marked_plots().iter().zip(at) {
            let path = paths::mark(plot, kind);
            if self.styled_marks.insert(path.clone()) {
                style::mark(&self.rec, &path, kind)?;
            }
            self.rec.log(path, &Scalars::new([y]))?;
        }
        Ok(())
    }

    fn state(&self, path: &str, tick: u64, sim_time_s: f64, state: &str) -> Sent {
        self.time(tick, sim_time_s);
        self.rec.log(path, &StateChange::single(state))
    }

    fn text(&self, path: &str, tick: u64, sim_time_s: f64, text: &str, level: &str) -> Sent {
        self.time(tick, sim_time_s);
        self.rec
            .log(path, &rerun::TextLog::new(text).with_level(level))
    }

    /// The vehicle and the target in 3-D, and every `PATH_EVERY_TICKS` ticks the paths.
    fn send_positions(&mut self, b: &[TickRecord]) -> Sent {
        let index = super::columns::index(b.iter());
        let positions = b.iter().map(|r| f32x3(r.position_world_ft));
        self.rec.send_columns(
            paths::VEHICLE,
            index.clone(),
            Points3D::new(positions).columns_of_unit_batches()?,
        )?;
        let targets = b.iter().map(|r| f32x3(r.target_world_ft));
        self.rec.send_columns(
            paths::TARGET,
            index,
            Points3D::new(targets).columns_of_unit_batches()?,
        )?;
        for r in b {
            self.reference.push(r.tick, f32x3(r.target_world_ft));
            self.vehicle.push(r.tick, f32x3(r.position_world_ft));
            self.ticks += 1;
            if r.tick.is_multiple_of(PATH_EVERY_TICKS) {
                self.send_paths(r.tick, r.sim_time_s)?;
            }
        }
        Ok(())
    }

    fn send_paths(&mut self, tick: u64, sim_time_s: f64) -> Sent {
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

    fn event(&mut self, sim_time_s: f64, tick: u64, kind: EventKind, text: &str) -> Sent {
        // Not a flush of the batch: an event has its own time stamps, and a flush here put a
        // burst of encoding on the tick of every swap and fault.
        let level = match kind {
            EventKind::Fault | EventKind::Death | EventKind::Safety => TextLogLevel::WARN,
            EventKind::Run | EventKind::Swap | EventKind::Note => TextLogLevel::INFO,
        };
        let path = if kind == EventKind::Safety {
            paths::SAFETY_EVENTS
        } else {
            paths::EVENTS
        };
        self.text(path, tick, sim_time_s, text, level)?;
        // In tick order: the events of a tick come in order, and a tick's after the last's.
        let at = self.pending.partition_point(|p| p.tick <= tick);
        self.pending.insert(
            at,
            Pending {
                tick,
                sim_time_s,
                kind,
                text: text.to_owned(),
            },
        );
        Ok(())
    }

    fn finish(&mut self, dropped: u64) -> Sent {
        self.flush()?;
        if let Some(last) = self.last.take() {
            self.apply_pending(&last, true)?;
            if self.paths_sent_at != Some(last.tick) {
                self.send_paths(last.tick, last.sim_time_s)?;
            }
        }
        let props = rerun::AnyValues::default()
            .with_component::<rerun::components::Text>("ticks", [self.ticks.to_string()])
            .with_component::<rerun::components::Text>("dropped_samples", [dropped.to_string()]);
        self.rec.send_property("helirig_stream", &props)
    }
}

/// The thread's body: until `Finish` or until the sender is gone.
pub(super) fn run(
    opened: Opened,
    rx: &Receiver<Msg>,
    controller: &str,
) -> Result<VizReport, VizError> {
    let mut w = Writer::new(opened.rec.clone(), controller);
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
