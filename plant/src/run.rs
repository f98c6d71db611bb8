//! The plant process: [`PlantNode`] on iceoryx2. Waits for Tick and Command samples, publishes
//! Measurement and Truth, and tells the supervisor when a tick's command is applied.

use crate::node::{CommandOutcome, PlantCounters, PlantNode};
use core::time::Duration;
use iceoryx2::prelude::EventId;
use wire::ports::{notify, receive_next, send};
use wire::{
    APPLIED_EVENT, Command, Endpoint, ExitReason, Measurement, Role, RunConfig, Tick, TickSchedule,
    Topic, Truth, WireError,
};

/// How long one wait may block before the loop checks for signals and a vanished parent.
pub const POLL_TIMEOUT: Duration = Duration::from_millis(50);

/// Commands queued per subscriber: several controllers publish on the command service.
pub const COMMAND_BUFFER: usize = 32;

/// Ticks queued for the plant. A tick that overflows this queue is a tick the plant never
/// steps, so its record is lost; with 16 (160 ms at 100 Hz) a stalled plant catches up by
/// holding (deadline misses, every tick recorded) instead. The other nodes' queues stay short:
/// what they miss makes a record incomplete, not lost.
pub const TICK_BUFFER: usize = 16;

/// Runs the plant node until the stop order, a signal, or the parent's death.
///
/// # Errors
/// [`WireError`] if a port cannot be opened or used.
pub fn run(
    mut logic: PlantNode,
    run: &RunConfig,
    spin: Duration,
) -> Result<(ExitReason, PlantCounters), WireError> {
    let ep = Endpoint::open(run, Role::Plant, "plant", spin)?;
    let ticks = ep.subscriber::<Tick>(TICK_BUFFER)?;
    let commands = ep.subscriber::<Command>(COMMAND_BUFFER)?;
    let measurements = ep.publisher::<Measurement>()?;
    let truths = ep.publisher::<Truth>()?;
    let wake_estimator = ep.wake_notifier(Role::Estimator)?;
    let wake_controller = ep.wake_notifier(Role::Controller)?;
    let wake_supervisor = ep.wake_notifier(Role::Supervisor)?;
    ep.announce_ready()?;
    let mut schedule = TickSchedule::default();
    loop {
        let mut stop: Option<Tick> = None;
        // With a tick's command pending, the command is what comes next (soon): wait for it as
        // usual. Otherwise the next tick is what comes, and when is known.
        let due = match logic.pending_tick() {
            Some(_) => None,
            None => schedule.next_due_ns(),
        };
        ep.wait_expecting(POLL_TIMEOUT, due, || -> Result<bool, WireError> {
            let mut progress = false;
            // Commands are drained before each tick is handled: one that arrived before the
            // next tick is applied, not counted as a deadline miss.
            let drain_commands = |logic: &mut PlantNode| -> Result<bool, WireError> {
                let mut applied = false;
                while let Some(c) = receive_next(&commands)? {
                    if let CommandOutcome::Applied(_) = logic.on_command(&c, wire::mono_now_ns()) {
                        ep.notify_supervisor(EventId::new(APPLIED_EVENT))?;
                        applied = true;
                    }
                }
                Ok(applied)
            };
            progress |= drain_commands(&mut logic)?;
            while let Some(t) = receive_next(&ticks)? {
                progress |= drain_commands(&mut logic)?;
                // The stop order is honored only with the run's token (a foreign STOP is ignored).
                if t.is_stop() && t.header.run_token == logic.run_token() {
                    stop = Some(t);
                    return Ok(true);
                }
                schedule.observe(&t);
                if let Some((m, truth)) = logic.on_tick(&t, wire::mono_now_ns()) {
                    // Fault injection: a dropped measurement is never published.
                    if !t.drops_measurement() {
                        send(&measurements, m)?;
                    }
                    send(&truths, truth)?;
                    notify(&wake_estimator, Topic::Measurement)?;
                    notify(&wake_controller, Topic::Measurement)?;
                    // The supervisor is woken by the APPLIED event of this tick, not by its truth.
                    progress = true;
                }
            }
            Ok(progress)
        })?;
        if let Some(t) = stop {
            send(
                &truths,
                logic.finish(t.header.sim_time_s, wire::mono_now_ns()),
            )?;
            notify(&wake_supervisor, Topic::Truth)?;
            return Ok((ExitReason::Stopped, logic.counters()));
        }
        if let Some(reason) = ep.exit_reason() {
            return Ok((reason, logic.counters()));
        }
    }
}
