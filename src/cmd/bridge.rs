//! `helirig bridge`: a node on another host, through Zenoh. `--remote --listen ENDPOINT` on the
//! node's host; `--connect ENDPOINT … -- PROGRAM ARGS` is the stand-in the supervisor starts on
//! the simulation host in place of the node (`run --remote-controller ENDPOINT`).

use crate::cli::UsageError;
use anyhow::Result;

#[derive(clap::Args)]
pub(crate) struct BridgeArgs {
    /// This is the remote host: serve launch requests and run the nodes they ask for.
    #[arg(long, requires = "listen", conflicts_with = "connect")]
    remote: bool,
    /// The Zenoh endpoint to listen on (with --remote), e.g. tls/0.0.0.0:7447 (with the
    /// --tls-* files); plain tcp/… only on loopback.
    #[arg(long, value_name = "ENDPOINT")]
    listen: Option<String>,
    #[command(flatten)]
    tls: crate::cli::tls::TlsArgs,
    /// Internal (the supervisor's stand-in): the remote bridge's endpoint.
    #[arg(long, value_name = "ENDPOINT", requires_all = ["run", "name"])]
    connect: Option<String>,
    /// Internal: the run on this host.
    #[arg(long, hide = true)]
    run: Option<wire::RunDomain>,
    /// Internal: the node's name in the run.
    #[arg(long, hide = true)]
    name: Option<String>,
    /// Internal: the node's spin before it blocks, µs.
    #[arg(long, hide = true, default_value_t = 0)]
    spin_us: u64,
    /// Internal: the stand-in's real-time scheduling, JSON (`scheduling::Request`).
    #[arg(long, hide = true, value_name = "JSON")]
    realtime: Option<String>,
    /// The remote bridge's SCHED_FIFO priority (its relay and Zenoh threads carry the loop's
    /// samples; the nodes it starts take their own, as asked by the supervisor).
    #[arg(long, value_name = "N", default_value_t = 50, conflicts_with = "no_rt")]
    rt_priority: u8,
    /// Run the remote bridge at normal priority.
    #[arg(long)]
    no_rt: bool,
    /// How long the stand-in waits for a remote bridge to answer, seconds.
    #[arg(long, default_value_t = 10.0, value_name = "S")]
    wait_s: f64,
    /// Internal: the node's program (`@helirig` for this helirig's `node …`) and arguments.
    #[arg(last = true, hide = true)]
    command: Vec<String>,
}

/// The stand-in ended with the remote node's exit code (or the lost link's): the process ends
/// with it, after every destructor of the run ran.
#[derive(Debug, thiserror::Error)]
#[error("the bridged node ended with exit code {0}")]
pub(crate) struct ExitWith(pub(crate) i32);

/// Refuses a remote controller this build cannot serve, a malformed endpoint, or TLS files
/// that do not go with it or cannot serve; a plain endpoint off loopback earns one warning line.
pub(crate) fn check_remote(
    endpoint: Option<&str>,
    tls: Option<&wire::remote::TlsFiles>,
) -> Result<()> {
    let Some(endpoint) = endpoint else {
        if tls.is_some() {
            return Err(UsageError(
                "--tls-ca/--tls-cert/--tls-key: given without a remote controller \
                 (--remote-controller tls/HOST:PORT, or [controller] remote)"
                    .into(),
            )
            .into());
        }
        return Ok(());
    };
    let parsed = wire::remote::LinkEndpoint::parse(endpoint)
        .map_err(|e| UsageError(format!("--remote-controller: {e}")))?;
    if let Some(m) = wire::remote::link::pairing_problem(&parsed, tls) {
        return Err(UsageError(format!(
            "--remote-controller: {m} (--tls-ca, --tls-cert, --tls-key)"
        ))
        .into());
    }
    if let Some((which, m)) = tls.and_then(wire::remote::TlsFiles::problem) {
        return Err(UsageError(format!("{}: {m}", which.flag())).into());
    }
    if !cfg!(feature = "zenoh") {
        return Err(UsageError(
            "a remote controller needs the bridge: build with `cargo build --release --features zenoh`"
                .into(),
        )
        .into());
    }
    if let Some(w) = parsed.plain_warning("--remote-controller") {
        eprintln!("helirig: {w}");
    }
    Ok(())
}

#[cfg(not(feature = "zenoh"))]
pub(crate) fn run(_: &BridgeArgs) -> Result<()> {
    Err(UsageError(
        "this helirig was built without the bridge: `cargo build --release --features zenoh`"
            .into(),
    )
    .into())
}

#[cfg(feature = "zenoh")]
pub(crate) fn run(args: &BridgeArgs) -> Result<()> {
    use core::time::Duration;
    if args.remote {
        let endpoint = args.listen.as_deref().unwrap_or_default();
        let tls = args.tls.files();
        if let Some(m) = scenario::endpoint_problem(endpoint) {
            return Err(UsageError(format!("--listen: {m}")).into());
        }
        let parsed = wire::remote::LinkEndpoint::parse(endpoint)
            .map_err(|e| UsageError(format!("--listen: {e}")))?;
        if let Some(m) = wire::remote::link::pairing_problem(&parsed, tls.as_ref()) {
            return Err(
                UsageError(format!("--listen: {m} (--tls-ca, --tls-cert, --tls-key)")).into(),
            );
        }
        if let Some((which, m)) = tls.as_ref().and_then(wire::remote::TlsFiles::problem) {
            return Err(UsageError(format!("{}: {m}", which.flag())).into());
        }
        let request = scheduling::Request {
            fifo_priority: (!args.no_rt).then_some(args.rt_priority),
            lock_memory: !args.no_rt,
            cpus: None,
            why_not: args.no_rt.then(|| "--no-rt".to_owned()),
        };
        announce(&scheduling::enter_inherited("bridge", &request));
        bridge::server::serve(endpoint, tls.as_ref())?;
        return Ok(());
    }
    let (Some(endpoint), Some(run), Some(name)) = (&args.connect, &args.run, &args.name) else {
        return Err(
            UsageError("either --remote --listen ENDPOINT, or --connect ENDPOINT".into()).into(),
        );
    };
    let Some((program, rest)) = args.command.split_first() else {
        return Err(UsageError("--connect needs the node's command after `--`".into()).into());
    };
    // The stand-in takes the scheduling the supervisor asked for the controller, for itself
    // and the threads it starts (Zenoh's among them).
    let request = match &args.realtime {
        Some(json) => {
            serde_json::from_str(json).map_err(|e| UsageError(format!("--realtime: {e}")))?
        }
        None => scheduling::Request::default(),
    };
    scheduling::enter_inherited("bridge", &request);
    let cfg = bridge::stand_in::StandIn {
        endpoint: endpoint.clone(),
        tls: args.tls.files(),
        run: run.clone(),
        node: name.clone(),
        program: wire::remote::launch::Program::from_arg(program),
        args: rest.to_vec(),
        wait: Duration::from_secs_f64(args.wait_s.max(0.0)),
        spin: Duration::from_micros(args.spin_us),
    };
    match bridge::stand_in::run(&cfg)? {
        0 => Ok(()),
        code => Err(ExitWith(code).into()),
    }
}

/// One line on stderr: the scheduling the remote bridge got.
#[cfg(feature = "zenoh")]
fn announce(g: &scheduling::Granted) {
    let note = g
        .note
        .as_deref()
        .map_or(String::new(), |n| format!(" ({n})"));
    eprintln!(
        "helirig bridge: scheduling {:?} {}, memory locked: {}{note}",
        g.policy, g.priority, g.locked_memory
    );
}
