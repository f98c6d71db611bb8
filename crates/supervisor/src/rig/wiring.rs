//! The supervisor's side of a run's services, opened once before the nodes start: the ports it
//! publishes on (ticks, controls, injected commands), the subscriptions its [`Intake`] turns
//! into records, its own wake event, the nodes' wake events and the swap-request server.

use super::assembler::Assembler;
use super::intake::Intake;
use super::swap::service::SwapServer;
use super::{RigError, RigOptions};
use iceoryx2::node::Node;
use std::collections::HashMap;
use std::time::Duration;
use wire::ports::{
    self, RECORDER_SUBSCRIBER_BUFFER, SamplePublisher, Transport, WakeNotifier, notify,
};
use wire::{
    Command, Control, Estimate, Measurement, Role, ServiceNames, Tick, Topic, Truth, Waiter,
    WireError,
};

/// The nodes' wake events.
pub(crate) struct Wakes {
    pub(crate) plant: WakeNotifier,
    pub(crate) estimator: WakeNotifier,
    pub(crate) controller: WakeNotifier,
}

impl Wakes {
    /// Wakes every node for `topic`.
    pub(crate) fn all(&self, topic: Topic) -> Result<(), WireError> {
        for n in [&self.plant, &self.estimator, &self.controller] {
            notify(n, topic)?;
        }
        Ok(())
    }
}

/// Everything the supervisor opens in the run's domain.
pub(crate) struct SupervisorPorts {
    pub(crate) ticks: SamplePublisher<Tick>,
    pub(crate) controls: SamplePublisher<Control>,
    /// Commands the supervisor injects itself (the `nan` fault).
    pub(crate) injector: SamplePublisher<Command>,
    pub(crate) intake: Intake,
    /// The supervisor's own wake event (samples, readiness, APPLIED).
    pub(crate) waiter: Waiter,
    pub(crate) wakes: Wakes,
    /// `helirig swap` requests; `None` if the service could not be opened (the run flies on).
    pub(crate) server: Option<SwapServer>,
}

impl SupervisorPorts {
    /// Opens the supervisor's ports on `node`; `spin` is its wake event's polling window.
    ///
    /// # Errors
    /// [`RigError::Wire`] naming the service that failed.
    pub(crate) fn open(
        node: &Node<Transport>,
        opts: &RigOptions,
        spin: Duration,
    ) -> Result<Self, RigError> {
        let names = ServiceNames::new(&opts.run.run_id);
        let buffer = RECORDER_SUBSCRIBER_BUFFER;
        let intake = Intake {
            measurements: ports::subscriber(
                &ports::open_pubsub::<Measurement>(node, &names)?,
                buffer,
            )?,
            truths: ports::subscriber(&ports::open_pubsub::<Truth>(node, &names)?, buffer)?,
            estimates: ports::subscriber(&ports::open_pubsub::<Estimate>(node, &names)?, buffer)?,
            commands: ports::subscriber(&ports::open_pubsub::<Command>(node, &names)?, buffer)?,
            assembler: Assembler::default(),
            stats: crate::summary::tally::TickStats::default(),
            timing: crate::summary::tally::TimingStats::default(),
            flips: Vec::new(),
            latest_truth: None,
            last_command: HashMap::new(),
            run_token: opts.run_token,
            safety: None,
            breach: None,
        };
        let wake = |role| -> Result<WakeNotifier, WireError> {
            ports::notifier(&ports::open_wake_event(node, &names, role)?)
        };
        let server = match SwapServer::open(node, &names) {
            Ok(s) => Some(s),
            Err(e) => {
                eprintln!("warning: no live swap for this run: {e}");
                None
            }
        };
        Ok(Self {
            ticks: ports::publisher(&ports::open_pubsub::<Tick>(node, &names)?)?,
            controls: ports::publisher(&ports::open_pubsub::<Control>(node, &names)?)?,
            injector: ports::publisher(&ports::open_pubsub::<Command>(node, &names)?)?,
            intake,
            waiter: Waiter::new(
                ports::listener(&ports::open_wake_event(node, &names, Role::Supervisor)?)?,
                spin,
            ),
            wakes: Wakes {
                plant: wake(Role::Plant)?,
                estimator: wake(Role::Estimator)?,
                controller: wake(Role::Controller)?,
            },
            server,
        })
    }
}
