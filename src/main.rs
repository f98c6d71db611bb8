//! The `helirig` command line: parses the arguments and dispatches to the crates.

use anyhow::Result;
use clap::{Parser, Subcommand};
use std::process::ExitCode;

mod bench_cmd;
mod compare_cmd;
mod layout_cmd;
mod realtime_args;
mod run_cmd;

use run_cmd::SinkArgs;

/// Exit code for a bad configuration or bad arguments (clap uses 2 for bad flags too).
const EXIT_USAGE: u8 = 2;
/// Exit code of a run ended by Ctrl-C (128 + SIGINT), as shells report it.
const EXIT_INTERRUPTED: u8 = 130;

#[derive(Parser)]
#[command(
    name = "helirig",
    version,
    about = "Digital flight control of the Yamaha R-50 model helicopter, after Mahmoud & Koesdwiady (2012)",
    long_about = "Digital flight control of the Yamaha R-50 model helicopter, after Mahmoud & \
Koesdwiady (2012).\n\nModel note: the shipped cruise model has the paper's cruise structure but \
takes its derivatives from the hover-identified set (Mettler et al. 2000), because the \
cruise-identified derivatives are not available to this project; load your own table with \
--model PATH."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Show the model: states, A, B, C, F, G, open-loop modes and its provenance.
    Model(ModelArgs),
    /// Design a controller (or only the Kalman filter) and show gains, poles, norms, γ.
    Design(DesignArgs),
    /// Fly a scenario: plant, estimator and controller as separate processes over iceoryx2.
    Run(run_cmd::RunArgs),
    /// Re-stream a `--record` file to Rerun with the same entity paths as the live run.
    Replay(ReplayArgs),
    /// Swap the controller of a running rig (live, bumpless, zero ticks lost).
    Swap(SwapArgs),
    /// Fly every design on the paper's steps and helix over seeds and judge the paper's findings.
    Compare(compare_cmd::CompareArgs),
    /// Measure design times, the lockstep rate beside the in-process loop, real-time latency.
    Bench(bench_cmd::BenchArgs),
    /// Remove what dead runs left in iceoryx2 (through its API) and list it, and the runs alive.
    Clean,
    /// Internal: one node process of a running rig (started by `helirig run`).
    #[command(hide = true)]
    Node(NodeArgs),
    /// Internal: the wire's sample layouts and protocol numbers as JSON (for other languages).
    #[command(hide = true)]
    WireLayout,
    /// Internal: compute until the parent process is gone (`helirig bench --load N`).
    #[command(hide = true)]
    Busy,
}

/// The scenario and what `run` may override in it.
#[derive(clap::Args)]
struct FlightArgs {
    /// A shipped scenario (helix, steps) or a scenario file.
    #[arg(long, default_value = supervisor::scenario::DEFAULT_SCENARIO, value_name = "NAME|FILE")]
    scenario: String,
    #[command(flatten)]
    overrides: Overrides,
    /// Read the trajectory as a world-frame target flown with guidance (world), or as the
    /// paper's body-frame velocity references (body).
    #[arg(long, value_enum, value_name = "FRAME")]
    frame: Option<FrameArg>,
}

/// What `run` and `compare` may override in a scenario.
#[derive(clap::Args)]
struct Overrides {
    /// Override the scenario's model (a shipped name or a path).
    #[arg(long, value_name = "NAME|FILE")]
    model: Option<String>,
    /// Override the scenario's noise seed (compare: the first of its seeds).
    #[arg(long, value_name = "N")]
    seed: Option<u64>,
    /// Override the scenario's duration, seconds.
    #[arg(long, value_name = "S", value_parser = positive_seconds)]
    duration: Option<f64>,
    /// Inject process and measurement noise (on) or fly noise-free (off).
    #[arg(long, value_enum)]
    noise: Option<Switch>,
}

/// `--noise`: on or off.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Switch {
    /// Enabled.
    On,
    /// Disabled.
    Off,
}

/// A built-in controller design on the command line (the names of [`controller::Kind`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum KindArg {
    /// Discrete LQI on the true state.
    Lqi,
    /// LQI gain on the Kalman estimate.
    Lqgi,
    /// H2-optimal output feedback.
    H2,
    /// H∞ output feedback.
    Hinf,
    /// Mixed H2/H∞.
    Mixed,
}

impl From<KindArg> for controller::Kind {
    fn from(k: KindArg) -> Self {
        match k {
            KindArg::Lqi => controller::Kind::Lqi,
            KindArg::Lqgi => controller::Kind::Lqgi,
            KindArg::H2 => controller::Kind::H2,
            KindArg::Hinf => controller::Kind::Hinf,
            KindArg::Mixed => controller::Kind::Mixed,
        }
    }
}

/// `helirig node ROLE`: which node process to be.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum RoleArg {
    /// The simulated R-50.
    Plant,
    /// The Kalman estimator.
    Estimator,
    /// A tracking controller (`--kind`).
    Controller,
}

impl Overrides {
    /// Scenario `name` (shipped or a file) with the overrides applied.
    fn config(&self, name: &str) -> Result<supervisor::RunConfig> {
        let (scenario, _) = supervisor::Scenario::load(name)?;
        let mut config = supervisor::RunConfig::from_scenario(&scenario);
        if let Some(m) = &self.model {
            config.model = m.clone();
        }
        if let Some(seed) = self.seed {
            config.seed = seed;
        }
        if let Some(d) = self.duration {
            config.duration_s = d;
        }
        if let Some(n) = self.noise {
            config.noise.enabled = n == Switch::On;
        }
        Ok(config)
    }
}

/// `--frame`: how the scenario's trajectory is read.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum FrameArg {
    /// A world-frame target: guidance through the attitude and a position loop.
    World,
    /// The paper's body-frame velocity references, no position loop.
    Body,
}

impl From<FrameArg> for supervisor::trajectory::Frame {
    fn from(f: FrameArg) -> Self {
        match f {
            FrameArg::World => Self::World,
            FrameArg::Body => Self::Body,
        }
    }
}

impl FlightArgs {
    /// The scenario file with the overrides applied.
    fn config(&self) -> Result<supervisor::RunConfig> {
        let mut config = self.overrides.config(&self.scenario)?;
        if let Some(f) = self.frame {
            config.reference.set_frame(f.into());
        }
        if let Some(problem) = config.problem() {
            return Err(UsageError(problem).into());
        }
        Ok(config)
    }
}

#[derive(clap::Args)]
struct SwapArgs {
    /// The controller to swap to: lqi, lqgi, h2, hinf, mixed, or a `[controllers.NAME]` of
    /// the running scenario.
    #[arg(
        long,
        value_name = "KIND|NAME",
        required_unless_present = "to_command",
        conflicts_with = "to_command"
    )]
    to: Option<String>,
    /// Swap to a controller program not declared in the scenario, e.g. "python3 my.py".
    #[arg(long, value_name = "COMMAND LINE")]
    to_command: Option<String>,
    /// The run id `helirig run` printed (optional with one rig running).
    #[arg(long, value_name = "ID")]
    run: Option<String>,
    /// How long to wait for the outcome, seconds.
    #[arg(long, default_value_t = 60.0, value_name = "S", value_parser = positive_seconds)]
    timeout: f64,
}

#[derive(clap::Args)]
struct ReplayArgs {
    /// A file written by `helirig run --record`.
    #[arg(value_name = "FILE.bin")]
    file: std::path::PathBuf,
    #[command(flatten)]
    sink: SinkArgs,
}

#[derive(clap::Args)]
struct NodeArgs {
    /// Which node.
    #[arg(value_enum)]
    role: RoleArg,
    /// The run's isolation argument, from the supervisor.
    #[arg(long)]
    run: String,
    /// The run configuration, JSON.
    #[arg(long)]
    config: String,
    /// Spin before blocking, µs.
    #[arg(long, default_value_t = 0)]
    spin_us: u64,
    /// Controller kind.
    #[arg(long, value_enum, default_value = "lqi")]
    kind: KindArg,
    /// Controller wire id.
    #[arg(long, default_value_t = 1)]
    id: u32,
    /// Bumpless tracking (the controller takes over a running loop).
    #[arg(long)]
    bumpless: bool,
    /// Real-time scheduling to take, JSON (`supervisor::realtime::Request`).
    #[arg(long)]
    realtime: Option<String>,
}

#[derive(clap::Args)]
struct DesignArgs {
    /// lqi, lqgi, h2, hinf, mixed, or kalman (the estimator alone).
    #[arg(long, value_name = "KIND")]
    controller: String,
    /// A shipped scenario (helix, steps) or a scenario file: weights and noise come from it.
    #[arg(long, default_value = supervisor::scenario::DEFAULT_SCENARIO, value_name = "NAME|FILE")]
    scenario: String,
    /// Override the scenario's model (a shipped name or a path).
    #[arg(long, value_name = "NAME|FILE")]
    model: Option<String>,
    /// Print the `design` JSON contract instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(clap::Args)]
struct ModelArgs {
    /// A shipped model name (r50-cruise, r50-hover) or the path of a model TOML file.
    #[arg(long, default_value = plant::source::DEFAULT_MODEL, value_name = "NAME|FILE")]
    model: String,
    /// Sample time of the discrete model, seconds.
    #[arg(long, default_value_t = 0.01, value_name = "S", value_parser = positive_seconds)]
    ts: f64,
    /// Print JSON (the `model` object of the design contract) instead of text.
    #[arg(long)]
    json: bool,
    /// Run the paper's Fig. 1 test: unit step on all inputs, continuous vs discrete u, v, w.
    #[arg(long)]
    check: bool,
    /// Duration of the --check comparison, seconds.
    #[arg(long, default_value_t = 2.0, value_name = "S", requires = "check", value_parser = positive_seconds)]
    duration: f64,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            if err.is::<Interrupted>() {
                return ExitCode::from(EXIT_INTERRUPTED);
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
                    || e.downcast_ref::<supervisor::launch::LaunchError>()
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
        let v = supervisor::report::design_json(&setup, design.as_ref(), design_time_s)?;
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print!(
            "{}",
            supervisor::report::design_text(&setup, design.as_ref(), design_time_s)?
        );
    }
    Ok(())
}

fn clean() -> Result<()> {
    let registry = supervisor::registry::ensure_dir()?;
    let found = supervisor::registry::lookup();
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
    use supervisor::launch::NodeRole;
    let role = match args.role {
        RoleArg::Plant => NodeRole::Plant,
        RoleArg::Estimator => NodeRole::Estimator,
        RoleArg::Controller => NodeRole::Controller {
            kind: args.kind.into(),
            id: args.id,
            bumpless: args.bumpless,
        },
    };
    let run: wire::RunConfig = args.run.parse()?;
    let spin = std::time::Duration::from_micros(args.spin_us);
    let realtime = match &args.realtime {
        Some(json) => serde_json::from_str(json)?,
        None => supervisor::realtime::Request::default(),
    };
    let (reason, counters) = supervisor::launch::run_node(
        role,
        &run,
        wire::token_from_env()?,
        &args.config,
        spin,
        &realtime,
    )?;
    println!("{counters}");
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
            let running = supervisor::registry::running();
            match running.as_slice() {
                [one] => one.clone(),
                [] => {
                    return Err(UsageError(format!(
                        "no running rig found in {}; give --run ID",
                        supervisor::registry::dir().display()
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
    let run: wire::RunConfig = id.parse()?;
    let timeout = std::time::Duration::from_secs_f64(args.timeout);
    let r = supervisor::rig::remote::request_swap(&run, request, timeout)?;
    let from = wire::decode_fixed_str(&r.from_kind);
    let to = wire::decode_fixed_str(&r.to_kind);
    if r.is_ok() {
        println!("run {id}: swapped {from} -> {to} at tick {}", r.tick);
        Ok(())
    } else {
        anyhow::bail!("run {id}: swap {from} -> {to} refused: {}", r.reason())
    }
}
