//! The machine's one-wake floor, by cyclictest's method: a thread at a given policy and
//! priority sleeps to absolute deadlines t0 + k·period on `CLOCK_MONOTONIC`
//! (`clock_nanosleep(TIMER_ABSTIME)`) and measures, at each wake, how late it woke.
//!
//! This is what one timed wake-up costs on this machine under its current load; the rig's
//! real-time figures are judged as ratios to it, measured in the same sitting, because the
//! floor of a virtual machine moves with its host (43–441 µs p99 on the same VM type).

use std::time::Duration;

use rustix::thread::clock_nanosleep_absolute;
use rustix::time::{ClockId, Timespec, clock_gettime};

use crate::{Granted, Request};

/// What one floor measurement found.
#[derive(Debug, Clone, PartialEq)]
pub struct WakeFloor {
    /// What the measuring thread was granted (policy, priority, CPUs, locked memory).
    pub granted: Granted,
    /// How late each wake-up was, µs, in order.
    pub latency_us: Vec<f64>,
}

/// Nanoseconds of a `Timespec`.
fn ns(t: Timespec) -> i128 {
    i128::from(t.tv_sec) * 1_000_000_000 + i128::from(t.tv_nsec)
}

fn timespec(ns: i128) -> Timespec {
    Timespec {
        tv_sec: (ns / 1_000_000_000) as i64,
        tv_nsec: (ns % 1_000_000_000) as i64,
    }
}

/// Measures `wakes` wake-ups `period` apart on a new thread that first takes `req` (as the
/// supervisor's clock thread does: [`crate::enter`]), like `cyclictest -m -p P -i PERIOD -l N`
/// on one thread. The first wake is one period after the start.
///
/// # Errors
/// The OS error if the thread cannot be spawned or a sleep fails (other than by a signal,
/// which is retried).
pub fn one_wake(req: &Request, period: Duration, wakes: usize) -> std::io::Result<WakeFloor> {
    let req = req.clone();
    let period_ns = i128::try_from(period.as_nanos()).unwrap_or(i128::MAX);
    let handle = std::thread::Builder::new()
        .name("wake-floor".into())
        .spawn(move || -> std::io::Result<WakeFloor> {
            let granted = crate::enter("wake floor", &req);
            let mut latency_us = Vec::with_capacity(wakes);
            let mut next = ns(clock_gettime(ClockId::Monotonic)) + period_ns;
            for _ in 0..wakes {
                let due = timespec(next);
                loop {
                    match clock_nanosleep_absolute(ClockId::Monotonic, &due) {
                        Ok(()) => break,
                        Err(rustix::io::Errno::INTR) => continue,
                        Err(e) => return Err(e.into()),
                    }
                }
                let now = ns(clock_gettime(ClockId::Monotonic));
                latency_us.push((now - next) as f64 / 1e3);
                next += period_ns;
            }
            Ok(WakeFloor {
                granted,
                latency_us,
            })
        })?;
    handle
        .join()
        .map_err(|_| std::io::Error::other("the wake-floor thread panicked"))?
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_wake_is_measured_and_none_is_early() {
        let floor = one_wake(&Request::default(), Duration::from_millis(1), 50)
            .expect("wake floor at normal priority");
        assert_eq!(floor.latency_us.len(), 50);
        // An absolute sleep never returns before its deadline (POSIX clock_nanosleep).
        assert!(floor.latency_us.iter().all(|l| *l >= 0.0), "{floor:?}");
        assert_eq!(floor.granted.process, "wake floor");
    }

    #[test]
    fn timespecs_round_trip_through_nanoseconds() {
        for v in [0_i128, 999_999_999, 1_000_000_000, 123_456_789_012_345] {
            assert_eq!(ns(timespec(v)), v);
        }
    }
}
