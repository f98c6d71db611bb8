//! The Zenoh session of either end: peer mode, only the endpoint given (no multicast or gossip
//! discovery, so two rigs on one network never meet by accident), a 1 s link lease (a silent
//! peer is dropped within a second, i.e. within 100 ticks at 100 Hz), and publishers that send
//! at once (`express`: no batching) at real-time priority, blocking rather than dropping.
//!
//! On a `tls/` endpoint the link is TLS 1.3 with mutual authentication: Zenoh's keys
//! `transport/link/tls/root_ca_certificate` (the CA), `enable_mtls = true`, and this end's
//! `listen_certificate` / `listen_private_key` (the remote bridge) or `connect_certificate` /
//! `connect_private_key` (the stand-in); `verify_name_on_connect = true` (the remote bridge's
//! certificate must name the endpoint's host). `close_link_on_expiration` stays `false`:
//! certificates are checked, expiry included, at every handshake (each stand-in's, each
//! reconnection), but Zenoh 1.10.2's watch of an open link's expiry slowed the lockstep loop
//! fourfold (61 against 242 ticks/s on loopback) and dropped the link within about a second,
//! its 1 s lease running out.

use core::time::Duration;
use std::path::Path;

use wire::remote::link::pairing_problem;
use wire::remote::{LinkEndpoint, TlsFiles};

use zenoh::pubsub::Subscriber;
use zenoh::qos::{CongestionControl, Priority};
use zenoh::sample::{Sample, SampleKind};
use zenoh::{Session, Wait};

use crate::error::BridgeError;

/// A silent link is declared dead after this long (Zenoh's link lease; 4 keep-alives in it).
pub const LEASE: Duration = Duration::from_millis(1000);

/// How one end opens its session.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The remote bridge: listens on the endpoint.
    Listen,
    /// The stand-in: connects to the endpoint, retrying every 100–500 ms for up to this long
    /// (opening the session waits for it), then keeps retrying in the background.
    Connect(Duration),
}

pub(crate) fn zenoh_err(what: &str) -> impl FnOnce(zenoh::Error) -> BridgeError + '_ {
    move |source| BridgeError::Zenoh {
        what: what.to_owned(),
        source,
    }
}

fn set(config: &mut zenoh::Config, key: &str, value: &str) -> Result<(), BridgeError> {
    config
        .insert_json5(key, value)
        .map_err(zenoh_err(&format!("config {key} = {value}")))
}

/// The Zenoh path of a file (a JSON string).
fn path_json(path: &Path) -> Result<String, BridgeError> {
    serde_json::to_string(&path.to_string_lossy()).map_err(BridgeError::Launch)
}

/// Sets the TLS keys of `role` (see the module doc) for `files`, checked first.
fn set_tls(config: &mut zenoh::Config, role: Role, files: &TlsFiles) -> Result<(), BridgeError> {
    crate::tls::check_files(files)?;
    let (cert_key, key_key) = match role {
        Role::Listen => ("listen_certificate", "listen_private_key"),
        Role::Connect(_) => ("connect_certificate", "connect_private_key"),
    };
    let tls = "transport/link/tls";
    set(
        config,
        &format!("{tls}/root_ca_certificate"),
        &path_json(&files.ca)?,
    )?;
    set(
        config,
        &format!("{tls}/{cert_key}"),
        &path_json(&files.cert)?,
    )?;
    set(config, &format!("{tls}/{key_key}"), &path_json(&files.key)?)?;
    set(config, &format!("{tls}/enable_mtls"), "true")?;
    set(config, &format!("{tls}/verify_name_on_connect"), "true")?;
    set(config, &format!("{tls}/close_link_on_expiration"), "false")
}

/// The endpoint parsed, with the TLS files it needs (or refuses).
///
/// # Errors
/// [`BridgeError::Endpoint`].
pub fn endpoint(text: &str, tls: Option<&TlsFiles>) -> Result<LinkEndpoint, BridgeError> {
    let e = LinkEndpoint::parse(text).map_err(|e| BridgeError::Endpoint {
        reason: e.to_string(),
    })?;
    match pairing_problem(&e, tls) {
        Some(reason) => Err(BridgeError::Endpoint { reason }),
        None => Ok(e),
    }
}

/// Opens the session of `role` on `endpoint` (`tls/HOST:PORT` with `tls`, or the plain
/// `tcp/HOST:PORT`, `udp/HOST:PORT` without).
///
/// # Errors
/// [`BridgeError::Endpoint`] for a malformed endpoint or one that does not go with `tls`,
/// [`BridgeError::TlsFile`], [`BridgeError::Zenoh`] for one that cannot be listened on.
pub fn open(role: Role, endpoint: &str, tls: Option<&TlsFiles>) -> Result<Session, BridgeError> {
    self::endpoint(endpoint, tls)?;
    let mut config = zenoh::Config::default();
    if let Some(files) = tls {
        set_tls(&mut config, role, files)?;
    }
    set(&mut config, "mode", "\"peer\"")?;
    set(&mut config, "scouting/multicast/enabled", "false")?;
    set(&mut config, "scouting/gossip/enabled", "false")?;
    set(
        &mut config,
        "transport/link/tx/lease",
        &LEASE.as_millis().to_string(),
    )?;
    let endpoints = serde_json::to_string(&[endpoint]).map_err(BridgeError::Launch)?;
    match role {
        Role::Listen => {
            set(&mut config, "listen/endpoints", &endpoints)?;
            // The stand-ins connect to us; we connect to nobody.
            set(&mut config, "listen/exit_on_failure", "true")?;
        }
        Role::Connect(wait) => {
            set(&mut config, "listen/endpoints", "[]")?;
            set(&mut config, "connect/endpoints", &endpoints)?;
            // Wait for the remote bridge while opening: one that comes up later (or comes
            // back after a loss) is found within half a second of its start.
            set(
                &mut config,
                "connect/timeout_ms",
                &wait.as_millis().max(1).to_string(),
            )?;
            set(&mut config, "connect/exit_on_failure", "false")?;
            set(
                &mut config,
                "connect/retry",
                "{ period_init_ms: 100, period_max_ms: 500, period_increase_factor: 2 }",
            )?;
        }
    }
    zenoh::open(config)
        .wait()
        .map_err(zenoh_err(&format!("open a session on {endpoint}")))
}

/// A publisher for the loop's frames on `key`.
///
/// # Errors
/// [`BridgeError::Zenoh`].
pub fn publisher(
    session: &Session,
    key: String,
) -> Result<zenoh::pubsub::Publisher<'static>, BridgeError> {
    session
        .declare_publisher(key)
        .congestion_control(CongestionControl::Block)
        .priority(Priority::RealTime)
        .express(true)
        .wait()
        .map_err(zenoh_err("declare a publisher"))
}

/// Calls `gone` when the liveliness token `key` goes (its holder ended, or the link to it was
/// silent for [`LEASE`]); the watch lasts as long as the returned subscriber.
///
/// # Errors
/// [`BridgeError::Zenoh`] naming `what`.
pub fn on_token_gone(
    session: &Session,
    key: String,
    what: &str,
    gone: impl Fn() + Send + Sync + 'static,
) -> Result<Subscriber<()>, BridgeError> {
    session
        .liveliness()
        .declare_subscriber(key)
        .callback(move |s: Sample| {
            if s.kind() == SampleKind::Delete {
                gone();
            }
        })
        .wait()
        .map_err(zenoh_err(what))
}
