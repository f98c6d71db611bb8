//! The supervisor's side of real-time scheduling: raising its clock thread for the tick loop
//! (and putting it back), the one line the user sees about it, and the `scheduling` object of
//! the run summary: what every process got, the kernel, and what the clock thread went through.

use crate::{GRANT_HINT, Granted, KernelInfo, RealtimeSettings, ThreadCounters, kernel};
use serde::{Deserialize, Serialize};

/// The clock thread while it runs the tick loop.
#[derive(Debug)]
pub struct ClockRun {
    requested: bool,
    kernel: KernelInfo,
    granted: Granted,
    before: ThreadCounters,
    steal_before_ms: Option<f64>,
}

/// What the supervisor's clock thread got, and its page faults, context switches and the
/// machine's steal time during the tick loop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClockReport {
    /// Whether real-time scheduling was asked for this run.
    pub requested: bool,
    /// The kernel.
    pub kernel: KernelInfo,
    /// What the clock thread got.
    pub granted: Granted,
    /// Its counters over the tick loop.
    pub tick_loop: ThreadCounters,
    /// CPU time the hypervisor took from this machine during the tick loop, ms (all CPUs).
    pub steal_ms: Option<f64>,
}

impl ClockRun {
    /// Raises the calling (clock) thread per `settings` (nothing in lockstep) and says so: one
    /// line on stderr when real-time scheduling was asked and not (fully) granted, and with
    /// `verbose`, what was granted and whether the kernel is PREEMPT_RT.
    pub fn enter(settings: &RealtimeSettings, lockstep: bool, verbose: bool) -> Self {
        let req = settings.supervisor_request(lockstep);
        let requested = req.fifo_priority.is_some();
        let kernel = KernelInfo::read();
        let granted = crate::enter("supervisor", &req);
        if requested {
            let note = granted.note.as_deref().unwrap_or("");
            if !granted.is_fifo() {
                eprintln!(
                    "helirig: real-time scheduling not granted ({note}); the run goes on at \
                     normal priority; {GRANT_HINT}"
                );
            } else if granted.note.is_some() {
                eprintln!(
                    "helirig: real time: SCHED_FIFO {}, but {note}",
                    granted.priority
                );
            } else if verbose {
                eprintln!(
                    "helirig: real time: clock SCHED_FIFO {}, nodes {}, memory locked; {}",
                    granted.priority,
                    settings.priority,
                    kernel.describe()
                );
            }
        }
        Self {
            requested,
            kernel,
            granted,
            before: ThreadCounters::of_this_thread(),
            steal_before_ms: kernel::steal_ms(),
        }
    }

    /// Ends the tick loop: the thread goes back to SCHED_OTHER on `inherited_cpus` (the CPUs
    /// the supervisor ran on before its clock thread was pinned).
    pub fn leave(self, settings: &RealtimeSettings, inherited_cpus: &[usize]) -> ClockReport {
        let tick_loop = ThreadCounters::of_this_thread().since(&self.before);
        let steal_ms = kernel::steal_ms()
            .zip(self.steal_before_ms)
            .map(|(after, before)| after - before);
        if self.requested || settings.cpus.supervisor.is_some() {
            crate::leave(inherited_cpus);
        }
        ClockReport {
            requested: self.requested,
            kernel: self.kernel,
            granted: self.granted,
            tick_loop,
            steal_ms,
        }
    }
}

/// The `scheduling` object of the run summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SchedulingSummary {
    /// Whether real-time scheduling was asked (real-time run, not `--no-rt`).
    pub requested: bool,
    /// The kernel.
    pub kernel: KernelInfo,
    /// What each process got: the supervisor's clock thread first, then every node that
    /// reported (its own reading after asking, printed with its counters at exit).
    pub processes: Vec<Granted>,
    /// The clock thread during the tick loop.
    pub clock_thread: ThreadCounters,
    /// Steal time during the tick loop, ms summed over CPUs.
    pub steal_ms: Option<f64>,
}

impl SchedulingSummary {
    /// From the clock's report and what each node reported it got (`None`: a node that
    /// printed no report, e.g. one that was killed).
    pub fn of<'a>(
        clock: &ClockReport,
        nodes: impl IntoIterator<Item = Option<&'a Granted>>,
    ) -> Self {
        let reported = nodes.into_iter().flatten().cloned();
        Self {
            requested: clock.requested,
            kernel: clock.kernel.clone(),
            processes: std::iter::once(clock.granted.clone())
                .chain(reported)
                .collect(),
            clock_thread: clock.tick_loop,
            steal_ms: clock.steal_ms,
        }
    }

    /// One line for the end-of-run table: `supervisor fifo 51, plant fifo 50, …; memory
    /// locked 4/4`.
    pub fn line(&self) -> String {
        let each: Vec<String> = self
            .processes
            .iter()
            .map(|g| format!("{} {}", g.process, g.policy_line()))
            .collect();
        let locked = self.processes.iter().filter(|g| g.locked_memory).count();
        format!(
            "{}; memory locked {locked}/{}",
            each.join(", "),
            self.processes.len()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Policy;

    fn granted(process: &str, policy: Policy, priority: i32) -> Granted {
        Granted {
            process: process.into(),
            pid: 1,
            tid: 1,
            policy,
            priority,
            locked_memory: policy == Policy::Fifo,
            cpu: vec![0, 1],
            note: None,
        }
    }

    #[test]
    fn the_summary_lists_the_supervisor_then_each_reporting_node() {
        let clock = ClockReport {
            requested: true,
            kernel: KernelInfo::default(),
            granted: granted("supervisor", Policy::Fifo, 51),
            tick_loop: ThreadCounters::default(),
            steal_ms: Some(0.0),
        };
        let plant = granted("plant", Policy::Fifo, 50);
        // The estimator was killed before it could print its report: nothing to list.
        let s = SchedulingSummary::of(&clock, [Some(&plant), None]);
        let names: Vec<&str> = s.processes.iter().map(|g| g.process.as_str()).collect();
        assert_eq!(names, ["supervisor", "plant"]);
        assert_eq!(
            s.line(),
            "supervisor fifo 51, plant fifo 50; memory locked 2/2"
        );
        let v = serde_json::to_value(&s).expect("JSON");
        assert_eq!(v["processes"][1]["policy"], "fifo");
        assert_eq!(v["processes"][0]["locked_memory"], true);
    }
}
