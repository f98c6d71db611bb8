//! The few scheduler system calls that neither the standard library nor `rustix` wraps:
//! `sched_setscheduler`, `sched_getscheduler` and `sched_getparam`, for one thread (tid 0 is
//! "this thread" on Linux). Each is one `libc` call on a local `sched_param`; the `unsafe` is
//! confined to those three lines.

use std::io;

/// Linux scheduling policy numbers (`<linux/sched.h>`).
pub const SCHED_OTHER: i32 = libc::SCHED_OTHER;
/// First-in first-out real-time policy.
pub const SCHED_FIFO: i32 = libc::SCHED_FIFO;
/// The flag `sched_getscheduler` may OR into the policy: children start at SCHED_OTHER.
const RESET_ON_FORK: i32 = libc::SCHED_RESET_ON_FORK;

/// Sets the calling thread's policy and static priority; `reset_on_fork` makes every thread
/// and process it creates afterwards start at SCHED_OTHER, nice 0 (`sched(7)`).
///
/// # Errors
/// The OS error: `EPERM` without CAP_SYS_NICE or an `RLIMIT_RTPRIO` of at least `priority`,
/// `EINVAL` for a priority outside the policy's range.
pub(crate) fn set_scheduler(policy: i32, priority: i32, reset_on_fork: bool) -> io::Result<()> {
    let flags = if reset_on_fork { RESET_ON_FORK } else { 0 };
    set_scheduler_of(0, policy | flags, priority)
}

/// Sets thread `tid`'s policy (with its flags, as [`raw_scheduler_of`] reads them) and static
/// priority; tid 0 is the calling thread.
///
/// # Errors
/// As [`set_scheduler`], and `ESRCH` for a thread that has exited.
pub(crate) fn set_scheduler_of(tid: i32, policy_and_flags: i32, priority: i32) -> io::Result<()> {
    let param = libc::sched_param {
        sched_priority: priority,
    };
    // SAFETY: `param` is a valid, initialized `sched_param` that outlives the call; the
    // kernel only reads it, and answers ESRCH for a tid that does not exist.
    #[allow(unsafe_code)]
    let rc = unsafe { libc::sched_setscheduler(tid, policy_and_flags, &raw const param) };
    if rc == 0 {
        Ok(())
    } else {
        Err(io::Error::last_os_error())
    }
}

/// The calling thread's policy (the reset-on-fork flag masked off) and static priority.
///
/// # Errors
/// The OS error (none is expected for the calling thread).
pub(crate) fn scheduler() -> io::Result<(i32, i32)> {
    raw_scheduler_of(0).map(|(policy, priority)| (policy & !RESET_ON_FORK, priority))
}

/// Thread `tid`'s policy, its flags included, and static priority; tid 0 is the calling thread.
///
/// # Errors
/// The OS error (`ESRCH` for a thread that has exited).
pub(crate) fn raw_scheduler_of(tid: i32) -> io::Result<(i32, i32)> {
    // SAFETY: no pointer is passed; the kernel answers ESRCH for a tid that does not exist.
    #[allow(unsafe_code)]
    let policy = unsafe { libc::sched_getscheduler(tid) };
    if policy < 0 {
        return Err(io::Error::last_os_error());
    }
    let mut param = libc::sched_param { sched_priority: 0 };
    // SAFETY: `param` is a valid, writable `sched_param` that outlives the call.
    #[allow(unsafe_code)]
    let rc = unsafe { libc::sched_getparam(tid, &raw mut param) };
    if rc != 0 {
        return Err(io::Error::last_os_error());
    }
    Ok((policy, param.sched_priority))
}

/// Whether a raw policy (as [`raw_scheduler_of`] reads it) is SCHED_FIFO.
pub(crate) fn is_fifo(raw_policy: i32) -> bool {
    raw_policy & !RESET_ON_FORK == SCHED_FIFO
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_test_thread_reads_its_own_policy() {
        let (policy, priority) = scheduler().expect("sched_getscheduler of this thread");
        // The test harness runs at whatever the shell gave it; SCHED_OTHER has priority 0.
        if policy == SCHED_OTHER {
            assert_eq!(priority, 0);
        } else {
            assert!((1..=99).contains(&priority), "{policy} {priority}");
        }
    }

    #[test]
    fn an_out_of_range_priority_is_refused_with_einval() {
        let e = set_scheduler(SCHED_FIFO, 1000, false).expect_err("priority 1000");
        assert_eq!(e.raw_os_error(), Some(libc::EINVAL));
    }
}
