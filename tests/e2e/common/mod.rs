//! Helpers shared by the end-to-end tests: run the real binary in a scratch directory.
#![allow(dead_code)]

#[cfg(feature = "zenoh")]
pub mod pki;
pub mod procfs;
pub mod python;

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

/// The machine, as the tests of one test binary share it (they run as threads of one process).
static MACHINE: std::sync::RwLock<()> = std::sync::RwLock::new(());

/// For a test whose assertions depend on timing (a real-time deadline at a given tick, no
/// sample lost from a 4-deep queue): it runs while no other test of its binary runs. On a
/// 2-core machine a concurrent lockstep test keeps both cores busy, and a real-time node then
/// waits milliseconds for a CPU. Measured on the development VM with the real-time swap test:
/// next to two busy loops it held the tick of a flip in 1 of 6 runs, next to one in 0 of 12,
/// alone in none.
pub fn alone() -> std::sync::RwLockWriteGuard<'static, ()> {
    MACHINE
        .write()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// For every other test of a binary that has an [`alone`] test.
pub fn shared() -> std::sync::RwLockReadGuard<'static, ()> {
    MACHINE
        .read()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// A run id unique to this test process (concurrent test runs on one machine never meet).
pub fn unique(name: &str) -> String {
    format!("{name}-{}", std::process::id())
}

/// The files of one test run in a scratch directory, named after its run id.
pub struct RunFiles {
    /// The run id (`--run-id`).
    pub run_id: String,
    /// `--summary-json`.
    pub summary: PathBuf,
    /// `--record`.
    pub record: PathBuf,
    /// `--save` (the Rerun recording).
    pub rrd: PathBuf,
}

impl RunFiles {
    /// The files of run `unique(name)` in `dir`.
    pub fn new(dir: &std::path::Path, name: &str) -> Self {
        let run_id = unique(name);
        Self {
            summary: dir.join(format!("{run_id}.json")),
            record: dir.join(format!("{run_id}.bin")),
            rrd: dir.join(format!("{run_id}.rrd")),
            run_id,
        }
    }

    /// `run --quiet --run-id … --summary-json … --record … --save …`, then `extra`.
    pub fn run_args<'a>(&'a self, extra: &[&'a str]) -> Vec<&'a str> {
        let path = |p: &'a PathBuf| p.to_str().expect("utf-8 path");
        let mut args = vec![
            "run",
            "--quiet",
            "--run-id",
            &self.run_id,
            "--summary-json",
            path(&self.summary),
            "--record",
            path(&self.record),
            "--save",
            path(&self.rrd),
        ];
        args.extend_from_slice(extra);
        args
    }
}

/// A fresh scratch directory for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("e2e")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir
}

/// Runs `helirig` with `args`.
pub fn helirig(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_helirig"))
        .args(args)
        .output()
        .expect("binary runs")
}

/// Runs `helirig` with `args` and Rerun enabled (for the tests of the Rerun sinks).
pub fn helirig_rerun(args: &[&str]) -> Output {
    helirig_command_rerun(args).output().expect("binary runs")
}

/// A `Command` for `helirig` with Rerun enabled.
pub fn helirig_command_rerun(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_helirig"));
    c.args(args).env_remove("RERUN").stdin(Stdio::null());
    c
}

/// A `Command` for `helirig` (for tests that start it in the background).
pub fn helirig_command(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_helirig"));
    // Tests that do not ask for a Rerun sink must not write runs/*.rrd or stream to a viewer
    // that happens to be listening (RERUN=off is Rerun's own switch).
    c.args(args).env("RERUN", "off");
    // The rig reads keys from stdin; a test must not take a developer's terminal.
    c.stdin(Stdio::null());
    c
}

/// Waits until ticks flow in a started run: its `--record` file has grown past about 50
/// ticks (or 30 s have passed, and the test's own assertions then say what is wrong).
pub fn wait_for_recording(record: &std::path::Path) {
    let started = std::time::Instant::now();
    while std::fs::metadata(record).map_or(0, |m| m.len()) < 20_000
        && started.elapsed() < std::time::Duration::from_secs(30)
    {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// Parses a summary JSON file.
pub fn summary(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("summary written"))
        .expect("summary is JSON")
}

/// Asserts that iceoryx2's own listing shows no node and no service of the run.
pub fn assert_no_stale_resources(run_id: &str) {
    let run = wire::RunDomain::new(wire::RunId::new(run_id).expect("run id"));
    let census = run.node_census().expect("node listing");
    assert_eq!(
        (census.alive, census.dead),
        (0, 0),
        "run {run_id}: nodes left: {census:?}"
    );
    let services = run.list_services().expect("service listing");
    assert!(
        services.is_empty(),
        "run {run_id}: services left: {services:?}"
    );
    let left = shared_memory_of(run_id);
    assert!(
        left.is_empty(),
        "run {run_id}: shared memory left: {left:?}"
    );
}

/// The run's files in /dev/shm: after a clean end none, not even the domain's own management
/// segment, which iceoryx2 never removes by itself (the supervisor removes it through iceoryx2
/// when no node is left). Only looked at here, never removed by hand.
pub fn shared_memory_of(run_id: &str) -> Vec<String> {
    let prefix = wire::RunDomain::new(wire::RunId::new(run_id).expect("run id")).prefix();
    std::fs::read_dir("/dev/shm")
        .map(|d| {
            d.filter_map(|e| e.ok()?.file_name().into_string().ok())
                .filter(|n| n.starts_with(&prefix))
                .collect()
        })
        .unwrap_or_default()
}

/// Output of a command as text, for messages.
pub fn text(out: &Output) -> String {
    format!(
        "status {:?}\nstdout:\n{}\nstderr:\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    )
}

/// `records` with their timing (measured only by the rig, different in every run) zeroed, for
/// comparing two runs record by record.
pub fn without_timing(records: &[record::TickRecord]) -> Vec<record::TickRecord> {
    records
        .iter()
        .cloned()
        .map(|mut r| {
            r.loop_latency_us = 0.0;
            r.tick_jitter_us = 0.0;
            r
        })
        .collect()
}
