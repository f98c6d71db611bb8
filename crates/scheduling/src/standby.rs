//! Changing a running process's real-time priority: the safety net's warm fallback waits one
//! FIFO priority below the loop, so that its shadow commands never take a CPU from the plant,
//! the estimator or the active controller, and the supervisor raises it to the loop's priority
//! when it takes over (and lowers a kept offender in its place).

use crate::sys;
use std::io;

/// Moves every SCHED_FIFO thread of process `pid` to static priority `priority`, keeping each
/// thread's flags (reset-on-fork); threads at another policy are left alone, so a process the
/// rig never raised (an external controller, or any process when real time is off) is not
/// touched. Returns how many threads moved.
///
/// # Errors
/// The OS error: the process's thread list cannot be read (it has exited), or the kernel
/// refuses the change (`EPERM` without CAP_SYS_NICE). A thread that exits meanwhile is skipped.
pub fn move_fifo_threads(pid: u32, priority: u8) -> io::Result<usize> {
    let mut moved = 0;
    for entry in std::fs::read_dir(format!("/proc/{pid}/task"))? {
        let Some(tid) = entry?
            .file_name()
            .to_str()
            .and_then(|t| t.parse::<i32>().ok())
        else {
            continue;
        };
        match sys::raw_scheduler_of(tid) {
            Ok((policy, _)) if sys::is_fifo(policy) => {
                match sys::set_scheduler_of(tid, policy, i32::from(priority)) {
                    Ok(()) => moved += 1,
                    Err(e) if e.raw_os_error() == Some(libc::ESRCH) => {}
                    Err(e) => return Err(e),
                }
            }
            Ok(_) => {}
            Err(e) if e.raw_os_error() == Some(libc::ESRCH) => {}
            Err(e) => return Err(e),
        }
    }
    Ok(moved)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A child process (`sleep`), raised to FIFO 10 by this test, moves to 12; without the
    /// privilege (the fallback path) it stays at SCHED_OTHER and nothing moves.
    #[test]
    fn a_raised_process_moves_and_an_unraised_one_is_left_alone() {
        let mut child = std::process::Command::new("sleep")
            .arg("30")
            .spawn()
            .expect("sleep");
        let pid = child.id();
        let tid = i32::try_from(pid).expect("pid");
        let raised = sys::set_scheduler_of(tid, sys::SCHED_FIFO, 10);
        let moved = move_fifo_threads(pid, 12);
        let after = sys::raw_scheduler_of(tid);
        let _ = child.kill();
        let _ = child.wait();
        match raised {
            Ok(()) => {
                assert_eq!(moved.expect("move"), 1, "sleep has one thread");
                let (policy, priority) = after.expect("read back");
                assert!(sys::is_fifo(policy));
                assert_eq!(priority, 12);
            }
            Err(e) => {
                eprintln!("no privilege for SCHED_FIFO ({e}): the unraised path only");
                assert_eq!(moved.expect("move"), 0);
                assert_eq!(after.expect("read back"), (sys::SCHED_OTHER, 0));
            }
        }
    }

    #[test]
    fn a_process_that_does_not_exist_is_an_error() {
        // Above the kernel's pid_max (at most 2²²).
        assert!(move_fifo_threads(u32::MAX - 1, 10).is_err());
    }
}
