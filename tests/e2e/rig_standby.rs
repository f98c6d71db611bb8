//! The safety net's standby slot under real-time scheduling: the warm fallback waits one FIFO
//! priority below the loop, and at a trip the supervisor raises it to the loop's priority and
//! lowers the kept offender in its place, as `/proc` shows while the run flies. Without the
//! privilege every controller runs SCHED_OTHER throughout.

use crate::common::procfs::{children_of, cmdline_of, sched_of};
use crate::common::{RunFiles, helirig_command, scratch, summary};
use std::collections::BTreeMap;
use std::time::Duration;

/// Controller wire id → the distinct (policy, kernel prio) it was seen at, in order.
type Seen = BTreeMap<u32, Vec<(i64, i64)>>;

/// The `--id` of a `node controller` process, if `pid` is one.
fn controller_id(pid: u32) -> Option<u32> {
    let args = cmdline_of(pid);
    if !args.iter().any(|a| a == "controller") {
        return None;
    }
    let at = args.iter().position(|a| a == "--id")?;
    args.get(at + 1)?.parse().ok()
}

#[test]
fn the_fallback_waits_below_the_loop_and_is_raised_when_it_takes_over() {
    let _machine = crate::common::shared();
    let dir = scratch("standby-prio");
    let files = RunFiles::new(&dir, "standby-prio");
    let kept = dir.join("keep.toml");
    let helix = include_str!("../../scenarios/helix.toml");
    std::fs::write(&kept, format!("{helix}\n[safety]\noffender = \"keep\"\n")).expect("write");
    let mut args = files.run_args(&["--duration", "8", "--fault", "nan:command@4"]);
    args.extend(["--scenario", kept.to_str().expect("utf-8")]);
    let mut child = helirig_command(&args).spawn().expect("spawn");
    let sup = child.id();
    let mut seen = Seen::new();
    let status = loop {
        for pid in children_of(sup) {
            if let (Some(id), Some(s)) = (controller_id(pid), sched_of(pid, pid)) {
                let history = seen.entry(id).or_default();
                if history.last() != Some(&s) {
                    history.push(s);
                }
            }
        }
        if let Some(status) = child.try_wait().expect("wait") {
            break status;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    assert!(status.success(), "exit {status}");
    let s = summary(&files.summary);
    let trip = &s["safety"]["trips"][0];
    assert_eq!(trip["limit"], "bad_command", "{s}");
    assert_eq!(trip["to"], "lqi", "{s}");
    let procs = s["scheduling"]["processes"].as_array().expect("processes");
    let fifo = procs
        .iter()
        .any(|p| p["process"] == "controller-1" && p["policy"] == "fifo");
    eprintln!("controllers seen (policy, kernel prio): {seen:?}");
    // Kernel prio of SCHED_FIFO priority p is 99 − p: the loop's 50 is 49, the standby's 49 is 50.
    let (loop_prio, standby_prio) = ((1, 49), (1, 50));
    if fifo {
        // A node starts at SCHED_OTHER and raises itself once it is up: that start is skipped.
        let raised = |id: u32| -> Vec<(i64, i64)> {
            let history = seen.get(&id).map_or(&[][..], Vec::as_slice);
            history
                .iter()
                .copied()
                .skip_while(|(policy, _)| *policy == 0)
                .collect()
        };
        assert_eq!(raised(1), [loop_prio, standby_prio], "{seen:?}");
        assert_eq!(raised(2), [standby_prio, loop_prio], "{seen:?}");
        let standby = procs
            .iter()
            .find(|p| p["process"] == "controller-2")
            .expect("the fallback's report");
        assert_eq!(standby["priority"], 49, "granted at its start: {standby}");
    } else {
        eprintln!("note: no real-time privilege here; every controller ran SCHED_OTHER");
        for history in seen.values() {
            assert!(history.iter().all(|(policy, _)| *policy == 0), "{seen:?}");
        }
    }
}
