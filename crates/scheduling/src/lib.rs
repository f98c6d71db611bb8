//! Real-time scheduling of the loop: the supervisor's clock thread and the three node
//! processes run SCHED_FIFO (the supervisor one priority above the nodes), with their memory
//! locked (`mlockall(MCL_CURRENT | MCL_FUTURE)`), a pre-faulted stack and an optional CPU
//! affinity, where the OS permits; otherwise they run at normal priority and say why.
//!
//! Only the loop threads are raised, and they are raised with `SCHED_RESET_ON_FORK`: every
//! thread or process they create afterwards (a swap's design thread, a restarted node before it
//! raises itself, the stderr forwarders) starts at SCHED_OTHER, nice 0. Threads created before
//! the raise (the Rerun logging thread, the key reader) stay at the policy they had.
//!
//! No loop thread busy-waits unboundedly: the clock polls at most the supervisor's `SPIN_LEAD`
//! before a deadline, and a node polls at most `wire::anticipate::LEAD + GRACE` around a due
//! tick (the plant also `REAL_TIME_PLANT_SPIN` for its command), yielding between polls; all
//! other waits block.

pub mod floor;
pub mod kernel;
pub mod load;
mod report;
mod settings;
mod standby;
mod sys;

pub use kernel::{KernelInfo, ThreadCounters};
pub use report::{ClockReport, ClockRun, SchedulingSummary};
pub use settings::Affinity;
pub use settings::RealtimeSettings;
pub use standby::move_fifo_threads;

use serde::{Deserialize, Serialize};

/// Bytes of stack each loop thread touches before it runs, so that its first ticks take no
/// page fault for stack (the loop's deepest path uses far less).
pub(crate) const STACK_PREFAULT_BYTES: usize = 256 * 1024;

/// A scheduling policy as the kernel reports it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Policy {
    /// SCHED_OTHER (normal, time-shared).
    Other,
    /// SCHED_FIFO (real time).
    Fifo,
    /// SCHED_RR (real time, round robin).
    Rr,
    /// SCHED_BATCH.
    Batch,
    /// SCHED_IDLE.
    Idle,
    /// SCHED_DEADLINE.
    Deadline,
    /// A number this build does not know.
    Unknown,
}

impl Policy {
    /// The policy of a Linux policy number (`/proc/PID/sched` prints the same number).
    pub(crate) fn from_number(n: i32) -> Self {
        match n {
            0 => Policy::Other,
            1 => Policy::Fifo,
            2 => Policy::Rr,
            3 => Policy::Batch,
            5 => Policy::Idle,
            6 => Policy::Deadline,
            _ => Policy::Unknown,
        }
    }
}

/// What one loop process (or the supervisor's clock thread) is asked to take.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    /// SCHED_FIFO at this priority; `None`: stay at normal priority.
    pub fifo_priority: Option<u8>,
    /// Lock all memory, present and future.
    pub lock_memory: bool,
    /// Run only on these CPUs; `None`: leave the affinity as it is.
    pub cpus: Option<Vec<usize>>,
    /// Why no real-time scheduling is asked for (lockstep, `--no-rt`), for the report.
    pub why_not: Option<String>,
}

/// What a process actually got, read back from the kernel after asking.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Granted {
    /// The process (`supervisor`, `plant`, `estimator`, `controller-N`).
    pub process: String,
    /// Its process id.
    pub pid: u32,
    /// The loop thread's id (the pid for a node; the supervisor's clock thread otherwise).
    pub tid: u32,
    /// The loop thread's policy.
    pub policy: Policy,
    /// Its static priority (0 for SCHED_OTHER).
    pub priority: i32,
    /// Whether `mlockall(MCL_CURRENT | MCL_FUTURE)` succeeded.
    pub locked_memory: bool,
    /// The CPUs the loop thread may run on.
    pub cpu: Vec<usize>,
    /// What was not granted and why (`None`: everything asked was granted).
    pub note: Option<String>,
}

impl Granted {
    /// Whether the loop thread runs SCHED_FIFO.
    pub fn is_fifo(&self) -> bool {
        self.policy == Policy::Fifo
    }

    /// The policy and priority as the tables print them: `fifo 51`, `other 0`.
    pub fn policy_line(&self) -> String {
        let policy = serde_json::to_value(self.policy)
            .ok()
            .and_then(|v| v.as_str().map(str::to_owned))
            .unwrap_or_default();
        format!("{policy} {}", self.priority)
    }
}

/// How to get real-time scheduling, for the one line printed when it was refused.
pub(crate) const GRANT_HINT: &str = "grant it with `sudo setcap cap_sys_nice,cap_ipc_lock+ep \
$(command -v helirig)`, or an rtprio limit (`ulimit -r 99`; /etc/security/limits.conf: \
`USER - rtprio 99` and `USER - memlock unlimited`), or in a container `--cap-add SYS_NICE \
--ulimit rtprio=99 --ulimit memlock=-1`";

/// The calling thread's CPU affinity.
pub fn current_cpus() -> Vec<usize> {
    rustix::thread::sched_getaffinity(None).map_or_else(
        |_| Vec::new(),
        |set| {
            (0..rustix::thread::CpuSet::MAX_CPU)
                .filter(|c| set.is_set(*c))
                .collect()
        },
    )
}

fn set_cpus(cpus: &[usize]) -> Result<(), String> {
    let mut set = rustix::thread::CpuSet::new();
    for &c in cpus {
        if c >= rustix::thread::CpuSet::MAX_CPU {
            return Err(format!("CPU {c} does not exist"));
        }
        set.set(c);
    }
    rustix::thread::sched_setaffinity(None, &set).map_err(|e| format!("CPUs {cpus:?}: {e}"))
}

/// Whether `mlockall(MCL_FUTURE)` is safe: with CAP_IPC_LOCK or an unlimited RLIMIT_MEMLOCK.
/// Under a finite limit every later allocation beyond it would fail, so memory is not locked.
fn may_lock_memory() -> Result<(), String> {
    let capable = rustix::thread::capabilities(None).is_ok_and(|c| {
        c.effective
            .contains(rustix::thread::CapabilitySet::IPC_LOCK)
    });
    let limit = rustix::process::getrlimit(rustix::process::Resource::Memlock);
    if capable || limit.current.is_none() {
        Ok(())
    } else {
        let kib = limit.current.map_or(0, |b| b / 1024);
        Err(format!(
            "memory not locked: no CAP_IPC_LOCK and RLIMIT_MEMLOCK is {kib} KiB (ulimit -l)"
        ))
    }
}

fn lock_memory() -> Result<(), String> {
    may_lock_memory()?;
    use rustix::mm::MlockAllFlags;
    rustix::mm::mlockall(MlockAllFlags::CURRENT | MlockAllFlags::FUTURE)
        .map_err(|e| format!("mlockall: {e}"))
}

/// Touches [`STACK_PREFAULT_BYTES`] of the calling thread's stack.
#[inline(never)]
fn prefault_stack() {
    let mut stack = [0u8; STACK_PREFAULT_BYTES];
    for page in stack.chunks_mut(4096) {
        page[0] = 1;
    }
    std::hint::black_box(&mut stack);
}

/// Applies `req` to the calling thread (affinity, locked memory, pre-faulted stack, then
/// SCHED_FIFO with reset-on-fork) and reports what the kernel granted. Nothing here fails the
/// run: what is refused is in [`Granted::note`].
pub fn enter(process: &str, req: &Request) -> Granted {
    enter_thread(process, req, true)
}

/// [`enter`] for a process whose every thread is part of the loop (`helirig bridge`: its relay
/// threads and Zenoh's I/O threads carry the loop's samples): SCHED_FIFO *without*
/// reset-on-fork, so that the threads the calling thread creates afterwards inherit it. Call
/// it before they are created. Those threads block when idle (Zenoh's runtime parks its
/// workers; the relays wait on events or channels with timeouts), so none spins unbounded.
pub fn enter_inherited(process: &str, req: &Request) -> Granted {
    enter_thread(process, req, false)
}

fn enter_thread(process: &str, req: &Request, reset_on_fork: bool) -> Granted {
    let mut notes: Vec<String> = req.why_not.iter().cloned().collect();
    if let Some(cpus) = &req.cpus
        && let Err(e) = set_cpus(cpus)
    {
        notes.push(format!("affinity not set: {e}"));
    }
    let mut locked = false;
    if req.lock_memory {
        match lock_memory() {
            Ok(()) => locked = true,
            Err(e) => notes.push(e),
        }
    }
    prefault_stack();
    if let Some(p) = req.fifo_priority
        && let Err(e) = sys::set_scheduler(sys::SCHED_FIFO, i32::from(p), reset_on_fork)
    {
        notes.push(format!("SCHED_FIFO {p} refused: {e}"));
    }
    let (policy, priority) = sys::scheduler().unwrap_or((-1, 0));
    Granted {
        process: process.to_owned(),
        pid: std::process::id(),
        tid: rustix::thread::gettid().as_raw_pid().unsigned_abs(),
        policy: Policy::from_number(policy),
        priority,
        locked_memory: locked,
        cpu: current_cpus(),
        note: (!notes.is_empty()).then(|| notes.join("; ")),
    }
}

/// Puts the calling thread back at SCHED_OTHER on `cpus` (the supervisor after its tick loop,
/// so that what follows — reaping, writing the outputs — competes normally).
pub(crate) fn leave(cpus: &[usize]) {
    // Best effort: a thread that was never raised is already there.
    let _ = sys::set_scheduler(sys::SCHED_OTHER, 0, false);
    if !cpus.is_empty() {
        let _ = set_cpus(cpus);
    }
}

/// The calling thread's policy and priority, as the kernel reports it (the tests' reading).
#[cfg(test)]
pub(crate) fn current_policy() -> (Policy, i32) {
    sys::scheduler().map_or((Policy::Unknown, 0), |(p, prio)| {
        (Policy::from_number(p), prio)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_request_for_nothing_changes_nothing() {
        let before = current_policy();
        let g = enter("test", &Request::default());
        assert_eq!((g.policy, g.priority), before);
        assert!(!g.locked_memory);
        assert_eq!(g.note, None);
        assert_eq!(g.pid, std::process::id());
        assert!(!g.cpu.is_empty());
    }

    #[test]
    fn a_thread_raised_to_fifo_creates_normal_threads_or_says_why_not() {
        // On its own thread: the test harness's threads must stay as they are.
        let (granted, child) = std::thread::spawn(|| {
            let req = Request {
                fifo_priority: Some(10),
                ..Request::default()
            };
            let granted = enter("test", &req);
            let child = std::thread::spawn(current_policy).join().expect("child");
            leave(&[]);
            (granted, child)
        })
        .join()
        .expect("raised thread");
        if granted.is_fifo() {
            assert_eq!(granted.priority, 10);
            assert_eq!(child, (Policy::Other, 0), "reset on fork");
        } else {
            eprintln!("skipped (FIFO not granted here): {:?}", granted.note);
            assert!(
                granted
                    .note
                    .is_some_and(|n| n.contains("SCHED_FIFO 10 refused"))
            );
        }
    }

    #[test]
    fn policy_numbers_are_the_kernels() {
        assert_eq!(Policy::from_number(sys::SCHED_FIFO), Policy::Fifo);
        assert_eq!(Policy::from_number(sys::SCHED_OTHER), Policy::Other);
        assert_eq!(Policy::from_number(42), Policy::Unknown);
    }
}
