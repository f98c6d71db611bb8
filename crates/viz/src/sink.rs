//! Where a recording goes: a spawned viewer, a viewer at an address, an `.rrd` file, or (by
//! default) a viewer already listening on the default port, else `runs/<scenario>-<time>.rrd`.

use super::blueprint::{self, LIVE_WINDOW, Layout, Window};
use super::{RerunProperties, VizError, layout};
use rerun::{RecordingStream, RecordingStreamBuilder, RecordingStreamError};
use std::net::{Ipv4Addr, SocketAddr, TcpStream};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// How to get the viewer that matches this build.
pub(crate) const VIEWER_INSTALL_HINT: &str = "pip install rerun-sdk==0.36.3";

/// How long the default sink waits to find a viewer on loopback.
const PROBE_TIMEOUT: Duration = Duration::from_millis(100);

/// Where a recording goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Sink {
    /// Start a viewer (`rerun` on PATH) and stream to it.
    Spawn,
    /// Stream to a viewer at `host:port` or a `rerun+http://…/proxy` URL.
    Connect(String),
    /// Write an `.rrd` file.
    Save(PathBuf),
    /// No stream (`helirig compare` without `--save-dir`).
    Off,
    /// A viewer listening on the default port, otherwise `runs/<scenario>-<timestamp>.rrd`.
    /// (With `RERUN=off` in the environment, no sink at all.)
    Auto {
        /// Names the file.
        scenario: String,
    },
}

/// An open stream and what it points at.
#[derive(Debug)]
pub(super) struct Opened {
    pub rec: RecordingStream,
    pub target: String,
    pub saved_to: Option<PathBuf>,
}

impl Opened {
    pub fn error(&self, e: RecordingStreamError) -> VizError {
        VizError::Rerun {
            target: self.target.clone(),
            source: Box::new(e),
        }
    }
}

/// The URL for `--connect ADDR`.
pub(crate) fn connect_url(addr: &str) -> String {
    if addr.contains("://") {
        addr.to_owned()
    } else {
        format!("rerun+http://{addr}/proxy")
    }
}

/// Whether a viewer (or anything) listens on the default gRPC port on loopback.
fn viewer_listening() -> bool {
    let addr = SocketAddr::from((Ipv4Addr::LOCALHOST, rerun::DEFAULT_SERVER_PORT));
    TcpStream::connect_timeout(&addr, PROBE_TIMEOUT).is_ok()
}

/// Whether `name` is an executable file in a PATH directory.
fn on_path(name: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|paths| {
        std::env::split_paths(&paths).any(|dir| {
            let p = dir.join(name);
            p.is_file() && is_executable(&p)
        })
    })
}

#[cfg(unix)]
fn is_executable(p: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt as _;
    p.metadata()
        .is_ok_and(|m| m.permissions().mode() & 0o111 != 0)
}

#[cfg(not(unix))]
fn is_executable(_: &Path) -> bool {
    true
}

/// `runs/<scenario>-<UTC yyyymmdd-hhmmss>.rrd`, the scenario reduced to a file-name stem.
pub(crate) fn default_file(scenario: &str) -> PathBuf {
    let stem = Path::new(scenario)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("run");
    let stem: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    PathBuf::from("runs").join(format!("{stem}-{}.rrd", utc_stamp(secs)))
}

/// `yyyymmdd-hhmmss` (UTC) of a Unix time.
fn utc_stamp(unix_s: u64) -> String {
    let days = (unix_s / 86_400) as i64;
    let rem = unix_s % 86_400;
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}{month:02}{day:02}-{:02}{:02}{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// Opens the stream for `sink` with the run's layout; its time panes show `window`, or by
/// default the last 30 s in a viewer and the whole run in a file.
pub(super) fn open(
    sink: &Sink,
    info: &RerunProperties,
    window: Option<Window>,
) -> Result<Opened, VizError> {
    open_with(sink, info, &|w| layout::run_layout(window.unwrap_or(w)))
}

/// Opens the stream for `sink` and sends it the layout `layout` makes for the sink's default
/// window (the comparison has its own layout).
pub(super) fn open_with(
    sink: &Sink,
    info: &RerunProperties,
    layout: &dyn Fn(Window) -> Layout,
) -> Result<Opened, VizError> {
    let opened = open_stream(sink, info)?;
    let window = if opened.saved_to.is_some() {
        Window::WholeRun
    } else {
        LIVE_WINDOW
    };
    blueprint::send(&opened.rec, &layout(window)).map_err(|e| opened.error(e))?;
    Ok(opened)
}

/// Opens the stream for `sink`.
fn open_stream(sink: &Sink, info: &RerunProperties) -> Result<Opened, VizError> {
    let builder = || {
        RecordingStreamBuilder::new("helirig").recording_name(format!(
            "{} {} seed {} ({})",
            info.scenario, info.controller, info.seed, info.run_id
        ))
    };
    let fail = |target: &str, e: RecordingStreamError| VizError::Rerun {
        target: target.to_owned(),
        source: Box::new(e),
    };
    let file = |path: &Path| -> Result<Opened, VizError> {
        let target = format!("file {}", path.display());
        let rec = builder().save(path).map_err(|e| fail(&target, e))?;
        Ok(Opened {
            rec,
            target,
            saved_to: Some(path.to_owned()),
        })
    };
    let grpc = |url: String| -> Result<Opened, VizError> {
        let target = format!("viewer at {url}");
        let rec = builder()
            .connect_grpc_opts(url)
            .map_err(|e| fail(&target, e))?;
        Ok(Opened {
            rec,
            target,
            saved_to: None,
        })
    };
    if !rerun::decide_logging_enabled(true) {
        // `RERUN=off`, Rerun's own switch: nothing is written or streamed.
        return Ok(Opened {
            rec: RecordingStream::disabled(),
            target: "nowhere (RERUN=off)".to_owned(),
            saved_to: None,
        });
    }
    match sink {
        Sink::Off => Ok(Opened {
            rec: RecordingStream::disabled(),
            target: "nowhere".to_owned(),
            saved_to: None,
        }),
        Sink::Save(path) => file(path),
        Sink::Connect(addr) => grpc(connect_url(addr)),
        Sink::Spawn => {
            if !on_path("rerun") {
                return Err(VizError::ViewerNotFound);
            }
            let target = "spawned viewer".to_owned();
            let rec = builder()
                .spawn_opts(&rerun::SpawnOptions::default())
                .map_err(|e| match e {
                    RecordingStreamError::SpawnViewer(
                        rerun::SpawnError::ExecutableNotFoundInPath { .. },
                    ) => VizError::ViewerNotFound,
                    e => fail(&target, e),
                })?;
            Ok(Opened {
                rec,
                target,
                saved_to: None,
            })
        }
        Sink::Auto { scenario } => {
            if viewer_listening() {
                grpc(rerun::DEFAULT_CONNECT_URL.to_owned())
            } else {
                let path = default_file(scenario);
                if let Some(dir) = path.parent() {
                    std::fs::create_dir_all(dir).map_err(|source| VizError::Dir {
                        path: dir.to_owned(),
                        source,
                    })?;
                }
                file(&path)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utc_stamps() {
        assert_eq!(utc_stamp(0), "19700101-000000");
        assert_eq!(utc_stamp(951_782_400), "20000229-000000");
        assert_eq!(utc_stamp(1_798_761_599), "20261231-235959");
    }

    #[test]
    fn default_file_is_under_runs_and_named_after_the_scenario() {
        let p = default_file("scenarios/my helix.toml");
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        assert!(p.starts_with("runs"), "{p:?}");
        assert!(
            name.starts_with("my_helix-") && name.ends_with(".rrd"),
            "{name}"
        );
    }

    #[test]
    fn connect_accepts_addresses_and_urls() {
        assert_eq!(
            connect_url("127.0.0.1:9876"),
            "rerun+http://127.0.0.1:9876/proxy"
        );
        assert_eq!(
            connect_url("rerun+http://h:1/proxy"),
            "rerun+http://h:1/proxy"
        );
    }
}
