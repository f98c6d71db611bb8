//! `helirig bench`: the command line of `supervisor::bench`.

use crate::FlightArgs;
use anyhow::Result;
use supervisor::bench::BenchPlan;

#[derive(clap::Args)]
pub(crate) struct BenchArgs {
    #[command(flatten)]
    flight: FlightArgs,
    /// The controller of the loop runs: lqi, lqgi, h2, hinf, mixed.
    #[arg(long, value_name = "KIND", default_value = "lqgi")]
    controller: String,
    /// Simulated seconds of the in-process and the lockstep loop.
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = crate::positive_seconds)]
    lockstep_s: f64,
    /// Seconds of the real-time run.
    #[arg(long, value_name = "S", default_value_t = 10.0, value_parser = crate::positive_seconds)]
    real_time_s: f64,
    /// Repetitions of each design (the median is reported).
    #[arg(long, value_name = "N", default_value_t = 5)]
    design_repeats: usize,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

pub(crate) fn bench(args: &BenchArgs) -> Result<()> {
    let mut config = args.flight.config()?;
    config.controller.kind = crate::parse_kind(&args.controller)?;
    let base = supervisor::launch::RunRequest::unattended(config, std::env::current_exe()?);
    let plan = BenchPlan {
        design_repeats: args.design_repeats,
        lockstep_s: args.lockstep_s,
        real_time_s: args.real_time_s,
    };
    let report = supervisor::bench::bench(&base, plan)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!("{}", supervisor::bench::text(&report));
    }
    Ok(())
}
