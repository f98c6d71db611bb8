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

use core::time::Duration;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::Instant;

use wire::ports::{self, NODE_SUBSCRIBER_BUFFER, SampleSubscriber, WireSample};
use wire::{
    Command, Control, Endpoint, Estimate, ExitReason, Measurement, Role, RunDomain, ServiceNames,
    Tick, TickSchedule, Topic, Truth, WIRE_VERSION,
};
use zenoh::handlers::FifoChannelHandler;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::sample::{Sample, SampleKind};
use zenoh::{Session, Wait};

use crate::error::BridgeError;
use crate::frame::{self, Frame};
use crate::histogram::Histogram;
use crate::keys::{self, Side};
use crate::launch::{LaunchReply, LaunchRequest, Program};
use crate::link::{self, zenoh_err};

/// Exit code of a stand-in whose link was lost (the node is then dead to the supervisor).
pub const LOST_EXIT_CODE: i32 = 3;
/// How long the stand-in waits for the remote node's exit after the run's stop order.
const EXIT_WAIT: Duration = Duration::from_secs(3);
/// Longest wait of the relay threads before they look at their stop flags.
const POLL: Duration = Duration::from_millis(20);

/// What the stand-in is to serve.
#[derive(Debug, Clone)]
pub struct StandIn {
    /// The remote bridge's Zenoh endpoint (`tcp/HOST:PORT`).
    pub endpoint: String,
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

/// What the downlink collected.
#[derive(Debug, Default)]
struct Downlink {
    lines: Vec<String>,
    link_us: Histogram,
    remote_us: Histogram,
    rejected: u64,
}

/// Runs the stand-in until the remote node exits, the link is lost, or this process is told to
/// end. Prints the node's report lines (the last one with the bridge's own figures added) on
/// stdout, and returns the exit code this process should end with.
///
/// # Errors
/// [`BridgeError`]: no remote bridge, a refused launch, a failing port or session.
pub fn run(cfg: &StandIn) -> Result<i32, BridgeError> {
    let token = wire::token_from_env()?;
    let run_id = cfg.run.run_id.as_str().to_owned();
    let link_name = crate::launch::link_name(&cfg.node, std::process::id());
    let session = link::open(link::Role::Connect(cfg.wait), &cfg.endpoint)?;
    let _alive = session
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
    let _watch = session
        .liveliness()
        .declare_subscriber(keys::alive(&run_id, &link_name, Side::Remote))
        .callback(move |s: Sample| {
            if s.kind() == SampleKind::Delete {
                watched.lost.store(true, Ordering::SeqCst);
            }
        })
        .wait()
        .map_err(zenoh_err("watch the remote session"))?;
    let request = LaunchRequest {
        wire_version: WIRE_VERSION,
        run_id: run_id.clone(),
        node: cfg.node.clone(),
        link: link_name.clone(),
        program: cfg.program.clone(),
        args: cfg.args.clone(),
        run_token: token,
        env: forwarded_env(),
    };
    // Every port of this end is open before the launch: the node's readiness (forwarded by
    // the downlink) lets the supervisor send tick 0 at once, and a sample published before a
    // subscriber exists would reach it only with the publisher's next sample — never, in
    // lockstep, where the supervisor waits for this tick's command.
    let inputs = Inputs::open(cfg)?;
    let up = link::publisher(&session, keys::up(&run_id, &link_name))?;
    let (ended, collected, domain) = std::thread::scope(|scope| {
        let (opened, ports_open) = std::sync::mpsc::channel::<bool>();
        let downlink = scope.spawn(|| downlink(cfg, token, &down, &shared, opened));
        let launched = match ports_open.recv() {
            Ok(true) => launch(&session, &request),
            // The downlink failed to open its ports: its error is the one to report.
            _ => Ok((String::new(), 0)),
        };
        let left = match &launched {
            Ok((domain, pid)) if !downlink.is_finished() => {
                eprintln!(
                    "{}: running on the remote host as pid {pid} in its domain {domain}, over {}",
                    cfg.node, cfg.endpoint
                );
                uplink(&inputs, token, &up, &shared, || downlink.is_finished())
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
    });
    let (domain, _) = domain?;
    let (down_end, collected) = collected?;
    let ended = match ended? {
        Some(reason) => Ended::Left(reason),
        None => down_end,
    };
    print_report(cfg, &domain, &collected, ended == Ended::Lost);
    Ok(match ended {
        Ended::Exited(code) => code,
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
    })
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

/// Sends one subscriber's queued samples up (only those of this run); true if any.
fn forward<T: WireSample>(
    sub: &SampleSubscriber<T>,
    token: u64,
    up: &Publisher<'_>,
    buf: &mut Vec<u8>,
    shared: &Shared,
    mut seen: impl FnMut(&T),
) -> Result<bool, BridgeError> {
    let mut any = false;
    while let Some(s) = ports::receive_next(sub)? {
        if s.header().run_token != token {
            continue;
        }
        seen(&s);
        frame::encode_sample(&s, 0, buf);
        up.put(buf.clone())
            .wait()
            .map_err(zenoh_err("send a sample up"))?;
        shared
            .last_up_ns
            .store(wire::mono_now_ns(), Ordering::SeqCst);
        any = true;
    }
    Ok(any)
}

/// The stand-in's ports in the run as the node: its endpoint and a subscriber per input.
struct Inputs {
    ep: Endpoint,
    ticks: SampleSubscriber<Tick>,
    controls: SampleSubscriber<Control>,
    truths: SampleSubscriber<Truth>,
    measurements: SampleSubscriber<Measurement>,
    estimates: SampleSubscriber<Estimate>,
}

impl Inputs {
    fn open(cfg: &StandIn) -> Result<Self, BridgeError> {
        let ep = Endpoint::open(&cfg.run, Role::Controller, &cfg.node, cfg.spin)?;
        Ok(Self {
            ticks: ep.subscriber(NODE_SUBSCRIBER_BUFFER)?,
            controls: ep.subscriber(NODE_SUBSCRIBER_BUFFER)?,
            truths: ep.subscriber(NODE_SUBSCRIBER_BUFFER)?,
            measurements: ep.subscriber(NODE_SUBSCRIBER_BUFFER)?,
            estimates: ep.subscriber(NODE_SUBSCRIBER_BUFFER)?,
            ep,
        })
    }
}

/// The node's inputs, from the run to the link, until the downlink ends or this process is
/// told to end (returned).
fn uplink(
    inputs: &Inputs,
    token: u64,
    up: &Publisher<'_>,
    shared: &Shared,
    down_finished: impl Fn() -> bool,
) -> Result<Option<ExitReason>, BridgeError> {
    let mut schedule = TickSchedule::default();
    let mut stop_sent: Option<Instant> = None;
    // The tick whose inputs are still coming: a tick's Estimate is its last input (the
    // estimator runs every tick, whatever the controller measures), so until it is sent up the
    // stand-in keeps polling from the tick's due time; only then does it sleep until shortly
    // before the next tick (as any node, `wire::anticipate`).
    let mut pending: Option<u64> = None;
    let mut buf = Vec::with_capacity(1024);
    let i = inputs;
    loop {
        if down_finished() {
            return Ok(None);
        }
        if stop_sent.is_some_and(|t| t.elapsed() > EXIT_WAIT) {
            // The stop order went up but the node never said it exited: leave.
            return Ok(Some(ExitReason::Stopped));
        }
        let due = if pending.is_some() {
            schedule.last_due_ns()
        } else {
            schedule.next_due_ns()
        };
        i.ep.wait_expecting(wire::task::POLL_TIMEOUT, due, || {
            let mut any = forward(&i.ticks, token, up, &mut buf, shared, |t: &Tick| {
                schedule.observe(t);
                pending = Some(t.header.tick);
                if t.is_stop() {
                    stop_sent.get_or_insert_with(Instant::now);
                }
            })?;
            any |= forward(&i.controls, token, up, &mut buf, shared, |_| {})?;
            any |= forward(&i.truths, token, up, &mut buf, shared, |_| {})?;
            any |= forward(&i.measurements, token, up, &mut buf, shared, |_| {})?;
            any |= forward(&i.estimates, token, up, &mut buf, shared, |e: &Estimate| {
                if pending.is_some_and(|k| e.header.tick >= k) {
                    pending = None;
                }
            })?;
            Ok::<bool, BridgeError>(any && pending.is_none())
        })?;
        if let Some(reason) = i.ep.exit_reason() {
            return Ok(Some(reason));
        }
    }
}

/// The node's frames, from the link to the run, until its exit, the link's loss or the
/// uplink's stop.
fn downlink(
    cfg: &StandIn,
    token: u64,
    down: &Subscriber<FifoChannelHandler<Sample>>,
    shared: &Shared,
    opened: std::sync::mpsc::Sender<bool>,
) -> Result<(Ended, Downlink), BridgeError> {
    let ports = (|| -> Result<_, BridgeError> {
        let node = ports::create_node(&cfg.run, &cfg.node)?;
        let names = ServiceNames::new(&cfg.run.run_id);
        let commands = ports::publisher(&ports::open_pubsub::<Command>(&node, &names)?)?;
        let plant = ports::notifier(&ports::open_wake_event(&node, &names, Role::Plant)?)?;
        let supervisor =
            ports::notifier(&ports::open_wake_event(&node, &names, Role::Supervisor)?)?;
        Ok((node, names, commands, plant, supervisor))
    })();
    let _ = opened.send(ports.is_ok());
    let (_node, names, commands, wake_plant, wake_supervisor) = ports?;
    let mut got = Downlink::default();
    loop {
        if shared.stop.load(Ordering::SeqCst) {
            return Ok((Ended::Exited(0), got));
        }
        // A lost link: whatever came before the loss is still taken in (the node's exit frame
        // precedes its session's end on the wire).
        let lost = shared.lost.load(Ordering::SeqCst);
        let received = if lost {
            down.try_recv()
        } else {
            down.recv_timeout(POLL)
        };
        let sample = match received {
            Ok(Some(s)) => s,
            Ok(None) if lost => return Ok((Ended::Lost, got)),
            Ok(None) => continue,
            Err(_) => return Ok((Ended::Lost, got)),
        };
        let bytes = sample.payload().to_bytes();
        match frame::decode(&bytes) {
            Ok(Frame::Sample {
                topic: Topic::Command,
                bytes,
                relay_ns,
            }) => match frame::decode_sample::<Command>(bytes, token) {
                Ok(mut c) => {
                    let now = wire::mono_now_ns();
                    // On this host's clock: when the command entered this run.
                    c.header.sent_mono_ns = now;
                    ports::send(&commands, c)?;
                    ports::notify(&wake_plant, Topic::Command)?;
                    let round_trip = now.saturating_sub(shared.last_up_ns.load(Ordering::SeqCst));
                    got.link_us
                        .push(round_trip.saturating_sub(relay_ns) as f64 / 1e3);
                    got.remote_us.push(relay_ns as f64 / 1e3);
                }
                Err(_) => got.rejected += 1,
            },
            Ok(Frame::Ready) => wake_supervisor
                .notify_with_custom_event_id(Role::Controller.ready_event_id())
                .map(|_| ())
                .map_err(|e| wire::WireError::Service {
                    service: names.wake(Role::Supervisor),
                    what: "notify".into(),
                    reason: format!("{e:?}"),
                })?,
            Ok(Frame::Line(line)) => got.lines.push(line.to_owned()),
            Ok(Frame::Exit(code)) => return Ok((Ended::Exited(code), got)),
            Ok(Frame::Sample { .. }) | Err(_) => got.rejected += 1,
        }
    }
}

/// Prints the node's report lines; the last (its JSON report) gains the link's figures under
/// [`crate::report::REPORT_KEY`]. A node lost with its link printed none: the stand-in prints
/// one of its own, with the link's figures and `link_lost`.
fn print_report(cfg: &StandIn, domain: &str, got: &Downlink, link_lost: bool) {
    let report = crate::BridgeReport {
        endpoint: cfg.endpoint.clone(),
        remote_domain: domain.to_owned(),
        link_round_trip_us: got.link_us.percentiles(),
        remote_node_us: got.remote_us.percentiles(),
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
                m.insert(crate::report::REPORT_KEY.into(), bridge.clone());
                serde_json::Value::Object(m).to_string()
            }
            _ => line.clone(),
        };
        println!("{merged}");
    }
}
