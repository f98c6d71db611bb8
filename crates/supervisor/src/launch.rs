//! A run from its request to its outputs: the designs checked before anything starts, the run
//! id and token, the `--record` file, the flight ([`crate::rig::fly`]) and the summary JSON.
//! What watches the flight (the Rerun stream of `helirig run`) is the caller's: it sees every
//! record and event through the output callback of [`Launch::fly`].

use crate::rig::{self, RigError, RigOptions, RigOutcome, RigOutput};
use crate::summary::{RunSummary, summarize};
use record::file::{self as record_file, BackgroundWriter, RecordFileError};
use scenario::{RunConfig, Setup, SetupError};
use std::path::PathBuf;
use wire::RunId;

/// What a run was asked to do.
#[derive(Debug, Clone)]
pub struct RunRequest {
    /// The effective configuration (scenario + flags).
    pub config: RunConfig,
    /// Lockstep instead of real time.
    pub lockstep: bool,
    /// Write the summary JSON here.
    pub summary_json: Option<PathBuf>,
    /// Write the raw recording here.
    pub record: Option<PathBuf>,
    /// Live progress line.
    pub progress: bool,
    /// Keys in the terminal (or bytes on a piped stdin) swap and stop.
    pub keys: bool,
    /// The helirig binary.
    pub exe: PathBuf,
    /// Use this run id instead of a generated one (tests open the run's services with it).
    pub run_id: Option<String>,
}

impl RunRequest {
    /// A run nobody watches (`helirig compare`, `helirig bench`): lockstep, no progress line,
    /// no keys, no summary or recording file.
    pub fn unattended(config: RunConfig, exe: PathBuf) -> Self {
        Self {
            config,
            lockstep: true,
            summary_json: None,
            record: None,
            progress: false,
            keys: false,
            exe,
            run_id: None,
        }
    }
}

/// Why a run failed.
#[derive(Debug, thiserror::Error)]
pub enum LaunchError {
    /// Building the designs.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// Flying.
    #[error(transparent)]
    Rig(#[from] RigError),
    /// The `--record` file.
    #[error(transparent)]
    Record(#[from] RecordFileError),
    /// Writing the summary.
    #[error("{path}: cannot write the summary")]
    Summary {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

impl LaunchError {
    /// Whether the user's input (a file or flag) is at fault.
    pub fn is_user_error(&self) -> bool {
        match self {
            LaunchError::Setup(e) => e.is_user_error(),
            // The `--record` path cannot be written.
            LaunchError::Record(_) => true,
            _ => false,
        }
    }
}

/// The outcome of a flown run.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// The summary (also written to `--summary-json`).
    pub summary: RunSummary,
    /// The rig's outcome.
    pub outcome: RigOutcome,
}

/// What a run is about, for whatever watches it (the Rerun recording's properties).
#[derive(Debug, Clone, PartialEq)]
pub struct RunLabel {
    /// Model name.
    pub model: String,
    /// The model's provenance line.
    pub model_source: String,
    /// Scenario name.
    pub scenario: String,
    /// The controller the run starts with (`lqi`, …, a declared name, or `external`).
    pub controller: String,
    /// Noise seed.
    pub seed: u64,
    /// The run id.
    pub run_id: String,
}

/// A run whose designs are built and whose id is chosen, ready to fly.
#[derive(Debug)]
pub struct Launch {
    req: RunRequest,
    setup: Setup,
    run: wire::RunDomain,
    label: RunLabel,
}

impl Launch {
    /// Builds the run's designs (failing before anything is started if the controller cannot be
    /// designed), chooses its id and prints its first line on stderr.
    ///
    /// # Errors
    /// [`LaunchError::Setup`] and, for a bad `--run-id`, [`LaunchError::Rig`].
    pub fn prepare(req: &RunRequest) -> Result<Self, LaunchError> {
        let setup = Setup::new(&req.config)?;
        let c = &req.config.controller;
        if c.command.is_none() && c.named.is_none() {
            setup.design(c.kind)?;
        }
        let run = wire::RunDomain::new(match &req.run_id {
            Some(id) => RunId::new(id).map_err(RigError::from)?,
            None => RunId::generate(),
        });
        let label = RunLabel {
            model: setup.model.name.clone(),
            model_source: setup.model.source.clone(),
            scenario: req.config.scenario.clone(),
            controller: start_label(&req.config),
            seed: req.config.seed,
            run_id: run.run_id.as_str().to_owned(),
        };
        announce(req, &setup, &label);
        Ok(Self {
            req: req.clone(),
            setup,
            run,
            label,
        })
    }

    /// What the run is about.
    pub fn label(&self) -> &RunLabel {
        &self.label
    }

    /// Flies the run: `out` sees a start event, every finished tick and event as they come, and
    /// a stop event; then the recording is flushed and the summary written.
    ///
    /// # Errors
    /// [`LaunchError`].
    pub fn fly(self, out: &mut dyn FnMut(RigOutput<'_>)) -> Result<RunReport, LaunchError> {
        let req = &self.req;
        let opts = RigOptions {
            exe: req.exe.clone(),
            run: self.run.clone(),
            run_token: wire::token::generate().map_err(RigError::from)?,
            lockstep: req.lockstep,
            progress: req.progress,
            keys: req.keys,
            realtime: req.config.realtime.clone(),
            inherited_cpus: scheduling::current_cpus(),
            remote_controller: req.config.controller.remote.clone(),
            remote_tls: req.config.controller.tls.clone(),
        };
        let mut writer = match &req.record {
            Some(p) => Some(BackgroundWriter::create(
                p,
                &record_file::Header::new(
                    self.run.run_id.as_str(),
                    &self.setup.model.source,
                    &req.config,
                ),
            )?),
            None => None,
        };
        let start = format!("start: controller {}", self.label.controller);
        out(RigOutput::Event {
            kind: rig::EventKind::Run,
            sim_time_s: 0.0,
            tick: 0,
            text: &start,
        });
        let outcome = rig::fly(&self.setup, &opts, &mut |o| {
            if let (RigOutput::Record(r), Some(w)) = (o, writer.as_mut()) {
                w.push(r);
            }
            out(o);
        })?;
        let (t, k) = outcome
            .stats
            .last()
            .map_or((0.0, 0), |r| (r.sim_time_s, r.tick));
        let stop = format!("stop: {} ticks", outcome.stats.ticks());
        out(RigOutput::Event {
            kind: rig::EventKind::Run,
            sim_time_s: t,
            tick: k,
            text: &stop,
        });
        if let Some(w) = writer {
            w.finish()?;
        }
        let summary = summarize(
            &req.config,
            req.lockstep,
            self.run.run_id.as_str(),
            &outcome,
        );
        if let Some(path) = &req.summary_json {
            let text = serde_json::to_string_pretty(&summary).unwrap_or_default();
            std::fs::write(path, text + "\n").map_err(|source| LaunchError::Summary {
                path: path.clone(),
                source,
            })?;
        }
        // What dead supervisors left is cleaned after this run, not before it: a process killed
        // while it cleans another run's nodes leaves that run half-cleaned (iceoryx2 creates a
        // node in that run's domain to wake its listeners), and a starting rig is the process
        // most often killed (a user's Ctrl-\, a test, a launcher timing out).
        for id in crate::housekeeping::registry::lookup().cleaned {
            eprintln!("helirig: removed what the dead supervisor of run {id} left in iceoryx2");
        }
        Ok(RunReport { summary, outcome })
    }
}

/// Flies `req` with nobody watching: [`Launch::prepare`] then [`Launch::fly`].
///
/// # Errors
/// [`LaunchError`].
pub fn run(req: &RunRequest) -> Result<RunReport, LaunchError> {
    Launch::prepare(req)?.fly(&mut |_| {})
}

/// The name of the controller a run starts with (`lqi`, …, a declared name, or `external`).
fn start_label(config: &RunConfig) -> String {
    let c = &config.controller;
    c.named.clone().unwrap_or_else(|| match c.command {
        Some(_) => "external".to_owned(),
        None => c.kind.name().to_owned(),
    })
}

/// The run's first line on stderr.
fn announce(req: &RunRequest, setup: &Setup, label: &RunLabel) {
    eprintln!(
        "helirig run {}: scenario {}, model {} ({}), controller {}, {} ticks, {}",
        label.run_id,
        req.config.scenario,
        setup.model.name,
        setup.model_shown,
        label.controller,
        req.config.ticks(),
        if req.lockstep {
            "lockstep"
        } else {
            "real time"
        }
    );
}
