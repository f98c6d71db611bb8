//! The supervisor's state during the tick loop, and what it does between two ticks: notice dead
//! nodes (waitpid every tick, iceoryx2 dead-node cleanup), inject faults, restart nodes per the
//! policy, and — in lockstep — wait until everything the tick must produce is in, so a run
//! stays deterministic. The swap side is in `swapping.rs`.

use super::children::{self, NodeProcess};
use super::crew::{self, Crew};
use super::keys::Keys;
use super::recorder::Recorder;
use super::remote::SwapServer;
use super::swap::{Swap, SwapOrder};
use super::{LOCKSTEP_TICK_TIMEOUT, READY_TIMEOUT, RigError, RigOptions, RigOutput, Wakes};
use crate::plan::{FaultKind, FaultNode};
use crate::setup::Setup;
use crate::summary::SwapSummary;
use controller::runtime::Measurement as Source;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::prelude::EventId;
use std::collections::{HashMap, HashSet, VecDeque};
use std::time::{Duration, Instant};
use wire::ports::{Transport, notify, send};
use wire::{APPLIED_EVENT, Command, Control, Role, SampleHeader, Topic, Waiter};

/// The flight's mutable state.
pub(crate) struct Flight<'a> {
    pub(crate) setup: &'a Setup,
    pub(crate) opts: &'a RigOptions,
    pub(crate) config_json: String,
    pub(crate) spin: Duration,
    pub(crate) controls: Publisher<Transport, Control, ()>,
    pub(crate) injector: Publisher<Transport, Command, ()>,
    pub(crate) recorder: Recorder,
    pub(crate) waiter: Waiter,
    pub(crate) wakes: Wakes,
    pub(crate) crew: Crew,
    pub(crate) server: Option<SwapServer>,
    pub(crate) queue: VecDeque<SwapOrder>,
    pub(crate) swap: Option<Swap>,
    pub(crate) swaps: Vec<SwapSummary>,
    pub(crate) restarts: u64,
    pub(crate) attempts: HashMap<Role, u32>,
    pub(crate) due: Vec<(Role, u64)>,
    pub(crate) fatal: Option<String>,
    pub(crate) ready_seen: HashSet<EventId>,
    pub(crate) lockstep_timeouts: u64,
    /// Key presses in the supervisor's terminal, if read.
    pub(crate) keys: Option<Keys>,
    /// `q` was pressed: end the run as on Ctrl-C.
    pub(crate) stop_key: bool,
}

pub(crate) type Out<'o> = &'o mut dyn FnMut(RigOutput<'_>);

fn status_text(p: &mut NodeProcess) -> String {
    // Give the stderr forwarder a moment to take in the last line.
    std::thread::sleep(Duration::from_millis(5));
    let status = p
        .exited()
        .map_or_else(|| "running".to_owned(), |s| s.to_string());
    match p.last_error() {
        Some(e) => format!("{status}: {e}"),
        None => status,
    }
}

impl Flight<'_> {
    pub(crate) fn ts(&self) -> f64 {
        self.setup.config.ts_s
    }

    pub(crate) fn event(&self, out: Out<'_>, k: u64, text: &str) {
        crate::progress::note(&format!("helirig: tick {k}: {text}"));
        out(RigOutput::Event {
            sim_time_s: k as f64 * self.ts(),
            tick: k,
            text,
        });
    }

    pub(crate) fn cleanup(&self) {
        if let Err(e) = self.opts.run.cleanup_dead_nodes() {
            eprintln!("warning: {e}");
        }
    }

    /// Notices dead processes (non-blocking waitpid) and acts: a dead plant ends the run, a
    /// dead estimator or controller is restarted per the policy, a dead shadow fails its swap.
    pub(crate) fn handle_deaths(&mut self, k: u64, out: Out<'_>) {
        if let Some(p) = self.crew.plant.as_mut()
            && p.exited().is_some()
        {
            let why = status_text(p);
            if let Some(p) = self.crew.plant.take() {
                self.crew.exits.push(p.reap(super::EXIT_GRACE));
            }
            self.cleanup();
            let msg = format!("plant died at tick {k} ({why}); the run cannot go on");
            self.event(out, k, &msg);
            self.fatal = Some(msg);
            return;
        }
        if let Some(p) = self.crew.estimator.as_mut()
            && p.exited().is_some()
        {
            let why = status_text(p);
            if let Some(p) = self.crew.estimator.take() {
                self.crew.exits.push(p.reap(super::EXIT_GRACE));
            }
            self.cleanup();
            self.event(out, k, &format!("estimator died ({why})"));
            self.schedule_restart(Role::Estimator, k, out);
        }
        if let Some(p) = self.crew.active.process.as_mut()
            && p.exited().is_some()
        {
            let why = status_text(p);
            if let Some(p) = self.crew.active.process.take() {
                self.crew.exits.push(p.reap(super::EXIT_GRACE));
            }
            self.cleanup();
            let id = self.crew.active.id;
            self.event(out, k, &format!("controller-{id} died ({why})"));
            self.schedule_restart(Role::Controller, k, out);
        }
        if let Some(sw) = self.swap.as_mut()
            && let Some(p) = sw.process.as_mut()
            && p.exited().is_some()
        {
            let why = status_text(p);
            self.fail_swap(k, &format!("the new controller exited ({why})"), out);
        }
    }

    fn schedule_restart(&mut self, role: Role, k: u64, out: Out<'_>) {
        let policy = self.setup.config.restart;
        let used = self.attempts.entry(role).or_insert(0);
        if *used >= policy.attempts {
            let msg = format!(
                "{} died at tick {k} and its {} restart attempt(s) are used up",
                role.as_str(),
                policy.attempts
            );
            self.event(out, k, &msg);
            self.fatal = Some(msg);
            return;
        }
        *used += 1;
        self.due.push((role, k + policy.backoff_ticks));
    }

    /// SIGKILLs the nodes a `kill` fault names for tick `k`; the death is then handled at once.
    pub(crate) fn kill_faults(&mut self, k: u64, out: Out<'_>) {
        let ts = self.ts();
        if self
            .setup
            .config
            .faults
            .iter()
            .any(|f| f.kind == FaultKind::Abort && f.start_tick(ts) == k)
        {
            // The fault asked for: die as an abort does, with nothing cleaned up.
            eprintln!("fault: the supervisor aborts at tick {k}");
            std::process::abort();
        }
        let kills: Vec<FaultNode> = self
            .setup
            .config
            .faults
            .iter()
            .filter(|f| f.kind == FaultKind::Kill && f.start_tick(ts) == k)
            .filter_map(|f| f.kill_target())
            .collect();
        for target in &kills {
            let p = match target {
                FaultNode::Plant => self.crew.plant.as_mut(),
                FaultNode::Estimator => self.crew.estimator.as_mut(),
                FaultNode::Controller => self.crew.active.process.as_mut(),
            };
            if let Some(p) = p {
                let name = p.name.clone();
                p.kill();
                self.event(out, k, &format!("fault: SIGKILL {name}"));
            }
        }
        if !kills.is_empty() {
            self.handle_deaths(k, out);
        }
    }

    /// Starts the nodes whose restart is due at tick `k`; in lockstep waits until each is up.
    pub(crate) fn start_restarts(&mut self, k: u64, out: Out<'_>) -> Result<(), RigError> {
        let (now, later): (Vec<_>, Vec<_>) = self.due.drain(..).partition(|(_, at)| *at <= k);
        self.due = later;
        for (role, _) in now {
            self.ready_seen.remove(&role.ready_event_id());
            let cfg = &self.setup.config;
            let process = match role {
                Role::Estimator => {
                    let args =
                        crew::node_args("estimator", self.opts, &self.config_json, self.spin);
                    children::spawn(&self.opts.exe, "estimator", &args, self.opts.run_token)
                        .map_err(|source| RigError::Spawn {
                            name: "estimator".into(),
                            source,
                        })?
                }
                _ => crew::spawn_controller(
                    &self.crew.active.launch,
                    self.crew.active.id,
                    cfg.controller.bumpless,
                    self.opts,
                    &self.config_json,
                    self.spin,
                )?,
            };
            let name = process.name.clone();
            match role {
                Role::Estimator => self.crew.estimator = Some(process),
                _ => self.crew.active.process = Some(process),
            }
            self.restarts += 1;
            self.event(out, k, &format!("restarted {name}"));
            if self.opts.lockstep {
                self.wait_ready(role, out)?;
            }
        }
        Ok(())
    }

    fn wait_ready(&mut self, role: Role, out: Out<'_>) -> Result<(), RigError> {
        self.wait_ready_event(role, out, |f| f.crew.any_exited())
    }

    /// Waits (taking in samples meanwhile) until node `role`'s readiness event has been seen,
    /// `gone(self)` says the process it waits for has exited, or [`READY_TIMEOUT`] passes.
    pub(crate) fn wait_ready_event(
        &mut self,
        role: Role,
        out: Out<'_>,
        gone: impl Fn(&mut Self) -> bool,
    ) -> Result<(), RigError> {
        let wanted = role.ready_event_id();
        let started = Instant::now();
        while started.elapsed() < READY_TIMEOUT {
            let (rec, seen) = (&mut self.recorder, &mut self.ready_seen);
            let up = self.waiter.wait_events(
                Duration::from_millis(50),
                |ids: &[EventId]| -> Result<bool, RigError> {
                    seen.extend(ids.iter().copied());
                    rec.drain(out)?;
                    Ok(seen.contains(&wanted))
                },
            )?;
            if up || gone(self) {
                return Ok(());
            }
        }
        Ok(())
    }

    /// Fault injection at tick `k`: a NaN command with the active id and the run token.
    pub(crate) fn inject_nan(&mut self, k: u64) -> Result<(), RigError> {
        let ts = self.ts();
        let nan = self
            .setup
            .config
            .faults
            .iter()
            .any(|f| f.kind == FaultKind::Nan && f.start_tick(ts) == k);
        if nan {
            let header = SampleHeader::new(k, k as f64 * ts, self.opts.run_token);
            let c = Command::new(header, self.crew.active.id, [f64::NAN; wire::N_INPUTS]);
            send(&self.injector, c)?;
            notify(&self.wakes.plant, Topic::Command)?;
        }
        Ok(())
    }

    /// Lockstep: waits until tick `k` is complete — Truth k, the applied command, the estimate
    /// and the shadow's command, each only where the node that makes it is up and not cut off
    /// by a measurement drop — or a node dies, or [`LOCKSTEP_TICK_TIMEOUT`] passes.
    pub(crate) fn wait_lockstep(
        &mut self,
        k: u64,
        dropped: bool,
        out: Out<'_>,
    ) -> Result<(), RigError> {
        let applied = EventId::new(APPLIED_EVENT);
        let est_alive = self.crew.estimator.is_some();
        let fed = |s: Source| {
            (s == Source::TrueState || !dropped) && (s != Source::Estimate || est_alive)
        };
        let expect_estimate = est_alive && !dropped;
        let act = &self.crew.active;
        let expect_applied = act.process.is_some() && fed(act.source);
        let shadow = self
            .swap
            .as_ref()
            .filter(|s| s.in_shadow() && fed(s.source))
            .map(|s| s.id);
        let started = Instant::now();
        let mut was_applied = false;
        loop {
            let (rec, seen) = (&mut self.recorder, &mut self.ready_seen);
            let wait_started = Instant::now();
            let done = self.waiter.wait_events(
                Duration::from_millis(50),
                |ids: &[EventId]| -> Result<bool, RigError> {
                    seen.extend(ids.iter().copied());
                    rec.drain(out)?;
                    was_applied |= ids.contains(&applied);
                    Ok(rec.last_truth_tick().is_some_and(|t| t >= k)
                        && (!expect_applied || was_applied)
                        && (!expect_estimate
                            || rec.assembler.newest_estimate().is_some_and(|t| t >= k))
                        && shadow.is_none_or(|id| rec.has_command(id, k)))
                },
            )?;
            if done {
                return Ok(());
            }
            let shadow_died = self
                .swap
                .as_mut()
                .and_then(|s| s.process.as_mut())
                .is_some_and(|p| p.exited().is_some());
            if self.crew.any_exited() || shadow_died {
                return Ok(());
            }
            if started.elapsed() >= LOCKSTEP_TICK_TIMEOUT {
                self.lockstep_timeouts += 1;
                return Ok(());
            }
            if wait_started.elapsed() < Duration::from_millis(40) {
                // Interrupted (Ctrl-C): the tick loop checks the signal.
                return Ok(());
            }
        }
    }
}
