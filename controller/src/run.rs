//! The controller process: [`ControllerNode`] on iceoryx2. Waits for Tick and the measurement
//! its design uses, publishes Command.

use crate::node::{ControllerCounters, ControllerNode};
use crate::runtime::Measurement as Source;
use core::time::Duration;
use wire::ports::{NODE_SUBSCRIBER_BUFFER, notify, receive_next, send};
use wire::{
    Command, Control, ControlKind, Endpoint, Estimate, ExitReason, Measurement, Role, RunConfig,
    Tick, TickSchedule, Topic, Truth, WireError,
};

/// How long one wait may block before the loop checks for signals and a vanished parent.
pub const POLL_TIMEOUT: Duration = Duration::from_millis(50);

/// Runs a controller node until the stop order, a signal, or the parent's death.
///
/// # Errors
/// [`WireError`] if a port cannot be opened or used.
pub fn run(
    mut logic: ControllerNode,
    node_name: &str,
    run: &RunConfig,
    spin: Duration,
) -> Result<(ExitReason, ControllerCounters), WireError> {
    let ep = Endpoint::open(run, Role::Controller, node_name, spin)?;
    let ticks = ep.subscriber::<Tick>(NODE_SUBSCRIBER_BUFFER)?;
    let truths = ep.subscriber::<Truth>(NODE_SUBSCRIBER_BUFFER)?;
    let estimates = ep.subscriber::<Estimate>(NODE_SUBSCRIBER_BUFFER)?;
    let measurements = ep.subscriber::<Measurement>(NODE_SUBSCRIBER_BUFFER)?;
    let controls = ep.subscriber::<Control>(NODE_SUBSCRIBER_BUFFER)?;
    let commands = ep.publisher::<Command>()?;
    let wake_plant = ep.wake_notifier(Role::Plant)?;
    ep.announce_ready()?;
    let source = logic.source();
    let id = logic.id();
    let mut schedule = TickSchedule::default();
    loop {
        let mut stopped = false;
        // The inputs of command k+1 come right after tick k+1, and when that is due is known.
        let due = schedule.next_due_ns();
        ep.wait_expecting(POLL_TIMEOUT, due, || -> Result<bool, WireError> {
            // A Stop addressed to this controller (or to all, id 0) with the run's token.
            while let Some(c) = receive_next(&controls)? {
                let addressed = c.controller_id == id || c.controller_id == 0;
                if addressed
                    && c.header.run_token == logic.run_token()
                    && c.kind() == Some(ControlKind::Stop)
                {
                    stopped = true;
                    return Ok(true);
                }
            }
            while let Some(t) = receive_next(&ticks)? {
                if t.is_stop() && t.header.run_token == logic.run_token() {
                    stopped = true;
                    return Ok(true);
                }
                schedule.observe(&t);
                logic.on_tick(&t);
            }
            // Only the measurement this design uses is handled; the others are drained.
            while let Some(x) = receive_next(&truths)? {
                if source == Source::TrueState || logic.tracking() {
                    logic.on_truth(&x);
                }
            }
            while let Some(e) = receive_next(&estimates)? {
                if source == Source::Estimate {
                    logic.on_estimate(&e);
                }
            }
            while let Some(m) = receive_next(&measurements)? {
                if source == Source::Outputs {
                    logic.on_measurement(&m);
                }
            }
            let Some(c) = logic.try_command() else {
                return Ok(false);
            };
            send(&commands, c)?;
            // The supervisor records commands when the plant reports them applied.
            notify(&wake_plant, Topic::Command)?;
            Ok(true)
        })?;
        if stopped {
            return Ok((ExitReason::Stopped, logic.counters()));
        }
        if let Some(reason) = ep.exit_reason() {
            return Ok((reason, logic.counters()));
        }
    }
}
