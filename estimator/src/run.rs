//! The estimator process: [`EstimatorNode`] on iceoryx2. Waits for Measurement samples (and
//! reads Tick and Command for pairing), publishes Estimate.

use crate::node::{EstimatorCounters, EstimatorNode};
use core::time::Duration;
use wire::ports::{NODE_SUBSCRIBER_BUFFER, notify, receive_next, send};
use wire::{
    Command, Endpoint, Estimate, ExitReason, Measurement, Role, RunConfig, Tick, TickSchedule,
    Topic, WireError,
};

/// How long one wait may block before the loop checks for signals and a vanished parent.
pub const POLL_TIMEOUT: Duration = Duration::from_millis(50);

/// Runs the estimator node until the stop order, a signal, or the parent's death.
///
/// # Errors
/// [`WireError`] if a port cannot be opened or used.
pub fn run(
    mut logic: EstimatorNode,
    run: &RunConfig,
    spin: Duration,
) -> Result<(ExitReason, EstimatorCounters), WireError> {
    let ep = Endpoint::open(run, Role::Estimator, "estimator", spin)?;
    let ticks = ep.subscriber::<Tick>(NODE_SUBSCRIBER_BUFFER)?;
    let commands = ep.subscriber::<Command>(32)?;
    let measurements = ep.subscriber::<Measurement>(NODE_SUBSCRIBER_BUFFER)?;
    let estimates = ep.publisher::<Estimate>()?;
    let wake_controller = ep.wake_notifier(Role::Controller)?;
    let wake_supervisor = ep.wake_notifier(Role::Supervisor)?;
    ep.announce_ready()?;
    let mut schedule = TickSchedule::default();
    loop {
        let mut stopped = false;
        // Measurement k+1 comes right after tick k+1, and when that is due is known.
        let due = schedule.next_due_ns();
        ep.wait_expecting(POLL_TIMEOUT, due, || -> Result<bool, WireError> {
            // Tick and Command samples are drained again after each measurement is received:
            // Command k−1 is sent before Measurement k, so it is queued by then.
            let drain = |logic: &mut EstimatorNode,
                         schedule: &mut TickSchedule|
             -> Result<bool, WireError> {
                while let Some(t) = receive_next(&ticks)? {
                    if t.is_stop() && t.header.run_token == logic.run_token() {
                        return Ok(true);
                    }
                    schedule.observe(&t);
                    logic.on_tick(&t);
                }
                while let Some(c) = receive_next(&commands)? {
                    logic.on_command(&c);
                }
                Ok(false)
            };
            if drain(&mut logic, &mut schedule)? {
                stopped = true;
                return Ok(true);
            }
            let mut progress = false;
            while let Some(m) = receive_next(&measurements)? {
                if drain(&mut logic, &mut schedule)? {
                    stopped = true;
                    return Ok(true);
                }
                if let Some(e) = logic.on_measurement(&m) {
                    send(&estimates, e)?;
                    notify(&wake_controller, Topic::Estimate)?;
                    notify(&wake_supervisor, Topic::Estimate)?;
                    progress = true;
                }
            }
            Ok(progress)
        })?;
        if stopped {
            return Ok((ExitReason::Stopped, logic.counters()));
        }
        if let Some(reason) = ep.exit_reason() {
            return Ok((reason, logic.counters()));
        }
    }
}
