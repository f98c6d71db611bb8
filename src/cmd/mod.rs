//! The verbs of `helirig` ([`Command`]), one file each: its own arguments and what it does
//! with the crates.

pub(crate) mod bench;
pub(crate) mod bridge;
pub(crate) mod clean;
pub(crate) mod compare;
pub(crate) mod design;
pub(crate) mod link_floor;
pub(crate) mod margins;
pub(crate) mod model;
pub(crate) mod node;
pub(crate) mod replay;
pub(crate) mod ring_node;
pub(crate) mod robust;
pub(crate) mod run;
pub(crate) mod swap;
pub(crate) mod wire_layout;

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
    Model(model::ModelArgs),
    /// Design a controller (or only the Kalman filter) and show gains, poles, norms, γ.
    Design(design::DesignArgs),
    /// Fly a scenario: plant, estimator and controller as separate processes over iceoryx2.
    Run(run::RunArgs),
    /// Re-stream a `--record` file to Rerun with the same entity paths as the live run.
    Replay(replay::ReplayArgs),
    /// Swap the controller of a running rig (live, bumpless, zero ticks lost).
    Swap(swap::SwapArgs),
    /// Fly every design on the paper's steps and helix over seeds and judge the paper's findings.
    Compare(compare::CompareArgs),
    /// Every design's stability margins: classical, disk (loop-at-a-time and simultaneous),
    /// delay; at the plant inputs and outputs u, v, w.
    Margins(margins::MarginsArgs),
    /// Fly every design on plants drawn from the model's uncertain parameters and judge
    /// whether H∞ is the most robust.
    Robust(robust::RobustArgs),
    /// Measure design times, the lockstep rate beside the in-process loop, real-time latency.
    Bench(bench::BenchArgs),
    /// Remove what dead runs left in iceoryx2 (through its API) and list it, and the runs alive.
    Clean,
    /// Relay a node to another host over Zenoh: `--remote --listen ENDPOINT` runs on that host
    /// (build with `--features zenoh`).
    Bridge(bridge::BridgeArgs),
    /// Internal: one node process of a running rig (started by `helirig run`).
    #[command(hide = true)]
    Node(node::NodeArgs),
    /// Internal: the wire's sample layouts and protocol numbers as JSON (for other languages).
    #[command(hide = true)]
    WireLayout,
    /// Internal: compute until the parent process is gone (`helirig bench --load N`).
    #[command(hide = true)]
    Busy,
    /// Internal: one process of the bench's lockstep floor, a ring passing a token
    /// (`helirig bench`).
    #[command(hide = true)]
    RingNode(ring_node::RingNodeArgs),
    /// Internal: the bench's bridge floor, a raw Zenoh ping-pong (`helirig bench --remote`).
    #[command(hide = true)]
    LinkFloor(link_floor::LinkFloorArgs),
}
