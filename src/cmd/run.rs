//! `helirig run`: its flags, and from them to a flown, recorded, summarized run.

use crate::cli::sink::SinkArgs;
use crate::cli::{FlightArgs, UsageError};
use anyhow::Result;
use supervisor::launch::{Launch, RunLabel, RunRequest};
use supervisor::rig::RigOutput;

/// The run was stopped by Ctrl-C or SIGTERM after writing its outputs: exit code 130.
#[derive(Debug, thiserror::Error)]
#[error("interrupted")]
pub(crate) struct Interrupted;

#[derive(clap::Args)]
pub(crate) struct RunArgs {
    #[command(flatten)]
    flight: FlightArgs,
    /// Override the scenario's controller: lqi, lqgi, h2, hinf, mixed, or the NAME of a
    /// `[controllers.NAME]` entry of the scenario.
    #[arg(long, value_name = "KIND|NAME")]
    controller: Option<String>,
    /// Step as fast as the processes allow, bit-for-bit deterministic for a seed.
    #[arg(long)]
    lockstep: bool,
    /// Write the run summary as JSON to this file.
    #[arg(long, value_name = "FILE")]
    summary_json: Option<std::path::PathBuf>,
    /// Write every tick's samples to this file (bincode, versioned header).
    #[arg(long, value_name = "FILE.bin")]
    record: Option<std::path::PathBuf>,
    /// Do not print the live progress line.
    #[arg(long)]
    quiet: bool,
    /// Schedule a live swap at S seconds to KIND or NAME (repeatable), e.g. 30:hinf.
    #[arg(long, value_name = "S:KIND")]
    swap_at: Vec<String>,
    /// Inject a fault (repeatable): kill:controller@20, nan:command@12, drop:measurement@5+2,
    /// delay:command@8+1:3.
    #[arg(long, value_name = "SPEC")]
    fault: Vec<String>,
    /// Start swapped-in and restarted controllers at zero state instead of bumplessly.
    #[arg(long)]
    no_bumpless: bool,
    /// Do not read stdin for keys (1-5 swap to lqi, lqgi, h2, hinf, mixed; q stops).
    #[arg(long)]
    no_keys: bool,
    /// Fly with the safety net: the envelope monitor and a warm fallback controller (the
    /// scenario's `[safety]`, or its defaults: fallback LQI; docs/swaps-and-faults.md).
    #[arg(long)]
    safety: bool,
    #[command(flatten)]
    realtime: crate::cli::scheduling::RealtimeArgs,
    /// Run every controller on another host, behind `helirig bridge --remote --listen
    /// ENDPOINT` there (needs the `zenoh` feature), e.g. tls/192.168.1.20:7447 with the
    /// --tls-* files (plain tcp/… only on loopback).
    #[arg(long, value_name = "ENDPOINT")]
    remote_controller: Option<String>,
    /// The stand-ins' TLS files for a tls/ remote controller (they replace the scenario's
    /// `[controller.tls]`).
    #[command(flatten)]
    tls: crate::cli::tls::TlsArgs,
    /// Internal (tests): use this run id instead of a generated one.
    #[arg(long, hide = true, value_name = "ID")]
    run_id: Option<String>,
    #[command(flatten)]
    sink: SinkArgs,
}

pub(crate) fn run(args: &RunArgs) -> Result<()> {
    let request = request(args)?;
    let sink = args.sink.sink(&request.config.scenario);
    let launch = Launch::prepare(&request)?;
    let mut viz = viz::Viz::start(sink, &properties(launch.label()))?;
    let report = launch.fly(&mut |o| match o {
        RigOutput::Record(r) => viz.record(r),
        RigOutput::Event {
            sim_time_s,
            tick,
            kind,
            text,
        } => viz.event(sim_time_s, tick, kind, text),
    });
    // The stream is finished however the flight ended, so the `.rrd` is complete.
    let viz = viz.finish();
    let report = report?;
    let viz = viz?;
    println!("{}", supervisor::summary::table::table(&report.summary));
    if let Some(p) = &args.record {
        println!("recording: {}", p.display());
    }
    if let Some(p) = &args.summary_json {
        println!("summary: {}", p.display());
    }
    print_viz(&viz);
    if let Some(f) = &report.outcome.fatal {
        anyhow::bail!("the run ended early: {f}");
    }
    if report.outcome.interrupted {
        eprintln!(
            "interrupted: the recording holds the {} ticks flown",
            report.summary.ticks
        );
        return Err(Interrupted.into());
    }
    Ok(())
}

/// The Rerun recording's properties of a run.
fn properties(label: &RunLabel) -> viz::RerunProperties {
    viz::RerunProperties {
        model: label.model.clone(),
        model_source: label.model_source.clone(),
        scenario: label.scenario.clone(),
        controller: label.controller.clone(),
        seed: label.seed,
        run_id: label.run_id.clone(),
    }
}

/// The run the flags ask for: the scenario with every override applied.
fn request(args: &RunArgs) -> Result<RunRequest> {
    let mut config = args.flight.config()?;
    if let Some(k) = &args.controller {
        let target = scenario::controllers::resolve(&config.controllers, k)
            .map_err(|why| UsageError(format!("--controller: {why}")))?;
        match target {
            scenario::controllers::Target::Named(name, _) => config.controller.named = Some(name),
            scenario::controllers::Target::Builtin(kind) => {
                config.controller.kind = kind;
                config.controller.named = None;
            }
            // `resolve` gives a kind or a declared name; a bare command is `swap`'s alone.
            scenario::controllers::Target::Command(_) => {
                return Err(UsageError(format!("--controller {k:?}: not a controller")).into());
            }
        }
    }
    for spec in &args.swap_at {
        let entry = scenario::schedule::SwapEntry::parse(spec, &config.controllers);
        config.swaps.push(entry.map_err(UsageError)?);
    }
    for spec in &args.fault {
        config
            .faults
            .push(scenario::schedule::FaultEntry::parse(spec).map_err(UsageError)?);
    }
    if args.no_bumpless {
        config.controller.bumpless = false;
    }
    if args.safety && config.safety.is_none() {
        config.safety = Some(scenario::safety::SafetySettings::default());
    }
    args.realtime.apply(&mut config)?;
    // --remote-controller names the link anew: its TLS files are the flags' (or none); the
    // flags alone replace the scenario's files for the scenario's endpoint.
    if let Some(endpoint) = &args.remote_controller {
        config.controller.remote = Some(endpoint.clone());
        config.controller.tls = args.tls.files();
    } else if let Some(files) = args.tls.files() {
        config.controller.tls = Some(files);
    }
    crate::cmd::bridge::check_remote(
        config.controller.remote.as_deref(),
        config.controller.tls.as_ref(),
    )?;
    Ok(RunRequest {
        config,
        lockstep: args.lockstep,
        summary_json: args.summary_json.clone(),
        record: args.record.clone(),
        progress: !args.quiet,
        keys: !args.no_keys,
        exe: std::env::current_exe()?,
        run_id: args.run_id.clone(),
    })
}

/// The end of the Rerun stream: where it went, the `.rrd` path, drops and warnings.
pub(crate) fn print_viz(v: &viz::VizReport) {
    match &v.saved_to {
        Some(p) => println!("rerun recording: {}", p.display()),
        None => println!("rerun: streamed to {}", v.target),
    }
    if v.dropped > 0 {
        eprintln!(
            "rerun: {} samples dropped (logging could not keep up)",
            v.dropped
        );
    }
    if let Some(w) = &v.warning {
        eprintln!("rerun: {w}");
    }
}
