//! `[controller] remote` with `[controller.tls]`: the TLS files of a `tls/` endpoint, relative to
//! the scenario file; a `tls/` endpoint without them, files without a `tls/` endpoint, a missing
//! file or a key others may read is refused naming file, line and field; an old file with a
//! plain endpoint still parses.

use scenario::{RunConfig, Scenario};
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

const HELIX: &str = include_str!("../../../../scenarios/helix.toml");
const CERT: &str = "-----BEGIN CERTIFICATE-----\nMIIB\n-----END CERTIFICATE-----\n";
const KEY: &str = "-----BEGIN PRIVATE KEY-----\nMIIB\n-----END PRIVATE KEY-----\n";

/// A directory with `ca.pem`, `me.pem` and `me.key` (mode 0600) of placeholder PEM text (the
/// scenario checks the files' kinds; the TLS handshake checks what they hold).
fn pem_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("scenario-tls-{name}-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("certs")).expect("dir");
    for (file, text) in [("ca.pem", CERT), ("me.pem", CERT), ("me.key", KEY)] {
        std::fs::write(dir.join("certs").join(file), text).expect("write");
    }
    set_key_mode(&dir, 0o600);
    dir
}

fn set_key_mode(dir: &Path, mode: u32) {
    let key = dir.join("certs/me.key");
    std::fs::set_permissions(key, std::fs::Permissions::from_mode(mode)).expect("chmod");
}

/// The helix with `controller` lines added to its `[controller]` table and `extra` at the end.
fn scenario(controller: &str, extra: &str) -> String {
    let text = HELIX.replace("[controller]\n", &format!("[controller]\n{controller}\n"));
    format!("{text}\n{extra}\n")
}

const TLS_TABLE: &str =
    "[controller.tls]\nca = \"certs/ca.pem\"\ncert = \"certs/me.pem\"\nkey = \"certs/me.key\"";

fn line_of(text: &str, prefix: &str) -> usize {
    text.lines()
        .position(|l| l.starts_with(prefix))
        .expect("present")
        + 1
}

fn parse_in(dir: &Path, text: &str) -> Result<Scenario, String> {
    let path = dir.join("s.toml");
    Scenario::parse(text, path.to_str().expect("utf-8")).map_err(|e| e.to_string())
}

#[test]
fn a_tls_remote_takes_its_files_relative_to_the_scenario() {
    let dir = pem_dir("ok");
    let text = scenario("remote = \"tls/robot.local:7447\"", TLS_TABLE);
    let s = parse_in(&dir, &text).expect("parses");
    let tls = s.controller.tls.clone().expect("the files");
    assert_eq!(tls.ca, dir.join("certs/ca.pem"));
    assert_eq!(tls.key, dir.join("certs/me.key"));
    // The nodes' configuration carries them (the supervisor hands them to the stand-ins).
    let config = RunConfig::from_scenario(&s);
    let json = serde_json::to_string(&config).expect("json");
    let back: RunConfig = serde_json::from_str(&json).expect("back");
    assert_eq!(back.controller.tls, Some(tls));
    // The same as an inline table.
    let inline = scenario(
        "remote = \"tls/robot.local:7447\"\ntls = { ca = \"certs/ca.pem\", cert = \"certs/me.pem\", key = \"certs/me.key\" }",
        "",
    );
    assert_eq!(
        parse_in(&dir, &inline).expect("parses").controller.tls,
        s.controller.tls
    );
}

#[test]
fn an_old_plain_remote_parses_as_before() {
    let dir = pem_dir("old");
    let text = scenario("remote = \"tcp/127.0.0.1:7447\"", "");
    let s = parse_in(&dir, &text).expect("an old file parses");
    assert_eq!(s.controller.remote.as_deref(), Some("tcp/127.0.0.1:7447"));
    assert_eq!(s.controller.tls, None);
}

#[test]
fn a_tls_remote_without_files_or_files_without_one_is_refused_by_line_and_field() {
    let dir = pem_dir("pairing");
    let path = dir.join("s.toml").display().to_string();
    let text = scenario("remote = \"tls/robot.local:7447\"", "");
    let e = parse_in(&dir, &text).expect_err("no files");
    let line = line_of(&text, "[controller]");
    assert!(
        e.starts_with(&format!("{path}:{line}: field `controller.remote`")),
        "{e}"
    );
    assert!(e.contains("certificates"), "{e}");

    let text = scenario("", TLS_TABLE);
    let e = parse_in(&dir, &text).expect_err("no remote");
    let line = line_of(&text, "[controller.tls]");
    assert!(
        e.starts_with(&format!("{path}:{line}: field `controller.tls`")),
        "{e}"
    );

    let text = scenario("remote = \"tcp/10.0.0.2:7447\"", TLS_TABLE);
    let e = parse_in(&dir, &text).expect_err("plain with files");
    assert!(
        e.contains("field `controller.tls`") && e.contains("tls/10.0.0.2:7447"),
        "{e}"
    );
}

#[test]
fn a_missing_file_or_an_open_key_is_refused_by_name() {
    let dir = pem_dir("files");
    let path = dir.join("s.toml").display().to_string();
    let text = scenario(
        "remote = \"tls/robot.local:7447\"",
        &TLS_TABLE.replace("certs/ca.pem", "certs/nowhere.pem"),
    );
    let e = parse_in(&dir, &text).expect_err("missing");
    let line = line_of(&text, "[controller.tls]");
    assert!(
        e.starts_with(&format!("{path}:{line}: field `controller.tls.ca`")),
        "{e}"
    );
    assert!(e.contains("nowhere.pem"), "{e}");

    set_key_mode(&dir, 0o644);
    let text = scenario("remote = \"tls/robot.local:7447\"", TLS_TABLE);
    let e = parse_in(&dir, &text).expect_err("open key");
    assert!(
        e.contains("field `controller.tls.key`") && e.contains("chmod 600"),
        "{e}"
    );

    let text = scenario("remote = \"quic/robot.local:7447\"", "");
    let e = parse_in(&dir, &text).expect_err("another transport");
    assert!(
        e.contains("controller.remote") && e.contains("tls/HOST:PORT"),
        "{e}"
    );
}
