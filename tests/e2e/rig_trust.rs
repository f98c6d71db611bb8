//! Trust end to end: two runs started together hand their nodes unrelated, unguessable tokens
//! (read from the nodes' `/proc/PID/environ`), and a dead run's registry entry whose pid now
//! names a live, unrelated process is cleaned, not listed as running.

use crate::common::procfs::{children_of, nul_separated};
use crate::common::{helirig_command, scratch, text, wait_for_recording};
use crate::rig_hardening::{clean_until_settled, iceoryx2_files_of};
use std::path::Path;
use std::process::{Child, Stdio};

/// The old, guessable formula's constant (see `wire::token`'s tests).
const OLD_MIX: u64 = 0x9e37_79b9_7f4a_7c15;

/// A real-time run of 20 s that generates its own run id, with its registry in `registry` and
/// its recording at `record`.
fn start(registry: &Path, record: &Path) -> Child {
    helirig_command(&["run", "--quiet", "--duration", "20"])
        .args(["--record", record.to_str().expect("utf-8")])
        .env("HELIRIG_RUN_DIR", registry)
        .stdout(Stdio::null())
        .spawn()
        .expect("rig starts")
}

/// The run id (`--run ID`) and the token (`HELIRIG_RUN_TOKEN`) of each node process of `rig`.
fn nodes_of(rig: &Child) -> Vec<(String, u64)> {
    children_of(rig.id())
        .into_iter()
        .filter_map(|pid| {
            let argv = nul_separated(&format!("/proc/{pid}/cmdline"));
            if argv.get(1).map(String::as_str) != Some("node") {
                return None;
            }
            let at = argv.iter().position(|a| a == "--run")?;
            let run = argv.get(at + 1)?.clone();
            let env = nul_separated(&format!("/proc/{pid}/environ"));
            let key = format!("{}=", wire::TOKEN_ENV);
            let token = env
                .iter()
                .find_map(|v| v.strip_prefix(&key))?
                .parse()
                .ok()?;
            Some((run, token))
        })
        .collect()
}

/// The pid and the time (ns since the epoch) a generated run id is made of.
fn pid_and_time(id: &str) -> (u64, u64) {
    let (pid, t) = id.split_once('-').expect("a generated id is pid-time");
    let parse = |s: &str| u64::from_str_radix(s, 36).expect("base 36");
    (parse(pid), parse(t))
}

/// SIGINT: the rig stops its nodes, closes its domain and exits 130.
fn interrupt(rig: Child) {
    let status = std::process::Command::new("kill")
        .args(["-INT", &rig.id().to_string()])
        .status()
        .expect("kill");
    assert!(status.success());
    let out = rig.wait_with_output().expect("reaped");
    assert_eq!(out.status.code(), Some(130), "{}", text(&out));
}

#[test]
fn two_runs_started_together_give_their_nodes_unrelated_tokens() {
    let _machine = crate::common::shared();
    let dir = scratch("token-pair");
    let registry = dir.join("runs");
    let records = [dir.join("a.bin"), dir.join("b.bin")];
    let rigs: Vec<Child> = records.iter().map(|r| start(&registry, r)).collect();
    records.iter().for_each(|r| wait_for_recording(r));
    let mut tokens = Vec::new();
    let mut run_ids = Vec::new();
    for rig in &rigs {
        let nodes = nodes_of(rig);
        assert_eq!(nodes.len(), 3, "plant, estimator, controller: {nodes:?}");
        let (run, token) = nodes[0].clone();
        assert!(
            nodes.iter().all(|n| *n == (run.clone(), token)),
            "one run, one token: {nodes:?}"
        );
        let (pid, t_ns) = pid_and_time(&run);
        assert_eq!(
            pid,
            u64::from(rig.id()),
            "the id names its supervisor: {run}"
        );
        let guess = token ^ (pid << 32) ^ OLD_MIX;
        assert!(
            guess.abs_diff(t_ns) > 1_000_000_000,
            "run {run}: its token {token} is the old formula of its id"
        );
        tokens.push(token);
        run_ids.push(run);
    }
    assert_ne!(run_ids[0], run_ids[1]);
    assert_ne!(tokens[0], tokens[1], "two runs, two tokens: {run_ids:?}");
    for rig in rigs {
        interrupt(rig);
    }
    for id in &run_ids {
        crate::common::assert_no_stale_resources(id);
    }
}

#[test]
fn a_dead_runs_entry_whose_pid_went_to_a_live_process_is_cleaned() {
    let _machine = crate::common::shared();
    let dir = scratch("pid-reused");
    let registry = dir.join("runs");
    let record = dir.join("run.bin");
    let mut rig = start(&registry, &record);
    wait_for_recording(&record);
    let run_id = nodes_of(&rig)
        .first()
        .map(|(run, _)| run.clone())
        .expect("a node of the run");
    let entry = registry.join(&run_id);
    assert!(entry.exists(), "the run registered");
    rig.kill().expect("SIGKILL the supervisor");
    rig.wait().expect("reaped");
    // Its pid goes to a process that lives on: init's.
    std::fs::write(&entry, "1\n").expect("entry rewritten");
    let said = clean_until_settled(&registry, &[&run_id]);
    assert!(!said.contains(&format!("running: {run_id}")), "{said}");
    assert!(!entry.exists(), "the entry is removed:\n{said}");
    let left = iceoryx2_files_of(&run_id);
    assert!(left.is_empty(), "{left:?}\n{said}");
    crate::common::assert_no_stale_resources(&run_id);
}
