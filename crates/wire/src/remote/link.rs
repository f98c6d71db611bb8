//! The bridge's link as the user names it: a Zenoh endpoint (`tls/HOST:PORT`, or the plain
//! `tcp/…` and `udp/…` kept for loopback tests) and, for TLS, the three PEM files of mutual
//! authentication. Parsed and judged here, where no network code is needed, so the scenario
//! checks, the command line and both ends of the bridge say the same thing.

use core::fmt;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// How an endpoint's bytes travel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LinkTransport {
    /// TLS 1.3 over TCP, both ends presenting a certificate of one CA.
    Tls,
    /// Plain TCP: anyone on the path reads it, anyone who reaches the port is served.
    Tcp,
    /// Plain UDP: the same.
    Udp,
}

impl LinkTransport {
    /// The endpoint prefix (`tls`, `tcp`, `udp`).
    pub fn prefix(self) -> &'static str {
        match self {
            LinkTransport::Tls => "tls",
            LinkTransport::Tcp => "tcp",
            LinkTransport::Udp => "udp",
        }
    }
}

/// A parsed bridge endpoint, `TRANSPORT/HOST:PORT`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct LinkEndpoint {
    /// The transport.
    pub transport: LinkTransport,
    /// The host: a name, an IPv4 address, or an IPv6 address in brackets (`[::1]`).
    pub host: String,
    /// The port, 1–65535.
    pub port: u16,
}

/// Why an endpoint is not one.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{text:?} is not a bridge endpoint tls/HOST:PORT (or tcp/HOST:PORT, udp/HOST:PORT)")]
pub struct EndpointError {
    /// The text given.
    pub text: String,
}

impl LinkEndpoint {
    /// Parses `tls/HOST:PORT`, `tcp/HOST:PORT` or `udp/HOST:PORT`.
    ///
    /// # Errors
    /// [`EndpointError`] for another transport, a missing host, or a port that is not 1–65535.
    pub fn parse(text: &str) -> Result<Self, EndpointError> {
        let bad = || EndpointError {
            text: text.to_owned(),
        };
        let (prefix, rest) = text.split_once('/').ok_or_else(bad)?;
        let transport = [LinkTransport::Tls, LinkTransport::Tcp, LinkTransport::Udp]
            .into_iter()
            .find(|t| t.prefix() == prefix)
            .ok_or_else(bad)?;
        let (host, port) = rest.rsplit_once(':').ok_or_else(bad)?;
        let port = port
            .parse::<u16>()
            .ok()
            .filter(|p| *p > 0)
            .ok_or_else(bad)?;
        let bracketed = host.starts_with('[') && host.ends_with(']') && host.len() > 2;
        let plain = !host.is_empty()
            && host
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_'));
        if !(bracketed || plain) {
            return Err(bad());
        }
        Ok(Self {
            transport,
            host: host.to_owned(),
            port,
        })
    }

    /// The host without the brackets of an IPv6 address.
    pub fn bare_host(&self) -> &str {
        self.host
            .strip_prefix('[')
            .and_then(|h| h.strip_suffix(']'))
            .unwrap_or(&self.host)
    }

    /// True for a loopback host (`localhost`, `127.x.y.z`, `::1`): the bytes never leave this
    /// machine.
    pub fn is_loopback(&self) -> bool {
        let host = self.bare_host();
        host.eq_ignore_ascii_case("localhost")
            || host
                .parse::<std::net::IpAddr>()
                .is_ok_and(|ip| ip.is_loopback())
    }

    /// The one line a plain (unencrypted, unauthenticated) endpoint off loopback earns, `None`
    /// for TLS or loopback. `side` says which end speaks (`--listen`, `--remote-controller`).
    pub fn plain_warning(&self, side: &str) -> Option<String> {
        (self.transport != LinkTransport::Tls && !self.is_loopback()).then(|| {
            format!(
                "warning: {side} {self} is plain {}: the run token, every sample and the launch \
                 requests cross the network unencrypted and unauthenticated, and anyone who \
                 reaches the port can start programs there; use tls/{}:{} with \
                 --tls-ca/--tls-cert/--tls-key (docs/security.md)",
                self.transport.prefix().to_uppercase(),
                self.host,
                self.port
            )
        })
    }
}

impl fmt::Display for LinkEndpoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}:{}", self.transport.prefix(), self.host, self.port)
    }
}

/// The PEM files of one end of a TLS link: the CA both ends trust (and nothing else), and this
/// end's certificate, signed by that CA, with its private key. In a scenario file,
/// `[controller.tls] ca = …, cert = …, key = …`; on the command line `--tls-ca`, `--tls-cert`,
/// `--tls-key`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TlsFiles {
    /// The CA certificate (PEM) that signs both ends' certificates: a peer whose certificate it
    /// did not sign is refused.
    pub ca: PathBuf,
    /// This end's certificate (PEM, its chain up to the CA). A remote bridge's must name the
    /// host the stand-ins connect to (a subject alternative name: the DNS name or IP address
    /// of the endpoint).
    pub cert: PathBuf,
    /// This end's private key (PEM: PKCS#8, PKCS#1 RSA or SEC1 EC), readable by its owner only.
    pub key: PathBuf,
}

/// One of the three files of [`TlsFiles`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TlsFile {
    /// [`TlsFiles::ca`].
    Ca,
    /// [`TlsFiles::cert`].
    Cert,
    /// [`TlsFiles::key`].
    Key,
}

impl TlsFile {
    /// All three, in the order they are checked.
    pub const ALL: [TlsFile; 3] = [TlsFile::Ca, TlsFile::Cert, TlsFile::Key];

    /// Its key in `[controller.tls]`.
    pub fn field(self) -> &'static str {
        match self {
            TlsFile::Ca => "ca",
            TlsFile::Cert => "cert",
            TlsFile::Key => "key",
        }
    }

    /// Its command-line flag.
    pub fn flag(self) -> &'static str {
        match self {
            TlsFile::Ca => "--tls-ca",
            TlsFile::Cert => "--tls-cert",
            TlsFile::Key => "--tls-key",
        }
    }
}

/// The PEM label a certificate file must hold.
const CERTIFICATE_PEM: &str = "-----BEGIN CERTIFICATE-----";

impl TlsFiles {
    /// The path of `which`.
    pub fn path(&self, which: TlsFile) -> &Path {
        match which {
            TlsFile::Ca => &self.ca,
            TlsFile::Cert => &self.cert,
            TlsFile::Key => &self.key,
        }
    }

    /// The files with every relative path taken from `base` (a scenario's directory).
    pub fn resolved(&self, base: &Path) -> Self {
        Self {
            ca: base.join(&self.ca),
            cert: base.join(&self.cert),
            key: base.join(&self.key),
        }
    }

    /// The first file that cannot serve, and why: one that cannot be read, a certificate file
    /// without a PEM certificate, a key file without a PEM private key or that others may read.
    /// (Whether the certificates verify is the TLS handshake's to say.)
    pub fn problem(&self) -> Option<(TlsFile, String)> {
        TlsFile::ALL
            .into_iter()
            .find_map(|which| file_problem(which, self.path(which)).map(|m| (which, m)))
    }
}

fn file_problem(which: TlsFile, path: &Path) -> Option<String> {
    let text = match std::fs::read(path) {
        Ok(bytes) => String::from_utf8_lossy(&bytes).into_owned(),
        Err(e) => return Some(format!("{}: {e}", path.display())),
    };
    match which {
        TlsFile::Ca | TlsFile::Cert if !text.contains(CERTIFICATE_PEM) => Some(format!(
            "{}: no PEM certificate in it ({CERTIFICATE_PEM})",
            path.display()
        )),
        TlsFile::Key if !text.contains("PRIVATE KEY-----") => Some(format!(
            "{}: no PEM private key in it (-----BEGIN PRIVATE KEY-----)",
            path.display()
        )),
        TlsFile::Key => {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(path).ok()?.permissions().mode() & 0o777;
            (mode & 0o077 != 0).then(|| {
                format!(
                    "{}: a private key others may read (mode {mode:o}); chmod 600 it",
                    path.display()
                )
            })
        }
        _ => None,
    }
}

/// What is wrong with an endpoint and its TLS files taken together, if anything: a `tls/`
/// endpoint needs them, a plain one must not be given them (it would not use them).
pub fn pairing_problem(endpoint: &LinkEndpoint, tls: Option<&TlsFiles>) -> Option<String> {
    match (endpoint.transport, tls) {
        (LinkTransport::Tls, None) => Some(format!(
            "{endpoint} needs the link's certificates: a CA, a certificate and its key"
        )),
        (LinkTransport::Tcp | LinkTransport::Udp, Some(_)) => Some(format!(
            "{endpoint} is plain {}, which would not use the certificates given: use tls/{}:{}",
            endpoint.transport.prefix().to_uppercase(),
            endpoint.host,
            endpoint.port
        )),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn endpoints_parse_with_their_transport_host_and_port() {
        let e = LinkEndpoint::parse("tls/robot.local:7447").expect("parses");
        assert_eq!(
            (e.transport, e.host.as_str(), e.port),
            (LinkTransport::Tls, "robot.local", 7447)
        );
        assert_eq!(e.to_string(), "tls/robot.local:7447");
        let v6 = LinkEndpoint::parse("tcp/[::1]:9").expect("parses");
        assert_eq!((v6.bare_host(), v6.is_loopback()), ("::1", true));
        for bad in [
            "tcp/127.0.0.1",
            "quic/h:1",
            "tls/:7447",
            "tls/h:0",
            "tls/h:65536",
            "tls/h:x",
            "h:7447",
            "tcp/a b:1",
            "tcp/[]:1",
        ] {
            assert!(LinkEndpoint::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn only_plain_endpoints_off_loopback_earn_the_warning() {
        let warn = |t: &str| {
            LinkEndpoint::parse(t)
                .expect("parses")
                .plain_warning("--listen")
        };
        for quiet in [
            "tcp/127.0.0.1:1",
            "tcp/127.8.9.10:1",
            "udp/localhost:1",
            "tcp/[::1]:1",
            "tls/10.0.0.2:1",
        ] {
            assert_eq!(warn(quiet), None, "{quiet}");
        }
        for loud in ["tcp/0.0.0.0:7447", "tcp/10.0.0.2:1", "udp/robot:1"] {
            let w = warn(loud).unwrap_or_default();
            assert!(
                w.starts_with("warning: --listen ") && w.contains("tls/"),
                "{w}"
            );
            assert_eq!(w.lines().count(), 1, "{w}");
        }
    }

    #[test]
    fn a_tls_endpoint_needs_its_files_and_a_plain_one_refuses_them() {
        let files = TlsFiles {
            ca: "ca.pem".into(),
            cert: "c.pem".into(),
            key: "k.pem".into(),
        };
        let tls = LinkEndpoint::parse("tls/h:1").expect("parses");
        let tcp = LinkEndpoint::parse("tcp/h:1").expect("parses");
        assert_eq!(pairing_problem(&tls, Some(&files)), None);
        assert_eq!(pairing_problem(&tcp, None), None);
        assert!(pairing_problem(&tls, None).is_some_and(|m| m.contains("certificates")));
        assert!(pairing_problem(&tcp, Some(&files)).is_some_and(|m| m.contains("tls/h:1")));
    }

    #[test]
    fn a_missing_file_a_file_of_the_wrong_kind_or_an_open_key_is_named() {
        use std::os::unix::fs::PermissionsExt;
        let dir = std::env::temp_dir().join(format!("wire-tls-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let cert = "-----BEGIN CERTIFICATE-----\nMII=\n-----END CERTIFICATE-----\n";
        let key = "-----BEGIN PRIVATE KEY-----\nMII=\n-----END PRIVATE KEY-----\n";
        for (name, text) in [("ca.pem", cert), ("c.pem", cert), ("k.pem", key)] {
            std::fs::write(dir.join(name), text).expect("write");
        }
        let set_mode = |mode| {
            std::fs::set_permissions(dir.join("k.pem"), std::fs::Permissions::from_mode(mode))
                .expect("chmod")
        };
        set_mode(0o600);
        let files = TlsFiles {
            ca: "ca.pem".into(),
            cert: "c.pem".into(),
            key: "k.pem".into(),
        }
        .resolved(&dir);
        assert_eq!(files.problem(), None);
        let swapped = TlsFiles {
            cert: files.key.clone(),
            ..files.clone()
        };
        let (which, why) = swapped.problem().expect("a key is no certificate");
        assert_eq!(which, TlsFile::Cert);
        assert!(why.contains("no PEM certificate"), "{why}");
        let missing = TlsFiles {
            ca: dir.join("nowhere.pem"),
            ..files.clone()
        };
        assert_eq!(missing.problem().map(|p| p.0), Some(TlsFile::Ca));
        set_mode(0o644);
        let (which, why) = files.problem().expect("an open key");
        assert_eq!((which.flag(), which.field()), ("--tls-key", "key"));
        assert!(why.contains("mode 644"), "{why}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
