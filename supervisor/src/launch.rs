//! `helirig run`: from parsed arguments to a flown, recorded, summarized run. The entry point
//! of each node process (`helirig node`) is in [`crate::node`], re-exported here.

pub use crate::node::{NodeError, NodeRole, run_node};
use crate::recording;
use crate::rig::{self, RigError, RigOptions, RigOutcome};
use crate::setup::{RunConfig, Setup, SetupError};
use crate::summary::{Percentiles, RunSummary, node_reports, rejected_total};
use crate::viz::{self, Viz};
use std::path::PathBuf;
use wire::RunId;

/// What `helirig run` was asked.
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
    /// Where the Rerun stream goes.
    pub sink: viz::Sink,
    /// Use this run id instead of a generated one (tests open the run's services with it).
    pub run_id: Option<String>,
}

impl RunRequest {
    /// A run nobody watches (`helirig compare`, `helirig bench`): lockstep, no progress line,
    /// no keys, no summary or recording file, no Rerun stream.
    pub fn unattended(config: RunConfig, exe: PathBuf) -> Self {
        Self {
            config,
            lockstep: true,
            summary_json: None,
            record: None,
            progress: false,
            keys: false,
            exe,
            sink: viz::Sink::Off,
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
    /// Recording.
    #[error(transparent)]
    Recording(#[from] recording::RecordingError),
    /// Streaming to Rerun.
    #[error(transparent)]
    Viz(#[from] viz::VizError),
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
            LaunchError::Recording(_) => true,
            _ => false,
        }
    }
}

/// The outcome shown to the user.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// The summary.
    pub summary: RunSummary,
    /// The rig's outcome.
    pub outcome: RigOutcome,
    /// How the Rerun stream ended.
    pub viz: viz::VizReport,
}

/// Flies a run and writes its outputs.
///
/// # Errors
/// [`LaunchError`].
pub fn run(req: &RunRequest) -> Result<RunReport, LaunchError> {
    let setup = Setup::new(&req.config)?;
    // Fail before launching anything if the controller cannot be designed.
    let c = &req.config.controller;
    if c.command.is_none() && c.named.is_none() {
        setup.design(c.kind)?;
    }
    let start_label = c.named.clone().unwrap_or_else(|| match c.command {
        Some(_) => "external".to_owned(),
        None => c.kind.name().to_owned(),
    });
    let run = wire::RunConfig::new(match &req.run_id {
        Some(id) => RunId::new(id).map_err(rig::RigError::from)?,
        None => RunId::generate(),
    });
    eprintln!(
        "helirig run {}: scenario {}, model {} ({}), controller {}, {} ticks, {}",
        run.run_id,
        req.config.scenario,
        setup.model.name,
        setup.model_shown,
        start_label,
        req.config.ticks(),
        if req.lockstep {
            "lockstep"
        } else {
            "real time"
        }
    );
    let opts = RigOptions {
        exe: req.exe.clone(),
        run: run.clone(),
        run_token: token(),
        lockstep: req.lockstep,
        progress: req.progress,
        keys: req.keys,
        realtime: req.config.realtime.clone(),
        inherited_cpus: crate::realtime::current_cpus(),
    };
    let mut writer = match &req.record {
        Some(p) => Some(recording::BackgroundWriter::create(
            p,
            &recording::Header::new(run.run_id.as_str(), &setup.model.source, &req.config),
        )?),
        None => None,
    };
    let mut viz = Viz::start(
        req.sink.clone(),
        &viz::RecordingInfo {
            model: setup.model.name.clone(),
            model_source: setup.model.source.clone(),
            scenario: req.config.scenario.clone(),
            controller: start_label.clone(),
            seed: req.config.seed,
            run_id: run.run_id.as_str().to_owned(),
        },
    )?;
    viz.event(0.0, 0, &format!("start: controller {start_label}"));
    let outcome = rig::fly(&setup, &opts, &mut |o| match o {
        rig::RigOutput::Record(r) => {
            viz.record(r);
            if let Some(w) = writer.as_mut() {
                w.push(r);
            }
        }
        rig::RigOutput::Event {
            sim_time_s,
            tick,
            text,
        } => viz.event(sim_time_s, tick, text),
    })?;
    let (t, k) = outcome
        .stats
        .last()
        .map_or((0.0, 0), |r| (r.sim_time_s, r.tick));
    viz.event(t, k, &format!("stop: {} ticks", outcome.stats.ticks()));
    let viz = viz.finish()?;
    if let Some(w) = writer {
        w.finish()?;
    }
    let summary = summarize(&req.config, req.lockstep, run.run_id.as_str(), &outcome);
    if let Some(path) = &req.summary_json {
        let text = serde_json::to_string_pretty(&summary).unwrap_or_default();
        std::fs::write(path, text + "\n").map_err(|source| LaunchError::Summary {
            path: path.clone(),
            source,
        })?;
    }
    // What dead supervisors left is cleaned after this run, not before it: a process killed
    // while it cleans another run's nodes leaves that run half-cleaned (iceoryx2 creates a
    // node in that run's domain to wake its listeners), and a starting rig is the process most
    // often killed (a user's Ctrl-\, a test, a launcher timing out).
    for id in crate::registry::lookup().cleaned {
        eprintln!("helirig: removed what the dead supervisor of run {id} left in iceoryx2");
    }
    Ok(RunReport {
        summary,
        outcome,
        viz,
    })
}

fn token() -> u64 {
    // Unique enough per run: time and pid; a foreign process cannot guess it from the prefix.
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64);
    t ^ (u64::from(std::process::id()) << 32) ^ 0x9e37_79b9_7f4a_7c15
}

/// The summary of a flown run.
pub fn summarize(config: &RunConfig, lockstep: bool, run_id: &str, o: &RigOutcome) -> RunSummary {
    let m = o.stats.metrics();
    let ticks = o.stats.ticks();
    RunSummary {
        ticks,
        held_ticks: m.held_ticks,
        deadline_misses: m.held_ticks,
        rejected_samples: rejected_total(&o.node_exits),
        swaps: o.swaps.clone(),
        restarts: o.restarts,
        controller: o.final_controller.clone(),
        seed: config.seed,
        rms_error: m.rms_error,
        max_abs_input_rad: m.max_abs_input_rad,
        max_abs_demand_rad: m.max_abs_demand_rad,
        saturated_fraction: m.saturated_fraction,
        loop_latency_us: o.timing.loop_latency_us.percentiles(),
        tick_jitter_us: if lockstep {
            Percentiles::default()
        } else {
            o.timing.tick_jitter_us.percentiles()
        },
        hop_latency_us: o.timing.hop_latency(),
        wall_time_s: o.wall_time_s,
        ticks_per_s: if o.wall_time_s > 0.0 {
            ticks as f64 / o.wall_time_s
        } else {
            0.0
        },
        final_position_ft: m.final_position_ft,
        position_error_ft: m.position_error_ft,
        frame: config.reference.frame().name().to_owned(),
        mode: if lockstep { "lockstep" } else { "real_time" }.to_owned(),
        run_id: run_id.to_owned(),
        scenario: config.scenario.clone(),
        incomplete_records: o.incomplete,
        interrupted: o.interrupted,
        fatal: o.fatal.clone(),
        nodes: node_reports(&o.node_exits),
        realtime: crate::realtime::RealtimeSummary::of(&o.clock, &o.node_exits),
    }
}

/// The end-of-run table.
pub fn table(s: &RunSummary) -> String {
    let deg = |r: f64| r.to_degrees();
    format!(
        "run {} ({}, {}): {} ticks in {:.2} s wall ({:.0} ticks/s)\n\
         controller {}, seed {}\n\
         rms tracking error   u {:.3}  v {:.3}  w {:.3} ft/s\n\
         max |input|          lat {:.2}  lon {:.2}  ped {:.2}  col {:.2} deg (limit 30)\n\
         max |demand|         lat {:.2}  lon {:.2}  ped {:.2}  col {:.2} deg\n\
         saturated            {:.1} % of ticks\n\
         held / misses        {} / {}   rejected samples {}   incomplete records {}\n\
         loop latency         p50 {:.1}  p99 {:.1}  max {:.1} us\n\
         its hops, p50 / p99  tick → plant {:.1} / {:.1}   plant → command {:.1} / {:.1}   \
         command → plant {:.1} / {:.1} us\n\
         tick jitter          p50 {:.1}  p99 {:.1}  max {:.1} us\n\
         scheduling           {}\n\
         final position       [{:.1}, {:.1}, {:.1}] ft (north, east, down)\n\
         position error       horizontal rms {:.2}  max {:.2}  final {:.2}   \
         vertical rms {:.2}  final {:.2} ft ({} frame)",
        s.run_id,
        s.scenario,
        s.mode,
        s.ticks,
        s.wall_time_s,
        s.ticks_per_s,
        s.controller,
        s.seed,
        s.rms_error.u,
        s.rms_error.v,
        s.rms_error.w,
        deg(s.max_abs_input_rad.lat),
        deg(s.max_abs_input_rad.lon),
        deg(s.max_abs_input_rad.ped),
        deg(s.max_abs_input_rad.col),
        deg(s.max_abs_demand_rad.lat),
        deg(s.max_abs_demand_rad.lon),
        deg(s.max_abs_demand_rad.ped),
        deg(s.max_abs_demand_rad.col),
        100.0 * s.saturated_fraction,
        s.held_ticks,
        s.deadline_misses,
        s.rejected_samples,
        s.incomplete_records,
        s.loop_latency_us.p50,
        s.loop_latency_us.p99,
        s.loop_latency_us.max,
        s.hop_latency_us.tick_to_plant.p50,
        s.hop_latency_us.tick_to_plant.p99,
        s.hop_latency_us.plant_to_command.p50,
        s.hop_latency_us.plant_to_command.p99,
        s.hop_latency_us.command_to_plant.p50,
        s.hop_latency_us.command_to_plant.p99,
        s.tick_jitter_us.p50,
        s.tick_jitter_us.p99,
        s.tick_jitter_us.max,
        s.realtime.line(),
        s.final_position_ft[0],
        s.final_position_ft[1],
        s.final_position_ft[2],
        s.position_error_ft.rms_horizontal,
        s.position_error_ft.max_horizontal,
        s.position_error_ft.final_horizontal,
        s.position_error_ft.rms_vertical,
        s.position_error_ft.final_vertical,
        s.frame,
    )
}
