//! The node processes of a run: started from the helirig binary itself (`helirig node …`),
//! watched for an early death, stopped, and reaped, with the counters each prints at exit.

use std::io::Read;
use std::path::Path;
use std::process::{Child, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// A running node process.
#[derive(Debug)]
pub struct NodeProcess {
    /// Name for messages (`plant`, `estimator`, `controller-1`).
    pub name: String,
    child: Child,
}

/// How a node process ended.
#[derive(Debug, Clone)]
pub struct NodeExit {
    /// The node's name.
    pub name: String,
    /// Its exit status (`None` if it could not be reaped).
    pub status: Option<ExitStatus>,
    /// Whether the supervisor had to kill it.
    pub killed: bool,
    /// The counters line the node printed on stdout at exit, parsed.
    pub counters: Option<serde_json::Value>,
}

/// Starts `exe` with `args` as node `name`. Its stdout (one JSON line of counters at exit) is
/// piped to the supervisor; its stderr goes to the terminal, so its errors are seen.
///
/// # Errors
/// The spawn error.
pub fn spawn(exe: &Path, name: &str, args: &[String]) -> std::io::Result<NodeProcess> {
    let child = std::process::Command::new(exe)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()?;
    Ok(NodeProcess {
        name: name.to_owned(),
        child,
    })
}

impl NodeProcess {
    /// The process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Its exit status if it has exited (reaping it), without blocking.
    pub fn exited(&mut self) -> Option<ExitStatus> {
        self.child.try_wait().ok().flatten()
    }

    /// Waits up to `grace` for the node to exit by itself, kills it otherwise, and reaps it.
    pub fn reap(mut self, grace: Duration) -> NodeExit {
        let deadline = Instant::now() + grace;
        let mut status = None;
        while Instant::now() < deadline {
            if let Some(s) = self.exited() {
                status = Some(s);
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        let killed = status.is_none();
        if killed {
            let _ = self.child.kill();
            status = self.child.wait().ok();
        }
        let mut out = String::new();
        if let Some(mut stdout) = self.child.stdout.take() {
            let _ = stdout.read_to_string(&mut out);
        }
        let counters = out.lines().rev().find_map(|l| serde_json::from_str(l).ok());
        NodeExit {
            name: self.name,
            status,
            killed,
            counters,
        }
    }
}
