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
}

#[cfg(feature = "zenoh")]
pub(crate) fn run(args: &LinkFloorArgs) -> Result<()> {
    let period = std::time::Duration::from_secs_f64(args.period_ms / 1e3);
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
