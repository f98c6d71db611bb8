//! The remote host's side of one bridged node: the node's own iceoryx2 domain on this host,
//! the node's process in it, and three threads — inbound (the link's input frames published
//! into the domain, each with the wake event its publisher would have sent, ticks restamped on
//! this host's clock so the node's tick schedule holds), outbound (the node's Command and its
//! readiness onto the link), and the process watcher (its stdout lines and its exit onto the
//! link). The session ends with the node; the stand-in's loss stops the node.

use core::time::Duration;
use std::io::BufRead;
use std::process::{Child, Stdio};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU32, AtomicU64, Ordering};
use std::sync::mpsc::Sender;
use std::thread::JoinHandle;

use wire::ports::{self, NODE_SUBSCRIBER_BUFFER, SamplePublisher, WireSample};
use wire::{
    Command, Control, Estimate, Measurement, Role, RunDomain, ServiceNames, TOKEN_ENV, Tick, Topic,
    Truth, Waiter,
};
use zenoh::handlers::FifoChannelHandler;
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::sample::{Sample, SampleKind};
use zenoh::{Session, Wait};

use crate::error::BridgeError;
use crate::frame::{self, Frame};
use crate::keys::{self, Side};
use crate::launch::{LaunchRequest, Program};
use crate::link::{self, zenoh_err};

/// Longest wait of a session thread before it looks at its stop flag.
const POLL: Duration = Duration::from_millis(20);
/// How long the relay threads may take to open their ports.
const PORTS_TIMEOUT: Duration = Duration::from_secs(5);
/// How long a node told to stop (its stand-in gone) has before it is killed.
const STOP_GRACE: Duration = Duration::from_secs(3);

/// Flags shared by a session's threads.
#[derive(Debug, Default)]
struct Flags {
    /// The session is over (the node exited): the threads end.
    stop: AtomicBool,
    /// The stand-in's liveliness token is gone.
    local_gone: AtomicBool,
    /// CLOCK_MONOTONIC ns at which the last input frame arrived.
    last_in_ns: AtomicU64,
}

/// One bridged node on this host.
pub(crate) struct NodeSession {
    /// The node's name in the run.
    pub node: String,
    /// This host's domain of the node.
    pub domain: RunDomain,
    /// The node's pid.
    pub pid: u32,
    flags: Arc<Flags>,
    threads: Vec<JoinHandle<()>>,
    _alive: LivelinessToken,
    _watch: Subscriber<()>,
}

impl NodeSession {
    /// Starts `request`'s node in `domain` (`helirig`: this executable).
    ///
    /// # Errors
    /// [`BridgeError`] if a port, a Zenoh declaration or the process cannot be made.
    pub fn start(
        session: &Session,
        request: LaunchRequest,
        domain: RunDomain,
    ) -> Result<Self, BridgeError> {
        let (run_id, link_name) = (request.run_id.as_str(), request.link.as_str());
        let flags = Arc::new(Flags::default());
        let watched = Arc::clone(&flags);
        let watch = session
            .liveliness()
            .declare_subscriber(keys::alive(run_id, link_name, Side::Local))
            .callback(move |s: Sample| {
                if s.kind() == SampleKind::Delete {
                    watched.local_gone.store(true, Ordering::SeqCst);
                }
            })
            .wait()
            .map_err(zenoh_err("watch the stand-in"))?;
        // Declared before the node starts, so that no input frame meets a missing subscriber.
        let up = session
            .declare_subscriber(keys::up(run_id, link_name))
            .wait()
            .map_err(zenoh_err("subscribe to the node's inputs"))?;
        let down = || link::publisher(session, keys::down(run_id, link_name));
        let (down_out, down_proc) = (down()?, down()?);
        // The relay threads open their ports first, the node starts after: its readiness
        // event (sent once, as soon as its ports are open) must find the outbound listener.
        let token = request.run_token;
        let pid = Arc::new(AtomicU32::new(0));
        let (opened, ports_open) = std::sync::mpsc::channel::<Result<(), String>>();
        let mut threads = Vec::new();
        let named = |what: &str| format!("{}-{what}", request.node);
        let (f, d, o) = (Arc::clone(&flags), domain.clone(), opened.clone());
        threads.push(thread(named("in"), move || inbound(&d, token, &up, &f, &o)));
        let (f, d, n, p) = (
            Arc::clone(&flags),
            domain.clone(),
            request.node.clone(),
            Arc::clone(&pid),
        );
        threads.push(thread(named("out"), move || {
            outbound(&d, &n, token, &down_out, &f, &p, &opened)
        }));
        for _ in 0..2 {
            let failed = |why: String| {
                flags.stop.store(true, Ordering::SeqCst);
                BridgeError::Refused {
                    node: request.node.clone(),
                    reason: why,
                }
            };
            match ports_open.recv_timeout(PORTS_TIMEOUT) {
                Ok(Ok(())) => {}
                Ok(Err(why)) => return Err(failed(why)),
                Err(_) => return Err(failed("the relay threads did not open their ports".into())),
            }
        }
        let child = match spawn(&request, &domain) {
            Ok(c) => c,
            Err(e) => {
                flags.stop.store(true, Ordering::SeqCst);
                return Err(e);
            }
        };
        pid.store(child.id(), Ordering::SeqCst);
        let f = Arc::clone(&flags);
        threads.push(thread(named("proc"), move || {
            watch_process(child, &down_proc, &f)
        }));
        let alive = session
            .liveliness()
            .declare_token(keys::alive(run_id, link_name, Side::Remote))
            .wait()
            .map_err(zenoh_err("declare the session's liveliness token"))?;
        Ok(Self {
            node: request.node,
            domain,
            pid: pid.load(Ordering::SeqCst),
            flags,
            threads,
            _alive: alive,
            _watch: watch,
        })
    }

    /// True once the node has exited and the session's threads are done.
    pub fn finished(&self) -> bool {
        self.threads.iter().all(JoinHandle::is_finished)
    }

    /// Stops the node (as if its stand-in were gone) and waits for the session to end.
    pub fn stop(self) {
        self.flags.local_gone.store(true, Ordering::SeqCst);
        for t in self.threads {
            let _ = t.join();
        }
    }
}

fn thread(
    name: String,
    body: impl FnOnce() -> Result<(), BridgeError> + Send + 'static,
) -> JoinHandle<()> {
    let label = name.clone();
    let spawned = std::thread::Builder::new()
        .name(name.clone())
        .spawn(move || {
            if let Err(e) = body() {
                eprintln!("helirig bridge: {label}: {e}");
            }
        });
    match spawned {
        Ok(h) => h,
        // Out of threads: the session is unusable; a finished placeholder ends it at once.
        Err(e) => {
            eprintln!("helirig bridge: {name}: cannot start a thread: {e}");
            std::thread::spawn(|| {})
        }
    }
}

fn spawn(request: &LaunchRequest, domain: &RunDomain) -> Result<Child, BridgeError> {
    let proc_err = |source: std::io::Error| BridgeError::Process {
        node: request.node.clone(),
        source,
    };
    let program = match &request.program {
        Program::Helirig => std::env::current_exe().map_err(proc_err)?,
        Program::Path(p) => p.into(),
    };
    let args = crate::launch::rewrite_run(&request.args, &domain.to_arg()).ok_or_else(|| {
        BridgeError::Refused {
            node: request.node.clone(),
            reason: "its arguments have no `--run <ID>`".into(),
        }
    })?;
    std::process::Command::new(program)
        .args(args)
        .env(TOKEN_ENV, request.run_token.to_string())
        .envs(request.env.iter().map(|(k, v)| (k, v)))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .map_err(proc_err)
}

/// Publishes one input frame's sample into the domain; false if refused.
fn publish<T: WireSample>(
    publisher: &SamplePublisher<T>,
    bytes: &[u8],
    token: u64,
) -> Result<bool, BridgeError> {
    let Ok(mut sample) = frame::decode_sample::<T>(bytes, token) else {
        return Ok(false);
    };
    if T::TOPIC == Topic::Tick && sample.header().sent_mono_ns != 0 {
        // The node's tick schedule is read off the send times: put them on this host's clock
        // (when the tick arrived here), so the schedule is that of the ticks as they arrive.
        sample.header_mut().sent_mono_ns = wire::mono_now_ns();
    }
    ports::send(publisher, sample)?;
    Ok(true)
}

/// The inbound thread's ports: a publisher per input topic and the node's wake event.
struct InboundPorts {
    _node: iceoryx2::node::Node<wire::Transport>,
    ticks: SamplePublisher<Tick>,
    controls: SamplePublisher<Control>,
    truths: SamplePublisher<Truth>,
    measurements: SamplePublisher<Measurement>,
    estimates: SamplePublisher<Estimate>,
    wake: wire::ports::WakeNotifier,
}

impl InboundPorts {
    fn open(domain: &RunDomain) -> Result<Self, BridgeError> {
        let node = ports::create_node(domain, "bridge-in")?;
        let names = ServiceNames::new(&domain.run_id);
        let wake = ports::notifier(&ports::open_wake_event(&node, &names, Role::Controller)?)?;
        Ok(Self {
            ticks: ports::publisher(&ports::open_pubsub(&node, &names)?)?,
            controls: ports::publisher(&ports::open_pubsub(&node, &names)?)?,
            truths: ports::publisher(&ports::open_pubsub(&node, &names)?)?,
            measurements: ports::publisher(&ports::open_pubsub(&node, &names)?)?,
            estimates: ports::publisher(&ports::open_pubsub(&node, &names)?)?,
            wake,
            _node: node,
        })
    }
}

/// The link's input frames into the domain.
fn inbound(
    domain: &RunDomain,
    token: u64,
    up: &Subscriber<FifoChannelHandler<Sample>>,
    flags: &Flags,
    opened: &Sender<Result<(), String>>,
) -> Result<(), BridgeError> {
    let ports = InboundPorts::open(domain);
    let _ = opened.send(ports.as_ref().map(|_| ()).map_err(ToString::to_string));
    let p = ports?;
    while !flags.stop.load(Ordering::SeqCst) {
        let Ok(Some(sample)) = up.recv_timeout(POLL) else {
            continue;
        };
        flags
            .last_in_ns
            .store(wire::mono_now_ns(), Ordering::SeqCst);
        let bytes = sample.payload().to_bytes();
        let Ok(Frame::Sample { topic, bytes, .. }) = frame::decode(&bytes) else {
            continue;
        };
        let published = match topic {
            Topic::Tick => publish(&p.ticks, bytes, token)?,
            Topic::Control => publish(&p.controls, bytes, token)?,
            Topic::Truth => publish(&p.truths, bytes, token)?,
            Topic::Measurement => publish(&p.measurements, bytes, token)?,
            Topic::Estimate => publish(&p.estimates, bytes, token)?,
            Topic::Command => false,
        };
        if published {
            ports::notify(&p.wake, topic)?;
        }
    }
    Ok(())
}

/// The outbound thread's ports: the Command subscriber, the plant's wake event (a command's
/// notification) and the supervisor's (the node's readiness).
struct OutboundPorts {
    _node: iceoryx2::node::Node<wire::Transport>,
    commands: wire::ports::SampleSubscriber<Command>,
    plant: Waiter,
    supervisor: iceoryx2::port::listener::Listener<wire::Transport>,
}

impl OutboundPorts {
    fn open(domain: &RunDomain) -> Result<Self, BridgeError> {
        let node = ports::create_node(domain, "bridge-out")?;
        let names = ServiceNames::new(&domain.run_id);
        let commands = ports::subscriber(
            &ports::open_pubsub::<Command>(&node, &names)?,
            NODE_SUBSCRIBER_BUFFER,
        )?;
        let plant = Waiter::new(
            ports::listener(&ports::open_wake_event(&node, &names, Role::Plant)?)?,
            Duration::ZERO,
        );
        let supervisor =
            ports::listener(&ports::open_wake_event(&node, &names, Role::Supervisor)?)?;
        Ok(Self {
            _node: node,
            commands,
            plant,
            supervisor,
        })
    }
}

/// The node's Command and readiness onto the link; stops the node when the stand-in is gone.
fn outbound(
    domain: &RunDomain,
    node_name: &str,
    token: u64,
    down: &Publisher<'_>,
    flags: &Flags,
    pid: &AtomicU32,
    opened: &Sender<Result<(), String>>,
) -> Result<(), BridgeError> {
    let ports = OutboundPorts::open(domain);
    let _ = opened.send(ports.as_ref().map(|_| ()).map_err(ToString::to_string));
    let OutboundPorts {
        commands,
        plant,
        supervisor,
        ..
    } = ports?;
    let mut buf = Vec::with_capacity(512);
    let (mut ready_sent, mut told_to_stop) = (false, None::<std::time::Instant>);
    while !flags.stop.load(Ordering::SeqCst) {
        plant.wait(POLL, || {
            let mut any = false;
            while let Some(c) = ports::receive_next(&commands)? {
                if c.header.run_token != token {
                    continue;
                }
                let since = flags.last_in_ns.load(Ordering::SeqCst);
                let relay_ns = wire::mono_now_ns().saturating_sub(since);
                frame::encode_sample(&c, relay_ns, &mut buf);
                down.put(buf.clone())
                    .wait()
                    .map_err(zenoh_err("send a command down"))?;
                any = true;
            }
            Ok::<bool, BridgeError>(any)
        })?;
        if !ready_sent {
            let mut ready = false;
            let _ = supervisor.try_wait(|a| ready |= a.id == Role::Controller.ready_event_id());
            if ready {
                frame::encode(&Frame::Ready, &mut buf);
                down.put(buf.clone())
                    .wait()
                    .map_err(zenoh_err("send the node's readiness"))?;
                ready_sent = true;
            }
        }
        if flags.local_gone.load(Ordering::SeqCst) {
            stop_node(node_name, pid.load(Ordering::SeqCst), &mut told_to_stop);
        }
    }
    Ok(())
}

/// SIGTERM to the node once its stand-in is gone, SIGKILL if it is still there after
/// [`STOP_GRACE`].
fn stop_node(node_name: &str, pid: u32, told: &mut Option<std::time::Instant>) {
    // 0: the node was never started.
    let Some(pid) = rustix::process::Pid::from_raw(pid as i32) else {
        return;
    };
    match told {
        None => {
            eprintln!("helirig bridge: {node_name}: its stand-in is gone; stopping it");
            let _ = rustix::process::kill_process(pid, rustix::process::Signal::TERM);
            *told = Some(std::time::Instant::now());
        }
        Some(t) if t.elapsed() > STOP_GRACE => {
            let _ = rustix::process::kill_process(pid, rustix::process::Signal::KILL);
        }
        Some(_) => {}
    }
}

/// The node's stdout lines and its exit onto the link; ends the session.
fn watch_process(mut child: Child, down: &Publisher<'_>, flags: &Flags) -> Result<(), BridgeError> {
    let mut buf = Vec::with_capacity(512);
    if let Some(out) = child.stdout.take() {
        for line in std::io::BufReader::new(out).lines() {
            let Ok(line) = line else { break };
            frame::encode(&Frame::Line(&line), &mut buf);
            // A line that cannot be sent (the link is down) is lost with the link; the node's
            // exit must still be waited for.
            let _ = down.put(buf.clone()).wait();
        }
    }
    let code = child.wait().ok().and_then(|s| s.code()).unwrap_or(-1);
    frame::encode(&Frame::Exit(code), &mut buf);
    let sent = down.put(buf.clone()).wait();
    flags.stop.store(true, Ordering::SeqCst);
    sent.map_err(zenoh_err("send the node's exit"))
}
