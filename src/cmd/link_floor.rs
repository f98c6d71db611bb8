//! `helirig link-floor` (hidden): the bench's bridge floor, a raw Zenoh ping-pong over the
//! bridge's link configuration (`bridge::floor`), printed as one JSON line.

use anyhow::Result;

#[derive(clap::Args)]
pub(crate) struct LinkFloorArgs {
    /// The Zenoh endpoint (`tcp/127.0.0.1:PORT`), the one the bench's bridge then listens on.
    #[arg(long)]
    endpoint: String,
    /// Pings.
    #[arg(long)]
    count: usize,
    /// Their period, ms (the loop's).
    #[arg(long)]
    period_ms: f64,
    /// SCHED_FIFO priority of this process and the Zenoh threads it starts, as the remote
    /// bridge takes by default (both ends of the ping-pong take it).
    #[arg(long, value_name = "N", default_value_t = 50, conflicts_with = "no_rt")]
    rt_priority: u8,
    /// Run at normal priority (as `helirig bridge --no-rt`).
    #[arg(long)]
    no_rt: bool,
}

#[cfg(feature = "zenoh")]
pub(crate) fn run(args: &LinkFloorArgs) -> Result<()> {
    let period = std::time::Duration::from_secs_f64(args.period_ms / 1e3);
    // Before any Zenoh thread exists, so that they inherit it (as in `helirig bridge`).
    scheduling::enter_inherited(
        "link floor",
        &scheduling::Request {
            fifo_priority: (!args.no_rt).then_some(args.rt_priority),
            lock_memory: !args.no_rt,
            cpus: None,
            why_not: args.no_rt.then(|| "--no-rt".to_owned()),
        },
    );
    let p = bridge::floor::ping_pong(&args.endpoint, args.count, period)?;
    let floor = bench::LinkFloor {
        round_trip_us: supervisor::summary::Percentiles::of(&p.round_trip_us),
        pings: args.count,
        lost: p.lost,
    };
    println!("{}", serde_json::to_string(&floor)?);
    Ok(())
}

#[cfg(not(feature = "zenoh"))]
pub(crate) fn run(_: &LinkFloorArgs) -> Result<()> {
    Err(crate::cli::UsageError(
        "this helirig was built without the bridge: `cargo build --release --features zenoh`"
            .into(),
    )
    .into())
}
