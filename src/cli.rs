//! The `helirig` command line as clap types: the verbs, their arguments, and the value enums.

use crate::run_cmd::SinkArgs;
use crate::{UsageError, bench_cmd, compare_cmd, positive_seconds, run_cmd};
use anyhow::Result;
use clap::{Parser, Subcommand};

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
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Subcommand)]
pub(crate) enum Command {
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
    /// Relay a node to another host over Zenoh: `--remote --listen ENDPOINT` runs on that host
    /// (build with `--features zenoh`).
    Bridge(crate::bridge_cmd::BridgeArgs),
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
pub(crate) struct FlightArgs {
    /// A shipped scenario (helix, steps) or a scenario file.
    #[arg(long, default_value = supervisor::config::scenario::DEFAULT_SCENARIO, value_name = "NAME|FILE")]
    pub(crate) scenario: String,
    #[command(flatten)]
    pub(crate) overrides: Overrides,
    /// Read the trajectory as a world-frame target flown with guidance (world), or as the
    /// paper's body-frame velocity references (body).
    #[arg(long, value_enum, value_name = "FRAME")]
    pub(crate) frame: Option<FrameArg>,
}

/// What `run` and `compare` may override in a scenario.
#[derive(clap::Args)]
pub(crate) struct Overrides {
    /// Override the scenario's model (a shipped name or a path).
    #[arg(long, value_name = "NAME|FILE")]
    pub(crate) model: Option<String>,
    /// Override the scenario's noise seed (compare: the first of its seeds).
    #[arg(long, value_name = "N")]
    pub(crate) seed: Option<u64>,
    /// Override the scenario's duration, seconds.
    #[arg(long, value_name = "S", value_parser = positive_seconds)]
    pub(crate) duration: Option<f64>,
    /// Inject process and measurement noise (on) or fly noise-free (off).
    #[arg(long, value_enum)]
    pub(crate) noise: Option<Switch>,
}

/// `--noise`: on or off.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Switch {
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
pub(crate) enum RoleArg {
    /// The simulated R-50.
    Plant,
    /// The Kalman estimator.
    Estimator,
    /// A tracking controller (`--kind`).
    Controller,
}

impl Overrides {
    /// Scenario `name` (shipped or a file) with the overrides applied.
    pub(crate) fn config(&self, name: &str) -> Result<supervisor::RunConfig> {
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
pub(crate) enum FrameArg {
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
    pub(crate) fn config(&self) -> Result<supervisor::RunConfig> {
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
pub(crate) struct SwapArgs {
    /// The controller to swap to: lqi, lqgi, h2, hinf, mixed, or a `[controllers.NAME]` of
    /// the running scenario.
    #[arg(
        long,
        value_name = "KIND|NAME",
        required_unless_present = "to_command",
        conflicts_with = "to_command"
    )]
    pub(crate) to: Option<String>,
    /// Swap to a controller program not declared in the scenario, e.g. "python3 my.py".
    #[arg(long, value_name = "COMMAND LINE")]
    pub(crate) to_command: Option<String>,
    /// The run id `helirig run` printed (optional with one rig running).
    #[arg(long, value_name = "ID")]
    pub(crate) run: Option<String>,
    /// How long to wait for the outcome, seconds.
    #[arg(long, default_value_t = 60.0, value_name = "S", value_parser = positive_seconds)]
    pub(crate) timeout: f64,
}

#[derive(clap::Args)]
pub(crate) struct ReplayArgs {
    /// A file written by `helirig run --record`.
    #[arg(value_name = "FILE.bin")]
    pub(crate) file: std::path::PathBuf,
    #[command(flatten)]
    pub(crate) sink: SinkArgs,
}

#[derive(clap::Args)]
pub(crate) struct NodeArgs {
    /// Which node.
    #[arg(value_enum)]
    pub(crate) role: RoleArg,
    /// The run's isolation argument, from the supervisor.
    #[arg(long)]
    pub(crate) run: String,
    /// The run configuration, JSON.
    #[arg(long)]
    pub(crate) config: String,
    /// Spin before blocking, µs.
    #[arg(long, default_value_t = 0)]
    pub(crate) spin_us: u64,
    /// Controller kind.
    #[arg(long, value_enum, default_value = "lqi")]
    pub(crate) kind: KindArg,
    /// Controller wire id.
    #[arg(long, default_value_t = 1)]
    pub(crate) id: u32,
    /// Bumpless tracking (the controller takes over a running loop).
    #[arg(long)]
    pub(crate) bumpless: bool,
    /// Real-time scheduling to take, JSON (`supervisor::realtime::Request`).
    #[arg(long)]
    pub(crate) realtime: Option<String>,
}

#[derive(clap::Args)]
pub(crate) struct DesignArgs {
    /// lqi, lqgi, h2, hinf, mixed, or kalman (the estimator alone).
    #[arg(long, value_name = "KIND")]
    pub(crate) controller: String,
    /// A shipped scenario (helix, steps) or a scenario file: weights and noise come from it.
    #[arg(long, default_value = supervisor::config::scenario::DEFAULT_SCENARIO, value_name = "NAME|FILE")]
    pub(crate) scenario: String,
    /// Override the scenario's model (a shipped name or a path).
    #[arg(long, value_name = "NAME|FILE")]
    pub(crate) model: Option<String>,
    /// Print the `design` JSON contract instead of text.
    #[arg(long)]
    pub(crate) json: bool,
}

#[derive(clap::Args)]
pub(crate) struct ModelArgs {
    /// A shipped model name (r50-cruise, r50-hover) or the path of a model TOML file.
    #[arg(long, default_value = plant::source::DEFAULT_MODEL, value_name = "NAME|FILE")]
    pub(crate) model: String,
    /// Sample time of the discrete model, seconds.
    #[arg(long, default_value_t = 0.01, value_name = "S", value_parser = positive_seconds)]
    pub(crate) ts: f64,
    /// Print JSON (the `model` object of the design contract) instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// Run the paper's Fig. 1 test: unit step on all inputs, continuous vs discrete u, v, w.
    #[arg(long)]
    pub(crate) check: bool,
    /// Duration of the --check comparison, seconds.
    #[arg(long, default_value_t = 2.0, value_name = "S", requires = "check", value_parser = positive_seconds)]
    pub(crate) duration: f64,
}
