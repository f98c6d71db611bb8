//! `helirig bridge --remote`: the remote host's bridge. It listens on a Zenoh endpoint, keeps a
//! liveliness token there (the stand-ins wait for it), and starts a [`NodeSession`] for every
//! launch request: the node in an iceoryx2 domain of its own on this host (`<bridge id>-<n>`),
//! so two bridged nodes, or a bridged and a local run, never share services.

use core::time::Duration;

use iceoryx2_bb_posix::signal::SignalHandler;
use wire::{RunDomain, RunId};
use zenoh::query::Query;
use zenoh::{Session, Wait};

use crate::error::BridgeError;
use crate::keys;
use crate::link::{self, zenoh_err};
use crate::session::NodeSession;
use wire::remote::TlsFiles;
use wire::remote::launch::{LaunchReply, LaunchRequest};

/// How often the bridge looks at its signals and its sessions while no request comes.
const POLL: Duration = Duration::from_millis(100);

/// Serves launch requests on `endpoint` until SIGINT or SIGTERM; then stops its nodes. On a
/// `tls/` endpoint only peers presenting a certificate signed by `tls`'s CA get through, and
/// each refused one is a line on stderr; a plain endpoint off loopback earns one warning line.
///
/// # Errors
/// [`BridgeError`] if the endpoint cannot be listened on or a declaration fails.
pub fn serve(endpoint: &str, tls: Option<&TlsFiles>) -> Result<(), BridgeError> {
    let parsed = link::endpoint(endpoint, tls)?;
    if let Some(w) = parsed.plain_warning("--listen") {
        eprintln!("helirig bridge: {w}");
    }
    if tls.is_some() {
        crate::refusals::install(endpoint);
    }
    let session = link::open(link::Role::Listen, endpoint, tls)?;
    let id = RunId::generate();
    let _alive = session
        .liveliness()
        .declare_token(keys::server(id.as_str()))
        .wait()
        .map_err(zenoh_err("declare the bridge's liveliness token"))?;
    let queryable = session
        .declare_queryable(keys::LAUNCH)
        .wait()
        .map_err(zenoh_err("declare the launch queryable"))?;
    let admits = match tls {
        Some(files) => format!(
            "TLS: peers need a certificate signed by {}",
            files.ca.display()
        ),
        None => "plain: every peer that reaches it is served".to_owned(),
    };
    eprintln!("helirig bridge: remote bridge {id} listening on {endpoint} ({admits})");
    let mut sessions: Vec<NodeSession> = Vec::new();
    let mut launched = 0u64;
    while !SignalHandler::termination_requested() {
        end_finished(&mut sessions);
        let query = match queryable.recv_timeout(POLL) {
            Ok(Some(q)) => q,
            Ok(None) => continue,
            Err(e) => {
                eprintln!("helirig bridge: the launch queryable closed: {e}");
                break;
            }
        };
        launched += 1;
        let domain = format!("{id}-{launched}");
        let reply = match start(&session, &query, &domain) {
            Ok(s) => {
                eprintln!(
                    "helirig bridge: started {} as pid {} in domain {}",
                    s.node, s.pid, s.domain.run_id
                );
                let r = LaunchReply::Started {
                    domain: domain.clone(),
                    pid: s.pid,
                };
                sessions.push(s);
                r
            }
            Err(e) => {
                eprintln!("helirig bridge: launch refused: {e}");
                LaunchReply::Refused {
                    reason: e.to_string(),
                }
            }
        };
        let payload = serde_json::to_vec(&reply)?;
        if let Err(e) = query.reply(query.key_expr().clone(), payload).wait() {
            eprintln!("helirig bridge: could not answer a launch request: {e}");
        }
    }
    eprintln!("helirig bridge: stopping {} node(s)", sessions.len());
    for s in sessions {
        let domain = s.domain.clone();
        s.stop();
        close(&domain);
    }
    Ok(())
}

/// Reports and drops the sessions whose node has exited.
fn end_finished(sessions: &mut Vec<NodeSession>) {
    let (done, running): (Vec<_>, Vec<_>) = sessions.drain(..).partition(NodeSession::finished);
    *sessions = running;
    for s in done {
        eprintln!("helirig bridge: {} (pid {}) ended", s.node, s.pid);
        close(&s.domain);
    }
}

fn start(session: &Session, query: &Query, domain: &str) -> Result<NodeSession, BridgeError> {
    let bytes = query.payload().map(|p| p.to_bytes()).unwrap_or_default();
    let request = LaunchRequest::decode(&bytes)?;
    let domain = RunDomain::new(RunId::new(domain)?);
    NodeSession::start(session, request, domain)
}

/// Removes what a finished session's domain left in iceoryx2 (its management segment; the
/// nodes of a session that ended normally are gone already).
fn close(domain: &RunDomain) {
    if let Err(e) = domain.close_domain() {
        eprintln!("helirig bridge: closing domain {}: {e}", domain.run_id);
    }
}
