//! The flight's side of the safety net (`[safety]`): the warm fallback controller, pre-started
//! with bumpless tracking so that its output follows the input the plant applies; the envelope
//! monitor's breaches (`policy::safety`, fed with every record by the intake) carried out in
//! the tick after the record — a bumpless swap to the fallback, or the end of the run; and the
//! trips for the summary. Nothing re-engages by itself: the fallback flies until the operator
//! swaps again, and then a new fallback is started.

use super::flight::{Flight, Out};
use super::nodes::{self, ActiveController, Slot, Spawn};
use super::{EventKind, RigError};
use crate::policy::safety::{Active, Breach};
use crate::summary::{SafetySummary, TripSummary};
use scenario::safety::{OffenderPolicy, SafetySettings, TripAction};
use wire::ports::{notify, send};
use wire::{Control, ControlKind, Role, SampleHeader, Topic};

/// Seconds the fallback flies after a trip before the tracking limits watch it again: it takes
/// over a flight that has left the envelope and needs time to bring it back.
pub(crate) const RECOVERY_S: f64 = 10.0;

impl Flight<'_> {
    /// The controller flying, as the monitor watches it.
    pub(crate) fn active_watched(&self) -> Active {
        Active {
            id: self.nodes.active.id,
            estimate_fed: self.nodes.active.source == controller::runtime::Feedback::Estimate,
        }
    }

    /// The safety settings of the run, if it has a safety net.
    fn safety_settings(&self) -> Option<&SafetySettings> {
        self.setup.config.safety.as_ref()
    }

    /// Starts the warm fallback (a built-in design with bumpless tracking, in the standby slot)
    /// if the run has a safety net and the slot is empty. Lockstep: waits until it is up;
    /// real time: it joins when its readiness is seen ([`Flight::fallback_id`] names it from
    /// then on).
    ///
    /// # Errors
    /// [`RigError::Spawn`].
    pub(crate) fn start_fallback(&mut self, k: u64, out: Out<'_>) -> Result<(), RigError> {
        let Some(kind) = self.safety_settings().map(|s| s.fallback) else {
            return Ok(());
        };
        if self.nodes.standby.is_some() || self.fatal.is_some() {
            return Ok(());
        }
        let id = self.nodes.new_id();
        let spawn = Spawn::Builtin(kind);
        let source = self
            .setup
            .design(kind)
            .map_or(controller::Feedback::TrueState, |d| d.form.measurement);
        self.ready_seen.remove(&Role::Controller.ready_event_id());
        let process = nodes::spawn_controller(
            &spawn,
            id,
            true,
            Slot::Standby,
            self.opts,
            &self.config_json,
            self.spin,
        )?;
        self.nodes.standby = Some(ActiveController {
            id,
            launch: spawn,
            source,
            process: Some(process),
        });
        self.standby_ready = false;
        // Before tick 0 (k = 0) the run waits for it in either mode; later only lockstep does
        // (real time polls for its readiness between ticks).
        if self.opts.lockstep || k == 0 {
            self.wait_ready_event(Role::Controller, out, |f| {
                f.nodes
                    .standby
                    .as_mut()
                    .and_then(|s| s.process.as_mut())
                    .is_none_or(|p| p.exited().is_some())
            })?;
        }
        self.note_standby_ready();
        let label = kind.name();
        self.event(
            out,
            k,
            EventKind::Safety,
            &format!("safety: fallback {label} (controller-{id}) started, warm"),
        );
        Ok(())
    }

    /// Marks the standby ready once its readiness event has been seen.
    fn note_standby_ready(&mut self) {
        if self.nodes.standby.is_some()
            && self.ready_seen.contains(&Role::Controller.ready_event_id())
        {
            self.standby_ready = true;
        }
    }

    /// The id the tick names as the fallback (0 while there is none, or it is not up yet).
    pub(crate) fn fallback_id(&self) -> u32 {
        match &self.nodes.standby {
            Some(s) if self.standby_ready => s.id,
            _ => 0,
        }
    }

    /// Between ticks: a breach the monitor reported is carried out (the fallback flies from
    /// tick `k`, or the run ends); a dead standby is replaced.
    ///
    /// # Errors
    /// [`RigError`] if the stop order cannot be sent or a fallback cannot be started.
    pub(crate) fn safety_step(&mut self, k: u64, out: Out<'_>) -> Result<(), RigError> {
        let Some(settings) = self.safety_settings().cloned() else {
            return Ok(());
        };
        if self.nodes.standby.is_some() && !self.standby_ready {
            self.poll_events()?;
        }
        self.note_standby_ready();
        if let Some(b) = self.intake.breach.take() {
            self.trip(k, &b, &settings, out)?;
        }
        let standby_died = self
            .nodes
            .standby
            .as_mut()
            .and_then(|s| s.process.as_mut())
            .is_some_and(|p| p.exited().is_some());
        if standby_died && let Some(s) = self.nodes.standby.take() {
            if let Some(p) = s.process {
                self.nodes.exits.push(p.reap(super::EXIT_GRACE));
            }
            self.cleanup();
            self.event(
                out,
                k,
                EventKind::Safety,
                &format!("safety: the standby controller-{} exited", s.id),
            );
            self.start_fallback(k, out)?;
        }
        Ok(())
    }

    fn trip(
        &mut self,
        k: u64,
        b: &Breach,
        settings: &SafetySettings,
        out: Out<'_>,
    ) -> Result<(), RigError> {
        let from = self.nodes.active.launch.label();
        let what = format!(
            "{} {:.4} beyond {} at tick {}",
            b.limit.name(),
            b.value,
            b.bound,
            b.tick
        );
        // A kept offender in the slot is no fallback.
        let fallback_up =
            self.standby_ready && self.nodes.standby.is_some() && !self.standby_is_offender;
        if settings.action == TripAction::Hold || !fallback_up {
            let why = if settings.action == TripAction::Hold {
                "action = hold"
            } else {
                "no warm fallback"
            };
            let msg = format!("safety: {what}: the run stops ({why})");
            self.event(out, k, EventKind::Safety, &msg);
            self.trips.push(trip_summary(b, &from, "none"));
            self.fatal = Some(msg);
            return Ok(());
        }
        self.fail_swap(k, "the safety net tripped", out);
        let Some(fallback) = self.nodes.standby.take() else {
            return Ok(());
        };
        let to = fallback.launch.label();
        let (old_id, new_id) = (self.nodes.active.id, fallback.id);
        let old = std::mem::replace(&mut self.nodes.active, fallback);
        self.standby_ready = false;
        // The fallback flies at the loop's priority from the tick that names it active.
        let fallback_pid = self.nodes.active.process.as_ref().map(|p| p.pid());
        self.seat(k, fallback_pid, Slot::Active, out);
        match settings.offender {
            OffenderPolicy::Stop => {
                if let Some(p) = old.process {
                    self.nodes.retiring.push((old_id, p));
                }
                let header = SampleHeader::new(k, k as f64 * self.ts(), self.opts.run_token);
                send(
                    &self.controls,
                    Control::new(header, ControlKind::Stop, old_id, k),
                )?;
                notify(&self.wakes.controller, Topic::Control)?;
            }
            OffenderPolicy::Keep => {
                self.seat(k, old.process.as_ref().map(|p| p.pid()), Slot::Standby, out);
                self.nodes.standby = Some(old);
                // Kept in the slot (its commands legitimate, never applied): not a fallback.
                self.standby_ready = true;
                self.standby_is_offender = true;
            }
        }
        let recovery = (RECOVERY_S / self.ts()).round() as u64;
        let active = self.active_watched();
        if let Some(m) = self.intake.safety.as_mut() {
            m.rearm(k, recovery, active);
        }
        self.event(
            out,
            k,
            EventKind::Safety,
            &format!(
                "safety: {what}: controller-{old_id} ({from}) -> controller-{new_id} ({to}), \
                 the fallback"
            ),
        );
        self.trips.push(trip_summary(b, &from, &to));
        Ok(())
    }

    /// Moves a controller process's real-time threads to `slot`'s priority (nothing in a run
    /// that is not real time, or for a process the rig never raised); a refusal is an event,
    /// not the run's end: the loop flies on at the priorities it has.
    fn seat(&mut self, k: u64, pid: Option<u32>, slot: Slot, out: Out<'_>) {
        let (Some(pid), Some(priority)) = (pid, slot.fifo_priority(self.opts)) else {
            return;
        };
        if let Err(e) = scheduling::move_fifo_threads(pid, priority) {
            let msg = format!("safety: pid {pid} not moved to SCHED_FIFO {priority}: {e}");
            self.event(out, k, EventKind::Safety, &msg);
        }
    }

    /// After the operator's swap: the monitor watches the new controller at once (the swap was
    /// bumpless), a kept offender is stopped, and a new warm fallback is started if the last
    /// one was spent.
    ///
    /// # Errors
    /// [`RigError`] if a stop order or a fallback cannot be started.
    pub(crate) fn safety_after_swap(&mut self, k: u64, out: Out<'_>) -> Result<(), RigError> {
        if self.safety_settings().is_none() {
            return Ok(());
        }
        let active = self.active_watched();
        if let Some(m) = self.intake.safety.as_mut() {
            m.rearm(k, 0, active);
        }
        if self.standby_is_offender
            && let Some(kept) = self.nodes.standby.take()
        {
            self.standby_is_offender = false;
            if let Some(p) = kept.process {
                self.nodes.retiring.push((kept.id, p));
            }
            let header = SampleHeader::new(k, k as f64 * self.ts(), self.opts.run_token);
            send(
                &self.controls,
                Control::new(header, ControlKind::Stop, kept.id, k),
            )?;
            notify(&self.wakes.controller, Topic::Control)?;
        }
        self.start_fallback(k, out)
    }

    /// The summary's `safety`, if the run had a safety net.
    pub(crate) fn safety_summary(&self) -> Option<SafetySummary> {
        self.safety_settings().map(|_| SafetySummary {
            trips: self.trips.clone(),
            peaks: self
                .intake
                .safety
                .as_ref()
                .map(|m| m.peaks())
                .unwrap_or_default(),
        })
    }
}

fn trip_summary(b: &Breach, from: &str, to: &str) -> TripSummary {
    TripSummary {
        tick: b.tick,
        limit: b.limit.name().to_owned(),
        value: b.value,
        bound: b.bound,
        from: from.to_owned(),
        to: to.to_owned(),
    }
}
