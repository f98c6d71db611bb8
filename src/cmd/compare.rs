//! `helirig compare` and `helirig compare merge`: the command line of `study::compare`.

use crate::cli::sink::SinkArgs;
use crate::cli::{Overrides, UsageError};
use anyhow::Result;
use std::io::IsTerminal as _;
use std::path::PathBuf;
use study::compare::{self, Campaign, Engine, Report, Shard, shard};
use viz::Sink;

/// Seeds flown when `--seeds` is not given: the 15 runs of one seed take about 11 s with the
/// rig in lockstep on the 2-core development VM (release build, 2 jobs; 4 seeds: 46 s), so the
/// default stays under a minute.
pub(crate) const DEFAULT_SEEDS: u64 = 4;

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub(crate) struct CompareArgs {
    #[command(subcommand)]
    command: Option<CompareCommand>,
    #[command(flatten)]
    fly: FlyArgs,
    #[command(flatten)]
    output: OutputArgs,
}

#[derive(clap::Subcommand)]
enum CompareCommand {
    /// Combine the results files of `compare --shard I/N` (all N of them) into one report.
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

/// `--engine`: how each run is flown.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum EngineArg {
    /// The multi-process rig in lockstep (four processes per run).
    Rig,
    /// The same loop in one process (bit-for-bit the rig's records; for large sweeps).
    Inproc,
}

impl From<EngineArg> for Engine {
    fn from(e: EngineArg) -> Self {
        match e {
            EngineArg::Rig => Engine::Rig,
            EngineArg::Inproc => Engine::Inproc,
        }
    }
}

/// `--turbulence`: a MIL-F-8785C intensity level.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum IntensityArg {
    /// W20 = 15 kt.
    Light,
    /// W20 = 30 kt.
    Moderate,
    /// W20 = 45 kt.
    Severe,
}

impl From<IntensityArg> for atmosphere::Intensity {
    fn from(i: IntensityArg) -> Self {
        match i {
            IntensityArg::Light => Self::Light,
            IntensityArg::Moderate => Self::Moderate,
            IntensityArg::Severe => Self::Severe,
        }
    }
}

#[derive(clap::Args)]
struct FlyArgs {
    /// The velocity-steps scenario (the paper's stage 1), flown with body-frame references.
    #[arg(long, default_value = "steps", value_name = "NAME|FILE")]
    steps: String,
    /// The helix scenario (stage 2), flown with body-frame references and as a world target.
    #[arg(long, default_value = "helix", value_name = "NAME|FILE")]
    helix: String,
    #[command(flatten)]
    overrides: Overrides,
    /// Seeds to fly every design on (from --seed on).
    #[arg(long, default_value_t = DEFAULT_SEEDS, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    seeds: u64,
    /// Runs flown at once (default: the number of cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    jobs: Option<u64>,
    /// rig: each run four processes in lockstep; inproc: the same loop in one process.
    #[arg(long, value_enum, default_value = "rig", value_name = "ENGINE")]
    engine: EngineArg,
    /// Fly only the I-th (from 0) of N slices of the seed list and write its raw results
    /// (`--results`); `helirig compare merge` combines the N files.
    #[arg(long, value_name = "I/N", value_parser = Shard::parse, conflicts_with_all = ["json", "report"])]
    shard: Option<Shard>,
    /// Fly the world-frame helix also in Dryden turbulence of these levels (MIL-F-8785C;
    /// comma-separated), beyond the paper: a table and a figure per level in the report.
    #[arg(long, value_enum, value_delimiter = ',', value_name = "LEVELS")]
    turbulence: Vec<IntensityArg>,
    /// Height above ground of the turbulence flights, ft (σ and L depend on it).
    #[arg(long, value_name = "FT", default_value_t = study::compare::DEFAULT_TURBULENCE_ALTITUDE_FT)]
    turbulence_altitude_ft: f64,
    /// Write the raw per-run results here (default with --shard: compare-shard-I-of-N.json).
    #[arg(long, value_name = "FILE")]
    results: Option<PathBuf>,
    /// Stream the first seed's flights of every design into one Rerun recording (none given:
    /// no recording).
    #[command(flatten)]
    sink: SinkArgs,
}

#[derive(clap::Args)]
struct OutputArgs {
    /// Print the report as JSON (README "Comparing the designs" lists its keys).
    #[arg(long)]
    json: bool,
    /// Write report.json, report.md and the figures (PNG and SVG) to DIR.
    #[arg(long, value_name = "DIR")]
    report: Option<PathBuf>,
}

pub(crate) fn run(args: &CompareArgs) -> Result<()> {
    match &args.command {
        Some(CompareCommand::Merge(m)) => merge(m),
        None => fly(&args.fly, &args.output),
    }
}

fn jobs(requested: Option<u64>) -> usize {
    requested.map_or_else(
        || std::thread::available_parallelism().map_or(1, std::num::NonZero::get),
        |j| j as usize,
    )
}

fn fly(args: &FlyArgs, output: &OutputArgs) -> Result<()> {
    let campaign = Campaign {
        steps: args.overrides.config(&args.steps)?,
        helix: args.overrides.config(&args.helix)?,
        first_seed: match args.overrides.seed {
            Some(s) => s,
            None => args.overrides.config(&args.steps)?.seed,
        },
        seeds: args.seeds,
        engine: args.engine.into(),
        turbulence: args.turbulence.iter().map(|&t| t.into()).collect(),
        turbulence_altitude_ft: args.turbulence_altitude_ft,
    };
    let shard = args.shard.unwrap_or(Shard::WHOLE);
    let jobs = jobs(args.jobs);
    let exe = std::env::current_exe()?;
    let started = std::time::Instant::now();
    let show = std::io::stderr().is_terminal();
    let progress = |done: usize, total: usize| {
        if show {
            eprint!("\rcompare: {done}/{total} runs");
        }
    };
    let sink = match args.sink.sink("compare") {
        Sink::Auto { .. } => None,
        s => Some(s),
    };
    let keep = |k: &compare::RunKey| sink.is_some() && k.seed_index == 0;
    let flown = compare::fly(&campaign, shard, jobs, &exe, &keep, &progress)?;
    if show {
        eprintln!();
    }
    let wall_s = started.elapsed().as_secs_f64();
    if let Some(sink) = &sink {
        stream(sink, &campaign, &flown)?;
    }
    let results: Vec<_> = flown.into_iter().map(|f| f.result).collect();
    let timing = format!(
        "compare: {} runs in {wall_s:.1} s wall ({jobs} jobs, engine {})",
        results.len(),
        campaign.engine.name()
    );
    let results_file = args.results.clone().or_else(|| {
        args.shard
            .map(|s| PathBuf::from(format!("compare-shard-{}-of-{}.json", s.index, s.count)))
    });
    if let Some(path) = &results_file {
        let file = shard::ShardFile {
            format: shard::SHARD_FORMAT,
            campaign: campaign.clone(),
            shard,
            results: results.clone(),
        };
        shard::write(path, &file)?;
        eprintln!("compare: wrote the raw results to {}", path.display());
    }
    if args.shard.is_some() {
        eprintln!("{timing}");
        return Ok(());
    }
    let report = Report::new(&campaign, &results);
    emit(&report, &results, output)?;
    eprintln!("{timing}");
    Ok(())
}

fn merge(args: &MergeArgs) -> Result<()> {
    let mut files = Vec::with_capacity(args.files.len());
    for path in &args.files {
        files.push((path.clone(), shard::read(path)?));
    }
    let (campaign, results) = shard::merge(&files).map_err(|e| UsageError(e.to_string()))?;
    let report = Report::new(&campaign, &results);
    emit(&report, &results, &args.output)
}

fn emit(report: &Report, results: &[compare::RunResult], output: &OutputArgs) -> Result<()> {
    if let Some(dir) = &output.report {
        let command: Vec<String> = std::env::args()
            .skip(1)
            .map(|a| if a.contains(' ') { format!("{a:?}") } else { a })
            .collect();
        let pngs = compare::report::write_dir(
            dir,
            report,
            results,
            &format!("helirig {}", command.join(" ")),
        )?;
        eprintln!(
            "compare: wrote {} (report.json, report.md, {} figures as PNG and SVG)",
            dir.display(),
            pngs.len()
        );
    }
    if output.json {
        println!("{}", serde_json::to_string_pretty(report)?);
    } else {
        print!("{}", compare::table::text(report));
    }
    Ok(())
}

/// Streams the first seed's flights of every design into one Rerun recording.
fn stream(sink: &Sink, campaign: &Campaign, flown: &[compare::engine::Flown]) -> Result<()> {
    let flights: Vec<_> = flown
        .iter()
        .filter_map(|f| {
            let stage = f.result.key.stage;
            Some(viz::designs::DesignFlight {
                stage: viz::designs::Stage {
                    name: stage.name(),
                    frame: stage.frame(),
                },
                kind: f.result.key.controller,
                records: f.records.as_deref()?,
            })
        })
        .collect();
    let info = viz::RerunProperties {
        model: campaign.steps.model.clone(),
        model_source: scenario::Setup::new(&campaign.steps)?.model.source,
        scenario: format!(
            "compare {} + {}",
            campaign.steps.scenario, campaign.helix.scenario
        ),
        controller: "every design".to_owned(),
        seed: campaign.first_seed,
        run_id: "compare".to_owned(),
    };
    let report = viz::designs::stream(sink, &info, &flights)?;
    // On stderr: stdout may be the JSON report.
    match &report.saved_to {
        Some(p) => eprintln!("rerun recording: {}", p.display()),
        None => eprintln!("rerun: streamed to {}", report.target),
    }
    if let Some(w) = &report.warning {
        eprintln!("rerun: {w}");
    }
    Ok(())
}
