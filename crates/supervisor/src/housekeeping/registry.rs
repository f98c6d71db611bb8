//! The run registry: how `helirig swap` finds a running rig without `--run`, and how whatever a
//! dead supervisor left is found. Each supervisor writes `<registry>/<run_id>` (its pid, for
//! people) before it creates any iceoryx2 resource, holds an exclusive `flock` on it for as long
//! as the run lives, and removes it only after the run's domain is closed. The lock is what
//! says the supervisor lives: the kernel drops it when the process ends, however it ends
//! (SIGKILL, SIGABRT, a panic that aborts, the OOM killer), and no other process can hold it
//! for the dead one, whereas a pid may be reused by anything (an entry holding `1` named a
//! process that never dies). An entry nobody holds belongs to a supervisor that died without
//! cleaning up: the next lookup — every `helirig run`, `helirig swap` and `helirig clean` does
//! one — closes that run's iceoryx2 domain through iceoryx2 (its dead nodes, then the domain
//! segment) and removes the entry once nothing of the run is left.
//!
//! An entry is written under a staging name (`.new-<run_id>`), locked, and only then renamed
//! into place, so a lookup never sees a run's entry before its lock is held.
//!
//! The registry is the owner's alone: `$XDG_RUNTIME_DIR/helirig/runs` when that is set (a
//! per-user tmpfs on systemd machines), otherwise `/tmp/helirig-<uid>/runs`; every directory is
//! created with mode 0700, and one that is a symlink or belongs to another user is refused, so
//! nobody else can read, plant or redirect entries. `HELIRIG_RUN_DIR` names the directory
//! instead (tests use it to stay isolated); it is checked the same way.

use std::fs::{File, TryLockError};
use std::io::Write;
use std::os::unix::fs::{DirBuilderExt, MetadataExt, OpenOptionsExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::time::{Duration, SystemTime};

/// The name prefix of an entry being written (see the module doc).
const STAGING_PREFIX: &str = ".new-";

/// A staging entry nobody holds is removed once it is older than this (its writer died between
/// creating and locking it); a younger one may be a supervisor about to lock it.
const STAGING_MAX_AGE: Duration = Duration::from_secs(10);

/// Why the registry cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum RegistryError {
    /// A directory on the way is a symlink.
    #[error("{path}: is a symbolic link; the run registry must be a real directory")]
    Symlink {
        /// The directory.
        path: PathBuf,
    },
    /// A directory on the way belongs to another user or is open to others.
    #[error(
        "{path}: owned by uid {owner} with mode {mode:o}; the run registry must be yours alone (uid {me}, mode 700)"
    )]
    NotOwn {
        /// The directory.
        path: PathBuf,
        /// Its owner.
        owner: u32,
        /// Its mode bits.
        mode: u32,
        /// This process's effective uid.
        me: u32,
    },
    /// Creating or writing failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> RegistryError + '_ {
    move |source| RegistryError::Io {
        path: path.to_owned(),
        source,
    }
}

/// The registry directory (not created; see [`ensure_dir`]).
pub fn dir() -> PathBuf {
    if let Some(d) = std::env::var_os("HELIRIG_RUN_DIR") {
        return PathBuf::from(d);
    }
    let base = match std::env::var_os("XDG_RUNTIME_DIR") {
        Some(x) if !x.is_empty() => PathBuf::from(x).join("helirig"),
        _ => PathBuf::from(format!(
            "/tmp/helirig-{}",
            rustix::process::geteuid().as_raw()
        )),
    };
    base.join("runs")
}

/// Creates `path` (mode 0700) if it is missing, then checks that it is a directory of this
/// user's, not a symlink, closed to others.
fn own_dir(path: &Path) -> Result<(), RegistryError> {
    match std::fs::DirBuilder::new().mode(0o700).create(path) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
        Err(e) => return Err(io(path)(e)),
    }
    let meta = std::fs::symlink_metadata(path).map_err(io(path))?;
    if meta.file_type().is_symlink() {
        return Err(RegistryError::Symlink {
            path: path.to_owned(),
        });
    }
    let me = rustix::process::geteuid().as_raw();
    let mode = meta.permissions().mode() & 0o777;
    if !meta.is_dir() || meta.uid() != me || mode & 0o022 != 0 {
        return Err(RegistryError::NotOwn {
            path: path.to_owned(),
            owner: meta.uid(),
            mode,
            me,
        });
    }
    Ok(())
}

/// The registry directory, created and checked (with its parent when it is helirig's own).
///
/// # Errors
/// [`RegistryError`]: a symlink, another user's directory, or an I/O error.
pub fn ensure_dir() -> Result<PathBuf, RegistryError> {
    let d = dir();
    match d.parent() {
        // helirig's own base (`…/helirig` or `/tmp/helirig-<uid>`) is checked too.
        Some(base) if std::env::var_os("HELIRIG_RUN_DIR").is_none() => own_dir(base)?,
        // A directory the user named: its parents are theirs to choose.
        Some(parent) if !parent.as_os_str().is_empty() => {
            std::fs::create_dir_all(parent).map_err(io(parent))?;
        }
        _ => {}
    }
    own_dir(&d)?;
    Ok(d)
}

/// A registry entry, locked for as long as it lives. Dropped, it closes what is left of the
/// run's iceoryx2 domain and removes itself only if nothing of the run is left: on an error path
/// with a node still alive it stays (unlocked) for a later lookup.
#[derive(Debug)]
pub(crate) struct Registration {
    path: PathBuf,
    run: Option<wire::RunDomain>,
    /// The open entry: its exclusive lock is released when this closes.
    _held: File,
}

impl Registration {
    /// Registers run `run_id` for this process in the registry (see [`Registration::new_in`]).
    ///
    /// # Errors
    /// [`RegistryError`]: the registry is not safe to use, or the entry cannot be written.
    pub fn new(run_id: &str) -> Result<Self, RegistryError> {
        Self::new_in(&ensure_dir()?, run_id)
    }

    /// Registers run `run_id` in `dir`: an entry of mode 0600 holding the pid, locked
    /// exclusively before it gets its name.
    ///
    /// # Errors
    /// [`RegistryError::Io`] naming the entry.
    pub(crate) fn new_in(dir: &Path, run_id: &str) -> Result<Self, RegistryError> {
        let path = dir.join(run_id);
        let staging = dir.join(format!("{STAGING_PREFIX}{run_id}"));
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(true)
            // No one else can plant a symlink here: the directory was checked to be ours alone.
            .mode(0o600)
            .open(&staging)
            .map_err(io(&staging))?;
        // Blocks only while a lookup looks at the staging entry (a shared lock, for a moment).
        file.lock().map_err(io(&staging))?;
        writeln!(file, "{}", std::process::id()).map_err(io(&staging))?;
        std::fs::rename(&staging, &path).map_err(io(&path))?;
        let run = wire::RunId::new(run_id).ok().map(wire::RunDomain::new);
        Ok(Self {
            path,
            run,
            _held: file,
        })
    }
}

impl Drop for Registration {
    fn drop(&mut self) {
        let left = self.run.as_ref().is_some_and(|run| {
            !matches!(
                run.close_domain_state(),
                Ok(wire::DomainState::Removed | wire::DomainState::Gone)
            )
        });
        if !left {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// Whether the supervisor that wrote an entry still holds it.
#[derive(Debug)]
enum Holder {
    /// Its lock is held: the supervisor lives.
    Alive,
    /// Nobody holds it: its supervisor is gone.
    Gone,
    /// The entry went while we looked (its supervisor removed it).
    Vanished,
    /// The lock could not be tried (a file system without `flock`?).
    Unknown(std::io::Error),
}

/// Tries a shared lock on the entry at `path`: it fails only while the supervisor's exclusive
/// lock is held, and two lookups at once both get one.
fn holder(path: &Path) -> Holder {
    let file = match File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Holder::Vanished,
        Err(e) => return Holder::Unknown(e),
    };
    match file.try_lock_shared() {
        // Released when `file` closes, at the end of this function.
        Ok(()) => Holder::Gone,
        Err(TryLockError::WouldBlock) => Holder::Alive,
        Err(TryLockError::Error(e)) => Holder::Unknown(e),
    }
}

/// Removes a staging entry (see the module doc) that nobody holds and that is older than
/// [`STAGING_MAX_AGE`].
fn tidy_staging(path: &Path) {
    let old = std::fs::symlink_metadata(path)
        .and_then(|m| m.modified())
        .is_ok_and(|t| SystemTime::now().duration_since(t).unwrap_or_default() > STAGING_MAX_AGE);
    if old && matches!(holder(path), Holder::Gone) {
        let _ = std::fs::remove_file(path);
    }
}

/// The registry's view: rigs running, and runs of dead supervisors cleaned up now.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Lookup {
    /// Ids of the running rigs, sorted.
    pub running: Vec<String>,
    /// Ids of runs whose supervisor was gone and whose iceoryx2 domain was closed now.
    pub cleaned: Vec<String>,
    /// Runs whose supervisor is gone but that could not be closed yet, with why: a node still
    /// lives (they exit within ~50 ms of seeing their parent gone; a later lookup cleans them),
    /// or iceoryx2's cleanup failed.
    pub pending: Vec<(String, String)>,
}

/// Looks up the registry, cleaning up after dead supervisors (see the module doc), then sweeps
/// the domains no entry accounts for (`sweep`). A registry that is missing or not safe to use
/// reads as empty.
pub fn lookup() -> Lookup {
    let Ok(dir) = ensure_dir() else {
        return Lookup::default();
    };
    let mut found = review(&dir);
    // Domains that no entry accounts for (see `sweep`); the runs registered here and alive
    // or pending are not touched.
    let known: Vec<String> = found
        .running
        .iter()
        .cloned()
        .chain(found.pending.iter().map(|(id, _)| id.clone()))
        .collect();
    found
        .cleaned
        .extend(crate::housekeeping::sweep::sweep(&known));
    found.cleaned.sort();
    found
}

/// The entries of the registry `dir`: the runs whose supervisor holds its entry, and the
/// runs of dead supervisors, closed now or pending.
pub(crate) fn review(dir: &Path) -> Lookup {
    let mut found = Lookup::default();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return found;
    };
    for e in entries.flatten() {
        let path = e.path();
        let id = e.file_name().to_string_lossy().into_owned();
        if id.starts_with(STAGING_PREFIX) {
            tidy_staging(&path);
            continue;
        }
        match holder(&path) {
            Holder::Alive => found.running.push(id),
            Holder::Vanished => {}
            Holder::Unknown(e) => found
                .pending
                .push((id, format!("cannot tell whether its supervisor lives: {e}"))),
            Holder::Gone => close_dead(&path, id, &mut found),
        }
    }
    found.running.sort();
    found.cleaned.sort();
    found.pending.sort();
    found
}

/// Closes the run of the entry at `path`, whose supervisor is gone, and removes the entry once
/// nothing of the run is left; notes the outcome in `found`.
fn close_dead(path: &Path, id: String, found: &mut Lookup) {
    // A name that is no run id is not a run: removed as before.
    let Ok(run_id) = wire::RunId::new(&id) else {
        let _ = std::fs::remove_file(path);
        return;
    };
    let run = wire::RunDomain::new(run_id);
    settle(&run);
    match run.close_domain_state() {
        Ok(wire::DomainState::Removed) => {
            found.cleaned.push(id);
            let _ = std::fs::remove_file(path);
        }
        // Closed already (its last node out does that when it sees its parent gone).
        Ok(wire::DomainState::Gone) => {
            let _ = std::fs::remove_file(path);
        }
        // A node still alive or in creation, or a cleanup that failed: the entry stays for
        // the next lookup.
        Ok(wire::DomainState::NodesLeft(c)) => found.pending.push((
            id,
            format!(
                "{} node(s) alive, {} dead, {} being created or inaccessible, {} orphaned",
                c.alive, c.dead, c.other, c.orphaned
            ),
        )),
        Err(e) => found.pending.push((id, e.to_string())),
    }
}

/// How long a node of a dead supervisor may take to finish removing its own files once it has
/// released its iceoryx2 monitor (it exits within ~50 ms of seeing its parent gone).
const EXIT_SETTLE: std::time::Duration = std::time::Duration::from_millis(150);

/// Waits [`EXIT_SETTLE`] when the run still has nodes that are not alive: a node on its way out
/// has released its monitor (it lists as dead) but may still be deleting its own files, and a
/// cleanup running at the same moment would leave some of them behind.
fn settle(run: &wire::RunDomain) {
    if run
        .node_census()
        .is_ok_and(|c| c.alive == 0 && c.dead + c.other > 0)
    {
        std::thread::sleep(EXIT_SETTLE);
    }
}

/// The ids of the running rigs (cleaning up after dead supervisors, see [`lookup`]).
pub fn running() -> Vec<String> {
    lookup().running
}

#[cfg(test)]
mod tests;
