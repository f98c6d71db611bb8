//! `helirig ring-node` (hidden): one process of the bench's lockstep floor, a ring of
//! processes passing a token through the loop's iceoryx2 path (`bench::ring`).

use anyhow::Result;

#[derive(clap::Args)]
pub(crate) struct RingNodeArgs {
    /// The ring's iceoryx2 domain (a run id), from the bench.
    #[arg(long)]
    run: String,
    /// This process's place in the ring (0 starts the token and measures).
    #[arg(long)]
    index: usize,
    /// Timed laps.
    #[arg(long)]
    laps: u64,
    /// Spin before blocking, µs (the lockstep nodes' value).
    #[arg(long)]
    spin_us: u64,
}

pub(crate) fn run(args: &RingNodeArgs) -> Result<()> {
    let domain: wire::RunDomain = args.run.parse()?;
    let spin = std::time::Duration::from_micros(args.spin_us);
    if let Some(rate) = bench::ring::ring_node(&domain, args.index, args.laps, spin)? {
        println!("{}", serde_json::to_string(&rate)?);
    }
    Ok(())
}
