//! The simulation host's end of a bridged node: to the supervisor it *is* the node (a child
//! process that joins the run as the controller, announces readiness, publishes Command and
//! prints the node's exit report); behind it the real node runs on the remote host.
//!
//! The main thread relays the node's inputs (Tick, Control, Truth, Measurement, Estimate) from
//! the run to the link, polling around each due tick like any node; a second thread relays the
//! node's frames back (Command into the run, readiness to the supervisor, its report lines,
//! its exit). The link's loss (the remote session's liveliness token gone: the remote bridge
//! died, or the network was silent for [`crate::link::LEASE`]) ends this process with
//! [`LOST_EXIT_CODE`], which the supervisor handles as the node's death (restart policy).

mod downlink;
mod uplink;

use core::time::Duration;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

use downlink::Downlink;
use wire::{ExitReason, RunDomain, WIRE_VERSION};
use zenoh::handlers::FifoChannelHandler;
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::sample::Sample;
use zenoh::{Session, Wait};

use crate::error::BridgeError;
use crate::keys::{self, Side};
use crate::link::{self, zenoh_err};
use wire::remote::launch::{LaunchReply, LaunchRequest, Program};
use wire::remote::report::Percentiles;

/// Exit code of a stand-in whose link was lost (the node is then dead to the supervisor).
pub const LOST_EXIT_CODE: i32 = 3;
/// How long the stand-in waits for the remote node's exit after the run's stop order.
const EXIT_WAIT: Duration = Duration::from_secs(3);
/// Longest wait of the relay threads before they look at their stop flags.
const POLL: Duration = Duration::from_millis(20);

/// What the stand-in is to serve.
#[derive(Debug, Clone)]
pub struct StandIn {
    /// The remote bridge's Zenoh endpoint (`tls/HOST:PORT`; `tcp/HOST:PORT` on loopback).
    pub endpoint: String,
    /// The TLS files of a `tls/` endpoint (this end's certificate, and the CA the remote
    /// bridge's must be signed by).
    pub tls: Option<wire::remote::TlsFiles>,
    /// The run on this host.
    pub run: RunDomain,
    /// The node's name in the run (`controller-2`).
    pub node: String,
    /// The node's program and arguments, as the supervisor would run it here.
    pub program: Program,
    /// Its arguments.
    pub args: Vec<String>,
    /// How long to wait for a remote bridge to answer.
    pub wait: Duration,
    /// The node's wake policy here (see `wire::Waiter`).
    pub spin: Duration,
}

/// How a stand-in ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Ended {
    /// The remote node exited with this code.
    Exited(i32),
    /// The link was lost.
    Lost,
    /// This process was told to end (signal) or its parent is gone; the remote node is stopped.
    Left(ExitReason),
}

/// Shared between the two relay threads.
#[derive(Debug, Default)]
struct Shared {
    /// CLOCK_MONOTONIC ns of the last input frame sent up.
    last_up_ns: AtomicU64,
    /// The remote session's token has gone.
    lost: AtomicBool,
    /// The uplink asks the downlink to end.
    stop: AtomicBool,
}

/// Runs the stand-in until the remote node exits, the link is lost, or this process is told to
/// end. Prints the node's report lines (the last one with the bridge's own figures added) on
/// stdout, and returns the exit code this process should end with.
///
/// # Errors
/// [`BridgeError`]: no remote bridge, a refused launch, a failing port or session.
pub fn run(cfg: &StandIn) -> Result<i32, BridgeError> {
    let token = wire::token_from_env()?;
    let link = Link::connect(cfg, token)?;
    // Every port of this end is open before the launch: the node's readiness (forwarded by
    // the downlink) lets the supervisor send tick 0 at once, and a sample published before a
    // subscriber exists would reach it only with the publisher's next sample — never, in
    // lockstep, where the supervisor waits for this tick's command.
    let inputs = uplink::Inputs::open(cfg)?;
    let (run_id, link_name) = (&link.request.run_id, &link.request.link);
    let up = link::publisher(&link.session, keys::up(run_id, link_name))?;
    let (left, collected, launched) = fly(cfg, token, &link, &inputs, &up);
    let (domain, _) = launched?;
    let (down_end, collected) = collected?;
    let ended = match left? {
        Some(reason) => Ended::Left(reason),
        None => down_end,
    };
    print_report(cfg, &domain, &collected, ended == Ended::Lost);
    Ok(exit_code(cfg, &ended))
}

/// This end of the link, before the node is launched: the session, this end's liveliness
/// token, the watch on the remote session's, the subscriber to the node's frames.
struct Link {
    session: Session,
    _alive: LivelinessToken,
    _watch: Subscriber<()>,
    down: Subscriber<FifoChannelHandler<Sample>>,
    shared: Arc<Shared>,
    request: LaunchRequest,
}

impl Link {
    fn connect(cfg: &StandIn, token: u64) -> Result<Self, BridgeError> {
        let run_id = cfg.run.run_id.as_str().to_owned();
        let link_name = wire::remote::launch::link_name(&cfg.node, std::process::id());
        let endpoint = link::endpoint(&cfg.endpoint, cfg.tls.as_ref())?;
        if let Some(files) = &cfg.tls {
            // A refused certificate, either way round, is said here in one line; Zenoh's own
            // session would retry in silence.
            crate::tls::probe(&endpoint, files, &cfg.node, cfg.wait)?;
        }
        let session = link::open(
            link::Role::Connect(cfg.wait),
            &cfg.endpoint,
            cfg.tls.as_ref(),
        )?;
        let alive = session
            .liveliness()
            .declare_token(keys::alive(&run_id, &link_name, Side::Local))
            .wait()
            .map_err(zenoh_err("declare the stand-in's liveliness token"))?;
        await_server(&session, cfg)?;
        let down = session
            .declare_subscriber(keys::down(&run_id, &link_name))
            .wait()
            .map_err(zenoh_err("subscribe to the node's frames"))?;
        let shared = Arc::new(Shared::default());
        let watched = Arc::clone(&shared);
        let watch = link::on_token_gone(
            &session,
            keys::alive(&run_id, &link_name, Side::Remote),
            "watch the remote session",
            move || watched.lost.store(true, Ordering::SeqCst),
        )?;
        let request = LaunchRequest {
            wire_version: WIRE_VERSION,
            run_id,
            node: cfg.node.clone(),
            link: link_name,
            program: cfg.program.clone(),
            args: cfg.args.clone(),
            run_token: token,
            env: forwarded_env(),
        };
        Ok(Self {
            session,
            _alive: alive,
            _watch: watch,
            down,
            shared,
            request,
        })
    }
}

/// What [`fly`] ends with: the uplink's end, the downlink's, the launch's reply.
type Flown = (
    Result<Option<ExitReason>, BridgeError>,
    Result<(Ended, Downlink), BridgeError>,
    Result<(String, u32), BridgeError>,
);

/// Starts the downlink, launches the node once the downlink's ports are open, and relays its
/// inputs until the node exits, the link is lost or this process is told to end.
fn fly(
    cfg: &StandIn,
    token: u64,
    link: &Link,
    inputs: &uplink::Inputs,
    up: &Publisher<'_>,
) -> Flown {
    let shared = &link.shared;
    std::thread::scope(|scope| {
        let (opened, ports_open) = std::sync::mpsc::channel::<bool>();
        let downlink = scope.spawn(|| downlink::downlink(cfg, token, &link.down, shared, opened));
        let launched = match ports_open.recv() {
            Ok(true) => launch(&link.session, &link.request),
            // The downlink failed to open its ports: its error is the one to report.
            _ => Ok((String::new(), 0)),
        };
        let left = match &launched {
            Ok((domain, pid)) if !downlink.is_finished() => {
                eprintln!(
                    "{}: running on the remote host as pid {pid} in its domain {domain}, over {}",
                    cfg.node, cfg.endpoint
                );
                uplink::uplink(inputs, token, up, shared, || downlink.is_finished())
            }
            _ => Ok(Some(ExitReason::Stopped)),
        };
        shared.stop.store(true, Ordering::SeqCst);
        let down_result = downlink.join().unwrap_or_else(|_| {
            Err(BridgeError::Frame {
                reason: "the downlink thread panicked".into(),
            })
        });
        (left, down_result, launched)
    })
}

/// The exit code of this process for how the stand-in ended (and the lost link said).
fn exit_code(cfg: &StandIn, ended: &Ended) -> i32 {
    match ended {
        Ended::Exited(code) => *code,
        Ended::Lost => {
            eprintln!(
                "{}: lost the link to {} (the remote bridge is gone, or the link was silent for {} ms)",
                cfg.node,
                cfg.endpoint,
                link::LEASE.as_millis()
            );
            LOST_EXIT_CODE
        }
        Ended::Left(_) => 0,
    }
}

/// Environment the node gets on the remote host as it would here.
fn forwarded_env() -> Vec<(String, String)> {
    ["HELIRIG_BUMPLESS"]
        .iter()
        .filter_map(|k| Some(((*k).to_owned(), std::env::var(k).ok()?)))
        .collect()
}

/// Waits until a remote bridge's liveliness token is visible on the link.
fn await_server(session: &Session, cfg: &StandIn) -> Result<(), BridgeError> {
    let start = Instant::now();
    while start.elapsed() < cfg.wait {
        let replies = session
            .liveliness()
            .get(keys::SERVERS)
            .timeout(Duration::from_millis(200))
            .wait()
            .map_err(zenoh_err("look for a remote bridge"))?;
        if replies.recv().is_ok() {
            return Ok(());
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    Err(BridgeError::Unreachable {
        endpoint: cfg.endpoint.clone(),
        waited_s: cfg.wait.as_secs_f64(),
    })
}

/// Asks the remote bridge to start the node; returns its domain and pid there.
fn launch(session: &Session, request: &LaunchRequest) -> Result<(String, u32), BridgeError> {
    let replies = session
        .get(keys::LAUNCH)
        .payload(serde_json::to_vec(request)?)
        .timeout(Duration::from_secs(10))
        .wait()
        .map_err(zenoh_err("send the launch request"))?;
    let refused = |reason: String| BridgeError::Refused {
        node: request.node.clone(),
        reason,
    };
    let reply = replies
        .recv()
        .map_err(|_| refused("no reply within 10 s".into()))?;
    let sample = reply
        .result()
        .map_err(|e| refused(format!("{:?}", e.payload())))?;
    match serde_json::from_slice::<LaunchReply>(&sample.payload().to_bytes())? {
        LaunchReply::Started { domain, pid } => Ok((domain, pid)),
        LaunchReply::Refused { reason } => Err(refused(reason)),
    }
}

/// Prints the node's report lines; the last (its JSON report) gains the link's figures under
/// [`wire::remote::report::REPORT_KEY`]. A node lost with its link printed none: the stand-in prints
/// one of its own, with the link's figures and `link_lost`.
fn print_report(cfg: &StandIn, domain: &str, got: &Downlink, link_lost: bool) {
    let report = wire::remote::BridgeReport {
        endpoint: cfg.endpoint.clone(),
        remote_domain: domain.to_owned(),
        link_round_trip_us: Percentiles::of(&got.link_us),
        remote_node_us: Percentiles::of(&got.remote_us),
        rejected_frames: got.rejected,
        link_lost,
    };
    let bridge = serde_json::to_value(&report).unwrap_or_default();
    let own;
    let lines = if got.lines.is_empty() {
        own = vec![serde_json::json!({ "node": cfg.node }).to_string()];
        &own
    } else {
        &got.lines
    };
    let n = lines.len();
    for (i, line) in lines.iter().enumerate() {
        let merged = match serde_json::from_str::<serde_json::Value>(line) {
            Ok(serde_json::Value::Object(mut m)) if i + 1 == n => {
                m.insert(wire::remote::report::REPORT_KEY.into(), bridge.clone());
                serde_json::Value::Object(m).to_string()
            }
            _ => line.clone(),
        };
        println!("{merged}");
    }
}
