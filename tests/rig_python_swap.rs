//! Named external controllers swapped in live like the built-in kinds: in lockstep LQI → the
//! Python LQI → H∞ → the Python LQI again lose no tick and stay bumpless, and a Python
//! controller that raises in `step` is refused with the Python error's last line; in real
//! time key `6` swaps to the first declared controller and `helirig swap --to-command` to a
//! program the scenario does not declare. Skipped (one line) without `HELIRIG_PYTHON`.

mod common;

use common::python::{command_line, fly, python, python_lqi, python_raising, repo, scenario};
use common::{RunFiles, assert_no_stale_resources, helirig_command, scratch, summary};
use std::io::Write;
use std::process::Stdio;
use std::time::Duration;

/// The bound of `tests/rig_swap.rs` on the applied-input jump at a bumpless flip, rad.
const BUMPLESS_JUMP_RAD: f64 = 0.05;

#[test]
fn lockstep_swaps_through_a_python_controller_are_bumpless_and_a_raising_one_is_refused() {
    let _machine = common::shared();
    let Some(py) = python() else { return };
    let dir = scratch("python-swap");
    let named = [
        ("pylqi", python_lqi(&dir, &py)),
        ("raises", python_raising(&py)),
    ];
    let scen = scenario(&dir, "swap.toml", &named);
    let files = RunFiles::new(&dir, "py-swap");
    let s = fly(
        &files,
        &[
            "--lockstep",
            "--scenario",
            scen.to_str().expect("utf-8"),
            "--duration",
            "12",
            "--swap-at",
            "2:pylqi",
            "--swap-at",
            "4:hinf",
            "--swap-at",
            "6:raises",
            "--swap-at",
            "8:pylqi",
        ],
    );
    assert_eq!(
        (s["ticks"].as_u64(), s["held_ticks"].as_u64()),
        (Some(1200), Some(0))
    );
    assert_eq!(s["controller"], "pylqi");
    let swaps = s["swaps"].as_array().expect("swaps");
    let seen: Vec<(&str, &str, bool)> = swaps
        .iter()
        .map(|w| {
            let t = |k: &str| w[k].as_str().expect("text");
            (t("from"), t("to"), w["ok"].as_bool().expect("ok"))
        })
        .collect();
    assert_eq!(
        seen,
        [
            ("lqi", "pylqi", true),
            ("pylqi", "hinf", true),
            ("hinf", "raises", false),
            ("hinf", "pylqi", true)
        ],
        "{s}"
    );
    let reason = swaps[2]["reason"].as_str().expect("reason");
    assert!(
        reason.ends_with("ValueError: gain schedule out of range)"),
        "the reason quotes the Python error's last line: {reason}"
    );
    let (_, records) = supervisor::recording::read(&files.record).expect("recording reads");
    assert_eq!(records.len(), 1200);
    for w in swaps.iter().filter(|w| w["ok"] == true) {
        let jump = w["jump_rad"].as_f64().expect("jump");
        assert!(jump <= BUMPLESS_JUMP_RAD, "bumpless jump {jump} rad at {w}");
        let flip = w["tick"].as_u64().expect("tick") as usize;
        assert!(!records[flip].held && !records[flip - 1].held);
        assert_ne!(records[flip].controller_id, records[flip - 1].controller_id);
    }
}

#[test]
fn key_6_and_swap_to_command_start_python_controllers_in_real_time() {
    let _machine = common::alone();
    let Some(py) = python() else { return };
    let dir = scratch("python-swap-rt");
    let lqi = python_lqi(&dir, &py);
    let scen = scenario(&dir, "rt.toml", &[("pylqi", lqi.clone())]);
    let files = RunFiles::new(&dir, "py-swap-rt");
    let registry = dir.join("runs");
    let args = [
        "--scenario",
        scen.to_str().expect("utf-8"),
        "--duration",
        "10",
    ];
    let mut rig = helirig_command(&files.run_args(&args))
        .env("PYTHONPATH", repo("python"))
        .env("HELIRIG_RUN_DIR", &registry)
        .stdin(Stdio::piped())
        .spawn()
        .expect("rig starts");
    common::wait_for_recording(&files.record);
    let stdin = rig.stdin.as_mut().expect("piped stdin");
    stdin.write_all(b"6").expect("key 6");
    stdin.flush().expect("flushed");
    std::thread::sleep(Duration::from_secs(2));
    let line = command_line(&lqi);
    let out = helirig_command(&["swap", "--to-command", &line, "--timeout", "20"])
        .env("HELIRIG_RUN_DIR", &registry)
        .output()
        .expect("swap runs");
    let said = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{said}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(said.contains("swapped pylqi -> external"), "{said}");
    assert!(rig.wait().expect("rig ends").success());
    let s = summary(&files.summary);
    assert_eq!(s["ticks"], 1000, "{s}");
    let swaps = s["swaps"].as_array().expect("swaps");
    let seen: Vec<(&str, &str, bool)> = swaps
        .iter()
        .map(|w| {
            let t = |k: &str| w[k].as_str().expect("text");
            (t("to"), t("origin"), w["ok"].as_bool().expect("ok"))
        })
        .collect();
    assert_eq!(
        seen,
        [("pylqi", "key", true), ("external", "remote", true)],
        "{s}"
    );
    for w in swaps {
        let jump = w["jump_rad"].as_f64().expect("jump");
        assert!(jump <= BUMPLESS_JUMP_RAD, "bumpless jump {jump} rad at {w}");
    }
    assert_eq!(s["controller"], "external");
    assert_no_stale_resources(&files.run_id);
}
