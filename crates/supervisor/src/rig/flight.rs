//! The supervisor's state during the tick loop, and its one way of waiting: [`Flight::wait_for`]
//! takes in every sample and readiness event while it waits for a condition (a node up, a
//! lockstep tick complete, the last Truth after the stop order). Deaths and restarts are in
//! `deaths.rs`, faults in `faults.rs`, the swap side in `swap/shadow.rs`, the tick loop and
//! its stop order in `ticks.rs`.

use super::intake::Intake;
use super::nodes::Nodes;
use super::swap::keys::Keys;
use super::swap::service::SwapServer;
use super::swap::{Swap, SwapOrder};
use super::wiring::{SupervisorPorts, Wakes};
use super::{EventKind, LOCKSTEP_TICK_TIMEOUT, READY_TIMEOUT, RigError, RigOptions, RigOutput};
use crate::policy::restart::Restarts;
use crate::summary::SwapSummary;
use controller::runtime::Feedback;
use iceoryx2::prelude::EventId;
use scenario::setup::Setup;
use std::collections::{HashSet, VecDeque};
use std::time::{Duration, Instant};
use wire::ports::SamplePublisher;
use wire::{APPLIED_EVENT, Command, Control, Role, Waiter};

/// One slice of every wait: how long the supervisor blocks on its wake event before it looks at
/// its processes (and, where the wait allows it, at signals) again.
pub(crate) const WAIT_SLICE: Duration = Duration::from_millis(50);

/// The flight's mutable state.
pub(crate) struct Flight<'a> {
    pub(crate) setup: &'a Setup,
    pub(crate) opts: &'a RigOptions,
    pub(crate) config_json: String,
    pub(crate) spin: Duration,
    pub(crate) controls: SamplePublisher<Control>,
    pub(crate) injector: SamplePublisher<Command>,
    pub(crate) intake: Intake,
    pub(crate) waiter: Waiter,
    pub(crate) wakes: Wakes,
    pub(crate) nodes: Nodes,
    pub(crate) server: Option<SwapServer>,
    /// Swap orders waiting for the current swap to end.
    pub(crate) queue: VecDeque<SwapOrder>,
    /// The swap under way.
    pub(crate) swap: Option<Swap>,
    /// Every swap attempted.
    pub(crate) swaps: Vec<SwapSummary>,
    pub(crate) restarts: Restarts,
    /// Why the run ended early, if a death ended it.
    pub(crate) fatal: Option<String>,
    /// Readiness events seen (a restarted or swapped-in node's tells it is up).
    pub(crate) ready_seen: HashSet<EventId>,
    pub(crate) lockstep_timeouts: u64,
    /// Key presses in the supervisor's terminal, if read.
    pub(crate) keys: Option<Keys>,
    /// `q` was pressed: end the run as on Ctrl-C.
    pub(crate) stop_key: bool,
    /// The standby controller (the fallback) has announced its ports.
    pub(crate) standby_ready: bool,
    /// The standby slot holds the controller that tripped the safety net (`offender = keep`).
    pub(crate) standby_is_offender: bool,
    /// Every trip of the safety net.
    pub(crate) trips: Vec<crate::summary::TripSummary>,
}

pub(crate) type Out<'o> = &'o mut dyn FnMut(RigOutput<'_>);

/// How a [`Flight::wait_for`] ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum WaitEnd {
    /// The condition held.
    Done,
    /// `give_up` said so (a process the wait depends on exited).
    GaveUp,
    /// The wait's timeout passed.
    TimedOut,
    /// A slice ended early: a signal (only where the wait ends on one).
    Interrupted,
}

/// The bounds of one [`Flight::wait_for`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct WaitLimits {
    pub(crate) timeout: Duration,
    /// End at a signal (the tick loop then sees it) instead of waiting on.
    pub(crate) end_on_signal: bool,
}

impl<'a> Flight<'a> {
    /// The flight of `nodes` on the supervisor's `ports` (all but the tick publisher, which the
    /// tick loop owns), with the readiness events already seen.
    pub(crate) fn new(
        setup: &'a Setup,
        opts: &'a RigOptions,
        (config_json, spin): (String, Duration),
        ports: SupervisorPorts,
        nodes: Nodes,
        ready_seen: HashSet<EventId>,
    ) -> (Self, SamplePublisher<wire::Tick>) {
        let SupervisorPorts {
            ticks,
            controls,
            injector,
            intake,
            waiter,
            wakes,
            server,
        } = ports;
        let flight = Self {
            setup,
            opts,
            config_json,
            spin,
            controls,
            injector,
            intake,
            waiter,
            wakes,
            nodes,
            server,
            queue: VecDeque::new(),
            swap: None,
            swaps: Vec::new(),
            restarts: Restarts::new(setup.config.restart),
            fatal: None,
            ready_seen,
            lockstep_timeouts: 0,
            keys: if opts.keys { Keys::from_stdin() } else { None },
            stop_key: false,
            standby_ready: false,
            standby_is_offender: false,
            trips: Vec::new(),
        };
        let mut flight = flight;
        let world = setup.config.reference.frame() == scenario::trajectory::Frame::World;
        flight.intake.safety = setup.config.safety.as_ref().map(|s| {
            crate::policy::safety::SafetyMonitor::new(
                s,
                setup.config.ts_s,
                world,
                flight.nodes.active.id,
            )
        });
        (flight, ticks)
    }
}

impl Flight<'_> {
    pub(crate) fn ts(&self) -> f64 {
        self.setup.config.ts_s
    }

    pub(crate) fn event(&self, out: Out<'_>, k: u64, kind: EventKind, text: &str) {
        crate::summary::progress::note(&format!("helirig: tick {k}: {text}"));
        out(RigOutput::Event {
            kind,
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

    /// Waits in slices of [`WAIT_SLICE`], taking in every sample and readiness event, until
    /// `done(intake, ids)` holds for what has come in (`ids`: the events of this slice),
    /// `give_up(self)` says the process waited for is gone, or `limits` end it.
    ///
    /// # Errors
    /// [`RigError`] if the wake event or a subscription fails.
    pub(crate) fn wait_for(
        &mut self,
        limits: WaitLimits,
        out: Out<'_>,
        mut done: impl FnMut(&Intake, &HashSet<EventId>, &[EventId]) -> bool,
        mut give_up: impl FnMut(&mut Self) -> bool,
    ) -> Result<WaitEnd, RigError> {
        let started = Instant::now();
        loop {
            let slice_started = Instant::now();
            let (intake, seen) = (&mut self.intake, &mut self.ready_seen);
            let finished = self.waiter.wait_events(
                WAIT_SLICE,
                |ids: &[EventId]| -> Result<bool, RigError> {
                    seen.extend(ids.iter().copied());
                    intake.drain(out)?;
                    Ok(done(intake, seen, ids))
                },
            )?;
            if finished {
                return Ok(WaitEnd::Done);
            }
            if give_up(self) {
                return Ok(WaitEnd::GaveUp);
            }
            if started.elapsed() >= limits.timeout {
                return Ok(WaitEnd::TimedOut);
            }
            // A slice that ended before its time without its condition: a signal woke it.
            if limits.end_on_signal && slice_started.elapsed() < WAIT_SLICE * 4 / 5 {
                return Ok(WaitEnd::Interrupted);
            }
        }
    }

    /// Waits until node `role`'s readiness event has been seen, `gone(self)` says the process
    /// it waits for has exited, or [`READY_TIMEOUT`] passes.
    pub(crate) fn wait_ready_event(
        &mut self,
        role: Role,
        out: Out<'_>,
        gone: impl FnMut(&mut Self) -> bool,
    ) -> Result<(), RigError> {
        let wanted = role.ready_event_id();
        let limits = WaitLimits {
            timeout: READY_TIMEOUT,
            end_on_signal: false,
        };
        self.wait_for(limits, out, |_, seen, _| seen.contains(&wanted), gone)?;
        Ok(())
    }

    /// Lockstep: waits until tick `k` is complete — Truth k, the applied command, the estimate
    /// and the shadow's command, each only where the node that makes it is up and not cut off
    /// by a measurement drop — or a node dies, a signal comes, or [`LOCKSTEP_TICK_TIMEOUT`]
    /// passes (counted).
    pub(crate) fn wait_lockstep(
        &mut self,
        k: u64,
        dropped: bool,
        out: Out<'_>,
    ) -> Result<(), RigError> {
        let applied = EventId::new(APPLIED_EVENT);
        let est_alive = self.nodes.estimator.is_some();
        let fed = |s: Feedback| {
            (s == Feedback::TrueState || !dropped) && (s != Feedback::Estimate || est_alive)
        };
        let expect_estimate = est_alive && !dropped;
        let act = &self.nodes.active;
        let expect_applied = act.process.is_some() && fed(act.source);
        let shadow = self
            .swap
            .as_ref()
            .filter(|s| s.in_shadow() && fed(s.source))
            .map(|s| s.id);
        let mut was_applied = false;
        let complete = |intake: &Intake, _: &HashSet<EventId>, ids: &[EventId]| {
            was_applied |= ids.contains(&applied);
            intake.last_truth_tick().is_some_and(|t| t >= k)
                && (!expect_applied || was_applied)
                && (!expect_estimate || intake.assembler.newest_estimate().is_some_and(|t| t >= k))
                && shadow.is_none_or(|id| intake.has_command(id, k))
        };
        let someone_died = |f: &mut Self| {
            let shadow_died = f
                .swap
                .as_mut()
                .and_then(|s| s.process.as_mut())
                .is_some_and(|p| p.exited().is_some());
            f.nodes.any_exited() || shadow_died
        };
        let limits = WaitLimits {
            timeout: LOCKSTEP_TICK_TIMEOUT,
            end_on_signal: true,
        };
        if self.wait_for(limits, out, complete, someone_died)? == WaitEnd::TimedOut {
            self.lockstep_timeouts += 1;
        }
        Ok(())
    }

    /// Ends the flight: stops and reaps every process left, takes in what is still queued and
    /// then whatever never completed, and hands out what the outcome needs (its ports close
    /// here).
    pub(crate) fn finish(self, out: Out<'_>) -> Result<Finished, RigError> {
        let safety = self.safety_summary();
        let Flight {
            mut intake,
            nodes,
            mut swaps,
            restarts,
            fatal,
            lockstep_timeouts,
            ..
        } = self;
        let final_controller = nodes.active.launch.label();
        let node_exits = nodes.finish();
        intake.drain(out)?;
        let rest = intake.assembler.flush();
        intake.emit(rest, out);
        Flight::swap_jumps(&mut swaps, &intake.flips);
        Ok(Finished {
            incomplete: intake.assembler.incomplete,
            stats: std::mem::take(&mut intake.stats),
            timing: std::mem::take(&mut intake.timing),
            node_exits,
            swaps,
            restarts: restarts.count(),
            fatal,
            lockstep_timeouts,
            final_controller,
            safety,
        })
    }
}

/// What a finished flight hands to its [`super::RigOutcome`].
pub(crate) struct Finished {
    pub(crate) stats: crate::summary::tally::TickStats,
    pub(crate) timing: crate::summary::tally::TimingStats,
    pub(crate) node_exits: Vec<super::process::NodeExit>,
    pub(crate) incomplete: u64,
    pub(crate) swaps: Vec<SwapSummary>,
    pub(crate) restarts: u64,
    pub(crate) fatal: Option<String>,
    pub(crate) lockstep_timeouts: u64,
    pub(crate) final_controller: String,
    pub(crate) safety: Option<crate::summary::SafetySummary>,
}
