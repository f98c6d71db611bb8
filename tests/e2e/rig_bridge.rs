//! The controller on "another host": two iceoryx2 domains on this machine standing for two
//! hosts, joined only by Zenoh over 127.0.0.1 (`helirig bridge`). The tests that need the link
//! are built with `--features zenoh` (`.ci/run` runs them); without it one test says so.

use crate::common::*;

/// `run --lockstep` of 1 s with the controller behind `endpoint`.
fn run_remote(endpoint: &str) -> std::process::Output {
    let args = ["run", "--lockstep", "--duration", "1", "--quiet"];
    helirig_command(&args)
        .args(["--remote-controller", endpoint])
        .output()
        .expect("runs")
}

/// A bridged controller is refused clearly by a build without the bridge, and a malformed
/// endpoint by every build (exit 2, naming the flag).
#[test]
fn a_remote_controller_needs_the_feature_and_a_well_formed_endpoint() {
    let _machine = crate::common::shared();
    let out = run_remote("tcp/127.0.0.1");
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(text(&out).contains("tcp/HOST:PORT"), "{}", text(&out));
    if cfg!(feature = "zenoh") {
        return;
    }
    println!(
        "rig_bridge: built without the `zenoh` feature: only the refusal is tested (.ci/run runs the rest with --features zenoh)"
    );
    let out = run_remote("tcp/127.0.0.1:7447");
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    assert!(text(&out).contains("--features zenoh"), "{}", text(&out));
}

#[cfg(feature = "zenoh")]
pub(crate) mod linked {
    #![allow(clippy::panic)] // a test fails by panicking
    use super::*;
    use crate::common::procfs::{children_of, cmdline_of, sched_of};
    use record::TickRecord;
    use std::process::{Child, Stdio};
    use std::time::{Duration, Instant};

    /// A port of this test process's own (two test runs on one machine never share one).
    pub(crate) fn port(offset: u32) -> u32 {
        20_000 + (std::process::id() % 10_000) * 2 + offset
    }

    /// `helirig bridge --remote --listen ENDPOINT` as a child of the test; stopped (SIGTERM:
    /// it stops its nodes and closes their domains) when dropped, a failing test included.
    pub(crate) struct RemoteBridge(Child);

    impl RemoteBridge {
        /// Starts it with its stderr in `log`; returns once it listens. Its nodes get its
        /// environment (the Python package's path among it).
        fn start(endpoint: &str, log: &std::path::Path) -> Self {
            Self::start_with(endpoint, &[], log)
        }

        /// [`RemoteBridge::start`] with `extra` flags (`--tls-ca …`).
        pub(crate) fn start_with(endpoint: &str, extra: &[&str], log: &std::path::Path) -> Self {
            let file = std::fs::File::create(log).expect("log file");
            let child = helirig_command(&["bridge", "--remote", "--listen", endpoint])
                .args(extra)
                .env("PYTHONPATH", crate::common::python::repo("python"))
                .stderr(Stdio::from(file))
                .spawn()
                .expect("bridge starts");
            let start = Instant::now();
            while !std::fs::read_to_string(log)
                .unwrap_or_default()
                .contains("listening")
                && start.elapsed() < Duration::from_secs(20)
            {
                std::thread::sleep(Duration::from_millis(20));
            }
            Self(child)
        }

        /// SIGKILL: the bridge ends without stopping anything.
        fn kill(mut self) {
            self.0.kill().expect("SIGKILL the remote bridge");
            let _ = self.0.wait();
        }
    }

    impl Drop for RemoteBridge {
        fn drop(&mut self) {
            if let Some(pid) = rustix::process::Pid::from_raw(self.0.id() as i32) {
                let _ = rustix::process::kill_process(pid, rustix::process::Signal::TERM);
            }
            let _ = self.0.wait();
        }
    }

    /// The domains the remote bridge started nodes in, from its log.
    pub(crate) fn remote_domains(log: &std::path::Path) -> Vec<String> {
        std::fs::read_to_string(log)
            .unwrap_or_default()
            .lines()
            .filter_map(|l| Some(l.split(" in domain ").nth(1)?.trim().to_owned()))
            .collect()
    }

    /// Asserts `a` equals `b` record for record, naming the first tick that differs.
    pub(crate) fn assert_same_records(a: &[TickRecord], b: &[TickRecord], what: &str) {
        assert_eq!(a.len(), b.len(), "{what}: record counts");
        let (a, b) = (without_timing(a), without_timing(b));
        if let Some((x, y)) = a.iter().zip(&b).find(|(x, y)| x != y) {
            panic!("{what}: tick {} differs:\n{x:?}\n{y:?}", x.tick);
        }
    }

    /// The summary's entry of the first node whose `field` is `value`.
    pub(crate) fn node_entry<'a>(
        summary: &'a serde_json::Value,
        field: &str,
        value: &str,
        what: &str,
    ) -> &'a serde_json::Value {
        summary["nodes"]
            .as_array()
            .and_then(|n| n.iter().find(|n| n[field] == value))
            .unwrap_or_else(|| panic!("{what}: no node with {field} = {value} in {summary}"))
    }

    /// The helix scenario in `dir` with `examples/python/lqi.py` as the controller `pylqi`.
    fn python_lqi_scenario(dir: &std::path::Path, python: &str) -> String {
        let lqi = crate::common::python::python_lqi(dir, python);
        let scen = crate::common::python::scenario(dir, "py.toml", &[("pylqi", lqi)]);
        scen.to_str().expect("utf-8").to_owned()
    }

    pub(crate) fn fly(
        dir: &std::path::Path,
        name: &str,
        extra: &[&str],
    ) -> (serde_json::Value, Vec<TickRecord>) {
        let files = RunFiles::new(dir, name);
        let mut args = files.run_args(&["--lockstep", "--seed", "5"]);
        args.extend_from_slice(extra);
        let out = helirig_command(&args)
            .env("PYTHONPATH", crate::common::python::repo("python"))
            .output()
            .expect("runs");
        assert!(out.status.success(), "{name}: {}", text(&out));
        let (_, records) = record::file::read(&files.record).expect("recording reads");
        (summary(&files.summary), records)
    }

    #[test]
    fn a_lockstep_helix_behind_the_bridge_equals_the_local_run_record_for_record() {
        let _machine = crate::common::shared();
        let dir = scratch("bridge-lockstep");
        let endpoint = format!("tcp/127.0.0.1:{}", port(0));
        let log = dir.join("remote.log");
        let bridge = RemoteBridge::start(&endpoint, &log);
        let lqgi = ["--duration", "60", "--controller", "lqgi"];
        let (local_s, local) = fly(&dir, "bridge-local", &lqgi);
        let remote = [&lqgi[..], &["--remote-controller", &endpoint]].concat();
        let (bridged_s, bridged) = fly(&dir, "bridge-remote", &remote);
        drop(bridge);
        assert_eq!(local.len(), 6000);
        assert_same_records(&bridged, &local, "the bridge changes no sample");
        assert_eq!(bridged_s["rms_error"], local_s["rms_error"]);
        let controller = node_entry(
            &bridged_s,
            "node",
            "controller-1",
            "the controller's report came back over the link",
        );
        let bridge = &controller["bridge"];
        assert_eq!(bridge["endpoint"], endpoint.as_str());
        assert_eq!(bridge["link_round_trip_us"]["count"], 6000, "{bridge}");
        assert_eq!(bridge["rejected_frames"], 0);
        assert_eq!(controller["commands"], 6000);
        assert_eq!(controller["exit"], "exit status: 0");
        assert_no_stale_resources(bridged_s["run_id"].as_str().expect("run id"));
        let domains = remote_domains(&log);
        assert_eq!(domains.len(), 1, "one remote node: {domains:?}");
        assert_no_stale_resources(&domains[0]);
    }

    #[test]
    fn a_python_controller_behind_the_bridge_flies_as_it_does_here() {
        let _machine = crate::common::shared();
        let Some(py) = crate::common::python::python() else {
            return;
        };
        let dir = scratch("bridge-python");
        let endpoint = format!("tcp/127.0.0.1:{}", port(2));
        let log = dir.join("remote.log");
        let bridge = RemoteBridge::start(&endpoint, &log);
        let scen = python_lqi_scenario(&dir, &py);
        let args = [
            "--scenario",
            &scen,
            "--controller",
            "pylqi",
            "--duration",
            "10",
        ];
        let (local_s, local) = fly(&dir, "bridge-py-local", &args);
        let remote = [&args[..], &["--remote-controller", &endpoint]].concat();
        let (bridged_s, bridged) = fly(&dir, "bridge-py-remote", &remote);
        drop(bridge);
        assert_eq!(local.len(), 1000);
        assert_same_records(&bridged, &local, "the same Python, the same records");
        assert_eq!(bridged_s["controller"], local_s["controller"]);
        let controller = node_entry(
            &bridged_s,
            "kind",
            "python",
            "the Python controller's report came back over the link",
        );
        assert_eq!(controller["bridge"]["link_round_trip_us"]["count"], 1000);
        for d in remote_domains(&log) {
            assert_no_stale_resources(&d);
        }
    }

    /// The stand-in carries every sample of the loop on the simulation host: it takes the
    /// controller's real-time scheduling even for a controller that is not helirig's own.
    #[test]
    fn the_stand_in_of_a_python_controller_takes_the_controllers_scheduling() {
        let _machine = crate::common::shared();
        let Some(py) = crate::common::python::python() else {
            return;
        };
        let dir = scratch("bridge-sched");
        let endpoint = format!("tcp/127.0.0.1:{}", port(3));
        let bridge = RemoteBridge::start(&endpoint, &dir.join("remote.log"));
        let scen = python_lqi_scenario(&dir, &py);
        let files = RunFiles::new(&dir, "bridge-sched");
        let args = files.run_args(&[
            "--scenario",
            &scen,
            "--controller",
            "pylqi",
            "--duration",
            "4",
            "--remote-controller",
            &endpoint,
        ]);
        let rig = helirig_command(&args)
            .env("PYTHONPATH", crate::common::python::repo("python"))
            .stdout(Stdio::null())
            .spawn()
            .expect("rig starts");
        wait_for_recording(&files.record);
        let stand_in = children_of(rig.id())
            .into_iter()
            .find(|pid| cmdline_of(*pid).iter().any(|a| a == "--connect"))
            .expect("the stand-in is a child of the supervisor while the run flies");
        let sched = sched_of(stand_in, stand_in).expect("its /proc/PID/sched");
        let out = rig.wait_with_output().expect("rig ends");
        drop(bridge);
        assert!(out.status.success(), "{}", text(&out));
        let s = summary(&files.summary);
        let plant = node_entry(&s, "node", "plant", "the plant's report");
        // The plant is asked for what the controller is; the kernel's word on the stand-in
        // must match what the plant got (SCHED_FIFO 50 here as root, SCHED_OTHER without).
        match plant["scheduling"]["policy"].as_str() {
            Some("fifo") => {
                let priority = plant["scheduling"]["priority"].as_i64().expect("priority");
                assert_eq!(sched, (1, 99 - priority), "stand-in pid {stand_in}");
            }
            other => {
                println!(
                    "no real-time scheduling here ({other:?}): the stand-in runs at normal priority"
                );
                assert_eq!(sched.0, 0, "stand-in pid {stand_in}");
            }
        }
    }

    #[test]
    fn killing_the_remote_bridge_is_a_dead_controller_and_a_new_bridge_resumes_the_loop() {
        let _machine = crate::common::shared();
        let dir = scratch("bridge-kill");
        let endpoint = format!("tcp/127.0.0.1:{}", port(1));
        let (log1, log2) = (dir.join("remote-1.log"), dir.join("remote-2.log"));
        let first = RemoteBridge::start(&endpoint, &log1);
        let files = RunFiles::new(&dir, "bridge-kill");
        let args = files.run_args(&[
            "--duration",
            "8",
            "--controller",
            "lqi",
            "--remote-controller",
            &endpoint,
        ]);
        let rig = helirig_command(&args)
            .stderr(Stdio::piped())
            .spawn()
            .expect("rig starts");
        wait_for_recording(&files.record);
        first.kill();
        std::thread::sleep(Duration::from_millis(500));
        let second = RemoteBridge::start(&endpoint, &log2);
        let out = rig.wait_with_output().expect("rig ends");
        drop(second);
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(out.status.success(), "{stderr}");
        assert!(
            stderr.contains("lost the link"),
            "the loss is said: {stderr}"
        );
        let s = summary(&files.summary);
        assert_eq!(s["ticks"], 800, "the run completed: {s}");
        assert!(
            s["restarts"].as_u64().is_some_and(|r| r >= 1),
            "restarted: {}",
            s["restarts"]
        );
        assert!(
            s["held_ticks"].as_u64().is_some_and(|h| h > 0),
            "the plant held: {}",
            s["held_ticks"]
        );
        let controllers: Vec<_> = s["nodes"]
            .as_array()
            .expect("nodes")
            .iter()
            .filter(|n| n["node"] == "controller-1")
            .collect();
        assert_eq!(
            controllers.len(),
            2,
            "the lost stand-in and the resumed one"
        );
        assert_eq!(
            controllers[0]["bridge"]["link_lost"], true,
            "the summary says which link was lost: {controllers:?}"
        );
        assert_eq!(controllers[0]["exit"], "exit status: 3");
        assert!(
            controllers
                .iter()
                .any(|c| c["bridge"]["link_round_trip_us"]["count"].as_u64() > Some(0)),
            "the resumed controller commanded: {controllers:?}"
        );
        // The killed bridge's own nodes are dead in its domain: `helirig clean` removes them.
        let out = helirig(&["clean"]);
        assert!(out.status.success(), "{}", text(&out));
        assert_no_stale_resources(s["run_id"].as_str().expect("run id"));
        for d in remote_domains(&log1).iter().chain(&remote_domains(&log2)) {
            assert_no_stale_resources(d);
        }
    }

    #[test]
    fn bench_remote_sets_the_bridged_round_trip_beside_a_raw_zenoh_ping_pong() {
        let _machine = crate::common::shared();
        let out = helirig(&[
            "bench",
            "--json",
            "--remote",
            "--lockstep-s",
            "1",
            "--real-time-s",
            "2",
            "--design-repeats",
            "1",
            "--scheduling",
            "other",
        ]);
        assert!(out.status.success(), "{}", text(&out));
        let r: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
        let floor = &r["link_floor"];
        assert_eq!(floor["pings"], 200, "one ping per tick of a run: {floor}");
        let lost = floor["lost"].as_u64().expect("lost");
        let f = |k: &str| {
            floor["round_trip_us"][k]
                .as_f64()
                .expect("floor percentile")
        };
        assert!(
            0.0 < f("p50") && f("p50") <= f("p99") && f("p99") <= f("max"),
            "{floor}"
        );
        assert!(lost < 200, "{floor}");
        let parts = r["real_time"].as_array().expect("real-time runs");
        assert_eq!(parts.len(), 2, "the local run, then the bridged one: {r}");
        assert!(
            parts[0]["link_round_trip_to_floor"].is_null(),
            "{}",
            parts[0]
        );
        let bridged = &parts[1];
        let link = &bridged["bridge"]["link_round_trip_us"];
        for k in ["p50", "p99", "max"] {
            let want = link[k].as_f64().expect("link") / f(k);
            let ratio = bridged["link_round_trip_to_floor"][k]
                .as_f64()
                .expect("ratio");
            assert!(((ratio - want) / want).abs() < 1e-12, "{k}: {bridged}");
        }
    }
}
