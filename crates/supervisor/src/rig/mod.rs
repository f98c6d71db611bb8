//! The multi-process rig: the supervisor's side of a run. It starts the plant, estimator and
//! controller processes, waits until every node is ready, owns the clock (real time or
//! lockstep), draws the noise, sends the ticks, records every sample, stops and reaps the
//! children, and removes the run's iceoryx2 resources.

pub mod assembler;
pub mod clock;
mod deaths;
pub mod faults;
mod flight;
mod intake;
pub mod nodes;
pub mod process;
mod safety;
pub mod swap;
mod ticks;
mod wiring;

use crate::housekeeping::registry::Registration;
use flight::Flight;
use nodes::Nodes;
use record::TickRecord;
use scenario::setup::Setup;
use std::path::PathBuf;
use std::time::{Duration, Instant};
use wire::WireError;
use wire::ports;
use wiring::SupervisorPorts;

/// How long the nodes have to open their ports (debug builds start slowly).
pub(crate) const READY_TIMEOUT: Duration = Duration::from_secs(30);
/// In lockstep, how long the supervisor waits for a tick's command to be applied before it
/// sends the next tick anyway (the plant then holds: a recorded miss).
pub(crate) const LOCKSTEP_TICK_TIMEOUT: Duration = Duration::from_secs(2);
/// How long a node has to exit after the stop order before it is killed.
pub(crate) const EXIT_GRACE: Duration = Duration::from_secs(3);
/// Spin before blocking in lockstep (see `wire::wake`).
pub const LOCKSTEP_SPIN: Duration = Duration::from_micros(200);
/// Spin before blocking in real time, for the plant only: after it has published a tick's
/// measurement it expects the command within a few hundred µs, so it polls (yielding) that
/// long before it sleeps. The other nodes block at once: more spinners than cores made the
/// loop slower in measurements on the 2-core development machine.
pub(crate) const REAL_TIME_PLANT_SPIN: Duration = Duration::from_micros(400);

/// How to fly.
#[derive(Debug, Clone)]
pub struct RigOptions {
    /// The helirig binary (the nodes are `exe node …`).
    pub exe: PathBuf,
    /// The run's isolation.
    pub run: wire::RunDomain,
    /// The run token every sample must carry.
    pub run_token: u64,
    /// Lockstep (as fast as possible, deterministic) instead of real time.
    pub lockstep: bool,
    /// Print a live progress line on stderr.
    pub progress: bool,
    /// Read keys from stdin during the flight (see [`swap::keys`]).
    pub keys: bool,
    /// Real-time scheduling of the clock thread and the nodes (real-time runs only).
    pub realtime: scheduling::RealtimeSettings,
    /// The CPUs the supervisor may run on before its clock thread is pinned: what a node
    /// without its own CPU list gets (see `scheduling::RealtimeSettings::node_request`).
    pub inherited_cpus: Vec<usize>,
    /// The Zenoh endpoint of a remote bridge (`tcp/HOST:PORT`): every controller of the run is
    /// started there, behind a local stand-in (`[controller] remote`, `--remote-controller`).
    pub remote_controller: Option<String>,
    /// The TLS files the stand-ins authenticate with on a `tls/` endpoint (`[controller.tls]`,
    /// `--tls-ca/--tls-cert/--tls-key`).
    pub remote_tls: Option<wire::remote::TlsFiles>,
}

/// Why the rig could not fly.
#[derive(Debug, thiserror::Error)]
pub enum RigError {
    /// IPC.
    #[error(transparent)]
    Wire(#[from] WireError),
    /// A node process could not be started.
    #[error("cannot start node {name}: {source}")]
    Spawn {
        /// The node.
        name: String,
        /// Why.
        source: std::io::Error,
    },
    /// A node did not open its ports in time, or died before.
    #[error("node(s) not ready after {waited_s:.1} s: {missing}")]
    NotReady {
        /// Which nodes.
        missing: String,
        /// How long the supervisor waited.
        waited_s: f64,
    },
    /// The run registry is not safe to use or cannot be written.
    #[error(transparent)]
    Registry(#[from] crate::housekeeping::registry::RegistryError),
    /// The run configuration could not be encoded for the nodes.
    #[error("run configuration: {0}")]
    Config(#[from] serde_json::Error),
    /// What the run's disturbances are built from (checked by `Setup::new` already; boxed:
    /// it is large and never expected).
    #[error(transparent)]
    Setup(Box<scenario::SetupError>),
}

impl From<scenario::SetupError> for RigError {
    fn from(e: scenario::SetupError) -> Self {
        RigError::Setup(Box::new(e))
    }
}

pub use crate::summary::RigOutcome;

pub use record::EventKind;

/// What the flight hands out while it runs.
#[derive(Debug, Clone, Copy)]
pub enum RigOutput<'a> {
    /// A finished tick.
    Record(&'a TickRecord),
    /// Something that happened (swap, fault, restart, trip): for the Rerun event entities.
    Event {
        /// What kind.
        kind: EventKind,
        /// Simulated time, s.
        sim_time_s: f64,
        /// Tick.
        tick: u64,
        /// What happened.
        text: &'a str,
    },
}

/// The wake events' polling windows (plant, other nodes): see [`LOCKSTEP_SPIN`] and
/// [`REAL_TIME_PLANT_SPIN`].
fn spins(lockstep: bool) -> (Duration, Duration) {
    if lockstep {
        (LOCKSTEP_SPIN, LOCKSTEP_SPIN)
    } else {
        (REAL_TIME_PLANT_SPIN, Duration::ZERO)
    }
}

/// Flies the run: `out` sees every finished tick and every event (for live streaming). It
/// reads top to bottom: register, open the ports, start the nodes and wait until it is ready,
/// fly the ticks, stop the nodes (stop order, last Truth), tear down, close the domain.
///
/// # Errors
/// [`RigError`] if the run cannot start; a node dying mid-run is handled per the restart
/// policy, or ends the run with [`RigOutcome::fatal`] set.
pub fn fly(
    setup: &Setup,
    opts: &RigOptions,
    out: &mut dyn FnMut(RigOutput<'_>),
) -> Result<RigOutcome, RigError> {
    let config_json = serde_json::to_string(&setup.config)?;
    let (plant_spin, spin) = spins(opts.lockstep);
    let first = nodes::first_controller(setup);
    // Registered before any iceoryx2 resource exists, so that whatever this process leaves
    // behind if it dies is found by the next lookup (see `housekeeping::registry`).
    let registration = Registration::new(opts.run.run_id.as_str())?;
    let node = ports::create_node(&opts.run, "supervisor")?;
    let io = SupervisorPorts::open(&node, opts, spin)?;
    let mut nodes = Nodes::launch(opts, &config_json, (plant_spin, spin), first)?;

    // Tick 0 only when every node has its ports open.
    let started = Instant::now();
    let (ready, missing) = nodes.await_ready(&io.waiter, &node)?;
    if !missing.is_empty() {
        let _ = nodes.finish();
        drop((io, node));
        let _ = opts.run.close_domain();
        return Err(RigError::NotReady {
            missing: missing.join(", "),
            waited_s: started.elapsed().as_secs_f64(),
        });
    }

    let (mut f, ticks) = Flight::new(setup, opts, (config_json, spin), io, nodes, ready);
    if opts.progress && f.keys.as_ref().is_some_and(swap::keys::Keys::on_terminal) {
        eprintln!("{}", swap::keys::help(&setup.config.controllers));
    }
    // The safety net's warm fallback is up before tick 0, in either mode.
    f.start_fallback(0, out)?;
    let clock_rt = scheduling::ClockRun::enter(&opts.realtime, opts.lockstep, opts.progress);
    let flown = f.fly_ticks(&node, &ticks, out);
    let clock = clock_rt.leave(&opts.realtime, &opts.inherited_cpus);
    let flown = flown?;
    f.end_swaps(flown.end_tick, out);
    f.stop_nodes(&ticks, flown.end_tick, out)?;
    let finished = f.finish(out)?;

    drop((ticks, node));
    let cleaned_nodes = opts.run.cleanup_dead_nodes().unwrap_or(0);
    if let Err(e) = opts.run.close_domain() {
        eprintln!("warning: {e}");
    }
    drop(registration);
    Ok(RigOutcome {
        stats: finished.stats,
        timing: finished.timing,
        interrupted: flown.interrupted,
        fatal: finished.fatal,
        node_exits: finished.node_exits,
        incomplete: finished.incomplete,
        lockstep_timeouts: finished.lockstep_timeouts,
        wall_time_s: flown.wall_time_s,
        cleaned_nodes,
        swaps: finished.swaps,
        restarts: finished.restarts,
        final_controller: finished.final_controller,
        clock,
        air_sigma: flown.air_sigma,
        safety: finished.safety,
    })
}
