//! The multi-process rig: the supervisor's side of a run. It starts the plant, estimator and
//! controller processes, waits until every node is ready, owns the clock (real time or
//! lockstep), draws the noise, sends the ticks, records every sample, stops and reaps the
//! children, and removes the run's iceoryx2 resources.

pub mod assemble;
pub mod children;
pub mod clock;
pub mod crew;
pub mod faults;
mod flight;
pub mod keys;
mod recorder;
pub mod remote;
pub mod swap;
mod swapping;
mod ticks;

use crate::record::TickRecord;
use crate::setup::Setup;
use crate::summary::SwapSummary;
use assemble::Assembler;
use children::NodeExit;
use controller::runtime::Measurement as Source;
use crew::{ActiveController, Crew, Launch, node_args, spawn_controller};
use flight::Flight;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::prelude::EventId;
use recorder::Recorder;
use remote::SwapServer;
use std::collections::{HashMap, VecDeque};
use std::path::PathBuf;
use std::time::{Duration, Instant};
use wire::ports::{self, RECORDER_SUBSCRIBER_BUFFER, Transport, notify, send};
use wire::{
    Command, Control, Estimate, Measurement, Role, SampleHeader, ServiceNames, TICK_FLAG_LOCKSTEP,
    TICK_FLAG_STOP, Tick, Topic, Truth, Waiter, WireError,
};

/// How long the nodes have to open their ports (debug builds start slowly).
pub const READY_TIMEOUT: Duration = Duration::from_secs(30);
/// In lockstep, how long the supervisor waits for a tick's command to be applied before it
/// sends the next tick anyway (the plant then holds: a recorded miss).
pub const LOCKSTEP_TICK_TIMEOUT: Duration = Duration::from_secs(2);
/// How long a node has to exit after the stop order before it is killed.
pub const EXIT_GRACE: Duration = Duration::from_secs(3);
/// Spin before blocking in lockstep (see `wire::wake`).
pub const LOCKSTEP_SPIN: Duration = Duration::from_micros(200);
/// Spin before blocking in real time, for the plant only: after it has published a tick's
/// measurement it expects the command within a few hundred µs, so it polls (yielding) that
/// long before it sleeps. The other nodes block at once: more spinners than cores made the
/// loop slower in measurements on the 2-core development machine.
pub const REAL_TIME_PLANT_SPIN: Duration = Duration::from_micros(400);

/// How to fly.
#[derive(Debug, Clone)]
pub struct RigOptions {
    /// The helirig binary (the nodes are `exe node …`).
    pub exe: PathBuf,
    /// The run's isolation.
    pub run: wire::RunConfig,
    /// The run token every sample must carry.
    pub run_token: u64,
    /// Lockstep (as fast as possible, deterministic) instead of real time.
    pub lockstep: bool,
    /// Print a live progress line on stderr.
    pub progress: bool,
    /// Read keys from stdin during the flight (see [`keys`]).
    pub keys: bool,
    /// Real-time scheduling of the clock thread and the nodes (real-time runs only).
    pub realtime: crate::realtime::RealtimeSettings,
    /// The CPUs the supervisor may run on before its clock thread is pinned: what a node
    /// without its own CPU list gets (see [`crate::realtime::RealtimeSettings::node_request`]).
    pub inherited_cpus: Vec<usize>,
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
    Registry(#[from] crate::registry::RegistryError),
    /// The run configuration could not be encoded for the nodes.
    #[error("run configuration: {0}")]
    Config(#[from] serde_json::Error),
}

/// What a flight produced.
#[derive(Debug, Clone)]
pub struct RigOutcome {
    /// The tracking metrics of every finished tick (the records themselves went to the
    /// output callback as they came).
    pub stats: crate::stats::TickStats,
    /// Latency, jitter and the latency's hop split, as histograms.
    pub timing: crate::stats::TimingStats,
    /// Ctrl-C (or SIGTERM) ended the run early.
    pub interrupted: bool,
    /// A node died and the run ended early: which and how.
    pub fatal: Option<String>,
    /// How each node process ended.
    pub node_exits: Vec<NodeExit>,
    /// Records with a part missing.
    pub incomplete: u64,
    /// Lockstep ticks whose command was not applied within [`LOCKSTEP_TICK_TIMEOUT`].
    pub lockstep_timeouts: u64,
    /// Wall-clock time from tick 0 to the stop order, s.
    pub wall_time_s: f64,
    /// iceoryx2 dead nodes cleaned after the run.
    pub cleaned_nodes: usize,
    /// Every swap attempted (the applied-input jump filled in for those that happened).
    pub swaps: Vec<SwapSummary>,
    /// Node restarts.
    pub restarts: u64,
    /// The controller active at the end (kind, or `external`).
    pub final_controller: String,
    /// What the supervisor's clock thread got and what happened to it during the tick loop.
    pub clock: crate::realtime::ClockReport,
}

/// What the flight hands out while it runs.
#[derive(Debug, Clone, Copy)]
pub enum RigOutput<'a> {
    /// A finished tick.
    Record(&'a TickRecord),
    /// Something that happened (swap, fault, restart): for the Rerun `events` entity.
    Event {
        /// Simulated time, s.
        sim_time_s: f64,
        /// Tick.
        tick: u64,
        /// What happened.
        text: &'a str,
    },
}

pub(crate) struct Wakes {
    pub(crate) plant: Notifier<Transport>,
    pub(crate) estimator: Notifier<Transport>,
    pub(crate) controller: Notifier<Transport>,
}

impl Wakes {
    fn all(&self, topic: Topic) -> Result<(), WireError> {
        for n in [&self.plant, &self.estimator, &self.controller] {
            notify(n, topic)?;
        }
        Ok(())
    }
}

/// Flies the run: `out` sees every finished tick and every event (for live streaming).
///
/// # Errors
/// [`RigError`] if the run cannot start; a node dying mid-run is handled per the restart
/// policy, or ends the run with [`RigOutcome::fatal`] set.
pub fn fly(
    setup: &Setup,
    opts: &RigOptions,
    out: &mut dyn FnMut(RigOutput<'_>),
) -> Result<RigOutcome, RigError> {
    let cfg = &setup.config;
    let config_json = serde_json::to_string(cfg)?;
    let spin = if opts.lockstep {
        LOCKSTEP_SPIN
    } else {
        Duration::ZERO
    };
    let plant_spin = if opts.lockstep {
        LOCKSTEP_SPIN
    } else {
        REAL_TIME_PLANT_SPIN
    };
    let named = cfg
        .controller
        .named
        .as_ref()
        .and_then(|n| Some((n, cfg.controllers.get(n)?)));
    let first_launch = match (&cfg.controller.command, named) {
        (_, Some((name, c))) => Launch::Named(name.clone(), c.command.clone()),
        (Some(cmd), None) => Launch::External(cmd.clone()),
        (None, None) => Launch::Builtin(cfg.controller.kind),
    };
    let first_source = match &first_launch {
        Launch::Builtin(kind) => setup
            .design(*kind)
            .map_or(Source::TrueState, |d| d.form.measurement),
        Launch::Named(_, _) => named.map_or(Source::TrueState, |(_, c)| c.measures),
        // An external controller is assumed to use the true state (see README).
        Launch::External(_) => Source::TrueState,
    };
    // Registered before any iceoryx2 resource exists, so that whatever this process leaves
    // behind if it dies is found by the next lookup (see `registry`).
    let registration = crate::registry::Registration::new(opts.run.run_id.as_str())?;
    let node = ports::create_node(&opts.run, "supervisor")?;
    let names = ServiceNames::new(&opts.run.run_id);
    let ticks = ports::publisher(&ports::open_pubsub::<Tick>(&node, &names)?)?;
    let controls = ports::publisher(&ports::open_pubsub::<Control>(&node, &names)?)?;
    let injector = ports::publisher(&ports::open_pubsub::<Command>(&node, &names)?)?;
    let buffer = RECORDER_SUBSCRIBER_BUFFER;
    let recorder = Recorder {
        measurements: ports::subscriber(
            &ports::open_pubsub::<Measurement>(&node, &names)?,
            buffer,
        )?,
        truths: ports::subscriber(&ports::open_pubsub::<Truth>(&node, &names)?, buffer)?,
        estimates: ports::subscriber(&ports::open_pubsub::<Estimate>(&node, &names)?, buffer)?,
        commands: ports::subscriber(&ports::open_pubsub::<Command>(&node, &names)?, buffer)?,
        assembler: Assembler::default(),
        stats: crate::stats::TickStats::default(),
        timing: crate::stats::TimingStats::default(),
        flips: Vec::new(),
        latest_truth: None,
        last_command: HashMap::new(),
        run_token: opts.run_token,
    };
    let waiter = Waiter::new(
        ports::listener(&ports::open_wake_event(&node, &names, Role::Supervisor)?)?,
        spin,
    );
    let wake = |role| -> Result<Notifier<Transport>, WireError> {
        ports::notifier(&ports::open_wake_event(&node, &names, role)?)
    };
    let wakes = Wakes {
        plant: wake(Role::Plant)?,
        estimator: wake(Role::Estimator)?,
        controller: wake(Role::Controller)?,
    };
    let server = match SwapServer::open(&node, &names) {
        Ok(s) => Some(s),
        Err(e) => {
            eprintln!("warning: no live swap for this run: {e}");
            None
        }
    };

    let spawn = |name: &str, args: &[String]| {
        children::spawn(&opts.exe, name, args, opts.run_token).map_err(|source| RigError::Spawn {
            name: name.into(),
            source,
        })
    };
    let plant = spawn("plant", &node_args("plant", opts, &config_json, plant_spin))?;
    let estimator = spawn(
        "estimator",
        &node_args("estimator", opts, &config_json, spin),
    )?;
    let controller = spawn_controller(&first_launch, 1, false, opts, &config_json, spin)?;
    let mut crew = Crew::new(
        plant,
        estimator,
        ActiveController {
            id: 1,
            launch: first_launch,
            source: first_source,
            process: Some(controller),
        },
    );

    // Tick 0 only when every node has its ports open.
    let started = Instant::now();
    let (ready, missing) = crew.await_ready(&waiter, &node)?;
    if !missing.is_empty() {
        let _ = crew.finish();
        drop(server);
        drop(node);
        let _ = opts.run.close_domain();
        return Err(RigError::NotReady {
            missing: missing.join(", "),
            waited_s: started.elapsed().as_secs_f64(),
        });
    }

    let mut f = Flight {
        setup,
        opts,
        config_json,
        spin,
        controls,
        injector,
        recorder,
        waiter,
        wakes,
        crew,
        server,
        queue: VecDeque::new(),
        swap: None,
        swaps: Vec::new(),
        restarts: 0,
        attempts: HashMap::new(),
        due: Vec::new(),
        fatal: None,
        ready_seen: ready,
        lockstep_timeouts: 0,
        keys: if opts.keys {
            keys::Keys::from_stdin()
        } else {
            None
        },
        stop_key: false,
    };
    if opts.progress && f.keys.as_ref().is_some_and(keys::Keys::on_terminal) {
        eprintln!("{}", keys::help(&cfg.controllers));
    }
    let clock_rt = crate::realtime::ClockRun::enter(opts);
    let flown = f.fly_ticks(&node, &ticks, out);
    let clock = clock_rt.leave(opts);
    let flown = flown?;
    let (interrupted, wall_time_s, end_tick) =
        (flown.interrupted, flown.wall_time_s, flown.end_tick);
    f.end_swaps(end_tick, out);

    // Stop order: the plant answers with the Truth that finishes the last record.
    let mut stop = Tick::new(SampleHeader::new(end_tick, 0.0, opts.run_token), 1);
    stop.flags = TICK_FLAG_STOP | if opts.lockstep { TICK_FLAG_LOCKSTEP } else { 0 };
    send(&ticks, stop)?;
    f.wakes.all(Topic::Tick)?;
    let wanted_final = stop.header.tick;
    let stop_started = Instant::now();
    while stop_started.elapsed() < EXIT_GRACE && f.crew.plant.is_some() {
        let rec = &mut f.recorder;
        let done = f.waiter.wait_events(
            Duration::from_millis(50),
            |_: &[EventId]| -> Result<bool, WireError> {
                rec.drain(out)?;
                Ok(rec.last_truth_tick().is_some_and(|t| t >= wanted_final))
            },
        )?;
        if done {
            break;
        }
    }
    let Flight {
        mut recorder,
        crew,
        mut swaps,
        restarts,
        fatal,
        lockstep_timeouts,
        server,
        waiter,
        wakes,
        controls,
        injector,
        ..
    } = f;
    let final_controller = crew.active.launch.label();
    let node_exits = crew.finish();
    // The nodes are gone: take in what is still queued, then whatever never completed.
    recorder.drain(out)?;
    let rest = recorder.assembler.flush();
    recorder.emit(rest, out);
    let incomplete = recorder.assembler.incomplete;
    Flight::swap_jumps(&mut swaps, &recorder.flips);
    let stats = std::mem::take(&mut recorder.stats);
    let timing = std::mem::take(&mut recorder.timing);
    drop((recorder, ticks, controls, injector, wakes, waiter, server));
    drop(node);
    let cleaned_nodes = opts.run.cleanup_dead_nodes().unwrap_or(0);
    if let Err(e) = opts.run.close_domain() {
        eprintln!("warning: {e}");
    }
    drop(registration);
    Ok(RigOutcome {
        stats,
        timing,
        interrupted,
        fatal,
        node_exits,
        incomplete,
        lockstep_timeouts,
        wall_time_s,
        cleaned_nodes,
        swaps,
        restarts,
        final_controller,
        clock,
    })
}
