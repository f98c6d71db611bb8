//! Open-or-create helpers for every service of a run, with the wire version checked on open.
//!
//! Each service carries the attribute `helirig.wire_version = WIRE_VERSION`. Opening a service
//! created by another wire version fails with [`WireError::VersionMismatch`]; a layout change
//! without a version bump fails with [`WireError::IncompatibleType`] (iceoryx2 checks the
//! payload's type name, size and alignment).

use core::fmt::Debug;

use iceoryx2::node::Node;
use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::{
    AttributeVerifier, EventId, MessagingPattern, NodeBuilder, NodeName, PortFactory as _, Service,
    ServiceName, ZeroCopySend,
};
use iceoryx2::service::builder::event::EventOpenOrCreateError;
use iceoryx2::service::builder::publish_subscribe::{
    PublishSubscribeOpenError, PublishSubscribeOpenOrCreateError,
};
use iceoryx2::service::builder::request_response::{
    RequestResponseOpenError, RequestResponseOpenOrCreateError,
};
use iceoryx2::service::port_factory::{event, publish_subscribe, request_response};

use crate::control::{Control, SwapRequest, SwapResponse};
use crate::error::WireError;
use crate::names::{Role, ServiceNames, Topic};
use crate::run::RunDomain;
use crate::samples::{Command, Estimate, Measurement, SampleHeader, Tick, Truth, WIRE_VERSION};

pub use crate::transport::Transport;

/// Publish–subscribe service of sample type `T`.
pub type PubSubService<T> = publish_subscribe::PortFactory<Transport, T, ()>;
/// Wake event service.
pub type EventService = event::PortFactory<Transport>;
/// A subscriber to the samples of topic `T` (what [`crate::Endpoint::subscriber`] opens).
pub type SampleSubscriber<T> = iceoryx2::port::subscriber::Subscriber<Transport, T, ()>;
/// A publisher of the samples of topic `T` (what [`crate::Endpoint::publisher`] opens).
pub type SamplePublisher<T> = iceoryx2::port::publisher::Publisher<Transport, T, ()>;
/// A notifier on a node's wake event (what [`crate::Endpoint::wake_notifier`] opens).
pub type WakeNotifier = iceoryx2::port::notifier::Notifier<Transport>;
/// Swap request–response service.
pub type SwapService = request_response::PortFactory<Transport, SwapRequest, (), SwapResponse, ()>;

/// Attribute key carrying the wire version on every service.
pub const WIRE_VERSION_KEY: &str = "helirig.wire_version";

/// Sizing of a publish–subscribe service. Openers require at least these values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Qos {
    /// Samples a late subscriber receives on connect.
    pub history: usize,
    /// Publishers the service supports at most.
    pub max_publishers: usize,
    /// Subscribers the service supports at most.
    pub max_subscribers: usize,
    /// Largest buffer a subscriber may ask for.
    pub max_subscriber_buffer: usize,
    /// Nodes that may open the service at once.
    pub max_nodes: usize,
}

/// Buffer a loop node's subscriber uses (it only needs the newest few samples).
pub const NODE_SUBSCRIBER_BUFFER: usize = 4;
/// Buffer the supervisor's recording subscriber uses (it drains once per tick or slower).
pub const RECORDER_SUBSCRIBER_BUFFER: usize = 256;

/// Notifiers a wake event supports (every node notifies the others' wake events).
pub const WAKE_MAX_NOTIFIERS: usize = 16;
/// Listeners a wake event supports (its node, and a restarted one overlapping it).
pub const WAKE_MAX_LISTENERS: usize = 8;
/// Nodes that may open a wake event at once.
pub const WAKE_MAX_NODES: usize = 16;

impl Topic {
    /// The service sizing of this topic.
    pub fn qos(self) -> Qos {
        let max_publishers = match self {
            // several controllers (active, shadow, user programs) publish commands
            Topic::Command => 8,
            // the supervisor, plus overlap while a restarted supervisor-side task takes over
            Topic::Tick | Topic::Control => 2,
            // a restarted node may overlap with its dead predecessor until cleanup
            Topic::Measurement | Topic::Truth | Topic::Estimate => 4,
        };
        Qos {
            history: 1,
            max_publishers,
            max_subscribers: 8,
            max_subscriber_buffer: RECORDER_SUBSCRIBER_BUFFER,
            max_nodes: 16,
        }
    }
}

/// A sample type bound to its topic.
///
/// `Pod`: a sample is its `#[repr(C)]` bytes and nothing else (no padding, no pointers), so it
/// can also travel as bytes where shared memory does not reach (`helirig bridge`).
pub trait WireSample: Debug + Copy + ZeroCopySend + bytemuck::Pod + 'static {
    /// The topic this sample is published on.
    const TOPIC: Topic;
    /// True if every floating-point field is finite (non-finite samples are rejected).
    fn is_finite(&self) -> bool;
    /// The sample's header (tick, time, send time, run token).
    fn header(&self) -> &SampleHeader;
    /// The sample's header, to change (a bridge restamps the send time on its host's clock).
    fn header_mut(&mut self) -> &mut SampleHeader;

    /// The sample's bytes, in this machine's byte order (the layout `crate::layout` asserts).
    fn as_bytes(&self) -> &[u8] {
        bytemuck::bytes_of(self)
    }

    /// The sample whose bytes are `bytes` (any alignment); `None` unless exactly
    /// `size_of::<Self>()` bytes.
    fn from_bytes(bytes: &[u8]) -> Option<Self> {
        (bytes.len() == size_of::<Self>()).then(|| bytemuck::pod_read_unaligned(bytes))
    }
}

macro_rules! wire_sample {
    ($t:ty, $topic:expr) => {
        impl WireSample for $t {
            const TOPIC: Topic = $topic;
            fn is_finite(&self) -> bool {
                <$t>::is_finite(self)
            }
            fn header(&self) -> &SampleHeader {
                &self.header
            }
            fn header_mut(&mut self) -> &mut SampleHeader {
                &mut self.header
            }
        }
    };
}
wire_sample!(Tick, Topic::Tick);
wire_sample!(Measurement, Topic::Measurement);
wire_sample!(Truth, Topic::Truth);
wire_sample!(Estimate, Topic::Estimate);
wire_sample!(Command, Topic::Command);
wire_sample!(Control, Topic::Control);

fn service_name(name: &str) -> Result<ServiceName, WireError> {
    ServiceName::new(name).map_err(|e| WireError::Service {
        service: name.to_string(),
        what: "name".into(),
        reason: format!("{e:?}"),
    })
}

fn service_err(service: &str, what: &str, e: impl Debug) -> WireError {
    WireError::Service {
        service: service.to_string(),
        what: what.to_string(),
        reason: format!("{e:?}"),
    }
}

/// The verifier every opener uses: requires `helirig.wire_version = WIRE_VERSION`.
/// (When the service does not exist yet, open-or-create defines the attribute from it.)
fn version_verifier(service: &str, version: u32) -> Result<AttributeVerifier, WireError> {
    let key = WIRE_VERSION_KEY
        .try_into()
        .map_err(|e| service_err(service, "attribute key", e))?;
    let value = version
        .to_string()
        .as_str()
        .try_into()
        .map_err(|e| service_err(service, "attribute value", e))?;
    AttributeVerifier::new()
        .require(&key, &value)
        .map_err(|e| service_err(service, "attribute", e))
}

/// Reads the version attribute of an existing service to name it in the error.
fn version_mismatch(
    node: &Node<Transport>,
    service: &str,
    name: &ServiceName,
    pattern: MessagingPattern,
    expected: u32,
) -> WireError {
    let mut found = String::from("none");
    if let Ok(Some(details)) = Transport::details(name, node.config(), pattern)
        && let Ok(key) = WIRE_VERSION_KEY.try_into()
        && let Some(v) = details.static_details.attributes().key_value(&key, 0)
    {
        found = v.to_string();
    }
    WireError::VersionMismatch {
        service: service.to_string(),
        found,
        expected,
    }
}

/// Creates the iceoryx2 node `<role>` (or any name) in the run's isolated domain.
///
/// iceoryx2's SIGINT/SIGTERM handler is left on (default): it records the signal instead of
/// terminating, so the node's loop must check [`termination_requested`] (WaitSet loops return
/// `WaitSetRunResult::TerminationRequest` / `Interrupt` by themselves).
pub fn create_node(run: &RunDomain, name: &str) -> Result<Node<Transport>, WireError> {
    let config = run.iceoryx2_config()?;
    let node_err = |reason: String| WireError::Node {
        node: name.to_string(),
        reason,
    };
    let node_name = NodeName::new(name).map_err(|e| node_err(format!("{e:?}")))?;
    NodeBuilder::new()
        .name(&node_name)
        .config(&config)
        .create::<Transport>()
        .map_err(|e| node_err(format!("{e:?}")))
}

/// True once SIGINT or SIGTERM was received (consumes the signal: call it from one place).
pub fn termination_requested(node: &Node<Transport>) -> bool {
    node.wait(core::time::Duration::ZERO).is_err()
}

/// Opens (or creates) the publish–subscribe service of `T`'s topic with the current wire version.
pub fn open_pubsub<T: WireSample>(
    node: &Node<Transport>,
    names: &ServiceNames,
) -> Result<PubSubService<T>, WireError> {
    open_pubsub_versioned::<T>(node, names, WIRE_VERSION)
}

/// [`open_pubsub`] with an explicit version (for tests and migration tools).
pub fn open_pubsub_versioned<T: WireSample>(
    node: &Node<Transport>,
    names: &ServiceNames,
    version: u32,
) -> Result<PubSubService<T>, WireError> {
    open_pubsub_at::<T>(node, &names.topic(T::TOPIC), version)
}

/// Opens (or creates) a publish–subscribe service of `T` under the explicit name `service`,
/// sized and versioned as `T`'s topic: the same path as the loop's samples without the loop
/// (`helirig bench`'s ring of processes measures it).
pub fn open_pubsub_named<T: WireSample>(
    node: &Node<Transport>,
    service: &str,
) -> Result<PubSubService<T>, WireError> {
    open_pubsub_at::<T>(node, service, WIRE_VERSION)
}

fn open_pubsub_at<T: WireSample>(
    node: &Node<Transport>,
    service: &str,
    version: u32,
) -> Result<PubSubService<T>, WireError> {
    let service = service.to_owned();
    let name = service_name(&service)?;
    let qos = T::TOPIC.qos();
    node.service_builder(&name)
        .publish_subscribe::<T>()
        .history_size(qos.history)
        .max_publishers(qos.max_publishers)
        .max_subscribers(qos.max_subscribers)
        .subscriber_max_buffer_size(qos.max_subscriber_buffer)
        .max_nodes(qos.max_nodes)
        .open_or_create_with_attributes(&version_verifier(&service, version)?)
        .map_err(|e| match e {
            PublishSubscribeOpenOrCreateError::PublishSubscribeOpenError(
                PublishSubscribeOpenError::IncompatibleAttributes,
            ) => version_mismatch(
                node,
                &service,
                &name,
                MessagingPattern::PublishSubscribe,
                version,
            ),
            PublishSubscribeOpenOrCreateError::PublishSubscribeOpenError(
                PublishSubscribeOpenError::IncompatibleTypes,
            ) => WireError::IncompatibleType {
                service: service.clone(),
                expected: format!("{} ({} bytes)", core::any::type_name::<T>(), size_of::<T>()),
            },
            e => service_err(&service, "open", e),
        })
}

/// Opens (or creates) the wake event of `role`.
pub fn open_wake_event(
    node: &Node<Transport>,
    names: &ServiceNames,
    role: Role,
) -> Result<EventService, WireError> {
    open_event_named(node, &names.wake(role))
}

/// Opens (or creates) an event service under the explicit name `service`, sized and versioned
/// as a node's wake event (for `helirig bench`'s ring of processes).
pub fn open_event_named(node: &Node<Transport>, service: &str) -> Result<EventService, WireError> {
    let service = service.to_owned();
    let name = service_name(&service)?;
    node.service_builder(&name)
        .event()
        .max_notifiers(WAKE_MAX_NOTIFIERS)
        .max_listeners(WAKE_MAX_LISTENERS)
        .max_nodes(WAKE_MAX_NODES)
        .open_or_create_with_attributes(&version_verifier(&service, WIRE_VERSION)?)
        .map_err(|e| match e {
            EventOpenOrCreateError::EventOpenError(
                iceoryx2::service::builder::event::EventOpenError::IncompatibleAttributes,
            ) => version_mismatch(node, &service, &name, MessagingPattern::Event, WIRE_VERSION),
            e => service_err(&service, "open", e),
        })
}

/// Opens (or creates) the swap request–response service.
pub fn open_swap(node: &Node<Transport>, names: &ServiceNames) -> Result<SwapService, WireError> {
    let service = names.swap();
    let name = service_name(&service)?;
    node.service_builder(&name)
        .request_response::<SwapRequest, SwapResponse>()
        .max_servers(2)
        .max_clients(4)
        .max_nodes(16)
        .open_or_create_with_attributes(&version_verifier(&service, WIRE_VERSION)?)
        .map_err(|e| match e {
            RequestResponseOpenOrCreateError::RequestResponseOpenError(
                RequestResponseOpenError::IncompatibleAttributes,
            ) => version_mismatch(
                node,
                &service,
                &name,
                MessagingPattern::RequestResponse,
                WIRE_VERSION,
            ),
            RequestResponseOpenOrCreateError::RequestResponseOpenError(
                RequestResponseOpenError::IncompatibleRequestOrResponseType,
            ) => WireError::IncompatibleType {
                service: service.clone(),
                expected: "SwapRequest/SwapResponse".into(),
            },
            e => service_err(&service, "open", e),
        })
}

/// A publisher on `service`.
pub fn publisher<T: WireSample>(
    service: &PubSubService<T>,
) -> Result<Publisher<Transport, T, ()>, WireError> {
    service
        .publisher_builder()
        .create()
        .map_err(|e| service_err(service.name().as_str(), "publisher", e))
}

/// A subscriber on `service` with a buffer of `buffer` samples
/// ([`NODE_SUBSCRIBER_BUFFER`] for loop nodes, [`RECORDER_SUBSCRIBER_BUFFER`] for recording).
pub fn subscriber<T: WireSample>(
    service: &PubSubService<T>,
    buffer: usize,
) -> Result<Subscriber<Transport, T, ()>, WireError> {
    service
        .subscriber_builder()
        .buffer_size(buffer)
        .create()
        .map_err(|e| service_err(service.name().as_str(), "subscriber", e))
}

/// A notifier on a wake event.
pub fn notifier(service: &EventService) -> Result<Notifier<Transport>, WireError> {
    service
        .notifier_builder()
        .create()
        .map_err(|e| service_err(service.name().as_str(), "notifier", e))
}

/// A listener on a wake event.
pub fn listener(service: &EventService) -> Result<Listener<Transport>, WireError> {
    service
        .listener_builder()
        .create()
        .map_err(|e| service_err(service.name().as_str(), "listener", e))
}

/// Loans a sample, writes `value` and sends it. Returns the number of subscribers reached.
pub fn send<T: WireSample>(
    publisher: &Publisher<Transport, T, ()>,
    value: T,
) -> Result<usize, WireError> {
    let sample = publisher
        .loan_uninit()
        .map_err(|e| service_err(T::TOPIC.as_str(), "loan", e))?;
    sample
        .write_payload(value)
        .send()
        .map_err(|e| service_err(T::TOPIC.as_str(), "send", e))
}

/// Wakes the listeners of a wake event, telling them `topic` has new data.
pub fn notify(notifier: &Notifier<Transport>, topic: Topic) -> Result<usize, WireError> {
    notifier
        .notify_with_custom_event_id(topic.event_id())
        .map_err(|e| service_err(topic.as_str(), "notify", e))
}

/// Sends event `id` on a wake event (`service`: its name, for the error), e.g. a node's
/// readiness on the supervisor's.
pub fn notify_event(
    notifier: &Notifier<Transport>,
    service: &str,
    id: EventId,
) -> Result<usize, WireError> {
    notifier
        .notify_with_custom_event_id(id)
        .map_err(|e| service_err(service, "notify", e))
}

/// Receives the newest available sample, dropping older ones still queued. `None` if none.
pub fn receive_latest<T: WireSample>(
    subscriber: &Subscriber<Transport, T, ()>,
) -> Result<Option<T>, WireError> {
    let mut latest = None;
    while let Some(sample) = subscriber
        .receive()
        .map_err(|e| service_err(T::TOPIC.as_str(), "receive", e))?
    {
        latest = Some(*sample);
    }
    Ok(latest)
}

/// Receives the next queued sample, oldest first. `None` if none.
pub fn receive_next<T: WireSample>(
    subscriber: &Subscriber<Transport, T, ()>,
) -> Result<Option<T>, WireError> {
    Ok(subscriber
        .receive()
        .map_err(|e| service_err(T::TOPIC.as_str(), "receive", e))?
        .map(|sample| *sample))
}
