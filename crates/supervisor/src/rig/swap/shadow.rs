//! The flight's side of a live swap: orders from the schedule, `helirig swap` and the
//! terminal's keys are queued and run one at a time — design on a thread, start the process,
//! shadow until consistent, flip the active id — or refused with the reason.

use super::keys::{KeyAction, Keys};
use super::{Origin, Swap, SwapOrder};
use crate::policy::swap::{SwapAction, SwapEvent, SwapMachine, SwapPhase};
use crate::rig::EventKind;
use crate::rig::RigError;
use crate::rig::flight::{Flight, Out};
use crate::rig::nodes::{self, Spawn};
use crate::summary::SwapSummary;
use controller::runtime::Feedback;
use iceoryx2::prelude::EventId;
use scenario::controllers::{self as named, Target};
use std::time::Duration;
use wire::ports::{notify, send};
use wire::{Control, ControlKind, Role, SampleHeader, SwapResponse, Topic};

impl Flight<'_> {
    /// Takes in swap orders (schedule, `helirig swap`) and drives the swap in progress.
    pub(crate) fn swap_step(&mut self, k: u64, out: Out<'_>) -> Result<(), RigError> {
        let ts = self.ts();
        for e in &self.setup.config.swaps {
            if (e.at_s / ts).round() as u64 == k {
                self.queue.push_back(SwapOrder {
                    to: e.to.clone(),
                    command: None,
                    origin: Origin::Scheduled,
                });
            }
        }
        if let Some(server) = self.server.as_mut() {
            while let Some((to, command)) = server.poll()? {
                self.queue.push_back(SwapOrder {
                    to,
                    command,
                    origin: Origin::SwapCommand,
                });
            }
        }
        for key in self.keys.as_ref().map(Keys::pressed).unwrap_or_default() {
            match key {
                KeyAction::Swap(kind) => self.queue.push_back(SwapOrder {
                    to: kind.name().to_owned(),
                    command: None,
                    origin: Origin::Key,
                }),
                KeyAction::Named(i) => {
                    match super::keys::named(&self.setup.config.controllers, i) {
                        Some(name) => self.queue.push_back(SwapOrder {
                            to: name.to_owned(),
                            command: None,
                            origin: Origin::Key,
                        }),
                        None => crate::summary::progress::note(&format!(
                            "key {}: no [controllers.NAME] entry for it",
                            i + 6
                        )),
                    }
                }
                KeyAction::Stop => {
                    self.event(out, k, EventKind::Note, "q pressed: stopping");
                    self.stop_key = true;
                }
                KeyAction::Help => {
                    crate::summary::progress::note(&super::keys::help(
                        &self.setup.config.controllers,
                    ));
                }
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
        let from = self.nodes.active.launch.label();
        let target = match &order.command {
            Some(line) => named::split_command(line).map(Target::Command),
            None => named::resolve(&self.setup.config.controllers, &order.to),
        };
        let target = match target {
            Ok(t) => t,
            Err(reason) => {
                let to = order
                    .command
                    .as_deref()
                    .map_or(order.to.as_str(), |_| "external");
                self.refuse(k, &from, to, order.origin, &reason, out);
                return;
            }
        };
        let (launch, design) = match target {
            Target::Builtin(kind) => {
                let setup = self.setup.clone();
                let design = std::thread::spawn(move || {
                    setup
                        .design(kind)
                        .map(|d| d.form.measurement)
                        .map_err(|e| e.to_string())
                });
                (Spawn::Builtin(kind), design)
            }
            // A program has no design to check: it is started at once.
            Target::Named(name, c) => (
                Spawn::Named(name, c.command),
                std::thread::spawn(move || Ok(c.measures)),
            ),
            Target::Command(words) => (
                Spawn::External(words),
                std::thread::spawn(|| Ok(Feedback::TrueState)),
            ),
        };
        let to = launch.label();
        let id = self.nodes.new_id();
        self.event(
            out,
            k,
            EventKind::Swap,
            &format!("swap {from} -> {to} started (controller-{id})"),
        );
        self.swap = Some(Swap {
            to,
            launch,
            from,
            id,
            origin: order.origin,
            machine: SwapMachine::new(k),
            design: Some(design),
            process: None,
            source: Feedback::Outputs,
        });
    }

    /// Feeds the swap in progress what happened since the last tick (its design done, its
    /// process up) and this tick, and carries out what its state machine says.
    fn advance_swap(&mut self, k: u64, out: Out<'_>) -> Result<(), RigError> {
        let lockstep = self.opts.lockstep;
        let Some(sw) = self.swap.as_mut() else {
            return Ok(());
        };
        let designed = sw
            .design
            .as_ref()
            .is_some_and(|h| lockstep || h.is_finished());
        if designed && let Some(h) = sw.design.take() {
            let result = h
                .join()
                .unwrap_or_else(|_| Err("the design thread panicked".into()));
            let action = sw.machine.on(SwapEvent::Designed(result));
            if !self.carry_out(k, action, out)? {
                return Ok(());
            }
        }
        if self
            .swap
            .as_ref()
            .is_some_and(|s| s.machine.phase() == SwapPhase::Starting)
        {
            if lockstep {
                self.wait_shadow_up(out)?;
            } else {
                self.poll_events()?;
            }
            if let Some(sw) = self.swap.as_mut()
                && self.ready_seen.contains(&Role::Controller.ready_event_id())
            {
                sw.machine.on(SwapEvent::Up);
            }
        }
        let Some(sw) = self.swap.as_mut() else {
            return Ok(());
        };
        let action = sw.machine.on(SwapEvent::Tick(k));
        self.carry_out(k, action, out)?;
        Ok(())
    }

    /// Carries out a swap action; `false` when the swap is over (flipped or failed).
    fn carry_out(&mut self, k: u64, action: SwapAction, out: Out<'_>) -> Result<bool, RigError> {
        match action {
            SwapAction::Wait => Ok(true),
            SwapAction::Spawn(source) => {
                let Some(sw) = self.swap.as_mut() else {
                    return Ok(false);
                };
                sw.source = source;
                let spawned = nodes::spawn_controller(
                    &sw.launch,
                    sw.id,
                    self.setup.config.controller.bumpless,
                    nodes::Slot::Active,
                    self.opts,
                    &self.config_json,
                    self.spin,
                );
                let result = match spawned {
                    Ok(p) => {
                        sw.process = Some(p);
                        self.ready_seen.remove(&Role::Controller.ready_event_id());
                        Ok(())
                    }
                    Err(e) => Err(e.to_string()),
                };
                let next = sw.machine.on(SwapEvent::Spawned(result));
                self.carry_out(k, next, out)
            }
            SwapAction::Flip => {
                self.flip(k, out)?;
                Ok(false)
            }
            SwapAction::Fail(reason) => {
                self.fail_swap(k, &reason, out);
                Ok(false)
            }
        }
    }

    /// Real time: takes in pending events (readiness of a starting node) without waiting.
    pub(crate) fn poll_events(&mut self) -> Result<(), RigError> {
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
    /// event), it exits, or [`crate::rig::READY_TIMEOUT`] passes; it answers from the next tick on.
    fn wait_shadow_up(&mut self, out: Out<'_>) -> Result<(), RigError> {
        self.wait_ready_event(Role::Controller, out, |f| {
            f.swap
                .as_mut()
                .and_then(|s| s.process.as_mut())
                .is_none_or(|p| p.exited().is_some())
        })
    }

    /// Judges the shadow controller's command for tick `k` (nothing before it is up).
    pub(crate) fn judge_shadow(&mut self, k: u64) {
        if let Some(sw) = self.swap.as_mut() {
            let c = self.intake.last_command.get(&sw.id);
            let consistent = c.is_some_and(|c| super::consistent(c, k));
            sw.machine.on(SwapEvent::Command { consistent });
        }
    }

    fn flip(&mut self, k: u64, out: Out<'_>) -> Result<(), RigError> {
        let Some(mut sw) = self.swap.take() else {
            return Ok(());
        };
        let old_id = self.nodes.active.id;
        let old = std::mem::replace(
            &mut self.nodes.active,
            nodes::ActiveController {
                id: sw.id,
                launch: sw.launch.clone(),
                source: sw.source,
                process: sw.process.take(),
            },
        );
        if let Some(p) = old.process {
            self.nodes.retiring.push((old_id, p));
        }
        let stop = Control::new(
            SampleHeader::new(k, k as f64 * self.ts(), self.opts.run_token),
            ControlKind::Stop,
            old_id,
            k,
        );
        send(&self.controls, stop)?;
        notify(&self.wakes.controller, Topic::Control)?;
        let to = sw.to.clone();
        self.event(
            out,
            k,
            EventKind::Swap,
            &format!("swap {} -> {to}: controller-{} active", sw.from, sw.id),
        );
        self.swaps.push(SwapSummary {
            tick: k,
            from: sw.from.clone(),
            to: to.clone(),
            ok: true,
            reason: "ok".into(),
            origin: sw.origin.name().to_owned(),
            jump_rad: None,
        });
        if sw.origin == Origin::SwapCommand
            && let Some(s) = self.server.as_mut()
        {
            s.answer(SwapResponse::new(true, k, &sw.from, &to, "ok"));
        }
        self.safety_after_swap(k, out)
    }

    fn refuse(&mut self, k: u64, from: &str, to: &str, origin: Origin, reason: &str, out: Out<'_>) {
        self.event(
            out,
            k,
            EventKind::Swap,
            &format!("swap {from} -> {to} refused: {reason}"),
        );
        self.swaps.push(SwapSummary {
            tick: k,
            from: from.to_owned(),
            to: to.to_owned(),
            ok: false,
            reason: reason.to_owned(),
            origin: origin.name().to_owned(),
            jump_rad: None,
        });
        if origin == Origin::SwapCommand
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
            self.nodes.exits.push(p.reap(crate::rig::EXIT_GRACE));
            self.cleanup();
        }
        let to = sw.to.clone();
        self.refuse(k, &sw.from, &to, sw.origin, reason, out);
    }

    /// Refuses what is still queued or in progress when the run ends.
    pub(crate) fn end_swaps(&mut self, k: u64, out: Out<'_>) {
        if let Some(SwapAction::Fail(reason)) = self
            .swap
            .as_mut()
            .map(|sw| sw.machine.on(SwapEvent::RunEnded))
        {
            self.fail_swap(k, &reason, out);
        }
        while let Some(order) = self.queue.pop_front() {
            let from = self.nodes.active.launch.label();
            self.refuse(k, &from, &order.to, order.origin, "the run ended", out);
        }
    }

    /// The second legitimate controller id of the next tick.
    pub(crate) fn shadow_id(&self) -> u32 {
        match &self.swap {
            Some(sw) if sw.process.is_some() => sw.id,
            _ => self.nodes.retiring_id(),
        }
    }

    /// Fills in the applied-input jump of every swap that happened, from the intake's
    /// `(flip tick, jump)` list.
    pub(crate) fn swap_jumps(swaps: &mut [SwapSummary], flips: &[(u64, f64)]) {
        for s in swaps.iter_mut().filter(|s| s.ok) {
            s.jump_rad = flips.iter().find(|(t, _)| *t == s.tick).map(|(_, j)| *j);
        }
    }
}
