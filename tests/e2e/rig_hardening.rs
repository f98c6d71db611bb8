//! Hardening end to end: the run token never appears on a command line; a supervisor that is
//! aborted, or killed before it could register, leaves nothing behind once `helirig clean` (or
//! the next run) has looked; the registry is the owner's alone; a run too long to count is
//! refused, a very long one interrupted exits 130 with its summary; a missing, corrupt or
//! truncated recording is replayed or refused in one line.

use crate::common::procfs::{children_of, nul_separated};
use crate::common::{RunFiles, helirig, helirig_command, scratch, shared_memory_of, text};
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

fn is_root() -> bool {
    std::fs::read_to_string("/proc/self/status").is_ok_and(|s| {
        s.lines()
            .any(|l| l.starts_with("Uid:") && l.split_whitespace().nth(2) == Some("0"))
    })
}

/// A real-time run of 20 s with its own registry, once its ticks flow.
fn flying(name: &str) -> (PathBuf, RunFiles, std::process::Child) {
    let dir = scratch(name);
    let registry = dir.join("runs");
    let files = RunFiles::new(&dir, name);
    let rig = helirig_command(&files.run_args(&["--duration", "20"]))
        .env("HELIRIG_RUN_DIR", &registry)
        .stdout(Stdio::null())
        .spawn()
        .expect("rig starts");
    crate::common::wait_for_recording(&files.record);
    (registry, files, rig)
}

#[test]
fn no_child_carries_the_run_token_on_its_command_line() {
    let _machine = crate::common::shared();
    let (registry, files, mut rig) = flying("token-argv");
    let kids = children_of(rig.id());
    let mut seen = 0;
    for pid in &kids {
        let argv = nul_separated(&format!("/proc/{pid}/cmdline"));
        if argv.get(1).map(String::as_str) != Some("node") {
            continue;
        }
        seen += 1;
        assert!(!argv.iter().any(|a| a == "--token"), "pid {pid}: {argv:?}");
        let env = nul_separated(&format!("/proc/{pid}/environ"));
        let token = env
            .iter()
            .find_map(|v| v.strip_prefix(&format!("{}=", wire::TOKEN_ENV)));
        assert!(
            token.is_some(),
            "pid {pid}: no {} in its environment",
            wire::TOKEN_ENV
        );
        let token = token.unwrap_or_default();
        assert!(token.parse::<u64>().is_ok(), "{token}");
        assert!(
            !argv.iter().any(|a| a.contains(token)),
            "pid {pid}: the token is in {argv:?}"
        );
        // The environment is the owner's to read alone.
        let mode = std::fs::metadata(format!("/proc/{pid}/environ"))
            .expect("environ")
            .permissions()
            .mode();
        assert_eq!(mode & 0o077, 0, "environ mode {mode:o}");
    }
    assert_eq!(seen, 3, "plant, estimator, controller among {kids:?}");
    rig.kill().expect("stop");
    rig.wait().expect("reaped");
    let said = clean_until_settled(&registry, &[&files.run_id]);
    let left = iceoryx2_files_of(&files.run_id);
    assert!(left.is_empty(), "{left:?}\n{said}");
}

/// Runs `helirig clean` until no run of a dead supervisor is pending (its nodes exit within
/// about 50 ms of seeing their parent gone) and no iceoryx2 file of `run_ids` is left, or 25 s
/// have passed, and returns the last output. A file no registry entry accounts for any more (a
/// node directory whose creator was killed after the run's entry went) is only removed once it
/// is older than the sweep's 10 s, hence the budget.
pub(crate) fn clean_until_settled(registry: &Path, run_ids: &[&str]) -> String {
    let started = Instant::now();
    loop {
        let out = helirig_command(&["clean"])
            .env("HELIRIG_RUN_DIR", registry)
            .output()
            .expect("clean runs");
        assert!(out.status.success(), "{}", text(&out));
        let said = String::from_utf8_lossy(&out.stdout).into_owned();
        let settled =
            !said.contains("left run") && run_ids.iter().all(|id| iceoryx2_files_of(id).is_empty());
        if settled || started.elapsed() > Duration::from_secs(25) {
            return said;
        }
        std::thread::sleep(Duration::from_millis(200));
    }
}

/// Every file of iceoryx2's that names `run_id`: segments in /dev/shm, service and node files.
pub(crate) fn iceoryx2_files_of(run_id: &str) -> Vec<PathBuf> {
    let prefix = wire::RunDomain::new(wire::RunId::new(run_id).expect("id")).prefix();
    let mut found: Vec<PathBuf> = shared_memory_of(run_id)
        .into_iter()
        .map(PathBuf::from)
        .collect();
    let mut stack = vec![PathBuf::from("/tmp/iceoryx2")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if e.file_name().to_string_lossy().starts_with(&prefix) {
                found.push(p);
            }
        }
    }
    found
}

#[test]
fn an_aborted_supervisor_and_one_killed_before_registering_leave_nothing() {
    // Alone: a concurrent test's run would sweep the dead domains before `clean` looks (see
    // rig_realtime's SIGKILL test).
    let _machine = crate::common::alone();
    let dir = scratch("abort-kill");
    let registry = dir.join("runs");
    // 1. An abort in the middle of a real-time run (SIGABRT: no destructor runs), the way an
    //    allocation failure ends a process.
    let aborted = RunFiles::new(&dir, "aborted");
    let out =
        helirig_command(&aborted.run_args(&["--duration", "60", "--fault", "abort:supervisor@1"]))
            .env("HELIRIG_RUN_DIR", &registry)
            .output()
            .expect("rig runs");
    assert!(!out.status.success(), "{}", text(&out));
    assert_eq!(
        std::os::unix::process::ExitStatusExt::signal(&out.status),
        Some(6),
        "SIGABRT: {}",
        text(&out)
    );
    assert!(registry.join(&aborted.run_id).exists(), "its entry stays");

    // 2. SIGKILL a moment after start, at several delays: before it registers, or just after.
    let mut early = Vec::new();
    for delay_ms in [0u64, 2, 10, 40] {
        let files = RunFiles::new(&dir, &format!("early-{delay_ms}"));
        let mut rig = helirig_command(&files.run_args(&["--duration", "60"]))
            .env("HELIRIG_RUN_DIR", &registry)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("rig starts");
        std::thread::sleep(Duration::from_millis(delay_ms));
        rig.kill().expect("SIGKILL");
        rig.wait().expect("reaped");
        early.push(files.run_id);
    }

    // Its nodes may have closed the domain themselves on their way out (the last one out
    // does); whatever is left, `clean` removes.
    let ids: Vec<&str> = std::iter::once(&aborted.run_id)
        .chain(&early)
        .map(String::as_str)
        .collect();
    let said = clean_until_settled(&registry, &ids);
    for id in std::iter::once(&aborted.run_id).chain(&early) {
        let left = iceoryx2_files_of(id);
        assert!(left.is_empty(), "run {id} left {left:?}\n{said}");
        crate::common::assert_no_stale_resources(id);
        assert!(!registry.join(id).exists(), "run {id}: entry left");
    }
}

#[test]
fn the_registry_and_the_runs_files_are_the_owners_alone() {
    let _machine = crate::common::shared();
    let (registry, files, mut rig) = flying("modes");
    let mode = |p: &Path| {
        std::fs::symlink_metadata(p)
            .expect("exists")
            .permissions()
            .mode()
            & 0o777
    };
    assert_eq!(mode(&registry), 0o700, "registry directory");
    assert_eq!(mode(&registry.join(&files.run_id)), 0o600, "registry entry");
    let segments = shared_memory_of(&files.run_id);
    assert!(!segments.is_empty());
    for s in &segments {
        // iceoryx2 0.10 creates every segment 0600 but the domain's management segment, which
        // it opens to everyone (0666); README "Files a run creates" says so.
        let want = if s.ends_with(".global_mgmt") {
            0o666
        } else {
            0o600
        };
        assert_eq!(mode(&Path::new("/dev/shm").join(s)), want, "{s}");
    }
    rig.kill().expect("stop");
    rig.wait().expect("reaped");
    clean_until_settled(&registry, &[&files.run_id]);
}

#[test]
fn a_registry_that_is_a_symlink_or_someone_elses_is_refused() {
    let _machine = crate::common::shared();
    let dir = scratch("registry-refused");
    let real = dir.join("real");
    std::fs::create_dir_all(&real).expect("dir");
    let link = dir.join("link");
    std::os::unix::fs::symlink(&real, &link).expect("symlink");
    let files = RunFiles::new(&dir, "symlinked");
    let out = helirig_command(&files.run_args(&["--lockstep", "--duration", "0.2"]))
        .env("HELIRIG_RUN_DIR", &link)
        .output()
        .expect("runs");
    assert!(!out.status.success(), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("symbolic link"), "{err}");
    assert!(
        iceoryx2_files_of(&files.run_id).is_empty(),
        "nothing was created"
    );

    if !is_root() {
        println!("skipped: the foreign-owner case needs root (chown)");
        return;
    }
    let foreign = dir.join("foreign");
    std::fs::create_dir_all(&foreign).expect("dir");
    let status = std::process::Command::new("chown")
        .args(["65534:65534", foreign.to_str().expect("utf-8")])
        .status()
        .expect("chown");
    assert!(status.success());
    let files = RunFiles::new(&dir, "foreign");
    let out = helirig_command(&files.run_args(&["--lockstep", "--duration", "0.2"]))
        .env("HELIRIG_RUN_DIR", &foreign)
        .output()
        .expect("runs");
    assert!(!out.status.success(), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("owned by uid 65534"), "{err}");
}

#[test]
fn a_run_too_long_to_count_is_refused_in_one_line() {
    let _machine = crate::common::shared();
    let out = helirig(&["run", "--lockstep", "--duration", "1e16", "--quiet"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("at most 9007199254740992"), "{err}");
}

#[test]
fn a_very_long_run_interrupted_exits_130_with_its_summary() {
    let _machine = crate::common::shared();
    let dir = scratch("very-long");
    let files = RunFiles::new(&dir, "very-long");
    let mut rig = helirig_command(&files.run_args(&["--lockstep", "--duration", "1e12"]))
        .stdout(Stdio::null())
        .spawn()
        .expect("rig starts");
    crate::common::wait_for_recording(&files.record);
    let status = std::process::Command::new("kill")
        .args(["-INT", &rig.id().to_string()])
        .status()
        .expect("kill");
    assert!(status.success());
    let ended = rig.wait().expect("reaped");
    assert_eq!(ended.code(), Some(130), "{ended:?}");
    let s = crate::common::summary(&files.summary);
    assert_eq!(s["interrupted"], true, "{s}");
    let (_, records) = record::file::read(&files.record).expect("recording");
    assert_eq!(s["ticks"], records.len() as u64);
    crate::common::assert_no_stale_resources(&files.run_id);
}

#[test]
fn replay_refuses_a_missing_or_corrupt_file_and_replays_a_truncated_one() {
    let _machine = crate::common::shared();
    let dir = scratch("replay-files");
    let missing = dir.join("missing.bin");
    let out = helirig_command(&["replay", missing.to_str().expect("utf-8")])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert_eq!(
        String::from_utf8_lossy(&out.stderr).trim().lines().count(),
        1
    );

    let corrupt = dir.join("corrupt.bin");
    std::fs::write(&corrupt, b"not a recording at all").expect("write");
    let out = helirig_command(&["replay", corrupt.to_str().expect("utf-8")])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("not a helirig recording"), "{err}");

    let files = RunFiles::new(&dir, "to-cut");
    let out = helirig(&files.run_args(&["--lockstep", "--duration", "1"]));
    assert!(out.status.success(), "{}", text(&out));
    let whole = std::fs::read(&files.record).expect("recording");
    let (_, records) = record::file::read(&files.record).expect("reads");
    // Cut in the middle of the file: about half the records remain whole.
    let cut = dir.join("cut.bin");
    std::fs::write(&cut, &whole[..whole.len() / 2]).expect("write");
    let out = helirig_command(&["replay", cut.to_str().expect("utf-8")])
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", text(&out));
    let said = String::from_utf8_lossy(&out.stdout);
    let replayed: u64 = said
        .split_whitespace()
        .nth(1)
        .and_then(|n| n.parse().ok())
        .unwrap_or(0);
    assert!(replayed > 0 && replayed < records.len() as u64, "{said}");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(&format!(
            "cut after record {replayed} (tick {})",
            replayed - 1
        )),
        "{err}"
    );
}
