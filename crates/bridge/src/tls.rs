//! TLS on the bridge's link, beside what Zenoh does with it: the files are checked before Zenoh
//! reads them, and the stand-in shakes hands with the remote bridge once itself before it opens
//! its Zenoh session ([`probe`]), so that a refused certificate — either way round — is one
//! line naming who refused whom, instead of a session that retries in silence until its wait
//! runs out. The probe trusts the given CA alone (Zenoh's TLS client also trusts the public web
//! roots), so a remote bridge whose certificate that CA did not sign is refused here first.
//!
//! In TLS 1.3 the client's handshake is complete before the server has judged the client's
//! certificate: the probe then waits for the server's first record. A refusal is an alert; an
//! acceptance is the session tickets a rustls server sends as soon as it has accepted.

use core::time::Duration;
use std::io::ErrorKind;
use std::net::TcpStream;
use std::sync::Arc;
use std::time::Instant;

use rustls::pki_types::pem::PemObject;
use rustls::pki_types::{CertificateDer, PrivateKeyDer, ServerName};
use rustls::{AlertDescription, CertificateError, ClientConfig, ClientConnection, RootCertStore};
use wire::remote::{LinkEndpoint, TlsFile, TlsFiles};

use crate::error::BridgeError;

/// How long the probe waits for the remote bridge's verdict once its handshake is done.
const VERDICT_WAIT: Duration = Duration::from_secs(2);
/// How often the probe retries a connection the remote host refused (no bridge there yet).
const CONNECT_RETRY: Duration = Duration::from_millis(100);

/// Checks the three files (present, of their kind, a key closed to others) before Zenoh reads
/// them.
///
/// # Errors
/// [`BridgeError::TlsFile`] naming the flag and the file.
pub fn check_files(files: &TlsFiles) -> Result<(), BridgeError> {
    match files.problem() {
        Some((which, reason)) => Err(BridgeError::TlsFile {
            flag: which.flag(),
            reason,
        }),
        None => Ok(()),
    }
}

fn file_err(which: TlsFile, files: &TlsFiles) -> impl Fn(String) -> BridgeError + '_ {
    move |why| BridgeError::TlsFile {
        flag: which.flag(),
        reason: format!("{}: {why}", files.path(which).display()),
    }
}

/// A TLS 1.3 client configuration that trusts `files.ca` alone and presents `files.cert`.
///
/// # Errors
/// [`BridgeError::TlsFile`] for a file that does not parse or a key that does not fit.
pub fn client_config(files: &TlsFiles) -> Result<ClientConfig, BridgeError> {
    let mut roots = RootCertStore::empty();
    let ca = CertificateDer::pem_file_iter(&files.ca)
        .map_err(|e| file_err(TlsFile::Ca, files)(e.to_string()))?;
    for cert in ca {
        let cert = cert.map_err(|e| file_err(TlsFile::Ca, files)(e.to_string()))?;
        roots
            .add(cert)
            .map_err(|e| file_err(TlsFile::Ca, files)(e.to_string()))?;
    }
    let chain = CertificateDer::pem_file_iter(&files.cert)
        .and_then(|certs| certs.collect::<Result<Vec<_>, _>>())
        .map_err(|e| file_err(TlsFile::Cert, files)(e.to_string()))?;
    let key = PrivateKeyDer::from_pem_file(&files.key)
        .map_err(|e| file_err(TlsFile::Key, files)(e.to_string()))?;
    // The provider Zenoh's TLS link installs (ring), so the probe offers what the link will;
    // rustls 0.23.48 deprecates it for lacking post-quantum key exchange, which Zenoh's link
    // lacks as well.
    #[allow(deprecated)]
    let provider = Arc::new(rustls::crypto::ring::default_provider());
    ClientConfig::builder_with_provider(provider)
        .with_protocol_versions(&[&rustls::version::TLS13])
        .map_err(|e| file_err(TlsFile::Cert, files)(e.to_string()))?
        .with_root_certificates(roots)
        .with_client_auth_cert(chain, key)
        .map_err(|e| file_err(TlsFile::Key, files)(format!("does not fit --tls-cert: {e}")))
}

/// Shakes hands with the remote bridge at `endpoint` as the stand-in `node` will, waiting up to
/// `wait` for one to listen there.
///
/// # Errors
/// [`BridgeError::TlsRefused`] when either end refuses the other's certificate;
/// [`BridgeError::Unreachable`] when nothing listens within `wait`; [`BridgeError::TlsFile`].
pub fn probe(
    endpoint: &LinkEndpoint,
    files: &TlsFiles,
    node: &str,
    wait: Duration,
) -> Result<(), BridgeError> {
    let config = Arc::new(client_config(files)?);
    let refused = |reason: String| BridgeError::TlsRefused {
        node: node.to_owned(),
        endpoint: endpoint.to_string(),
        reason,
    };
    let name = ServerName::try_from(endpoint.bare_host().to_owned())
        .map_err(|e| refused(format!("{:?} is no TLS server name: {e}", endpoint.host)))?;
    let mut socket = connect(endpoint, wait)?;
    let mut conn = ClientConnection::new(config, name)
        .map_err(|e| refused(format!("cannot start the TLS handshake: {e}")))?;
    let io_timeout = Some(VERDICT_WAIT);
    socket
        .set_read_timeout(io_timeout)
        .and_then(|()| socket.set_write_timeout(io_timeout))
        .map_err(|e| refused(format!("socket: {e}")))?;
    let verdict = handshake(&mut conn, &mut socket, files)
        .and_then(|()| await_verdict(&mut conn, &mut socket));
    conn.send_close_notify();
    let _ = conn.write_tls(&mut socket);
    verdict.map_err(refused)
}

/// Connects to the endpoint, retrying while the host refuses (no bridge there yet).
fn connect(endpoint: &LinkEndpoint, wait: Duration) -> Result<TcpStream, BridgeError> {
    let start = Instant::now();
    loop {
        match TcpStream::connect((endpoint.bare_host(), endpoint.port)) {
            Ok(s) => return Ok(s),
            Err(_) if start.elapsed() + CONNECT_RETRY < wait => {
                std::thread::sleep(CONNECT_RETRY);
            }
            Err(_) => {
                return Err(BridgeError::Unreachable {
                    endpoint: endpoint.to_string(),
                    waited_s: wait.as_secs_f64(),
                });
            }
        }
    }
}

/// The client's half of the handshake; `Err` says why it failed.
fn handshake(
    conn: &mut ClientConnection,
    socket: &mut TcpStream,
    files: &TlsFiles,
) -> Result<(), String> {
    while conn.is_handshaking() {
        conn.complete_io(socket)
            .map_err(|e| handshake_failure(&e, files))?;
    }
    while conn.wants_write() {
        conn.write_tls(socket)
            .map_err(|e| handshake_failure(&e, files))?;
    }
    Ok(())
}

/// Waits for the server's first record after the handshake: an alert refuses this end's
/// certificate, any other record (the session tickets) accepts it. No record within
/// [`VERDICT_WAIT`] is taken as acceptance: Zenoh then has the last word.
fn await_verdict(conn: &mut ClientConnection, socket: &mut TcpStream) -> Result<(), String> {
    let start = Instant::now();
    while start.elapsed() < VERDICT_WAIT {
        match conn.read_tls(socket) {
            Ok(0) => {
                return Err(
                    "the remote bridge closed the connection after the handshake, \
                     refusing this host's certificate"
                        .to_owned(),
                );
            }
            Ok(_) => {
                return match conn.process_new_packets() {
                    Ok(_) => Ok(()),
                    Err(e) => Err(tls_failure(&e, None)),
                };
            }
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {
                return Ok(());
            }
            Err(e) if e.kind() == ErrorKind::Interrupted => {}
            Err(e) => return Err(format!("the connection failed after the handshake: {e}")),
        }
    }
    Ok(())
}

/// An I/O error of the handshake in words: rustls's own error where it is one.
fn handshake_failure(e: &std::io::Error, files: &TlsFiles) -> String {
    if let Some(tls) = e.get_ref().and_then(|i| i.downcast_ref::<rustls::Error>()) {
        return tls_failure(tls, Some(files));
    }
    match e.kind() {
        ErrorKind::UnexpectedEof | ErrorKind::ConnectionReset | ErrorKind::ConnectionAborted => {
            format!(
                "the remote end closed the connection during the TLS handshake ({e}): is it a \
                 bridge listening on tls/, not tcp/?"
            )
        }
        _ => format!("the TLS handshake failed: {e}"),
    }
}

/// Who refused whom, from rustls's error (`files` names the CA this end trusts).
fn tls_failure(e: &rustls::Error, files: Option<&TlsFiles>) -> String {
    let ca = files.map_or(String::new(), |f| format!(" ({})", f.ca.display()));
    match e {
        rustls::Error::InvalidCertificate(CertificateError::UnknownIssuer) => format!(
            "this host refused the remote bridge's certificate: not signed by the CA of \
             --tls-ca{ca}"
        ),
        rustls::Error::InvalidCertificate(
            CertificateError::NotValidForName | CertificateError::NotValidForNameContext { .. },
        ) => "this host refused the remote bridge's certificate: it does not name the \
              endpoint's host"
            .to_owned(),
        rustls::Error::InvalidCertificate(c) => {
            format!("this host refused the remote bridge's certificate: {c:?}")
        }
        rustls::Error::AlertReceived(a) => match a {
            AlertDescription::UnknownCA
            | AlertDescription::BadCertificate
            | AlertDescription::CertificateRequired
            | AlertDescription::CertificateUnknown
            | AlertDescription::CertificateExpired
            | AlertDescription::CertificateRevoked
            | AlertDescription::UnsupportedCertificate
            | AlertDescription::DecryptError
            | AlertDescription::AccessDenied => format!(
                "the remote bridge refused this host's certificate (TLS alert {a:?}): it is \
                 not signed by the CA the remote bridge trusts"
            ),
            other => format!("the remote bridge ended the handshake (TLS alert {other:?})"),
        },
        other => format!("the TLS handshake failed: {other}"),
    }
}
