//! The remote bridge's inputs from the link besides frames: a launch request's JSON
//! (`wire::remote::launch::LaunchRequest::decode`), decoded from any bytes without a panic, a
//! valid one round-tripping, and one corrupted field refused by name; the bridge endpoint and
//! the samples' fixed-size text fields likewise.

use fuzzkit::fuzz;
use proptest::prelude::*;
use wire::remote::launch::{LaunchRequest, LaunchRequestError, Program};
use wire::remote::{LinkEndpoint, LinkTransport};
use wire::{WIRE_VERSION, decode_fixed_str, encode_fixed_str};

fn valid_request() -> impl Strategy<Value = LaunchRequest> {
    let program = prop_oneof![
        Just(Program::Helirig),
        "[a-zA-Z0-9/._ -]{1,40}".prop_map(Program::Path),
    ];
    let args = (
        proptest::collection::vec("\\PC{0,20}", 0..6),
        any::<proptest::sample::Index>(),
        "[a-z0-9_-]{1,32}",
    )
        .prop_map(|(mut args, at, run)| {
            let at = at.index(args.len() + 1);
            args.splice(at..at, ["--run".to_owned(), run]);
            args
        });
    let env = proptest::collection::vec(
        ("\\PC{0,6}").prop_map(|v| ("HELIRIG_BUMPLESS".to_owned(), v)),
        0..2,
    );
    let names = ("[a-z0-9_-]{1,32}", "[a-z0-9_-]{1,64}", "[a-z0-9_-]{1,64}");
    (names, program, args, any::<u64>(), env).prop_map(
        |((run_id, node, link), program, args, run_token, env)| LaunchRequest {
            wire_version: WIRE_VERSION,
            run_id,
            node,
            link,
            program,
            args,
            run_token,
            env,
        },
    )
}

#[test]
fn fuzz_launch_request_from_any_bytes() {
    let strategy = prop_oneof![
        proptest::collection::vec(any::<u8>(), 0..300).boxed(),
        // Almost a request: JSON text of a valid one with a byte replaced or cut.
        (
            valid_request(),
            any::<proptest::sample::Index>(),
            any::<u8>()
        )
            .prop_map(|(r, at, b)| {
                let mut json = serde_json::to_vec(&r).unwrap_or_default();
                let i = at.index(json.len());
                if b % 2 == 0 {
                    json[i] = b;
                } else {
                    json.truncate(i);
                }
                json
            })
            .boxed(),
    ];
    fuzz(
        file!(),
        "launch request from any bytes",
        1024,
        strategy,
        |bytes| {
            if let Ok(r) = LaunchRequest::decode(&bytes) {
                // Whatever is accepted is safe to act on: it round-trips and passes again.
                let again = serde_json::to_vec(&r).expect("serializes");
                prop_assert_eq!(LaunchRequest::decode(&again).ok(), Some(r));
            }
            Ok(())
        },
    );
}

#[test]
fn fuzz_launch_request_round_trips() {
    fuzz(
        file!(),
        "launch request round trip",
        512,
        valid_request(),
        |r| {
            let json = serde_json::to_vec(&r).expect("serializes");
            let back = LaunchRequest::decode(&json);
            prop_assert!(back.is_ok(), "{:?} refused: {:?}", r, back);
            prop_assert_eq!(back.ok(), Some(r));
            Ok(())
        },
    );
}

/// One corruption of a valid request, and what the error must name.
#[derive(Debug, Clone)]
enum Corruption {
    /// A field set to a value that cannot be acted on.
    Field(&'static str, String),
    /// Another wire version.
    Version(u32),
    /// A JSON key removed.
    Missing(&'static str),
    /// A key the request does not have.
    Unknown,
}

fn corruption() -> impl Strategy<Value = Corruption> {
    let bad_name = prop_oneof![
        Just(String::new()),
        "[a-z]{0,4}[/*$?# A\\x00.][a-z]{0,4}",
        "[a-z]{65,70}",
    ];
    let keys = [
        "wire_version",
        "run_id",
        "node",
        "link",
        "program",
        "args",
        "run_token",
        "env",
    ];
    prop_oneof![
        (
            prop_oneof![Just("run_id"), Just("node"), Just("link")],
            bad_name
        )
            .prop_map(|(f, v)| Corruption::Field(f, v)),
        "[A-Z_]{1,12}".prop_map(|k| Corruption::Field("env", k)),
        Just(Corruption::Field("args", String::new())),
        any::<u32>()
            .prop_filter("another version", |v| *v != WIRE_VERSION)
            .prop_map(Corruption::Version),
        proptest::sample::select(keys.to_vec()).prop_map(Corruption::Missing),
        Just(Corruption::Unknown),
    ]
}

/// The request's JSON with `c` applied.
fn corrupt(r: &LaunchRequest, c: &Corruption) -> Vec<u8> {
    let mut r = r.clone();
    match c {
        Corruption::Field("run_id", v) => r.run_id = v.clone(),
        Corruption::Field("node", v) => r.node = v.clone(),
        Corruption::Field("link", v) => r.link = v.clone(),
        Corruption::Field("env", k) => r.env = vec![(k.clone(), "1".into())],
        Corruption::Field(_, _) => r.args.retain(|a| a != "--run"),
        Corruption::Version(v) => r.wire_version = *v,
        Corruption::Missing(_) | Corruption::Unknown => {}
    }
    let mut json = serde_json::to_value(&r).expect("serializes");
    match (c, json.as_object_mut()) {
        (Corruption::Missing(k), Some(m)) => {
            m.remove(*k);
        }
        (Corruption::Unknown, Some(m)) => {
            m.insert("x_extra".into(), serde_json::json!(1));
        }
        _ => {}
    }
    serde_json::to_vec(&json).expect("serializes")
}

#[test]
fn fuzz_launch_request_with_one_corrupted_field_is_refused_by_name() {
    let strategy = (valid_request(), corruption());
    fuzz(
        file!(),
        "launch request, one field corrupted",
        512,
        strategy,
        |(r, c)| {
            let got = LaunchRequest::decode(&corrupt(&r, &c));
            let e = match got {
                Ok(r) => return Err(TestCaseError::fail(format!("{c:?} accepted: {r:?}"))),
                Err(e) => e,
            };
            let text = e.to_string();
            let named = match (&c, &e) {
                (Corruption::Field(f, _), LaunchRequestError::Field { field, .. }) => field == f,
                (Corruption::Version(v), LaunchRequestError::WireVersion { found, .. }) => {
                    found == v
                }
                (Corruption::Missing(k), LaunchRequestError::Json(_)) => text.contains(k),
                (Corruption::Unknown, LaunchRequestError::Json(_)) => text.contains("x_extra"),
                _ => false,
            };
            prop_assert!(named, "{:?}: {}", c, text);
            Ok(())
        },
    );
}

#[test]
fn a_launch_request_naming_a_node_with_a_nul_byte_is_refused() {
    // Found by the target above while it was written: the remote bridge named a thread after
    // the node, and a thread name with a NUL byte panics the bridge's main loop.
    let json = br#"{"wire_version":WV,"run_id":"r","node":"controller-1\u0000","link":"l",
        "program":"helirig","args":["--run","r"],"run_token":1,"env":[]}"#;
    let json = String::from_utf8_lossy(json).replace("WV", &WIRE_VERSION.to_string());
    let e = LaunchRequest::decode(json.as_bytes()).expect_err("refused");
    assert!(
        matches!(e, LaunchRequestError::Field { field: "node", .. }),
        "{e}"
    );
}

fn valid_endpoint() -> impl Strategy<Value = LinkEndpoint> {
    let transport = prop_oneof![
        Just(LinkTransport::Tls),
        Just(LinkTransport::Tcp),
        Just(LinkTransport::Udp),
    ];
    let host = prop_oneof![
        "[a-z0-9][a-z0-9.-]{0,20}",
        any::<[u8; 4]>().prop_map(|b| std::net::Ipv4Addr::from(b).to_string()),
        any::<[u16; 8]>().prop_map(|s| format!("[{}]", std::net::Ipv6Addr::from(s))),
    ];
    (transport, host, 1u16..=u16::MAX).prop_map(|(transport, host, port)| LinkEndpoint {
        transport,
        host,
        port,
    })
}

#[test]
fn fuzz_bridge_endpoint() {
    let strategy = prop_oneof![
        "\\PC{0,40}".prop_map(|s| (s, None)),
        valid_endpoint().prop_map(|e| (e.to_string(), Some(e))),
    ];
    fuzz(
        file!(),
        "bridge endpoint",
        1024,
        strategy,
        |(text, valid)| {
            let parsed = LinkEndpoint::parse(&text);
            if let Some(e) = valid {
                prop_assert_eq!(parsed.as_ref().ok(), Some(&e));
            }
            if let Ok(e) = parsed {
                // Written back, it reads the same (the port's leading zeros aside).
                prop_assert_eq!(LinkEndpoint::parse(&e.to_string()).ok(), Some(e.clone()));
                let _ = (e.is_loopback(), e.plain_warning("--listen"));
            }
            Ok(())
        },
    );
}

#[test]
fn fuzz_fixed_size_text_fields() {
    let strategy = (
        proptest::collection::vec(any::<u8>(), 0..40),
        "[^\\x00]{0,40}",
    );
    fuzz(
        file!(),
        "fixed-size text fields",
        1024,
        strategy,
        |(raw, text)| {
            let _ = decode_fixed_str(&raw);
            let buf: [u8; 16] = encode_fixed_str(&text);
            let back = decode_fixed_str(&buf);
            prop_assert!(text.starts_with(back), "{:?} → {:?}", text, back);
            prop_assert!(back.len() == text.len() || text.len() > 16);
            Ok(())
        },
    );
}
