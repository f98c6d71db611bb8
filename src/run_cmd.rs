//! `helirig run`: its flags, and from them to a flown, recorded, summarized run.

use crate::{FlightArgs, Interrupted, UsageError};
use anyhow::Result;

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
    #[command(flatten)]
    realtime: crate::realtime_args::RealtimeArgs,
    /// Run every controller on another host, behind `helirig bridge --remote --listen
    /// ENDPOINT` there (needs the `zenoh` feature), e.g. tcp/192.168.1.20:7447.
    #[arg(long, value_name = "ENDPOINT")]
    remote_controller: Option<String>,
    /// Internal (tests): use this run id instead of a generated one.
    #[arg(long, hide = true, value_name = "ID")]
    run_id: Option<String>,
    #[command(flatten)]
    sink: SinkArgs,
}

/// Where the Rerun stream goes; none given: a viewer listening on the default port, otherwise
/// `runs/<scenario>-<timestamp>.rrd`.
#[derive(clap::Args)]
#[group(multiple = false)]
pub(crate) struct SinkArgs {
    /// Write the Rerun recording to this file.
    #[arg(long, value_name = "FILE.rrd")]
    save: Option<std::path::PathBuf>,
    /// Start a Rerun viewer (`rerun` on PATH) and stream to it.
    #[arg(long)]
    spawn: bool,
    /// Stream to a Rerun viewer at host:port or a rerun+http://…/proxy URL.
    #[arg(long, value_name = "ADDR")]
    connect: Option<String>,
}

impl SinkArgs {
    pub(crate) fn sink(&self, scenario: &str) -> supervisor::viz::Sink {
        use supervisor::viz::Sink;
        match (&self.save, self.spawn, &self.connect) {
            (Some(p), _, _) => Sink::Save(p.clone()),
            (_, true, _) => Sink::Spawn,
            (_, _, Some(a)) => Sink::Connect(a.clone()),
            _ => Sink::Auto {
                scenario: scenario.to_owned(),
            },
        }
    }
}

pub(crate) fn run(args: &RunArgs) -> Result<()> {
    let mut config = args.flight.config()?;
    if let Some(k) = &args.controller {
        let target = supervisor::config::controllers::resolve(&config.controllers, k)
            .map_err(|why| UsageError(format!("--controller: {why}")))?;
        match target {
            supervisor::config::controllers::Target::Named(name, _) => {
                config.controller.named = Some(name)
            }
            supervisor::config::controllers::Target::Builtin(kind) => {
                config.controller.kind = kind;
                config.controller.named = None;
            }
            // `resolve` gives a kind or a declared name; a bare command is `swap`'s alone.
            supervisor::config::controllers::Target::Command(_) => {
                return Err(UsageError(format!("--controller {k:?}: not a controller")).into());
            }
        }
    }
    for spec in &args.swap_at {
        let entry = supervisor::config::schedule::SwapEntry::parse(spec, &config.controllers);
        config.swaps.push(entry.map_err(UsageError)?);
    }
    for spec in &args.fault {
        config
            .faults
            .push(supervisor::config::schedule::FaultEntry::parse(spec).map_err(UsageError)?);
    }
    if args.no_bumpless {
        config.controller.bumpless = false;
    }
    args.realtime.apply(&mut config)?;
    if let Some(endpoint) = &args.remote_controller {
        config.controller.remote = Some(endpoint.clone());
    }
    crate::bridge_cmd::check_remote(config.controller.remote.as_deref())?;
    let sink = args.sink.sink(&config.scenario);
    let request = supervisor::commands::run::RunRequest {
        sink,
        config,
        lockstep: args.lockstep,
        summary_json: args.summary_json.clone(),
        record: args.record.clone(),
        progress: !args.quiet,
        keys: !args.no_keys,
        exe: std::env::current_exe()?,
        run_id: args.run_id.clone(),
    };
    let report = supervisor::commands::run::run(&request)?;
    println!("{}", supervisor::summary::table::table(&report.summary));
    if let Some(p) = &args.record {
        println!("recording: {}", p.display());
    }
    if let Some(p) = &args.summary_json {
        println!("summary: {}", p.display());
    }
    print_viz(&report.viz);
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

/// The end of the Rerun stream: where it went, the `.rrd` path, drops and warnings.
pub(crate) fn print_viz(v: &supervisor::viz::VizReport) {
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
