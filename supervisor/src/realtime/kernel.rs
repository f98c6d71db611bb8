//! What the kernel offers and what it did to a thread, read from `/proc` and `/sys`: whether
//! the kernel is PREEMPT_RT, its real-time throttling budget, a thread's page faults and
//! context switches, and the CPU time the hypervisor took from this machine (steal). These are
//! the figures that explain a late tick: a fault or a switch in the clock thread is the rig's
//! doing; steal is the host's.

use serde::{Deserialize, Serialize};

/// The kernel's real-time properties.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct KernelInfo {
    /// `uname -r`.
    pub release: String,
    /// A PREEMPT_RT kernel (`/sys/kernel/realtime` is 1, or `uname -v` says PREEMPT_RT).
    pub preempt_rt: bool,
    /// The preemption model `uname -v` names (`PREEMPT_RT`, `PREEMPT_DYNAMIC`, `PREEMPT`, …).
    pub preemption: String,
    /// `/proc/sys/kernel/sched_rt_runtime_us`: real-time tasks may use this much of every
    /// `sched_rt_period_us` per CPU before they are throttled (-1: never), µs.
    pub rt_runtime_us: Option<i64>,
    /// `/proc/sys/kernel/sched_rt_period_us`, µs.
    pub rt_period_us: Option<i64>,
}

fn read_trimmed(path: &str) -> Option<String> {
    std::fs::read_to_string(path)
        .ok()
        .map(|s| s.trim().to_owned())
}

impl KernelInfo {
    /// Reads the running kernel's properties.
    pub fn read() -> Self {
        let version = read_trimmed("/proc/sys/kernel/version").unwrap_or_default();
        let release = read_trimmed("/proc/sys/kernel/osrelease").unwrap_or_default();
        let sys_flag = read_trimmed("/sys/kernel/realtime").is_some_and(|s| s == "1");
        Self::from_parts(&release, &version, sys_flag)
    }

    /// The properties from `uname -r`, `uname -v` and the `/sys/kernel/realtime` flag.
    pub fn from_parts(release: &str, version: &str, sys_realtime: bool) -> Self {
        let preemption = ["PREEMPT_RT", "PREEMPT_DYNAMIC", "PREEMPT_LAZY", "PREEMPT"]
            .into_iter()
            .find(|p| version.split_whitespace().any(|w| w == *p))
            .unwrap_or("none named")
            .to_owned();
        let num = |p: &str| read_trimmed(p).and_then(|s| s.parse().ok());
        Self {
            release: release.to_owned(),
            preempt_rt: sys_realtime || preemption == "PREEMPT_RT",
            preemption,
            rt_runtime_us: num("/proc/sys/kernel/sched_rt_runtime_us"),
            rt_period_us: num("/proc/sys/kernel/sched_rt_period_us"),
        }
    }

    /// One line for the user.
    pub fn describe(&self) -> String {
        if self.preempt_rt {
            format!("kernel {} is PREEMPT_RT", self.release)
        } else {
            format!(
                "kernel {} is not PREEMPT_RT ({}): expect occasional wake-ups late by up to a \
                 few ms under load",
                self.release, self.preemption
            )
        }
    }
}

/// What the kernel counted for one thread (`/proc/thread-self/stat` and `status`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ThreadCounters {
    /// Page faults served without I/O.
    pub minor_faults: u64,
    /// Page faults that needed I/O.
    pub major_faults: u64,
    /// Times the thread gave up the CPU by blocking or sleeping.
    pub voluntary_switches: u64,
    /// Times the thread was preempted.
    pub involuntary_switches: u64,
}

impl ThreadCounters {
    /// The calling thread's counters (zero if `/proc` is not readable).
    pub fn of_this_thread() -> Self {
        let stat = std::fs::read_to_string("/proc/thread-self/stat").unwrap_or_default();
        let status = std::fs::read_to_string("/proc/thread-self/status").unwrap_or_default();
        Self::parse(&stat, &status)
    }

    /// Parses a `stat` line (fields after the parenthesized command name) and a `status` text.
    pub fn parse(stat: &str, status: &str) -> Self {
        // Fields after ") ": 1 state, ..., 8 minflt, 10 majflt (proc_pid_stat(5) fields 10, 12).
        let rest = stat.rsplit_once(") ").map_or("", |(_, r)| r);
        let field = |i: usize| {
            rest.split_whitespace()
                .nth(i)
                .and_then(|v| v.parse().ok())
                .unwrap_or(0)
        };
        let status_field = |name: &str| {
            status
                .lines()
                .find_map(|l| l.strip_prefix(name))
                .and_then(|v| v.trim().parse().ok())
                .unwrap_or(0)
        };
        Self {
            minor_faults: field(7),
            major_faults: field(9),
            voluntary_switches: status_field("voluntary_ctxt_switches:"),
            involuntary_switches: status_field("nonvoluntary_ctxt_switches:"),
        }
    }

    /// `self − earlier`, per counter.
    pub fn since(&self, earlier: &Self) -> Self {
        Self {
            minor_faults: self.minor_faults.saturating_sub(earlier.minor_faults),
            major_faults: self.major_faults.saturating_sub(earlier.major_faults),
            voluntary_switches: self
                .voluntary_switches
                .saturating_sub(earlier.voluntary_switches),
            involuntary_switches: self
                .involuntary_switches
                .saturating_sub(earlier.involuntary_switches),
        }
    }
}

/// CPU time the hypervisor ran something else instead of this machine's CPUs, summed over
/// CPUs, ms (`/proc/stat`, the `steal` column, in `USER_HZ` = 100 ticks/s), if reported.
pub fn steal_ms() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/stat").ok()?;
    parse_steal_ms(&stat)
}

/// [`steal_ms`] from the text of `/proc/stat`.
pub fn parse_steal_ms(stat: &str) -> Option<f64> {
    let line = stat.lines().find(|l| l.starts_with("cpu "))?;
    let steal: u64 = line.split_whitespace().nth(8)?.parse().ok()?;
    // USER_HZ is 100 on every Linux architecture helirig builds for.
    Some(steal as f64 * 10.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preempt_rt_is_read_from_the_version_or_the_sys_flag() {
        let rt = KernelInfo::from_parts("6.6.1-rt15", "#1 SMP PREEMPT_RT Tue Jan 2", false);
        assert!(rt.preempt_rt);
        assert_eq!(rt.preemption, "PREEMPT_RT");
        let dynamic = KernelInfo::from_parts("6.18.44", "#1 SMP PREEMPT_DYNAMIC @0", false);
        assert!(!dynamic.preempt_rt);
        assert_eq!(dynamic.preemption, "PREEMPT_DYNAMIC");
        assert!(dynamic.describe().contains("not PREEMPT_RT"));
        assert!(KernelInfo::from_parts("6.12", "#1 SMP", true).preempt_rt);
    }

    #[test]
    fn thread_counters_come_from_stat_and_status() {
        // A real /proc/thread-self/stat line: the command may contain spaces and parentheses.
        let stat = "4242 (helirig (x) y) R 1 2 3 0 -1 4194560 1234 0 56 0 7 8 0 0 20 0 1 0";
        let status =
            "Name:\thelirig\nvoluntary_ctxt_switches:\t99\nnonvoluntary_ctxt_switches:\t3\n";
        let c = ThreadCounters::parse(stat, status);
        assert_eq!(
            c,
            ThreadCounters {
                minor_faults: 1234,
                major_faults: 56,
                voluntary_switches: 99,
                involuntary_switches: 3,
            }
        );
        let later = ThreadCounters {
            minor_faults: 1240,
            ..c
        };
        assert_eq!(later.since(&c).minor_faults, 6);
        assert_eq!(later.since(&c).voluntary_switches, 0);
    }

    #[test]
    fn a_sleep_is_a_voluntary_switch_of_this_thread() {
        let before = ThreadCounters::of_this_thread();
        std::thread::sleep(std::time::Duration::from_millis(1));
        let slept = ThreadCounters::of_this_thread().since(&before);
        assert!(slept.voluntary_switches >= 1, "{slept:?}");
    }

    #[test]
    fn steal_is_the_eighth_value_of_the_cpu_line() {
        let stat = "cpu  39493 5600 7439 9320 173 0 56 98 0 0\ncpu0 1 2 3 4 5 6 7 8 9 10\n";
        assert_eq!(parse_steal_ms(stat), Some(980.0));
        assert_eq!(parse_steal_ms("intr 1 2\n"), None);
    }
}
