//! The multi-process rig: the supervisor's side of a run. It starts the plant, estimator and
//! controller processes, waits until every node is ready, owns the clock (real time or
//! lockstep), draws the noise, sends the ticks, records every sample, stops and reaps the
//! children, and removes the run's iceoryx2 resources.

pub mod assemble;
pub mod children;
pub mod clock;

use crate::record::TickRecord;
use crate::reference::TargetPath;
use crate::setup::Setup;
use assemble::Assembler;
use children::{NodeExit, NodeProcess};
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::EventId;
use std::collections::HashSet;
use std::path::PathBuf;
use std::time::{Duration, Instant};
use wire::ports::{self, RECORDER_SUBSCRIBER_BUFFER, Transport, notify, receive_next, send};
use wire::{
    APPLIED_EVENT, Command, Estimate, Measurement, Role, SampleHeader, ServiceNames,
    TICK_FLAG_LOCKSTEP, TICK_FLAG_STOP, Tick, Topic, Truth, Waiter, WireError,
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
    /// The run configuration could not be encoded for the nodes.
    #[error("run configuration: {0}")]
    Config(#[from] serde_json::Error),
}

/// What a flight produced.
#[derive(Debug, Clone)]
pub struct RigOutcome {
    /// One record per finished tick, in order.
    pub records: Vec<TickRecord>,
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
}

struct Recorder {
    measurements: Subscriber<Transport, Measurement, ()>,
    truths: Subscriber<Transport, Truth, ()>,
    estimates: Subscriber<Transport, Estimate, ()>,
    commands: Subscriber<Transport, Command, ()>,
    assembler: Assembler,
    records: Vec<TickRecord>,
    last_truth_tick: Option<u64>,
}

impl Recorder {
    fn drain_others(&mut self) -> Result<(), WireError> {
        while let Some(m) = receive_next(&self.measurements)? {
            self.assembler.on_measurement(&m);
        }
        while let Some(e) = receive_next(&self.estimates)? {
            self.assembler.on_estimate(&e);
        }
        while let Some(c) = receive_next(&self.commands)? {
            self.assembler.on_command(&c);
        }
        Ok(())
    }

    /// Takes in everything queued. Truth k+1 finishes record k, so the other samples are taken
    /// in again after each truth: anything of tick k was sent before it.
    fn drain(&mut self, on_record: &mut dyn FnMut(&TickRecord)) -> Result<(), WireError> {
        self.drain_others()?;
        while let Some(t) = receive_next(&self.truths)? {
            self.drain_others()?;
            self.last_truth_tick = Some(t.header.tick);
            self.assembler.on_truth(&t);
        }
        let ready = self.assembler.take_ready();
        self.emit(ready, on_record);
        Ok(())
    }

    fn emit(&mut self, ready: Vec<TickRecord>, on_record: &mut dyn FnMut(&TickRecord)) {
        for r in ready {
            on_record(&r);
            self.records.push(r);
        }
    }
}

struct Wakes {
    plant: Notifier<Transport>,
    estimator: Notifier<Transport>,
    controller: Notifier<Transport>,
}

impl Wakes {
    fn all(&self, topic: Topic) -> Result<(), WireError> {
        for n in [&self.plant, &self.estimator, &self.controller] {
            notify(n, topic)?;
        }
        Ok(())
    }
}

fn node_args(role: &str, opts: &RigOptions, config_json: &str, spin: Duration) -> Vec<String> {
    vec![
        "node".into(),
        role.into(),
        "--run".into(),
        opts.run.to_arg(),
        "--token".into(),
        opts.run_token.to_string(),
        "--config".into(),
        config_json.into(),
        "--spin-us".into(),
        spin.as_micros().to_string(),
    ]
}

/// Flies the run: `on_record` sees every finished tick (for live streaming).
///
/// # Errors
/// [`RigError`] if the run cannot start; a node dying mid-run ends the run with
/// [`RigOutcome::fatal`] set instead.
pub fn fly(
    setup: &Setup,
    opts: &RigOptions,
    on_record: &mut dyn FnMut(&TickRecord),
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
    let node = ports::create_node(&opts.run, "supervisor")?;
    let names = ServiceNames::new(&opts.run.run_id);
    let ticks = ports::publisher(&ports::open_pubsub::<Tick>(&node, &names)?)?;
    let buffer = RECORDER_SUBSCRIBER_BUFFER;
    let mut recorder = Recorder {
        measurements: ports::subscriber(
            &ports::open_pubsub::<Measurement>(&node, &names)?,
            buffer,
        )?,
        truths: ports::subscriber(&ports::open_pubsub::<Truth>(&node, &names)?, buffer)?,
        estimates: ports::subscriber(&ports::open_pubsub::<Estimate>(&node, &names)?, buffer)?,
        commands: ports::subscriber(&ports::open_pubsub::<Command>(&node, &names)?, buffer)?,
        assembler: Assembler::default(),
        records: Vec::with_capacity(cfg.ticks() as usize),
        last_truth_tick: None,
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

    let mut children: Vec<(Role, NodeProcess)> = Vec::new();
    let mut controller_args = node_args("controller", opts, &config_json, spin);
    controller_args.extend([
        "--kind".into(),
        cfg.controller.kind.name().into(),
        "--id".into(),
        "1".into(),
    ]);
    for (role, name, args) in [
        (
            Role::Plant,
            "plant",
            node_args("plant", opts, &config_json, plant_spin),
        ),
        (
            Role::Estimator,
            "estimator",
            node_args("estimator", opts, &config_json, spin),
        ),
        (Role::Controller, "controller-1", controller_args),
    ] {
        let child = children::spawn(&opts.exe, name, &args).map_err(|source| RigError::Spawn {
            name: name.into(),
            source,
        })?;
        children.push((role, child));
    }

    // Tick 0 only when every node has its ports open.
    let started = Instant::now();
    let mut ready: HashSet<EventId> = HashSet::new();
    let wanted: Vec<EventId> = children.iter().map(|(r, _)| r.ready_event_id()).collect();
    let mut died: Vec<String> = Vec::new();
    while ready.len() < wanted.len() && started.elapsed() < READY_TIMEOUT && died.is_empty() {
        waiter.wait_events(
            Duration::from_millis(50),
            |ids: &[EventId]| -> Result<bool, WireError> {
                ready.extend(ids.iter().filter(|id| wanted.contains(id)));
                Ok(ready.len() == wanted.len())
            },
        )?;
        for (_, c) in children.iter_mut() {
            if let Some(status) = c.exited() {
                died.push(format!("{} exited ({status})", c.name));
            }
        }
        if ports::termination_requested(&node) {
            died.push("interrupted".into());
        }
    }
    if ready.len() < wanted.len() {
        let missing: Vec<String> = children
            .iter()
            .filter(|(r, _)| !ready.contains(&r.ready_event_id()))
            .map(|(_, c)| c.name.clone())
            .chain(died)
            .collect();
        let _ = finish_children(children);
        drop(node);
        let _ = opts.run.close_domain();
        return Err(RigError::NotReady {
            missing: missing.join(", "),
            waited_s: started.elapsed().as_secs_f64(),
        });
    }

    let mut noise = setup.noise_source();
    let mut target = TargetPath::default();
    let n_ticks = cfg.ticks();
    let clock = clock::Clock::start(cfg.ts_s, Duration::from_millis(20));
    let flags = if opts.lockstep { TICK_FLAG_LOCKSTEP } else { 0 };
    let mut interrupted = false;
    let mut fatal = None;
    let mut lockstep_timeouts = 0;
    let mut progress = crate::progress::Progress::new(opts.progress, n_ticks);
    let t_start = Instant::now();
    let mut last_sent: Option<u64> = None;
    for k in 0..n_ticks {
        if ports::termination_requested(&node) {
            interrupted = true;
            break;
        }
        // A node that died is noticed within 10 ticks (waitpid without blocking).
        let died = if k % 10 == 0 {
            children.iter_mut().find_map(|(_, c)| {
                c.exited()
                    .map(|s| format!("node {} died at tick {k} ({s})", c.name))
            })
        } else {
            None
        };
        if let Some(msg) = died {
            fatal = Some(msg);
            break;
        }
        let t = k as f64 * cfg.ts_s;
        let reference = cfg.reference.at(t);
        let tn = noise.draw();
        let mut tick = Tick::new(SampleHeader::new(k, t, opts.run_token), 1);
        tick.reference_body_ftps = reference;
        tick.measurement_noise_ftps = tn.v_ftps;
        let n_w = tn.w.len().min(wire::MAX_STATES);
        tick.process_noise[..n_w].copy_from_slice(&tn.w[..n_w]);
        tick.process_noise_len = n_w as u32;
        tick.flags = flags;
        let jitter_us = if opts.lockstep {
            0.0
        } else {
            let late = clock.wait_for(k);
            recorder.drain(on_record)?;
            late
        };
        tick.header.stamp();
        send(&ticks, tick)?;
        wakes.all(Topic::Tick)?;
        last_sent = Some(k);
        recorder
            .assembler
            .on_tick(&tick, target.position_world_ft(), jitter_us);
        target.advance(reference, cfg.ts_s);
        let applied = EventId::new(APPLIED_EVENT);
        if opts.lockstep {
            // Tick k is done when its command is applied and its estimate is in: the estimate
            // may be off the critical path (LQI), but a lockstep record must be complete.
            let mut was_applied = false;
            let done = waiter.wait_events(
                LOCKSTEP_TICK_TIMEOUT,
                |ids: &[EventId]| -> Result<bool, WireError> {
                    recorder.drain(on_record)?;
                    was_applied |= ids.contains(&applied);
                    Ok(was_applied && recorder.assembler.newest_estimate().is_some_and(|t| t >= k))
                },
            )?;
            lockstep_timeouts += u64::from(!done);
        } else {
            // Take in what arrived; the clock sleeps (precisely) until the next deadline. An
            // event wait is not used here: its timeout has the kernel's tick granularity.
            recorder.drain(on_record)?;
        }
        progress.update(k, recorder.records.last(), &recorder.records);
    }
    let wall_time_s = t_start.elapsed().as_secs_f64();
    progress.finish();

    // Stop order: the plant answers with the Truth that finishes the last record.
    let mut stop = Tick::new(
        SampleHeader::new(last_sent.map_or(0, |t| t + 1), 0.0, opts.run_token),
        1,
    );
    stop.flags = TICK_FLAG_STOP | flags;
    send(&ticks, stop)?;
    wakes.all(Topic::Tick)?;
    let wanted_final = stop.header.tick;
    let stop_started = Instant::now();
    while stop_started.elapsed() < EXIT_GRACE && fatal.is_none() {
        let done = waiter.wait_events(
            Duration::from_millis(50),
            |_: &[EventId]| -> Result<bool, WireError> {
                recorder.drain(on_record)?;
                Ok(recorder.last_truth_tick.is_some_and(|t| t >= wanted_final))
            },
        )?;
        if done {
            break;
        }
    }
    let node_exits = finish_children(children);
    // The nodes are gone: take in what is still queued, then whatever never completed.
    recorder.drain(on_record)?;
    let rest = recorder.assembler.flush();
    recorder.emit(rest, on_record);
    let incomplete = recorder.assembler.incomplete;
    let records = std::mem::take(&mut recorder.records);
    drop(recorder);
    drop(ticks);
    drop(wakes);
    drop(waiter);
    drop(node);
    let cleaned_nodes = opts.run.cleanup_dead_nodes().unwrap_or(0);
    if let Err(e) = opts.run.close_domain() {
        eprintln!("warning: {e}");
    }
    Ok(RigOutcome {
        records,
        interrupted,
        fatal,
        node_exits,
        incomplete,
        lockstep_timeouts,
        wall_time_s,
        cleaned_nodes,
    })
}

fn finish_children(children: Vec<(Role, NodeProcess)>) -> Vec<NodeExit> {
    children
        .into_iter()
        .map(|(_, c)| c.reap(EXIT_GRACE))
        .collect()
}
