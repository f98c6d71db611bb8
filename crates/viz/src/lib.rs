//! Streaming a run to Rerun, off the loop's critical path: the loop hands each tick to a bounded
//! queue without ever waiting (a full queue drops the sample and counts it), and a logging thread
//! batches the ticks into columns for the viewer or an `.rrd` file. Entity paths: [`paths`].

pub mod designs;
pub mod inspect;
mod path3d;
pub mod paths;
mod replay;
mod sink;
mod style;
mod writer;

pub use replay::replay;
pub use sink::Sink;
pub(crate) use sink::VIEWER_INSTALL_HINT;

use record::TickRecord;
use std::path::PathBuf;
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::thread::JoinHandle;

/// Ticks the queue holds before samples are dropped (82 s at 100 Hz, about 4 MB).
pub(crate) const QUEUE_TICKS: usize = 8192;

/// The exact Rerun version this build speaks; the viewer must match.
pub(crate) const RERUN_VERSION: &str = "0.36.3";

/// The git revision helirig was built from (`git rev-parse --short HEAD`), or "unknown".
pub(crate) const GIT_REVISION: &str = match option_env!("HELIRIG_GIT_REVISION") {
    Some(r) => r,
    None => "unknown",
};

/// What the recording says about the run (its recording properties).
#[derive(Debug, Clone, PartialEq)]
pub struct RerunProperties {
    /// Model name.
    pub model: String,
    /// The model's provenance line.
    pub model_source: String,
    /// Scenario name.
    pub scenario: String,
    /// Controller kind at the start.
    pub controller: String,
    /// Noise seed.
    pub seed: u64,
    /// The rig's run id.
    pub run_id: String,
}

/// Why streaming to Rerun failed.
#[derive(Debug, thiserror::Error)]
pub enum VizError {
    /// `--spawn` without a viewer on PATH.
    #[error(
        "cannot spawn the Rerun viewer: `rerun` is not on PATH; install it with `{VIEWER_INSTALL_HINT}`"
    )]
    ViewerNotFound,
    /// The Rerun SDK refused (bad address, file not writable, viewer failed to start, …).
    #[error("rerun ({target}): {source}")]
    Rerun {
        /// The sink.
        target: String,
        /// The SDK's error.
        source: Box<rerun::RecordingStreamError>,
    },
    /// `runs/` could not be created.
    #[error("{path}: cannot create the directory for the recording")]
    Dir {
        /// The directory.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Data could not be flushed to a file sink.
    #[error("rerun ({target}): cannot flush: {reason}")]
    Flush {
        /// The sink.
        target: String,
        /// Why.
        reason: String,
    },
    /// The logging thread could not be started or died.
    #[error("rerun logging thread: {0}")]
    Thread(String),
    /// The `--record` file to replay.
    #[error(transparent)]
    Recording(#[from] record::file::RecordFileError),
    /// An `.rrd` file that cannot be read back.
    #[error("{path}: cannot decode the rrd: {reason}")]
    Decode {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

impl VizError {
    /// Whether the user's file is at fault (a recording or `.rrd` that is missing or damaged).
    pub fn is_user_error(&self) -> bool {
        matches!(self, VizError::Recording(_) | VizError::Decode { .. })
    }
}

/// How the stream ended.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct VizReport {
    /// Samples (ticks and events) dropped because the queue was full.
    pub dropped: u64,
    /// Ticks streamed.
    pub ticks: u64,
    /// The `.rrd` file written, if the sink was a file.
    pub saved_to: Option<PathBuf>,
    /// Where the data went, for people ("viewer at …", "file …").
    pub target: String,
    /// A problem that did not lose the run (e.g. a viewer that went away).
    pub warning: Option<String>,
}

/// One message to the logging thread.
#[derive(Debug)]
#[expect(
    clippy::large_enum_variant,
    reason = "a tick travels by value: boxing it would allocate on the loop's critical path"
)]
enum Msg {
    Tick(TickRecord),
    Event {
        sim_time_s: f64,
        tick: u64,
        kind: record::EventKind,
        text: String,
    },
    Finish {
        dropped: u64,
    },
}

/// A live stream to Rerun. Create with [`Viz::start`], feed with [`Viz::record`], end with
/// [`Viz::finish`].
#[derive(Debug)]
pub struct Viz {
    tx: Option<SyncSender<Msg>>,
    thread: Option<JoinHandle<Result<VizReport, VizError>>>,
    dropped: u64,
}

/// Niceness of the logging thread and of the threads Rerun starts from it (Linux: per thread;
/// raising it needs no privilege). A viewer started by `--spawn` inherits it too, which keeps
/// its rendering from competing with a real-time run on a small machine.
pub const LOGGING_NICE: i32 = 10;

fn lower_priority() {
    // Best effort: if the OS refuses, the recording is the same, only the loop has less room.
    let _ = rustix::process::setpriority_process(None, LOGGING_NICE);
}

impl Viz {
    /// Opens `sink`, sends the recording properties, the styling and the blueprint, and starts
    /// the logging thread.
    ///
    /// The logging thread runs at a lower CPU priority ([`LOGGING_NICE`]) and opens the sink
    /// itself, so that Rerun's own threads (batcher, encoder, file or network writer), which it
    /// starts, inherit that priority: encoding a batch costs milliseconds of CPU, and on a
    /// 2-core machine that made the loop's processes miss deadlines (measured: the tick of a
    /// swap event had 2–5 ms loop latency instead of 0.3 ms, and was held in 4 of 5 runs next
    /// to one busy process).
    ///
    /// # Errors
    /// [`VizError`] if the sink cannot be opened (no viewer to spawn, bad address, unwritable
    /// file).
    pub fn start(sink: Sink, info: &RerunProperties) -> Result<Self, VizError> {
        let (tx, rx): (SyncSender<Msg>, Receiver<Msg>) = sync_channel(QUEUE_TICKS);
        let (opened_tx, opened_rx) = std::sync::mpsc::channel::<Result<(), VizError>>();
        let info = info.clone();
        let thread = std::thread::Builder::new()
            .name("helirig-rerun".into())
            .spawn(move || {
                lower_priority();
                let opened = sink::open(&sink, &info).and_then(|o| {
                    style::setup(&o.rec, &info).map_err(|e| o.error(e))?;
                    Ok(o)
                });
                match opened {
                    Ok(o) => {
                        let _ = opened_tx.send(Ok(()));
                        writer::run(o, &rx)
                    }
                    Err(e) => {
                        let _ = opened_tx.send(Err(e));
                        Err(VizError::Thread("the sink did not open".into()))
                    }
                }
            })
            .map_err(|e| VizError::Thread(e.to_string()))?;
        match opened_rx.recv() {
            Ok(Ok(())) => Ok(Self {
                tx: Some(tx),
                thread: Some(thread),
                dropped: 0,
            }),
            Ok(Err(e)) => {
                let _ = thread.join();
                Err(e)
            }
            Err(_) => Err(VizError::Thread(
                "the logging thread ended before opening the sink".into(),
            )),
        }
    }

    /// Hands one tick to the logging thread; never blocks. A full queue drops it (counted).
    pub fn record(&mut self, record: &TickRecord) {
        self.offer(Msg::Tick(record.clone()));
    }

    /// Hands one tick to the logging thread, waiting for room (for replays, not for the loop).
    pub(crate) fn record_blocking(&mut self, record: &TickRecord) {
        if let Some(tx) = &self.tx
            && tx.send(Msg::Tick(record.clone())).is_err()
        {
            self.dropped += 1;
        }
    }

    /// A text entry at (`sim_time_s`, `tick`): on `events/safety` for the safety net's,
    /// on `events` for the others (start, swap, fault, restart, stop); faults, deaths and the
    /// safety net's at warning level. Never blocks; a full queue drops it (counted).
    pub fn event(&mut self, sim_time_s: f64, tick: u64, kind: record::EventKind, text: &str) {
        self.offer(Msg::Event {
            sim_time_s,
            tick,
            kind,
            text: text.to_owned(),
        });
    }

    fn offer(&mut self, msg: Msg) {
        if let Some(tx) = &self.tx {
            match tx.try_send(msg) {
                Ok(()) => {}
                Err(TrySendError::Full(_) | TrySendError::Disconnected(_)) => self.dropped += 1,
            }
        }
    }

    /// Drains the queue, records the drop count, flushes the sink and stops the thread.
    ///
    /// # Errors
    /// [`VizError`] if a file sink cannot be flushed or the thread died.
    pub fn finish(mut self) -> Result<VizReport, VizError> {
        self.stop()
    }

    fn stop(&mut self) -> Result<VizReport, VizError> {
        if let Some(tx) = self.tx.take() {
            // The loop is over: waiting for room is fine now.
            let _ = tx.send(Msg::Finish {
                dropped: self.dropped,
            });
        }
        let Some(thread) = self.thread.take() else {
            return Err(VizError::Thread("already finished".into()));
        };
        let mut report = thread
            .join()
            .map_err(|_| VizError::Thread("the logging thread panicked".into()))??;
        report.dropped = self.dropped;
        Ok(report)
    }
}

impl Drop for Viz {
    fn drop(&mut self) {
        if self.thread.is_some() {
            let _ = self.stop();
        }
    }
}
