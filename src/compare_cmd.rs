//! `helirig compare`: the command line of `supervisor::compare`.

use crate::FlightArgs;
use anyhow::{Context, Result};
use supervisor::viz::Sink;

#[derive(clap::Args)]
pub(crate) struct CompareArgs {
    #[command(flatten)]
    flight: FlightArgs,
    /// Print the rows as JSON (each with its run's full summary).
    #[arg(long)]
    json: bool,
    /// Write each design's Rerun recording to DIR/<kind>.rrd (default: no recording).
    #[arg(long, value_name = "DIR")]
    save_dir: Option<std::path::PathBuf>,
}

pub(crate) fn compare(args: &CompareArgs) -> Result<()> {
    let config = args.flight.config()?;
    if let Some(dir) = &args.save_dir {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create", dir.display()))?;
    }
    let base = supervisor::launch::RunRequest::unattended(config, std::env::current_exe()?);
    let rows = supervisor::compare::compare(&base, |kind| match &args.save_dir {
        Some(dir) => Sink::Save(dir.join(format!("{}.rrd", kind.name()))),
        None => Sink::Off,
    })?;
    if args.json {
        let c = &base.config;
        let v = serde_json::json!({
            "scenario": c.scenario,
            "duration_s": c.duration_s,
            "seed": c.seed,
            "rows": rows,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "{}, {} s, seed {}, lockstep, each design flown by the rig (4 processes)\n{}",
            base.config.scenario,
            base.config.duration_s,
            base.config.seed,
            supervisor::compare::table(&rows)
        );
    }
    Ok(())
}
