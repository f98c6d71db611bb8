//! The node processes of a flight and how each is started: the plant, the estimator, the
//! active controller (built in, or an external program), and controllers being retired after a
//! swap. Every exit is kept as a [`NodeExit`] for the summary.

use super::process::{self, NodeExit, NodeProcess};
use super::{EXIT_GRACE, READY_TIMEOUT, RigError, RigOptions};
use controller::Kind;
use controller::runtime::Feedback;
use iceoryx2::node::Node;
use iceoryx2::prelude::EventId;
use scenario::setup::Setup;
use std::collections::HashSet;
use std::time::{Duration, Instant};
use wire::ports::{self, Transport};
use wire::remote::launch::Program;
use wire::{Role, Waiter, WireError};

/// How a controller process is started.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Spawn {
    /// `helirig node controller --kind K`.
    Builtin(Kind),
    /// An external program speaking the wire protocol (`[controller] command`, `helirig swap
    /// --to-command`).
    External(Vec<String>),
    /// A program the scenario declares as `[controllers.NAME]`: (name, command).
    Named(String, Vec<String>),
}

impl Spawn {
    /// The name shown in summaries and events (`lqi`, …, `external`).
    pub(crate) fn label(&self) -> String {
        match self {
            Spawn::Builtin(k) => k.name().to_owned(),
            Spawn::External(_) => "external".to_owned(),
            Spawn::Named(name, _) => name.clone(),
        }
    }
}

/// Environment variable set to `1` for an external controller that takes over a running loop
/// with bumpless transfer on (a swap or a restart): it should start from the applied input.
pub(crate) const BUMPLESS_ENV: &str = "HELIRIG_BUMPLESS";

/// The controller whose id the ticks name as active.
#[derive(Debug)]
pub(crate) struct ActiveController {
    /// Wire id.
    pub id: u32,
    /// How it is started (a restart starts it the same way, with the same id).
    pub launch: Spawn,
    /// What it measures (decides what a lockstep tick waits for during a measurement drop).
    pub source: Feedback,
    /// The process; `None` while it is dead and not yet restarted.
    pub process: Option<NodeProcess>,
}

/// The scheduling a controller process starts with: the loop's, or the standby slot's one
/// FIFO priority lower (`scheduling::RealtimeSettings::standby_priority`), where a shadow's
/// commands take only CPU time no loop process wants.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Slot {
    /// Flies, or is about to (the first controller, a restart, an operator's swap).
    Active,
    /// The safety net's warm fallback, commanding in shadow.
    Standby,
}

impl Slot {
    /// The scheduling a process of `role` in this slot asks for in the run.
    fn request(self, role: &str, opts: &RigOptions) -> scheduling::Request {
        let (rt, cpus) = (&opts.realtime, &opts.inherited_cpus);
        match self {
            Slot::Active => rt.node_request(role, cpus, opts.lockstep),
            Slot::Standby => rt.standby_request(cpus, opts.lockstep),
        }
    }

    /// A controller's SCHED_FIFO priority in this slot, if the run is real time.
    pub(crate) fn fifo_priority(self, opts: &RigOptions) -> Option<u8> {
        self.request("controller", opts).fifo_priority
    }
}

/// The processes of a flight.
#[derive(Debug)]
pub(crate) struct Nodes {
    /// The plant.
    pub plant: Option<NodeProcess>,
    /// The estimator (`None` while dead).
    pub estimator: Option<NodeProcess>,
    /// The active controller.
    pub active: ActiveController,
    /// Controllers told to stop after a swap, until they have exited.
    pub retiring: Vec<(u32, NodeProcess)>,
    /// The safety net's warm fallback (or, after a trip with `offender = keep`, the
    /// controller that tripped it), commanding in shadow.
    pub standby: Option<ActiveController>,
    /// Every node process that has ended.
    pub exits: Vec<NodeExit>,
    next_id: u32,
}

/// The node arguments every `helirig node` process gets (`role`: plant, estimator, controller).
pub(crate) fn node_args(
    role: &str,
    opts: &RigOptions,
    config_json: &str,
    spin: Duration,
) -> Vec<String> {
    node_args_in(role, Slot::Active, opts, config_json, spin)
}

/// [`node_args`] for a process in `slot`.
fn node_args_in(
    role: &str,
    slot: Slot,
    opts: &RigOptions,
    config_json: &str,
    spin: Duration,
) -> Vec<String> {
    // `node ROLE --run ID` first: the run's processes are found by that prefix (pgrep -f).
    let mut args = vec!["node".into(), role.into()];
    args.extend(loop_args(role, slot, opts, spin));
    args.extend(["--config".into(), config_json.into()]);
    args
}

/// What every process that takes part in the loop for `role` is told: the run, its wake
/// policy and the real-time scheduling to take (a node, or the stand-in of a bridged one).
fn loop_args(role: &str, slot: Slot, opts: &RigOptions, spin: Duration) -> [String; 6] {
    let realtime = slot.request(role, opts);
    [
        "--run".into(),
        opts.run.to_arg(),
        "--spin-us".into(),
        spin.as_micros().to_string(),
        "--realtime".into(),
        serde_json::to_string(&realtime).unwrap_or_default(),
    ]
}

/// Starts a controller process with wire id `id` in `slot`; `bumpless` turns on bumpless
/// tracking (a controller that takes over a running loop). With [`RigOptions::remote_controller`] set,
/// the process started here is the bridge's stand-in (`helirig bridge --connect …`), and the
/// controller itself runs behind it on the remote host, started the same way there.
///
/// # Errors
/// [`RigError::Spawn`].
pub(crate) fn spawn_controller(
    launch: &Spawn,
    id: u32,
    bumpless: bool,
    slot: Slot,
    opts: &RigOptions,
    config_json: &str,
    spin: Duration,
) -> Result<NodeProcess, RigError> {
    let name = format!("controller-{id}");
    let spawn_err = |source| RigError::Spawn {
        name: name.clone(),
        source,
    };
    let (program, args) = controller_command(launch, id, (bumpless, slot), opts, config_json, spin)
        .ok_or_else(|| spawn_err(std::io::Error::other("empty controller command")))?;
    let env: &[(&str, &str)] = match (launch, bumpless) {
        (Spawn::External(_) | Spawn::Named(..), true) => &[(BUMPLESS_ENV, "1")],
        _ => &[],
    };
    let (program, args) = match &opts.remote_controller {
        None => (program, args),
        Some(endpoint) => (
            Program::Helirig,
            stand_in_args(endpoint, &name, (program, args), slot, opts, spin),
        ),
    };
    let exe = match &program {
        Program::Helirig => opts.exe.clone(),
        Program::Path(p) => p.into(),
    };
    process::spawn_with_env(&exe, &name, &args, opts.run_token, env).map_err(spawn_err)
}

/// The arguments of the bridge's stand-in (`helirig bridge --connect …`) for controller
/// `name`, whose own command on the remote host is `program` with `args`. The stand-in carries
/// the loop's samples: it takes the controller's scheduling whatever the controller is (an
/// external one is not told its own).
fn stand_in_args(
    endpoint: &str,
    name: &str,
    (program, args): (Program, Vec<String>),
    slot: Slot,
    opts: &RigOptions,
    spin: Duration,
) -> Vec<String> {
    let mut outer: Vec<String> = vec![
        "bridge".into(),
        "--connect".into(),
        endpoint.into(),
        "--name".into(),
        name.into(),
    ];
    if let Some(tls) = &opts.remote_tls {
        for which in wire::remote::TlsFile::ALL {
            outer.push(which.flag().into());
            outer.push(tls.path(which).to_string_lossy().into_owned());
        }
    }
    outer.extend(loop_args("controller", slot, opts, spin));
    outer.push("--".into());
    outer.push(match program {
        Program::Helirig => wire::remote::launch::HELIRIG_ARG.to_owned(),
        Program::Path(p) => p,
    });
    outer.extend(args);
    outer
}

/// The program and arguments of a controller process as run on this host: helirig's own
/// `node controller`, or the external command with `--run` and `--id` appended. `None` for an
/// empty external command.
fn controller_command(
    launch: &Spawn,
    id: u32,
    (bumpless, slot): (bool, Slot),
    opts: &RigOptions,
    config_json: &str,
    spin: Duration,
) -> Option<(Program, Vec<String>)> {
    match launch {
        Spawn::Builtin(kind) => {
            let mut args = node_args_in("controller", slot, opts, config_json, spin);
            args.extend([
                "--kind".into(),
                kind.name().into(),
                "--id".into(),
                id.to_string(),
            ]);
            if bumpless {
                args.push("--bumpless".into());
            }
            Some((Program::Helirig, args))
        }
        Spawn::External(cmd) | Spawn::Named(_, cmd) => {
            let (program, rest) = cmd.split_first()?;
            let mut args: Vec<String> = rest.to_vec();
            args.extend([
                "--run".into(),
                opts.run.to_arg(),
                "--id".into(),
                id.to_string(),
            ]);
            Some((Program::Path(program.clone()), args))
        }
    }
}

/// The controller a flight starts with, and what it measures: the scenario's named program,
/// its external command, or its built-in kind.
pub(crate) fn first_controller(setup: &Setup) -> (Spawn, Feedback) {
    let cfg = &setup.config;
    let named = cfg
        .controller
        .named
        .as_ref()
        .and_then(|n| Some((n, cfg.controllers.get(n)?)));
    match (&cfg.controller.command, named) {
        (_, Some((name, c))) => (Spawn::Named(name.clone(), c.command.clone()), c.measures),
        // An external controller is assumed to use the true state (see README).
        (Some(cmd), None) => (Spawn::External(cmd.clone()), Feedback::TrueState),
        (None, None) => {
            let kind = cfg.controller.kind;
            let source = setup
                .design(kind)
                .map_or(Feedback::TrueState, |d| d.form.measurement);
            (Spawn::Builtin(kind), source)
        }
    }
}

impl Nodes {
    /// Starts the plant, the estimator and the first controller (id 1, `first`); `spins` are
    /// the plant's and the other nodes' polling windows.
    ///
    /// # Errors
    /// [`RigError::Spawn`] naming the node that could not be started.
    pub(crate) fn launch(
        opts: &RigOptions,
        config_json: &str,
        (plant_spin, spin): (Duration, Duration),
        (launch, source): (Spawn, Feedback),
    ) -> Result<Self, RigError> {
        let spawn = |name: &str, args: &[String]| {
            process::spawn(&opts.exe, name, args, opts.run_token).map_err(|source| {
                RigError::Spawn {
                    name: name.into(),
                    source,
                }
            })
        };
        let plant = spawn("plant", &node_args("plant", opts, config_json, plant_spin))?;
        let estimator = spawn(
            "estimator",
            &node_args("estimator", opts, config_json, spin),
        )?;
        let controller =
            spawn_controller(&launch, 1, false, Slot::Active, opts, config_json, spin)?;
        Ok(Self {
            plant: Some(plant),
            estimator: Some(estimator),
            active: ActiveController {
                id: 1,
                launch,
                source,
                process: Some(controller),
            },
            retiring: Vec::new(),
            standby: None,
            exits: Vec::new(),
            next_id: 2,
        })
    }

    /// A fresh controller id.
    pub(crate) fn new_id(&mut self) -> u32 {
        let id = self.next_id;
        self.next_id += 1;
        id
    }

    /// The second legitimate controller id for the next tick: a retiring controller's.
    pub(crate) fn retiring_id(&self) -> u32 {
        self.retiring.first().map_or(0, |(id, _)| *id)
    }

    /// Reaps retiring controllers that have exited.
    pub(crate) fn reap_retired(&mut self) {
        let mut i = 0;
        while i < self.retiring.len() {
            if self.retiring[i].1.exited().is_some() {
                let (_, p) = self.retiring.remove(i);
                self.exits.push(p.reap(EXIT_GRACE));
            } else {
                i += 1;
            }
        }
    }

    /// The loop's running processes: plant, estimator, active controller (those that are up).
    fn loop_processes(&mut self) -> impl Iterator<Item = &mut NodeProcess> {
        [
            self.plant.as_mut(),
            self.estimator.as_mut(),
            self.active.process.as_mut(),
        ]
        .into_iter()
        .flatten()
    }

    /// Whether a running process of the loop (plant, estimator, active controller) has exited.
    pub(crate) fn any_exited(&mut self) -> bool {
        // Every process is asked (`exited` reaps), not only up to the first dead one.
        self.loop_processes()
            .fold(false, |dead, p| p.exited().is_some() | dead)
    }

    /// Stops and reaps every process left.
    pub(crate) fn finish(mut self) -> Vec<NodeExit> {
        let mut rest: Vec<NodeProcess> = Vec::new();
        rest.extend(self.plant.take());
        rest.extend(self.estimator.take());
        rest.extend(self.active.process.take());
        rest.extend(self.standby.take().and_then(|s| s.process));
        rest.extend(self.retiring.drain(..).map(|(_, p)| p));
        for p in rest {
            self.exits.push(p.reap(EXIT_GRACE));
        }
        self.exits
    }

    /// Waits until the plant, the estimator and the first controller have announced that their
    /// ports are open, one of them exits, a signal comes, or [`super::READY_TIMEOUT`] passes.
    /// Returns the readiness events seen and, if not all came, what is missing and why (empty
    /// when all came).
    ///
    /// # Errors
    /// [`WireError`] if the wake event fails.
    pub(crate) fn await_ready(
        &mut self,
        waiter: &Waiter,
        node: &Node<Transport>,
    ) -> Result<(HashSet<EventId>, Vec<String>), WireError> {
        let started = Instant::now();
        let mut ready: HashSet<EventId> = HashSet::new();
        let wanted: Vec<(Role, EventId)> = [Role::Plant, Role::Estimator, Role::Controller]
            .into_iter()
            .map(|r| (r, r.ready_event_id()))
            .collect();
        let mut died: Vec<String> = Vec::new();
        while ready.len() < wanted.len() && started.elapsed() < READY_TIMEOUT && died.is_empty() {
            waiter.wait_events(
                Duration::from_millis(50),
                |ids: &[EventId]| -> Result<bool, WireError> {
                    ready.extend(ids.iter().filter(|id| wanted.iter().any(|(_, w)| w == *id)));
                    Ok(ready.len() == wanted.len())
                },
            )?;
            for p in self.loop_processes() {
                if let Some(status) = p.exited() {
                    std::thread::sleep(Duration::from_millis(20));
                    let why = p.last_error().map(|e| format!(": {e}")).unwrap_or_default();
                    died.push(format!("{} exited ({status}){why}", p.name));
                }
            }
            if ports::termination_requested(node) {
                died.push("interrupted".into());
            }
        }
        if ready.len() == wanted.len() {
            return Ok((ready, Vec::new()));
        }
        let missing = wanted
            .iter()
            .filter(|(_, id)| !ready.contains(id))
            .map(|(r, _)| r.as_str().to_owned())
            .chain(died)
            .collect();
        Ok((ready, missing))
    }
}
