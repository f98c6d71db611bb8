//! The `helirig` command line: parses the arguments and dispatches to the crates.

use anyhow::Result;
use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Exit code for a bad configuration or bad arguments (clap uses 2 for bad flags too).
const EXIT_USAGE: u8 = 2;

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
            eprintln!("error: {err:#}");
            // A bad file or flag is the user's to fix: exit 2, as clap does for bad flags.
            let usage = err.chain().any(|e| {
                e.is::<plant::ModelFileError>()
                    || e.is::<supervisor::ScenarioError>()
                    || e.is::<UsageError>()
            });
            ExitCode::from(if usage { EXIT_USAGE } else { 1 })
        }
    }
}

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
