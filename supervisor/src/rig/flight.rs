//! The supervisor's state during the tick loop, and what it does between two ticks: notice dead
//! nodes (waitpid every tick, iceoryx2 dead-node cleanup), inject faults, restart nodes per the
//! policy, drive a live swap, and — in lockstep — wait until everything the tick must produce
//! is in, so a run stays deterministic.

use super::children::{self, NodeProcess};
use super::crew::{self, Crew, Launch};
use super::recorder::Recorder;
use super::remote::SwapServer;
use super::swap::{Origin, Phase, Swap, SwapOrder, jump_at};
use super::{LOCKSTEP_TICK_TIMEOUT, READY_TIMEOUT, RigError, RigOptions, RigOutput, Wakes};
use crate::plan::{FaultKind, FaultNode};
use crate::setup::Setup;
use crate::summary::SwapSummary;
use controller::Kind;
use controller::runtime::Measurement as Source;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::prelude::EventId;
use std::collections::{HashMap, HashSet, VecDeque};
use std::time::{Duration, Instant};
use wire::ports::{Transport, notify, send};
use wire::{
    APPLIED_EVENT, Command, Control, ControlKind, Role, SampleHeader, SwapResponse, Topic, Waiter,
};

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
}

type Out<'o> = &'o mut dyn FnMut(RigOutput<'_>);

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
    fn ts(&self) -> f64 {
        self.setup.config.ts_s
    }

    fn event(&self, out: Out<'_>, k: u64, text: &str) {
        eprintln!("helirig: tick {k}: {text}");
        out(RigOutput::Event {
            sim_time_s: k as f64 * self.ts(),
            tick: k,
            text,
        });
    }

    fn cleanup(&self) {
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
                    children::spawn(&self.opts.exe, "estimator", &args).map_err(|source| {
                        RigError::Spawn {
                            name: "estimator".into(),
                            source,
                        }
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
            if up || self.crew.any_exited() {
                return Ok(());
            }
        }
        Ok(())
    }

    /// Takes in swap orders (schedule, `helirig swap`) and drives the swap in progress.
    pub(crate) fn swap_step(&mut self, k: u64, out: Out<'_>) -> Result<(), RigError> {
        let ts = self.ts();
        for e in &self.setup.config.swaps {
            if (e.at_s / ts).round() as u64 == k {
                self.queue.push_back(SwapOrder {
                    to: e.to.name().to_owned(),
                    origin: Origin::Scheduled,
                });
            }
        }
        if let Some(server) = self.server.as_mut() {
            while let Some(kind) = server.poll()? {
                self.queue.push_back(SwapOrder {
                    to: kind,
                    origin: Origin::Remote,
                });
            }
        }
        if self.swap.is_none()
            && let Some(order) = self.queue.pop_front()
        {
            self.start_swap(k, order, out);
        }
        self.advance_swap(k, out)
    }

    fn start_swap(&mut self, k: u64, order: SwapOrder, out: Out<'_>) {
        let from = self.crew.active.launch.label();
        let Some(to) = Kind::parse(&order.to) else {
            let reason = format!("unknown controller kind {:?}", order.to);
            self.refuse(k, &from, &order.to, order.origin, &reason, out);
            return;
        };
        let setup = self.setup.clone();
        let design = std::thread::spawn(move || {
            setup
                .design(to)
                .map(|d| d.form.measurement)
                .map_err(|e| e.to_string())
        });
        let id = self.crew.new_id();
        self.event(
            out,
            k,
            &format!("swap {from} -> {to} started (controller-{id})"),
        );
        self.swap = Some(Swap {
            to,
            from,
            id,
            origin: order.origin,
            started: k,
            phase: Phase::Designing(Some(design)),
            process: None,
            source: Source::Outputs,
        });
    }

    fn advance_swap(&mut self, k: u64, out: Out<'_>) -> Result<(), RigError> {
        let lockstep = self.opts.lockstep;
        let Some(sw) = self.swap.as_mut() else {
            return Ok(());
        };
        if let Phase::Designing(handle) = &mut sw.phase {
            let finished = handle.as_ref().is_some_and(|h| lockstep || h.is_finished());
            if finished && let Some(h) = handle.take() {
                match h.join() {
                    Ok(Ok(source)) => {
                        sw.source = source;
                        let launch = Launch::Builtin(sw.to);
                        let bumpless = self.setup.config.controller.bumpless;
                        match crew::spawn_controller(
                            &launch,
                            sw.id,
                            bumpless,
                            self.opts,
                            &self.config_json,
                            self.spin,
                        ) {
                            Ok(p) => {
                                sw.process = Some(p);
                                sw.phase = Phase::Starting;
                                self.ready_seen.remove(&Role::Controller.ready_event_id());
                            }
                            Err(e) => {
                                let reason = e.to_string();
                                self.fail_swap(k, &reason, out);
                                return Ok(());
                            }
                        }
                    }
                    Ok(Err(reason)) => {
                        self.fail_swap(k, &format!("design failed: {reason}"), out);
                        return Ok(());
                    }
                    Err(_) => {
                        self.fail_swap(k, "the design thread panicked", out);
                        return Ok(());
                    }
                }
            }
        }
        if self
            .swap
            .as_ref()
            .is_some_and(|s| matches!(s.phase, Phase::Starting))
        {
            if lockstep {
                self.wait_shadow_up(out)?;
            } else {
                self.poll_events()?;
            }
            if let Some(sw) = self.swap.as_mut()
                && self.ready_seen.contains(&Role::Controller.ready_event_id())
            {
                sw.phase = Phase::Shadow(0);
            }
        }
        let Some(sw) = self.swap.as_ref() else {
            return Ok(());
        };
        if sw.ready_to_flip() {
            self.flip(k, out)?;
        } else if sw.timed_out(k) {
            let reason = format!(
                "no {} consistent commands within {} ticks",
                super::swap::CONSISTENT_TICKS,
                super::swap::SWAP_TIMEOUT_TICKS
            );
            self.fail_swap(k, &reason, out);
        }
        Ok(())
    }

    /// Real time: takes in pending events (readiness of a starting node) without waiting.
    fn poll_events(&mut self) -> Result<(), RigError> {
        let seen = &mut self.ready_seen;
        self.waiter.wait_events(
            Duration::ZERO,
            |ids: &[EventId]| -> Result<bool, RigError> {
                seen.extend(ids.iter().copied());
                Ok(true)
            },
        )?;
        Ok(())
    }

    /// Lockstep: the ticks pause until the new controller has opened its ports (its readiness
    /// event), it exits, or [`READY_TIMEOUT`] passes; it answers from the next tick on.
    fn wait_shadow_up(&mut self, out: Out<'_>) -> Result<(), RigError> {
        let wanted = Role::Controller.ready_event_id();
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
            let died = self
                .swap
                .as_mut()
                .and_then(|s| s.process.as_mut())
                .is_none_or(|p| p.exited().is_some());
            if up || died {
                break;
            }
        }
        Ok(())
    }

    /// Judges the shadow controller's command for tick `k`.
    pub(crate) fn judge_shadow(&mut self, k: u64) {
        if let Some(sw) = self.swap.as_mut() {
            let c = self.recorder.last_command.get(&sw.id);
            sw.judge(k, c);
        }
    }

    fn flip(&mut self, k: u64, out: Out<'_>) -> Result<(), RigError> {
        let Some(mut sw) = self.swap.take() else {
            return Ok(());
        };
        let old_id = self.crew.active.id;
        let old = std::mem::replace(
            &mut self.crew.active,
            crew::ActiveController {
                id: sw.id,
                launch: Launch::Builtin(sw.to),
                source: sw.source,
                process: sw.process.take(),
            },
        );
        if let Some(p) = old.process {
            self.crew.retiring.push((old_id, p));
        }
        let stop = Control::new(
            SampleHeader::new(k, k as f64 * self.ts(), self.opts.run_token),
            ControlKind::Stop,
            old_id,
            k,
        );
        send(&self.controls, stop)?;
        notify(&self.wakes.controller, Topic::Control)?;
        let to = sw.to.name().to_owned();
        self.event(
            out,
            k,
            &format!("swap {} -> {to}: controller-{} active", sw.from, sw.id),
        );
        self.swaps.push(SwapSummary {
            tick: k,
            from: sw.from.clone(),
            to: to.clone(),
            ok: true,
            reason: "ok".into(),
            jump_rad: None,
        });
        if sw.origin == Origin::Remote
            && let Some(s) = self.server.as_mut()
        {
            s.answer(SwapResponse::new(true, k, &sw.from, &to, "ok"));
        }
        Ok(())
    }

    fn refuse(&mut self, k: u64, from: &str, to: &str, origin: Origin, reason: &str, out: Out<'_>) {
        self.event(out, k, &format!("swap {from} -> {to} refused: {reason}"));
        self.swaps.push(SwapSummary {
            tick: k,
            from: from.to_owned(),
            to: to.to_owned(),
            ok: false,
            reason: reason.to_owned(),
            jump_rad: None,
        });
        if origin == Origin::Remote
            && let Some(s) = self.server.as_mut()
        {
            s.answer(SwapResponse::new(false, 0, from, to, reason));
        }
    }

    /// Ends the swap in progress as failed: the old controller stays active.
    pub(crate) fn fail_swap(&mut self, k: u64, reason: &str, out: Out<'_>) {
        let Some(mut sw) = self.swap.take() else {
            return;
        };
        if let Some(mut p) = sw.process.take() {
            p.kill();
            self.crew.exits.push(p.reap(super::EXIT_GRACE));
            self.cleanup();
        }
        let to = sw.to.name().to_owned();
        self.refuse(k, &sw.from, &to, sw.origin, reason, out);
    }

    /// Refuses what is still queued or in progress when the run ends.
    pub(crate) fn end_swaps(&mut self, k: u64, out: Out<'_>) {
        self.fail_swap(k, "the run ended before the swap completed", out);
        while let Some(order) = self.queue.pop_front() {
            let from = self.crew.active.launch.label();
            self.refuse(k, &from, &order.to, order.origin, "the run ended", out);
        }
    }

    /// The second legitimate controller id of the next tick.
    pub(crate) fn shadow_id(&self) -> u32 {
        match &self.swap {
            Some(sw) if sw.process.is_some() => sw.id,
            _ => self.crew.retiring_id(),
        }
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
                    Ok(rec.last_truth_tick.is_some_and(|t| t >= k)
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

    /// Fills in the applied-input jump of every swap that happened.
    pub(crate) fn swap_jumps(swaps: &mut [SwapSummary], records: &[crate::record::TickRecord]) {
        for s in swaps.iter_mut().filter(|s| s.ok) {
            s.jump_rad = jump_at(records, s.tick);
        }
    }
}
