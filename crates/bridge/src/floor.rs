//! The bridge's floor: a raw Zenoh ping-pong over the link's own configuration ([`link::open`],
//! [`link::publisher`]: peer mode, express, real-time priority, blocking), with no iceoryx2 and
//! no relay logic. One session listens and echoes each ping; the other connects, sends one
//! command-sized frame at a time at the loop's period and times its echo. Its round trip is
//! what no bridged loop over the same endpoint can beat (`helirig bench --remote` sets the
//! bridge's link round trip beside it).

use core::time::Duration;
use std::sync::mpsc;
use std::time::Instant;

use zenoh::Wait;
use zenoh::sample::Sample;

use crate::error::BridgeError;
use crate::link::{self, Role, zenoh_err};

/// Bytes of one ping: a frame carrying a Command, as the bridge's return leg does.
pub const PING_BYTES: usize = crate::frame::HEADER_LEN + size_of::<wire::Command>();
/// How long the first ping may take to come back (the connecting session's retries).
const CONNECT_WAIT: Duration = Duration::from_secs(5);
/// A ping not echoed within this long is lost (counted, not timed).
const ECHO_WAIT: Duration = Duration::from_secs(1);

/// What the ping-pong measured.
#[derive(Debug, Clone, PartialEq)]
pub struct PingPong {
    /// Round trips, µs, in order.
    pub round_trip_us: Vec<f64>,
    /// Pings never echoed.
    pub lost: usize,
}

fn ping(seq: u64) -> Vec<u8> {
    let mut bytes = vec![0u8; PING_BYTES];
    bytes[..8].copy_from_slice(&seq.to_le_bytes());
    bytes
}

fn seq_of(sample: &Sample) -> Option<u64> {
    let bytes = sample.payload().to_bytes();
    Some(u64::from_le_bytes(bytes.get(..8)?.try_into().ok()?))
}

/// Times `count` pings, `period` apart, over the plain `endpoint` (`tcp/HOST:PORT`, as the
/// bench's loopback bridge listens on; both sessions in
/// this process, the echo on Zenoh's own threads as the remote bridge's relays are).
///
/// # Errors
/// [`BridgeError::Zenoh`] if a session or a port cannot be opened; [`BridgeError::NoEcho`] if
/// the first ping is not echoed within 5 s.
pub fn ping_pong(endpoint: &str, count: usize, period: Duration) -> Result<PingPong, BridgeError> {
    let root = format!("helirig/floor/{}", std::process::id());
    let (ping_key, pong_key) = (format!("{root}/ping"), format!("{root}/pong"));
    let echo_side = link::open(Role::Listen, endpoint, None)?;
    let echo = link::publisher(&echo_side, pong_key.clone())?;
    let _echoing = echo_side
        .declare_subscriber(ping_key.clone())
        .callback(move |s: Sample| {
            let _ = echo.put(s.payload().clone()).wait();
        })
        .wait()
        .map_err(zenoh_err("declare the echo"))?;
    let ping_side = link::open(Role::Connect(CONNECT_WAIT), endpoint, None)?;
    let pinger = link::publisher(&ping_side, ping_key)?;
    let (tx, rx) = mpsc::channel::<u64>();
    let _pongs = ping_side
        .declare_subscriber(pong_key)
        .callback(move |s: Sample| {
            if let Some(seq) = seq_of(&s) {
                let _ = tx.send(seq);
            }
        })
        .wait()
        .map_err(zenoh_err("declare the pong subscriber"))?;
    let put = |seq: u64| pinger.put(ping(seq)).wait().map_err(zenoh_err("ping"));
    // Connected when a ping comes back (declarations take a moment to reach the other side).
    let start = Instant::now();
    loop {
        put(0)?;
        if rx.recv_timeout(Duration::from_millis(50)) == Ok(0) {
            break;
        }
        if start.elapsed() > CONNECT_WAIT {
            return Err(BridgeError::NoEcho {
                endpoint: endpoint.to_owned(),
                waited_s: CONNECT_WAIT.as_secs_f64(),
            });
        }
    }
    while rx.try_recv().is_ok() {}
    let mut out = PingPong {
        round_trip_us: Vec::with_capacity(count),
        lost: 0,
    };
    let mut next = Instant::now();
    for seq in 1..=count as u64 {
        next += period;
        let sent = Instant::now();
        put(seq)?;
        loop {
            match rx.recv_timeout(ECHO_WAIT.saturating_sub(sent.elapsed())) {
                Ok(s) if s == seq => {
                    out.round_trip_us.push(sent.elapsed().as_secs_f64() * 1e6);
                    break;
                }
                Ok(_) => {}
                Err(_) => {
                    out.lost += 1;
                    break;
                }
            }
        }
        std::thread::sleep(next.saturating_duration_since(Instant::now()));
    }
    Ok(out)
}
