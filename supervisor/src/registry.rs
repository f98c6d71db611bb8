//! The run registry: how `helirig swap` finds a running rig without `--run`. Each supervisor
//! writes `/tmp/helirig/runs/<run_id>` (its pid) while it flies and removes it at the end; a
//! file whose pid is gone (a supervisor killed with SIGKILL) is ignored and removed by the next
//! lookup. `HELIRIG_RUN_DIR` overrides the directory (tests use it to stay isolated).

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

/// The ids of the running rigs (stale entries are removed).
pub fn running() -> Vec<String> {
    let Ok(entries) = std::fs::read_dir(dir()) else {
        return Vec::new();
    };
    let mut ids = Vec::new();
    for e in entries.flatten() {
        let path = e.path();
        let pid = std::fs::read_to_string(&path).unwrap_or_default();
        if alive(&pid) {
            ids.push(e.file_name().to_string_lossy().into_owned());
        } else {
            let _ = std::fs::remove_file(&path);
        }
    }
    ids.sort();
    ids
}
