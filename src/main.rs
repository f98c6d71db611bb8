//! The `helirig` command line: parses the arguments and dispatches to the crates.

use anyhow::Result;
use clap::Parser;
use std::io::Write as _;
use std::process::ExitCode;

mod bench_cmd;
mod bridge_cmd;
mod cli;
mod compare_cmd;
mod layout_cmd;
mod realtime_args;
mod run_cmd;

pub(crate) use cli::{
    Cli, Command, DesignArgs, FlightArgs, KindArg, ModelArgs, NodeArgs, Overrides, ReplayArgs,
    RoleArg, SwapArgs,
};

/// Exit code for a bad configuration or bad arguments (clap uses 2 for bad flags too).
const EXIT_USAGE: u8 = 2;
/// Exit code of a run ended by Ctrl-C (128 + SIGINT), as shells report it.
const EXIT_INTERRUPTED: u8 = 130;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            if err.is::<Interrupted>() {
                return ExitCode::from(EXIT_INTERRUPTED);
            }
            if let Some(bridge_cmd::ExitWith(code)) = err.downcast_ref() {
                return ExitCode::from(u8::try_from(*code).unwrap_or(1));
            }
            eprintln!("error: {err:#}");
            // A bad file or flag is the user's to fix: exit 2, as clap does for bad flags.
            let usage = err.chain().any(|e| {
                // Model and scenario files share one error type.
                e.is::<plant::source::ConfigFileError>()
                    || e.is::<UsageError>()
                    || e.downcast_ref::<supervisor::viz::VizError>()
                        .is_some_and(|v| v.is_user_error())
                    || e.downcast_ref::<supervisor::SetupError>()
                        .is_some_and(|s| s.is_user_error())
                    || e.downcast_ref::<supervisor::commands::run::LaunchError>()
                        .is_some_and(|l| l.is_user_error())
                    || e.downcast_ref::<supervisor::compare::CompareError>()
                        .is_some_and(|c| c.is_user_error())
                    || e.is::<supervisor::compare::shard::ShardError>()
            });
            ExitCode::from(if usage { EXIT_USAGE } else { 1 })
        }
    }
}

/// The run was stopped by Ctrl-C or SIGTERM after writing its outputs: exit code 130.
#[derive(Debug, thiserror::Error)]
#[error("interrupted")]
struct Interrupted;

/// A flag value that clap cannot check by itself: exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct UsageError(String);

/// Parses a controller kind, with the list of kinds in the error.
fn parse_kind(s: &str) -> Result<controller::Kind> {
    controller::Kind::parse(s).ok_or_else(|| {
        let kinds: Vec<&str> = controller::Kind::ALL.iter().map(|k| k.name()).collect();
        UsageError(format!(
            "unknown controller kind {s:?}; expected one of {}",
            kinds.join(", ")
        ))
        .into()
    })
}

/// Parses a duration in seconds that must be positive and finite.
fn positive_seconds(s: &str) -> std::result::Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("{v} is not a positive number of seconds")),
        Err(e) => Err(format!("{s:?}: {e}")),
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Model(args) => model(&args),
        Command::Design(args) => design(&args),
        Command::Run(args) => run_cmd::run(&args),
        Command::Replay(args) => replay(&args),
        Command::Swap(args) => swap(&args),
        Command::Compare(args) => compare_cmd::compare(&args),
        Command::Bench(args) => bench_cmd::bench(&args),
        Command::Clean => clean(),
        Command::Node(args) => node(&args),
        Command::Bridge(args) => bridge_cmd::bridge(&args),
        Command::WireLayout => layout_cmd::print(),
        Command::Busy => {
            supervisor::realtime::load::burn();
            Ok(())
        }
    }
}

fn model(args: &ModelArgs) -> Result<()> {
    let (params, shown) = plant::load_model(&args.model)?;
    let model = plant::R50Model::from_params(&params)?;
    if args.check {
        let check = plant::fig1::fig1_check(&model, args.ts, args.duration)?;
        if args.json {
            println!("{}", serde_json::to_string_pretty(&check)?);
        } else {
            print!("{}", plant::fig1::text(&check, &model));
        }
    } else if args.json {
        let json = plant::report::ModelJson::new(&model, args.ts)?;
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({ "model": json }))?
        );
    } else {
        print!("{}", plant::report::text(&model, args.ts, &shown)?);
    }
    Ok(())
}

fn design(args: &DesignArgs) -> Result<()> {
    let (scenario, _) = supervisor::Scenario::load(&args.scenario)?;
    let mut config = supervisor::RunConfig::from_scenario(&scenario);
    if let Some(m) = &args.model {
        config.model = m.clone();
    }
    let kind = if args.controller == "kalman" {
        None
    } else {
        Some(parse_kind(&args.controller)?)
    };
    let started = std::time::Instant::now();
    let setup = supervisor::Setup::new(&config)?;
    let design = kind.map(|k| setup.design(k)).transpose()?;
    let design_time_s = started.elapsed().as_secs_f64();
    if args.json {
        let v = supervisor::commands::design::design_json(&setup, design.as_ref(), design_time_s)?;
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print!(
            "{}",
            supervisor::commands::design::design_text(&setup, design.as_ref(), design_time_s)?
        );
    }
    Ok(())
}

fn clean() -> Result<()> {
    let registry = supervisor::housekeeping::registry::ensure_dir()?;
    let found = supervisor::housekeeping::registry::lookup();
    for id in &found.cleaned {
        println!("removed run {id}: its dead nodes and its iceoryx2 domain");
    }
    for (id, why) in &found.pending {
        println!(
            "left run {id}: its supervisor is gone but it cannot be closed yet ({why}); run clean again"
        );
    }
    for id in &found.running {
        println!("running: {id}");
    }
    println!(
        "{} removed, {} left, {} running (registry {})",
        found.cleaned.len(),
        found.pending.len(),
        found.running.len(),
        registry.display()
    );
    Ok(())
}

fn replay(args: &ReplayArgs) -> Result<()> {
    let (report, cut) = supervisor::viz::replay(&args.file, |scenario| args.sink.sink(scenario))?;
    println!(
        "replayed {} ticks from {}",
        report.ticks,
        args.file.display()
    );
    if let Some(cut) = cut {
        eprintln!("warning: {}: the recording is {cut}", args.file.display());
    }
    run_cmd::print_viz(&report);
    Ok(())
}

fn node(args: &NodeArgs) -> Result<()> {
    use supervisor::commands::node::NodeRole;
    let role = match args.role {
        RoleArg::Plant => NodeRole::Plant,
        RoleArg::Estimator => NodeRole::Estimator,
        RoleArg::Controller => NodeRole::Controller {
            kind: args.kind.into(),
            id: args.id,
            bumpless: args.bumpless,
        },
    };
    let run: wire::RunDomain = args.run.parse()?;
    let spin = std::time::Duration::from_micros(args.spin_us);
    let realtime = match &args.realtime {
        Some(json) => serde_json::from_str(json)?,
        None => supervisor::realtime::Request::default(),
    };
    let (reason, counters) = supervisor::commands::node::run_node(
        role,
        &run,
        wire::token_from_env()?,
        &args.config,
        spin,
        &realtime,
    )?;
    // Nobody reads the report of a node whose parent is gone (its stdout may be a closed pipe):
    // a failed write is not an error of the node.
    let _ = writeln!(std::io::stdout(), "{counters}");
    if reason == wire::ExitReason::ParentGone {
        // The supervisor died without cleaning up: the last node out removes its stale
        // resources and the run's domain (close_domain does nothing while a node is left).
        let _ = run.close_domain();
    }
    Ok(())
}

fn swap(args: &SwapArgs) -> Result<()> {
    let request = match (&args.to, &args.to_command) {
        (_, Some(line)) => {
            let r = wire::SwapRequest::with_command(line);
            if r.command() != Some(line.as_str()) {
                let max = wire::COMMAND_LEN;
                return Err(UsageError(format!("--to-command: longer than {max} bytes")).into());
            }
            r
        }
        (Some(to), None) => wire::SwapRequest::new(to),
        (None, None) => return Err(UsageError("--to or --to-command is required".into()).into()),
    };
    let id = match &args.run {
        Some(id) => id.clone(),
        None => {
            let running = supervisor::housekeeping::registry::running();
            match running.as_slice() {
                [one] => one.clone(),
                [] => {
                    return Err(UsageError(format!(
                        "no running rig found in {}; give --run ID",
                        supervisor::housekeeping::registry::dir().display()
                    ))
                    .into());
                }
                many => {
                    return Err(UsageError(format!(
                        "{} rigs are running ({}); give --run ID",
                        many.len(),
                        many.join(", ")
                    ))
                    .into());
                }
            }
        }
    };
    let run: wire::RunDomain = id.parse()?;
    let timeout = std::time::Duration::from_secs_f64(args.timeout);
    let r = supervisor::rig::swap::remote::request_swap(&run, request, timeout)?;
    let from = wire::decode_fixed_str(&r.from_kind);
    let to = wire::decode_fixed_str(&r.to_kind);
    if r.is_ok() {
        println!("run {id}: swapped {from} -> {to} at tick {}", r.tick);
        Ok(())
    } else {
        anyhow::bail!("run {id}: swap {from} -> {to} refused: {}", r.reason())
    }
}
