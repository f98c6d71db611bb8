//! The run registry: how `helirig swap` finds a running rig without `--run`, and how a killed
//! supervisor's leftovers are found. Each supervisor writes `/tmp/helirig/runs/<run_id>` (its
//! pid) while it flies and removes it at the end. A file whose pid is gone belongs to a
//! supervisor killed with SIGKILL: the next lookup (every `helirig run` and `helirig swap` does
//! one) closes that run's iceoryx2 domain through iceoryx2 — its dead nodes, then the domain
//! segment — and removes the file once nothing of the run is left. `HELIRIG_RUN_DIR` overrides
//! the directory (tests use it to stay isolated).

use std::path::PathBuf;

/// The registry directory.
pub fn dir() -> PathBuf {
    std::env::var_os("HELIRIG_RUN_DIR")
        .map_or_else(|| PathBuf::from("/tmp/helirig/runs"), PathBuf::from)
}

/// A registry entry that removes itself when dropped.
#[derive(Debug)]
pub struct Registration {
    path: Option<PathBuf>,
}

impl Registration {
    /// Registers run `run_id` for this process; a failure (read-only /tmp) only means that
    /// `helirig swap` needs `--run`.
    pub fn new(run_id: &str) -> Self {
        let d = dir();
        let path = d.join(run_id);
        let ok = std::fs::create_dir_all(&d).is_ok()
            && std::fs::write(&path, format!("{}\n", std::process::id())).is_ok();
        Self {
            path: ok.then_some(path),
        }
    }
}

impl Drop for Registration {
    fn drop(&mut self) {
        if let Some(p) = self.path.take() {
            let _ = std::fs::remove_file(p);
        }
    }
}

fn alive(pid: &str) -> bool {
    let pid = pid.trim();
    !pid.is_empty() && PathBuf::from("/proc").join(pid).exists()
}

/// The registry's view: rigs running, and runs of killed supervisors cleaned up now.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Lookup {
    /// Ids of the running rigs, sorted.
    pub running: Vec<String>,
    /// Ids of runs whose supervisor was gone and whose iceoryx2 domain was closed now.
    pub cleaned: Vec<String>,
}

/// Looks up the registry, cleaning up after killed supervisors (see the module doc). A run whose
/// nodes are still alive (children of a just-killed supervisor exit within ~50 ms, when they see
/// their parent gone) keeps its entry for a later lookup.
pub fn lookup() -> Lookup {
    let Ok(entries) = std::fs::read_dir(dir()) else {
        return Lookup::default();
    };
    let mut found = Lookup::default();
    for e in entries.flatten() {
        let path = e.path();
        let id = e.file_name().to_string_lossy().into_owned();
        let pid = std::fs::read_to_string(&path).unwrap_or_default();
        if alive(&pid) {
            found.running.push(id);
            continue;
        }
        // A name that is no run id is not a run: removed as before.
        let Ok(run_id) = wire::RunId::new(&id) else {
            let _ = std::fs::remove_file(&path);
            continue;
        };
        let run = wire::RunConfig::new(run_id);
        if let Ok(true) = run.close_domain() {
            found.cleaned.push(id);
        }
        if run
            .node_census()
            .is_ok_and(|c| c.alive + c.dead + c.other == 0)
        {
            let _ = std::fs::remove_file(&path);
        }
    }
    found.running.sort();
    found.cleaned.sort();
    found
}

/// The ids of the running rigs (cleaning up after killed supervisors, see [`lookup`]).
pub fn running() -> Vec<String> {
    lookup().running
}
