//! The lockstep floor: a ring of four processes passing one token around through the loop's
//! own path — a `Tick`-sized sample published on an iceoryx2 service and a notify on the next
//! process's wake event, waited for with the nodes' `Waiter` and the lockstep spin — doing no
//! work. One lap is four hops, as one lockstep tick is (supervisor → plant → estimator →
//! controller → supervisor), so laps/s is the rate no lockstep rig on this machine can beat.
//!
//! The processes are the helirig binary itself (`helirig ring-node`, hidden). Process 0 starts
//! the token, counts the laps and prints its figure as one JSON line; the others pass the token
//! on. A lap number of [`STOP`] ends them all.

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};
use wire::ports::{self, open_event_named, open_pubsub_named};
use wire::{RunDomain, SampleHeader, Tick, Topic, WireError};

/// Processes in the ring (the lockstep rig's four: supervisor, plant, estimator, controller).
pub const RING_SIZE: usize = 4;
/// The lap number that stops the ring.
pub const STOP: u64 = u64::MAX;
/// Laps before the timed ones (connections made, caches warm).
const WARMUP_LAPS: u64 = 200;
/// A process that sees no token this long gives up (its ring is broken).
const IDLE_TIMEOUT: Duration = Duration::from_secs(10);
/// How often process 0 re-sends the first token until the ring is connected.
const CONNECT_RETRY: Duration = Duration::from_millis(20);

/// What process 0 measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RingRate {
    /// Timed laps.
    pub laps: u64,
    /// Their wall time, s.
    pub elapsed_s: f64,
    /// Laps per second: the lockstep floor in ticks/s.
    pub laps_per_s: f64,
}

/// The hop into process `index`: its sample service and its wake event.
fn hop_names(domain: &RunDomain, index: usize) -> (String, String) {
    let root = format!("helirig/{}/ring", domain.run_id);
    (format!("{root}/{index}"), format!("{root}/wake/{index}"))
}

fn token(lap: u64) -> Tick {
    let mut t: Tick = bytemuck::Zeroable::zeroed();
    t.header = SampleHeader::new(lap, 0.0, 0);
    t
}

/// The body of `helirig ring-node`: process `index` of the ring in `domain`. Process 0 returns
/// the rate of `laps` timed laps; the others return `None` once the stop token passed them.
///
/// # Errors
/// [`WireError`] if a service cannot be opened or used, or if no token arrives for 10 s.
pub fn ring_node(
    domain: &RunDomain,
    index: usize,
    laps: u64,
    spin: Duration,
) -> Result<Option<RingRate>, WireError> {
    let node = ports::create_node(domain, &format!("ring-{index}"))?;
    let (own_samples, own_wake) = hop_names(domain, index);
    let (next_samples, next_wake) = hop_names(domain, (index + 1) % RING_SIZE);
    let input = ports::subscriber(
        &open_pubsub_named::<Tick>(&node, &own_samples)?,
        ports::NODE_SUBSCRIBER_BUFFER,
    )?;
    let waiter =
        wire::wake::Waiter::new(ports::listener(&open_event_named(&node, &own_wake)?)?, spin);
    let output = ports::publisher(&open_pubsub_named::<Tick>(&node, &next_samples)?)?;
    let wake_next = ports::notifier(&open_event_named(&node, &next_wake)?)?;
    let pass = |lap: u64| -> Result<(), WireError> {
        ports::send(&output, token(lap))?;
        ports::notify(&wake_next, Topic::Tick).map(drop)
    };
    let next_token = || -> Result<Option<u64>, WireError> {
        let mut got = None;
        let arrived = waiter.wait(IDLE_TIMEOUT, || -> Result<bool, WireError> {
            got = ports::receive_next(&input)?.map(|t| t.header.tick);
            Ok(got.is_some())
        })?;
        Ok(if arrived { got } else { None })
    };
    if index != 0 {
        loop {
            let lap = next_token()?.ok_or_else(|| broken(index))?;
            pass(lap)?;
            if lap == STOP {
                return Ok(None);
            }
        }
    }
    // Process 0: send lap 0 until it comes back (the others may still be connecting).
    let mut sent_at = Instant::now();
    pass(0)?;
    let mut lap = 0;
    let mut timed_from: Option<Instant> = None;
    loop {
        let got = match ports::receive_next(&input)? {
            Some(t) => Some(t.header.tick),
            None if lap == 0 => {
                if sent_at.elapsed() > CONNECT_RETRY {
                    pass(0)?;
                    sent_at = Instant::now();
                }
                std::thread::yield_now();
                continue;
            }
            None => next_token()?,
        };
        // A duplicate of a connection attempt is dropped where it returns.
        if got.ok_or_else(|| broken(index))? != lap {
            continue;
        }
        lap += 1;
        if lap == WARMUP_LAPS {
            timed_from = Some(Instant::now());
        }
        if lap == WARMUP_LAPS + laps {
            let elapsed_s = timed_from.map_or(0.0, |t| t.elapsed().as_secs_f64());
            pass(STOP)?;
            return Ok(Some(RingRate {
                laps,
                elapsed_s,
                laps_per_s: laps as f64 / elapsed_s,
            }));
        }
        pass(lap)?;
    }
}

fn broken(index: usize) -> WireError {
    WireError::Config {
        reason: format!(
            "ring process {index}: no token for {} s (the ring is broken)",
            IDLE_TIMEOUT.as_secs()
        ),
    }
}

/// Why the ring could not be measured.
#[derive(Debug, thiserror::Error)]
pub enum RingError {
    /// A ring process could not be started.
    #[error("starting ring process {index} ({exe}): {source}")]
    Spawn {
        /// Which process.
        index: usize,
        /// The program.
        exe: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// A ring process failed.
    #[error("ring process {index} failed ({status}): {stderr}")]
    Failed {
        /// Which process.
        index: usize,
        /// Its exit status.
        status: std::process::ExitStatus,
        /// What it printed on stderr.
        stderr: String,
    },
    /// Process 0 printed no rate.
    #[error("ring process 0 printed no rate: {0}")]
    NoRate(String),
}

/// Runs the ring of [`RING_SIZE`] processes (`exe ring-node`) for `laps` timed laps in a
/// fresh domain, waits for all of them and closes the domain.
///
/// # Errors
/// [`RingError`] if a process cannot be started, fails, or process 0 prints no rate.
pub fn measure(exe: &std::path::Path, laps: u64, spin: Duration) -> Result<RingRate, RingError> {
    let domain = RunDomain::generate();
    let mut children = Vec::with_capacity(RING_SIZE);
    for index in (0..RING_SIZE).rev() {
        let child = Command::new(exe)
            .args(["ring-node", "--run", &domain.to_arg()])
            .args(["--index", &index.to_string(), "--laps", &laps.to_string()])
            .args(["--spin-us", &spin.as_micros().to_string()])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|source| RingError::Spawn {
                index,
                exe: exe.display().to_string(),
                source,
            })?;
        children.push((index, child));
    }
    let mut rate = None;
    let mut failure = None;
    for (index, child) in children {
        let out = child.wait_with_output();
        match out {
            Ok(o) if o.status.success() => {
                if index == 0 {
                    let line = String::from_utf8_lossy(&o.stdout).trim().to_owned();
                    rate = Some(serde_json::from_str::<RingRate>(&line).map_err(|_| line));
                }
            }
            Ok(o) => {
                failure.get_or_insert(RingError::Failed {
                    index,
                    status: o.status,
                    stderr: String::from_utf8_lossy(&o.stderr).trim().to_owned(),
                });
            }
            Err(source) => {
                failure.get_or_insert(RingError::Spawn {
                    index,
                    exe: exe.display().to_string(),
                    source,
                });
            }
        }
    }
    // Every process is reaped: nothing of the ring is alive, so its domain can go.
    let _ = domain.close_domain();
    if let Some(f) = failure {
        return Err(f);
    }
    match rate {
        Some(Ok(r)) => Ok(r),
        Some(Err(line)) => Err(RingError::NoRate(line)),
        None => Err(RingError::NoRate(String::new())),
    }
}
