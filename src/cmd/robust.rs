//! `helirig robust` and `helirig robust merge`: the command line of `robust`'s sweep over
//! uncertain plants (Latin hypercube draws, stability by eigenvalues, flights of the stable
//! ones), its shards and their merge.

use crate::cli::UsageError;
use anyhow::Result;
use robust::shard::{self, ShardFile};
use robust::{Engine, RobustReport, Sweep};
use std::io::IsTerminal as _;
use std::path::PathBuf;
use study::compare::Shard;

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub(crate) struct RobustArgs {
    #[command(subcommand)]
    command: Option<RobustCommand>,
    #[command(flatten)]
    sweep: SweepArgs,
    #[command(flatten)]
    output: OutputArgs,
}

#[derive(clap::Subcommand)]
enum RobustCommand {
    /// Combine the results files of `robust --shard I/N` (all N of them) into one report.
    Merge(MergeArgs),
}

#[derive(clap::Args)]
struct MergeArgs {
    /// The shards' results files.
    #[arg(value_name = "FILES", required = true)]
    files: Vec<PathBuf>,
    #[command(flatten)]
    output: OutputArgs,
}

/// `--engine`.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum EngineArg {
    /// The loop in one process.
    Inproc,
    /// The multi-process rig in lockstep (four processes per flight).
    Rig,
}

#[derive(clap::Args)]
struct SweepArgs {
    /// The scenario every sample flies; its `[uncertainty]` widens the model file's ranges.
    #[arg(long, default_value = "helix", value_name = "NAME|FILE")]
    scenario: String,
    /// Override the scenario's model (a shipped name or a path).
    #[arg(long, value_name = "NAME|FILE")]
    model: Option<String>,
    /// Override the scenario's duration, seconds.
    #[arg(long, value_name = "S", value_parser = crate::cli::positive_seconds)]
    duration: Option<f64>,
    /// Plants drawn.
    #[arg(long, default_value_t = 100, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    samples: u64,
    /// Seed of the Latin hypercube (the flights' noise keeps the scenario's seed).
    #[arg(long, default_value_t = 1, value_name = "S")]
    seed: u64,
    /// inproc: each flight in this process; rig: four processes in lockstep.
    #[arg(long, value_enum, default_value = "inproc", value_name = "ENGINE")]
    engine: EngineArg,
    /// Samples judged at once (default: the number of cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    jobs: Option<u64>,
    /// Only the I-th (from 0) of N slices of the samples; writes its raw results (`--results`)
    /// for `helirig robust merge`.
    #[arg(long, value_name = "I/N", value_parser = Shard::parse, conflicts_with_all = ["json", "report"])]
    shard: Option<Shard>,
    /// Write the raw per-sample results here (default with --shard: robust-shard-I-of-N.json).
    #[arg(long, value_name = "FILE")]
    results: Option<PathBuf>,
}

#[derive(clap::Args)]
struct OutputArgs {
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
    /// Write report.json, report.md and the figures (PNG and SVG) to DIR.
    #[arg(long, value_name = "DIR")]
    report: Option<PathBuf>,
}

pub(crate) fn run(args: &RobustArgs) -> Result<()> {
    match &args.command {
        Some(RobustCommand::Merge(m)) => merge(m),
        None => sweep(&args.sweep, &args.output),
    }
}

fn make_sweep(args: &SweepArgs) -> Result<Sweep> {
    let (scenario, _) = scenario::Scenario::load(&args.scenario)?;
    let mut config = scenario::RunConfig::from_scenario(&scenario);
    if let Some(m) = &args.model {
        config.model = m.clone();
    }
    if let Some(d) = args.duration {
        config.duration_s = d;
    }
    if let Some(problem) = config.problem() {
        return Err(UsageError(problem).into());
    }
    let uncertainty = scenario
        .uncertainty
        .as_ref()
        .map(|u| u.get_ref().clone())
        .unwrap_or_default();
    let engine = match args.engine {
        EngineArg::Inproc => Engine::Inproc,
        EngineArg::Rig => Engine::Rig,
    };
    Ok(Sweep::new(
        config,
        uncertainty,
        args.samples as usize,
        args.seed,
        engine,
    )?)
}

fn sweep(args: &SweepArgs, output: &OutputArgs) -> Result<()> {
    let sweep = make_sweep(args)?;
    let prepared = sweep.prepare()?;
    let shard = args.shard.unwrap_or(Shard { index: 0, count: 1 });
    let jobs = args.jobs.map_or_else(
        || std::thread::available_parallelism().map_or(1, std::num::NonZero::get),
        |j| j as usize,
    );
    let started = std::time::Instant::now();
    let show = std::io::stderr().is_terminal();
    let progress = |done: usize, total: usize| {
        if show {
            eprint!("\rrobust: {done}/{total} samples");
        }
    };
    let exe = std::env::current_exe()?;
    let results = robust::run::run(&sweep, &prepared, shard, jobs, &exe, &progress)?;
    if show {
        eprintln!();
    }
    let timing = format!(
        "robust: {} samples × {} designs in {:.1} s wall ({jobs} jobs, engine {})",
        results.len() / controller::Kind::ALL.len(),
        controller::Kind::ALL.len(),
        started.elapsed().as_secs_f64(),
        sweep.engine.name()
    );
    let results_file = args.results.clone().or_else(|| {
        args.shard
            .map(|s| PathBuf::from(format!("robust-shard-{}-of-{}.json", s.index, s.count)))
    });
    if let Some(path) = &results_file {
        let file = ShardFile {
            format: shard::SHARD_FORMAT,
            sweep: sweep.clone(),
            shard,
            results: results.clone(),
        };
        shard::write(path, &file)?;
        eprintln!("robust: wrote the raw results to {}", path.display());
    }
    eprintln!("{timing}");
    if args.shard.is_some() {
        return Ok(());
    }
    let report = RobustReport::new(&sweep, &prepared, &results)?;
    emit(&report, &prepared, &results, output)
}

fn merge(args: &MergeArgs) -> Result<()> {
    let mut files = Vec::with_capacity(args.files.len());
    for path in &args.files {
        files.push((path.clone(), shard::read(path)?));
    }
    let (sweep, results) = shard::merge(&files)?;
    // The nominal setup and the designs, for the margins and the figures' loops.
    let prepared = sweep.prepare()?;
    let report = RobustReport::new(&sweep, &prepared, &results)?;
    emit(&report, &prepared, &results, &args.output)
}

fn emit(
    report: &RobustReport,
    prepared: &robust::sweep::Prepared,
    results: &[robust::sweep::SampleResult],
    output: &OutputArgs,
) -> Result<()> {
    if let Some(dir) = &output.report {
        let command: Vec<String> = std::env::args().skip(1).collect();
        let inputs = robust::figures::FigureInputs::new(prepared, results)?;
        let figures = robust::table::write_dir(
            dir,
            report,
            &inputs,
            &format!("helirig {}", command.join(" ")),
        )?;
        let names: Vec<String> = figures.iter().map(|f| format!("{}.png", f.stem)).collect();
        eprintln!(
            "robust: wrote {} (report.json, report.md, {}/{} and their SVGs)",
            dir.display(),
            robust::table::FIGURES_DIR,
            names.join(", ")
        );
    }
    if output.json {
        println!("{}", serde_json::to_string_pretty(report)?);
    } else {
        print!("{}", robust::table::robust_text(report));
    }
    Ok(())
}
