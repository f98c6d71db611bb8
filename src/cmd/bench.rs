//! `helirig bench`: the command line of `bench`.

use crate::cli::{FlightArgs, KindArg, positive_seconds};
use anyhow::Result;
use bench::{BenchPlan, Scheduling};

/// Which real-time runs `helirig bench` flies.
#[derive(Clone, Copy, clap::ValueEnum)]
enum SchedulingArg {
    /// With real-time scheduling, then without (as `--no-rt`), in the same sitting.
    Both,
    /// Only with real-time scheduling (e.g. a soak).
    Rt,
    /// Only at normal priority.
    Other,
}

#[derive(clap::Args)]
pub(crate) struct BenchArgs {
    #[command(flatten)]
    flight: FlightArgs,
    /// The controller of the loop runs.
    #[arg(long, value_enum, default_value = "lqgi")]
    controller: KindArg,
    /// Simulated seconds of the in-process and the lockstep loop.
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = positive_seconds)]
    lockstep_s: f64,
    /// Seconds of each real-time run (600 for a 10-minute soak).
    #[arg(long, value_name = "S", default_value_t = 10.0, value_parser = positive_seconds)]
    real_time_s: f64,
    /// Run N CPU-bound busy processes at normal priority beside the real-time runs.
    #[arg(long, value_name = "N", default_value_t = 0)]
    load: usize,
    /// Which real-time runs: with and without real-time scheduling, or one of them.
    #[arg(long, value_enum, default_value = "both")]
    scheduling: SchedulingArg,
    /// SCHED_FIFO priority of the nodes (the supervisor's clock thread runs one above).
    #[arg(long, value_name = "N")]
    rt_priority: Option<u8>,
    /// Repetitions of each design (the median is reported).
    #[arg(long, value_name = "N", default_value_t = 5)]
    design_repeats: usize,
    /// Also fly each real-time run with the controller behind `helirig bridge` over a
    /// loopback Zenoh link, beside the local one (needs the `zenoh` feature).
    #[arg(long)]
    remote: bool,
    /// Also fly each real-time run with the safety net (warm fallback, monitor), right after
    /// the same run without it: its cost side by side.
    #[arg(long)]
    safety: bool,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

pub(crate) fn run(args: &BenchArgs) -> Result<()> {
    let mut config = args.flight.config()?;
    config.controller.kind = args.controller.into();
    crate::cli::scheduling::set_priority(&mut config, args.rt_priority)?;
    let base = supervisor::launch::RunRequest::unattended(config, std::env::current_exe()?);
    let plan = BenchPlan {
        design_repeats: args.design_repeats,
        lockstep_s: args.lockstep_s,
        real_time_s: args.real_time_s,
        load: args.load,
        scheduling: match args.scheduling {
            SchedulingArg::Both => Scheduling::Both,
            SchedulingArg::Rt => Scheduling::Rt,
            SchedulingArg::Other => Scheduling::Other,
        },
        remote: args.remote,
        safety: args.safety,
    };
    if args.remote {
        crate::cmd::bridge::check_remote(Some("tcp/127.0.0.1:7447"), None)?;
    }
    let report = bench::bench(&base, plan)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        println!("{}", bench::text(&report));
    }
    Ok(())
}
