//! `helirig bridge --remote` on a loopback port, for the bench's bridged runs, and the raw
//! Zenoh ping-pong on the same port before it (`helirig link-floor`).

use crate::{BenchError, LinkFloor};

/// A loopback port of this process's own, so that two benches on one machine never meet.
pub(crate) fn endpoint() -> String {
    format!("tcp/127.0.0.1:{}", 40_000 + std::process::id() % 20_000)
}

/// Runs `exe link-floor` on `endpoint`: `pings` pings `ts_s` apart.
pub(crate) fn link_floor(
    exe: &std::path::Path,
    endpoint: &str,
    pings: usize,
    ts_s: f64,
) -> Result<LinkFloor, BenchError> {
    let out = std::process::Command::new(exe)
        .args(["link-floor", "--endpoint", endpoint])
        .args(["--count", &pings.to_string()])
        .args(["--period-ms", &(ts_s * 1e3).to_string()])
        .stdin(std::process::Stdio::null())
        .output()
        .map_err(|e| BenchError::LinkFloor(format!("starting {}: {e}", exe.display())))?;
    if !out.status.success() {
        return Err(BenchError::LinkFloor(
            String::from_utf8_lossy(&out.stderr).trim().to_owned(),
        ));
    }
    serde_json::from_slice(&out.stdout)
        .map_err(|e| BenchError::LinkFloor(format!("its report: {e}")))
}

/// `helirig bridge --remote` on a loopback port, for the bench's bridged runs; stopped
/// (SIGTERM, then waited for) when dropped.
pub(crate) struct LoopbackBridge {
    child: std::process::Child,
    pub(crate) endpoint: String,
}

impl LoopbackBridge {
    pub(crate) fn start(exe: &std::path::Path, endpoint: String) -> std::io::Result<Self> {
        let child = std::process::Command::new(exe)
            .args(["bridge", "--remote", "--listen", &endpoint])
            .stdin(std::process::Stdio::null())
            .stdout(std::process::Stdio::null())
            .spawn()?;
        Ok(Self { child, endpoint })
    }
}

impl Drop for LoopbackBridge {
    fn drop(&mut self) {
        if let Some(pid) = rustix::process::Pid::from_raw(self.child.id() as i32) {
            let _ = rustix::process::kill_process(pid, rustix::process::Signal::TERM);
        }
        let _ = self.child.wait();
    }
}
