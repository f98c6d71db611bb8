//! The `[realtime]` scenario section (and what `--rt-priority N` / `--no-rt` change in it), and
//! from it the [`Request`] of each loop process.

use super::Request;
use serde::{Deserialize, Serialize};

/// Real-time scheduling of a real-time run (lockstep runs always run at normal priority).
///
/// ```toml
/// [realtime]
/// enabled = true             # SCHED_FIFO where permitted (--no-rt: false)
/// priority = 50              # the nodes' SCHED_FIFO priority (--rt-priority N)
/// supervisor_priority = 51   # the clock thread's; default priority + 1
/// lock_memory = true         # mlockall(MCL_CURRENT | MCL_FUTURE)
/// [realtime.cpus]            # optional CPU affinity per process
/// supervisor = [0]
/// plant = [1]
/// ```
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RealtimeSettings {
    /// Ask for SCHED_FIFO in real-time runs.
    #[serde(default = "yes")]
    pub enabled: bool,
    /// The node processes' SCHED_FIFO priority, 1..=97 (ros2_control's default is 50).
    #[serde(default = "default_priority")]
    pub priority: u8,
    /// The supervisor clock thread's priority, above the nodes', at most 98 (99 is the
    /// kernel's own watchdog and migration threads'); default `priority + 1`.
    #[serde(default)]
    pub supervisor_priority: Option<u8>,
    /// Lock every process's memory so that the loop takes no page fault.
    #[serde(default = "yes")]
    pub lock_memory: bool,
    /// CPU affinity per process (none: wherever the OS puts them).
    #[serde(default)]
    pub cpus: Affinity,
}

/// CPU lists per process (CPU numbers as in `/proc/cpuinfo`).
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Affinity {
    /// The supervisor's clock thread.
    pub supervisor: Option<Vec<usize>>,
    /// The plant.
    pub plant: Option<Vec<usize>>,
    /// The estimator.
    pub estimator: Option<Vec<usize>>,
    /// Every built-in controller (the active one and a swap's shadow).
    pub controller: Option<Vec<usize>>,
}

fn yes() -> bool {
    true
}
fn default_priority() -> u8 {
    50
}

/// Highest priority a helirig thread takes.
pub const MAX_PRIORITY: u8 = 98;

impl Default for RealtimeSettings {
    fn default() -> Self {
        Self {
            enabled: true,
            priority: default_priority(),
            supervisor_priority: None,
            lock_memory: true,
            cpus: Affinity::default(),
        }
    }
}

impl RealtimeSettings {
    /// The supervisor clock thread's priority.
    pub fn supervisor_priority(&self) -> u8 {
        self.supervisor_priority
            .unwrap_or(self.priority.saturating_add(1))
    }

    /// What is wrong with the settings, as (field, message), if anything.
    pub fn problem(&self) -> Option<(String, String)> {
        if !(1..MAX_PRIORITY).contains(&self.priority) {
            return Some((
                "priority".into(),
                format!("{} must be in 1..={}", self.priority, MAX_PRIORITY - 1),
            ));
        }
        let sup = self.supervisor_priority();
        if sup <= self.priority || sup > MAX_PRIORITY {
            return Some((
                "supervisor_priority".into(),
                format!(
                    "{sup} must be above priority ({}) and at most {MAX_PRIORITY}",
                    self.priority
                ),
            ));
        }
        let c = &self.cpus;
        let lists = [
            ("supervisor", &c.supervisor),
            ("plant", &c.plant),
            ("estimator", &c.estimator),
            ("controller", &c.controller),
        ];
        for (name, list) in lists {
            if let Some(l) = list {
                let max = rustix::thread::CpuSet::MAX_CPU;
                if l.is_empty() || l.iter().any(|&cpu| cpu >= max) {
                    return Some((
                        format!("cpus.{name}"),
                        format!("{l:?} must list CPUs 0..{max}, at least one"),
                    ));
                }
            }
        }
        None
    }

    /// Why no real-time scheduling is asked in a run, if it is not.
    fn why_not(&self, lockstep: bool) -> Option<String> {
        if lockstep {
            Some("lockstep runs at normal priority".into())
        } else if !self.enabled {
            Some("real-time scheduling off (--no-rt or [realtime] enabled = false)".into())
        } else {
            None
        }
    }

    fn request(&self, priority: u8, cpus: Option<Vec<usize>>, lockstep: bool) -> Request {
        let why_not = self.why_not(lockstep);
        let on = why_not.is_none();
        Request {
            fifo_priority: on.then_some(priority),
            lock_memory: on && self.lock_memory,
            cpus,
            why_not,
        }
    }

    /// The supervisor clock thread's request.
    pub fn supervisor_request(&self, lockstep: bool) -> Request {
        let cpus = if lockstep {
            None
        } else {
            self.cpus.supervisor.clone()
        };
        self.request(self.supervisor_priority(), cpus, lockstep)
    }

    /// A node's request (`role`: `plant`, `estimator`, `controller`). `inherited` is the
    /// supervisor's affinity before its clock thread was pinned: a node started while the
    /// clock thread is pinned would inherit that pin, so it is told its CPUs explicitly.
    pub fn node_request(&self, role: &str, inherited: &[usize], lockstep: bool) -> Request {
        let own = match role {
            "plant" => &self.cpus.plant,
            "estimator" => &self.cpus.estimator,
            _ => &self.cpus.controller,
        };
        let cpus = match own {
            Some(l) if !lockstep => Some(l.clone()),
            _ => (!inherited.is_empty()).then(|| inherited.to_vec()),
        };
        self.request(self.priority, cpus, lockstep)
    }

    /// The priority of a controller in the safety net's standby slot: one below the loop's
    /// (at least 1), so that its shadow commands run only on a CPU no loop process wants.
    pub fn standby_priority(&self) -> u8 {
        self.priority.saturating_sub(1).max(1)
    }

    /// A standby controller's request: the controller's, at [`Self::standby_priority`].
    pub fn standby_request(&self, inherited: &[usize], lockstep: bool) -> Request {
        let mut r = self.node_request("controller", inherited, lockstep);
        r.fifo_priority = r.fifo_priority.map(|_| self.standby_priority());
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_are_fifo_50_under_a_supervisor_at_51() {
        let s = RealtimeSettings::default();
        assert_eq!(s.problem(), None);
        let sup = s.supervisor_request(false);
        assert_eq!(sup.fifo_priority, Some(51));
        assert!(sup.lock_memory);
        let plant = s.node_request("plant", &[0, 1], false);
        assert_eq!(plant.fifo_priority, Some(50));
        assert_eq!(plant.cpus, Some(vec![0, 1]));
    }

    #[test]
    fn the_standby_waits_one_below_the_loop_and_never_below_one() {
        let s = RealtimeSettings::default();
        let r = s.standby_request(&[0, 1], false);
        assert_eq!(r.fifo_priority, Some(49));
        assert_eq!(r.cpus, s.node_request("controller", &[0, 1], false).cpus);
        let lowest = RealtimeSettings {
            priority: 1,
            ..RealtimeSettings::default()
        };
        assert_eq!(lowest.standby_request(&[], false).fifo_priority, Some(1));
        assert_eq!(s.standby_request(&[], true).fifo_priority, None);
    }

    #[test]
    fn lockstep_and_no_rt_ask_for_nothing_and_say_why() {
        let s = RealtimeSettings::default();
        let r = s.node_request("estimator", &[], true);
        assert_eq!((r.fifo_priority, r.lock_memory), (None, false));
        assert!(r.why_not.is_some_and(|w| w.contains("lockstep")));
        let off = RealtimeSettings {
            enabled: false,
            ..s
        };
        let r = off.supervisor_request(false);
        assert_eq!(r.fifo_priority, None);
        assert!(r.why_not.is_some_and(|w| w.contains("--no-rt")));
    }

    #[test]
    fn bad_priorities_and_cpu_lists_are_named() {
        let bad = |s: RealtimeSettings| s.problem().map(|(f, _)| f);
        let d = RealtimeSettings::default;
        assert_eq!(
            bad(RealtimeSettings { priority: 0, ..d() }).as_deref(),
            Some("priority")
        );
        assert_eq!(
            bad(RealtimeSettings {
                priority: 98,
                ..d()
            })
            .as_deref(),
            Some("priority")
        );
        let sup = RealtimeSettings {
            supervisor_priority: Some(50),
            ..d()
        };
        assert_eq!(bad(sup).as_deref(), Some("supervisor_priority"));
        let mut cpus = d();
        cpus.cpus.plant = Some(vec![]);
        assert_eq!(bad(cpus).as_deref(), Some("cpus.plant"));
        let mut pinned = d();
        pinned.cpus.controller = Some(vec![1]);
        assert_eq!(
            pinned.node_request("controller", &[0, 1], false).cpus,
            Some(vec![1])
        );
    }
}
