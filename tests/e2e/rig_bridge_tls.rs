//! The bridge over TLS with mutual authentication, on loopback (`tls/127.0.0.1:PORT`), with
//! certificates made in the test: the lockstep helix behind a TLS bridge equals the local run
//! record for record; the run token, the run id and the launch request do not cross in clear
//! (a relay in the middle sees them over plain TCP and not over TLS); a peer with a certificate
//! of another CA, with none, or speaking plain TCP is refused in one line, as is a remote bridge
//! this host's CA did not sign, and nothing is launched on the remote side. Built with
//! `--features zenoh` (`.ci/run` runs `rig_bridge*`); without it one test says so, and checks
//! that the TLS settings are judged before the missing feature is.

use crate::common::*;

/// Placeholder PEM files (`ca.pem`, `me.pem`, `me.key` at mode 0600) in `dir`, as flags: enough
/// for the checks made before anything connects.
fn placeholder_flags(dir: &std::path::Path) -> Vec<String> {
    use std::os::unix::fs::PermissionsExt;
    let cert = "-----BEGIN CERTIFICATE-----\nMII=\n-----END CERTIFICATE-----\n";
    let key = "-----BEGIN PRIVATE KEY-----\nMII=\n-----END PRIVATE KEY-----\n";
    let mut flags = Vec::new();
    for (flag, name, pem) in [
        ("--tls-ca", "ca.pem", cert),
        ("--tls-cert", "me.pem", cert),
        ("--tls-key", "me.key", key),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, pem).expect("PEM file");
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).expect("chmod");
        flags.extend([flag.to_owned(), path.to_str().expect("utf-8").to_owned()]);
    }
    flags
}

/// Every build refuses a `tls/` endpoint without its files and a plain one given them (exit 2,
/// naming the flag); a build without the bridge then refuses well-formed TLS settings naming
/// the feature.
#[test]
fn tls_settings_are_checked_in_every_build() {
    let _machine = crate::common::shared();
    let dir = scratch("bridge-tls-settings");
    let flags = placeholder_flags(&dir);
    let run = |endpoint: &str, extra: &[String]| {
        helirig_command(&["run", "--lockstep", "--duration", "1", "--quiet"])
            .args(["--remote-controller", endpoint])
            .args(extra)
            .output()
            .expect("runs")
    };
    let bare = run("tls/127.0.0.1:7447", &[]);
    assert_eq!(bare.status.code(), Some(2), "{}", text(&bare));
    assert!(
        text(&bare).contains("needs the link's certificates"),
        "{}",
        text(&bare)
    );
    let plain = run("tcp/127.0.0.1:7447", &flags);
    assert_eq!(plain.status.code(), Some(2), "{}", text(&plain));
    assert!(
        text(&plain).contains("use tls/127.0.0.1:7447"),
        "{}",
        text(&plain)
    );
    if cfg!(feature = "zenoh") {
        return;
    }
    println!(
        "rig_bridge_tls: built without the `zenoh` feature: only the settings' checks are tested (.ci/run runs the TLS link with --features zenoh)"
    );
    let out = run("tls/127.0.0.1:7447", &flags);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(text(&out).contains("--features zenoh"), "{}", text(&out));
}

#[cfg(feature = "zenoh")]
mod tls {
    #![allow(clippy::panic)] // a test fails by panicking
    use crate::common::pki::{Ca, EndFiles};
    use crate::common::procfs::{children_of, cmdline_of, nul_separated};
    use crate::common::*;
    use crate::rig_bridge::linked::{
        RemoteBridge, assert_same_records, fly, node_entry, remote_domains,
    };
    use std::io::{Read, Write};
    use std::net::{TcpListener, TcpStream};
    use std::path::Path;
    use std::process::Stdio;
    use std::sync::{Arc, Mutex};
    use std::time::{Duration, Instant};

    /// A port of this test process's own for these tests (ten each, apart from `rig_bridge`'s).
    fn port(offset: u32) -> u32 {
        40_000 + (std::process::id() % 2_500) * 10 + offset
    }

    /// The remote bridge's files and the stand-ins' of one CA, and a second CA.
    struct Pki {
        bridge: EndFiles,
        stand_in: EndFiles,
        other: Ca,
    }

    fn pki(dir: &Path) -> Pki {
        let ca = Ca::new(dir, "a");
        let other = Ca::new(dir, "b");
        Pki {
            bridge: ca.end("remote-bridge", true),
            stand_in: ca.end("stand-in", false),
            other,
        }
    }

    fn strs(v: &[String]) -> Vec<&str> {
        v.iter().map(String::as_str).collect()
    }

    fn tls_bridge(endpoint: &str, files: &EndFiles, log: &Path) -> RemoteBridge {
        RemoteBridge::start_with(endpoint, &strs(&files.flags()), log)
    }

    #[test]
    fn a_lockstep_helix_over_tls_equals_the_local_run_record_for_record() {
        let _machine = crate::common::shared();
        let dir = scratch("bridge-tls-lockstep");
        let pki = pki(&dir);
        let endpoint = format!("tls/127.0.0.1:{}", port(0));
        let log = dir.join("remote.log");
        let bridge = tls_bridge(&endpoint, &pki.bridge, &log);
        let lqgi = ["--duration", "60", "--controller", "lqgi"];
        let (local_s, local) = fly(&dir, "tls-local", &lqgi);
        let flags = pki.stand_in.flags();
        let remote = [
            &lqgi[..],
            &["--remote-controller", &endpoint],
            &strs(&flags),
        ]
        .concat();
        let (bridged_s, bridged) = fly(&dir, "tls-remote", &remote);
        drop(bridge);
        assert_eq!(local.len(), 6000);
        assert_same_records(&bridged, &local, "the TLS bridge changes no sample");
        assert_eq!(bridged_s["rms_error"], local_s["rms_error"]);
        let controller = node_entry(&bridged_s, "node", "controller-1", "over TLS");
        assert_eq!(controller["bridge"]["endpoint"], endpoint.as_str());
        assert_eq!(controller["bridge"]["link_round_trip_us"]["count"], 6000);
        assert_eq!(controller["bridge"]["rejected_frames"], 0);
        let said = std::fs::read_to_string(&log).unwrap_or_default();
        assert!(said.contains("(TLS: peers need a certificate"), "{said}");
        assert!(!said.contains("refused"), "{said}");
        let domains = remote_domains(&log);
        assert_eq!(domains.len(), 1, "{domains:?}");
        assert_no_stale_resources(&domains[0]);
    }

    /// A TCP relay from a port of its own to `upstream`, keeping every byte it carries.
    struct Relay {
        port: u32,
        seen: Arc<Mutex<Vec<u8>>>,
    }

    impl Relay {
        fn start(port: u32, upstream: u32) -> Self {
            let listener = TcpListener::bind(("127.0.0.1", port as u16)).expect("relay port");
            let seen = Arc::new(Mutex::new(Vec::new()));
            let kept = Arc::clone(&seen);
            std::thread::spawn(move || {
                for client in listener.incoming().flatten() {
                    let Ok(server) = TcpStream::connect(("127.0.0.1", upstream as u16)) else {
                        continue;
                    };
                    for (from, to) in [(&client, &server), (&server, &client)] {
                        let (mut from, mut to) = (from.try_clone(), to.try_clone());
                        let kept = Arc::clone(&kept);
                        std::thread::spawn(move || {
                            let (Ok(from), Ok(to)) = (from.as_mut(), to.as_mut()) else {
                                return;
                            };
                            copy_keeping(from, to, &kept);
                        });
                    }
                }
            });
            Self { port, seen }
        }

        fn seen(&self) -> Vec<u8> {
            self.seen.lock().map(|s| s.clone()).unwrap_or_default()
        }
    }

    fn copy_keeping(from: &mut TcpStream, to: &mut TcpStream, kept: &Mutex<Vec<u8>>) {
        let mut buf = [0u8; 16 * 1024];
        while let Ok(n) = from.read(&mut buf) {
            if n == 0 || to.write_all(&buf[..n]).is_err() {
                break;
            }
            if let Ok(mut k) = kept.lock() {
                k.extend_from_slice(&buf[..n]);
            }
        }
        let _ = to.shutdown(std::net::Shutdown::Both);
    }

    fn contains(hay: &[u8], needle: &[u8]) -> bool {
        hay.windows(needle.len()).any(|w| w == needle)
    }

    /// A 3 s real-time run whose stand-in connects through `relay`; returns the run id and the
    /// run token (read from the stand-in's environment while it flies).
    fn through(dir: &Path, name: &str, endpoint: &str, flags: &[String]) -> (String, u64) {
        let files = RunFiles::new(dir, name);
        let mut args = files.run_args(&["--duration", "3", "--remote-controller", endpoint]);
        args.extend(strs(flags));
        let rig = helirig_command(&args)
            .stdout(Stdio::null())
            .spawn()
            .expect("rig starts");
        let start = Instant::now();
        let mut token = None;
        while token.is_none() && start.elapsed() < Duration::from_secs(30) {
            token = children_of(rig.id())
                .into_iter()
                .find(|pid| cmdline_of(*pid).iter().any(|a| a == "--connect"))
                .and_then(|pid| {
                    nul_separated(&format!("/proc/{pid}/environ"))
                        .iter()
                        .find_map(|v| {
                            v.strip_prefix(&format!("{}=", wire::TOKEN_ENV))?
                                .parse()
                                .ok()
                        })
                });
            std::thread::sleep(Duration::from_millis(10));
        }
        let out = rig.wait_with_output().expect("rig ends");
        assert!(out.status.success(), "{name}: {}", text(&out));
        let s = summary(&files.summary);
        assert!(s["ticks"].as_u64() > Some(100), "{name}: {s}");
        (files.run_id, token.expect("the stand-in's token"))
    }

    #[test]
    fn over_tls_the_run_token_and_the_launch_request_do_not_cross_in_clear() {
        let _machine = crate::common::shared();
        let dir = scratch("bridge-tls-clear");
        let pki = pki(&dir);
        let log = dir.join("remote.log");
        let (tls_port, tcp_port) = (port(1), port(2));
        let _tls = tls_bridge(&format!("tls/127.0.0.1:{tls_port}"), &pki.bridge, &log);
        let _tcp = RemoteBridge::start_with(
            &format!("tcp/127.0.0.1:{tcp_port}"),
            &[],
            &dir.join("remote-tcp.log"),
        );
        let relays = [
            Relay::start(port(3), tcp_port),
            Relay::start(port(4), tls_port),
        ];
        let plain = format!("tcp/127.0.0.1:{}", relays[0].port);
        let secure = format!("tls/127.0.0.1:{}", relays[1].port);
        for (relay, endpoint, flags) in [
            (&relays[0], plain, Vec::new()),
            (&relays[1], secure, pki.stand_in.flags()),
        ] {
            let tls = endpoint.starts_with("tls/");
            let (run_id, token) = through(&dir, &format!("clear-{tls}"), &endpoint, &flags);
            let seen = relay.seen();
            assert!(
                seen.len() > 10_000,
                "{endpoint}: {} bytes relayed",
                seen.len()
            );
            let shown = [
                ("the run token", contains(&seen, &token.to_le_bytes())),
                ("the run id", contains(&seen, run_id.as_bytes())),
                ("the launch request", contains(&seen, b"run_token")),
            ];
            for (what, found) in shown {
                // Over plain TCP the relay reads them: it sees what it carries. Over TLS not.
                assert_eq!(found, !tls, "{endpoint}: {what} seen: {found}");
            }
        }
    }

    /// A refused run: it fails, one line of its stderr (the run's error) names the refusal,
    /// and the stand-in said it once.
    fn refused(dir: &Path, name: &str, endpoint: &str, flags: &[String], says: &str) {
        let files = RunFiles::new(dir, name);
        let mut args = files.run_args(&["--lockstep", "--duration", "1"]);
        args.extend(["--remote-controller", endpoint]);
        args.extend(strs(flags));
        let out = helirig_command(&args).output().expect("runs");
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(!out.status.success(), "{name}: {err}");
        let errors: Vec<&str> = err.lines().filter(|l| l.starts_with("error:")).collect();
        assert_eq!(errors.len(), 1, "{name}: one error line: {err}");
        assert!(errors[0].contains(says), "{name}: {err}");
        let from_stand_in = err
            .lines()
            .filter(|l| l.starts_with("[controller-1]") && l.contains(says))
            .count();
        assert_eq!(from_stand_in, 1, "{name}: the stand-in says it once: {err}");
    }

    /// A TLS client that presents no certificate: the remote bridge ends its handshake with an
    /// alert (rustls, trusting the bridge's CA).
    fn handshake_without_a_certificate(ca: &Path, tls_port: u32) -> rustls::Error {
        use rustls::pki_types::pem::PemObject;
        let mut roots = rustls::RootCertStore::empty();
        for c in rustls::pki_types::CertificateDer::pem_file_iter(ca).expect("ca") {
            roots.add(c.expect("cert")).expect("root");
        }
        #[allow(deprecated)] // the provider Zenoh's link uses
        let provider = Arc::new(rustls::crypto::ring::default_provider());
        let config = rustls::ClientConfig::builder_with_provider(provider)
            .with_safe_default_protocol_versions()
            .expect("versions")
            .with_root_certificates(roots)
            .with_no_client_auth();
        let name = rustls::pki_types::ServerName::try_from("127.0.0.1").expect("name");
        let mut conn = rustls::ClientConnection::new(Arc::new(config), name).expect("client");
        let mut sock = TcpStream::connect(("127.0.0.1", tls_port as u16)).expect("connects");
        sock.set_read_timeout(Some(Duration::from_secs(5)))
            .expect("timeout");
        let mut tls = rustls::Stream::new(&mut conn, &mut sock);
        let mut buf = [0u8; 64];
        let e = tls
            .read(&mut buf)
            .expect_err("the bridge ends the handshake");
        match e.into_inner().map(|i| i.downcast::<rustls::Error>()) {
            Some(Ok(tls_error)) => *tls_error,
            other => panic!("not a TLS refusal: {other:?}"),
        }
    }

    #[test]
    fn a_peer_without_a_valid_certificate_is_refused_and_nothing_is_launched() {
        let _machine = crate::common::shared();
        let dir = scratch("bridge-tls-refused");
        let pki = pki(&dir);
        let tls_port = port(5);
        let endpoint = format!("tls/127.0.0.1:{tls_port}");
        let log = dir.join("remote.log");
        let bridge = tls_bridge(&endpoint, &pki.bridge, &log);
        // A stand-in whose certificate another CA signed.
        let stranger = EndFiles {
            ca: pki.bridge.ca.clone(),
            ..pki.other.end("stranger", false)
        };
        refused(
            &dir,
            "other-ca",
            &endpoint,
            &stranger.flags(),
            "refused this host's certificate",
        );
        // One that trusts another CA than the bridge's: it refuses the bridge itself.
        let wary = pki.stand_in.trusting(&pki.other);
        refused(
            &dir,
            "wary",
            &endpoint,
            &wary.flags(),
            "refused the remote bridge's certificate",
        );
        // A peer speaking plain TCP (no certificate at all): the bridge never answers it.
        let plain = format!("tcp/127.0.0.1:{tls_port}");
        refused(&dir, "plain", &plain, &[], "no remote bridge answered");
        // A TLS peer that presents no certificate.
        let alert = handshake_without_a_certificate(&pki.bridge.ca, tls_port);
        assert!(
            matches!(
                alert,
                rustls::Error::AlertReceived(rustls::AlertDescription::CertificateRequired)
            ),
            "{alert:?}"
        );
        std::thread::sleep(Duration::from_millis(300));
        drop(bridge);
        let said = std::fs::read_to_string(&log).unwrap_or_default();
        for reason in [
            "UnknownIssuer",
            "UnknownCA",
            "InvalidContentType",
            "no certificates",
        ] {
            let lines: Vec<&str> = said.lines().filter(|l| l.contains(reason)).collect();
            assert!(
                !lines.is_empty() && lines.iter().all(|l| l.contains("refused a peer")),
                "the bridge names the refusal ({reason}): {said}"
            );
        }
        assert!(!said.contains("started"), "nothing launched: {said}");
        assert!(remote_domains(&log).is_empty(), "{said}");
    }
}
