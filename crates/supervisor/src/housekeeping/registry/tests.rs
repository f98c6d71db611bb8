//! The registry's liveness is its entry's lock, not a pid: a held entry is running, an entry
//! nobody holds is a dead run's whatever its pid names, and a half-written one is left alone
//! while it is young.

use super::*;

/// A fresh registry directory (mode 0700) of this test process.
fn registry(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("helirig-registry-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::DirBuilder::new()
        .mode(0o700)
        .recursive(true)
        .create(&dir)
        .expect("registry directory");
    dir
}

/// A test run id unique to this process.
fn run_id(name: &str) -> String {
    format!("reg-{name}-{}", std::process::id())
}

#[test]
fn an_entry_held_by_its_supervisor_is_running_and_goes_with_it() {
    let dir = registry("held");
    let id = run_id("held");
    let entry = Registration::new_in(&dir, &id).expect("registers");
    assert_eq!(review(&dir).running, vec![id.clone()]);
    // Read twice: a lookup's probe leaves the supervisor's lock in place.
    assert_eq!(review(&dir).running, vec![id.clone()]);
    let pid = std::fs::read_to_string(dir.join(&id)).expect("entry");
    assert_eq!(
        pid.trim(),
        std::process::id().to_string(),
        "the pid, for people"
    );
    assert!(
        !dir.join(format!("{STAGING_PREFIX}{id}")).exists(),
        "renamed into place"
    );
    drop(entry);
    assert!(
        !dir.join(&id).exists(),
        "removed with its run (no domain was left)"
    );
    assert_eq!(review(&dir), Lookup::default());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_entry_whose_pid_is_a_live_unrelated_process_is_cleaned() {
    let dir = registry("reused");
    let id = run_id("reused");
    // What a supervisor killed long ago leaves when its pid has gone to init: an entry
    // holding `1`, a process that is alive and never ends. A pid-based check called it running.
    assert!(Path::new("/proc/1").exists(), "pid 1 is alive");
    std::fs::write(dir.join(&id), "1\n").expect("stale entry");
    let found = review(&dir);
    assert!(found.running.is_empty(), "not running: {found:?}");
    assert!(
        found.pending.is_empty(),
        "nothing of it was left: {found:?}"
    );
    assert!(!dir.join(&id).exists(), "the stale entry is removed");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_entry_held_elsewhere_stays_running_whatever_pid_it_holds() {
    let dir = registry("elsewhere");
    let id = run_id("elsewhere");
    // A supervisor whose entry names a pid that is long gone: the lock is what counts.
    std::fs::write(dir.join(&id), "4194304\n").expect("entry");
    let held = File::open(dir.join(&id)).expect("opens");
    held.lock().expect("exclusive lock");
    assert_eq!(review(&dir).running, vec![id.clone()]);
    drop(held);
    assert!(review(&dir).running.is_empty(), "released: a dead run");
    assert!(!dir.join(&id).exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_staging_entry_is_left_alone_while_young_and_removed_once_old() {
    let dir = registry("staging");
    let staging = dir.join(format!("{STAGING_PREFIX}{}", run_id("staging")));
    let file = File::create(&staging).expect("staging entry");
    assert_eq!(review(&dir), Lookup::default());
    assert!(staging.exists(), "a supervisor may be about to lock it");
    let long_ago = SystemTime::now() - STAGING_MAX_AGE - Duration::from_secs(5);
    file.set_modified(long_ago).expect("age it");
    file.lock().expect("held");
    review(&dir);
    assert!(staging.exists(), "held: its writer lives");
    drop(file);
    review(&dir);
    assert!(!staging.exists(), "old and nobody's: removed");
    let _ = std::fs::remove_dir_all(&dir);
}
