//! The Rerun stream end to end with the real binary: a short lockstep run saved as `.rrd`, read
//! back with Rerun's own decoder, has every contract path, one row per tick on every per-tick
//! series (and at most that on the held ones), the flown path ending at the run's final
//! position, the properties, a blueprint; `replay` of the `.bin` recording gives the same paths
//! and rows. A run with a swap, a kill and a sensor dropout has them on the controller and
//! sensor lanes, as events (a dropout where it starts and where it ends) and as markers.

use crate::common::{helirig_rerun as helirig, scratch, summary, text};
use std::path::Path;
use viz::inspect::{RrdSummary, read_rrd};
use viz::paths;

fn arg(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn assert_contract(rrd: &RrdSummary, ticks: usize) {
    for p in paths::all() {
        assert!(
            rrd.temporal_rows.contains_key(&p),
            "{p} missing; have {:?}",
            rrd.temporal_rows.keys().collect::<Vec<_>>()
        );
    }
    for p in paths::per_tick_series() {
        assert_eq!(rrd.temporal_rows[&p], ticks, "{p}: one row per tick");
        assert!(
            rrd.static_entities.contains(&p),
            "{p}: styled as static data"
        );
    }
    for p in paths::held_series() {
        let rows = rrd.temporal_rows[&p];
        assert!(
            (2..=ticks).contains(&rows),
            "{p}: {rows} rows for {ticks} ticks"
        );
        assert!(rrd.static_entities.contains(&p), "{p}: styled");
    }
    // The measurement is the sensor's: no copy under velocity/.
    assert!(!rrd.temporal_rows.contains_key("velocity/u/measured"));
    assert_eq!(rrd.temporal_rows[paths::VEHICLE], ticks);
    for t in [paths::SIM_TIME, paths::TICK] {
        assert!(
            rrd.timelines.contains(t),
            "timeline {t}: {:?}",
            rrd.timelines
        );
    }
    assert!(!rrd.timelines.contains("log_time"), "{:?}", rrd.timelines);
    assert!(
        rrd.has_blueprint,
        "the blueprint is stored with the recording"
    );
    let events = &rrd.texts[paths::EVENTS];
    assert!(
        events.first().is_some_and(|e| e.starts_with("start")),
        "{events:?}"
    );
    assert!(
        events.last().is_some_and(|e| e.starts_with("stop")),
        "{events:?}"
    );
    for key in [
        "model",
        "model_source",
        "scenario",
        "controller",
        "seed",
        "git_revision",
    ] {
        let v = rrd.properties.get(&format!("helirig/{key}"));
        assert!(
            v.is_some_and(|v| !v.is_empty()),
            "property {key}: {:?}",
            rrd.properties
        );
    }
    assert_eq!(rrd.properties["helirig_stream/dropped_samples"], "0");
    assert_eq!(rrd.properties["helirig_stream/ticks"], ticks.to_string());
}

#[test]
fn a_lockstep_run_saved_as_rrd_reads_back_with_every_path() {
    let _machine = crate::common::shared();
    let dir = scratch("rerun-rrd");
    let (rrd, bin, sum) = (dir.join("run.rrd"), dir.join("run.bin"), dir.join("s.json"));
    let out = helirig(&[
        "run",
        "--lockstep",
        "--duration",
        "2",
        "--quiet",
        "--save",
        arg(&rrd),
        "--record",
        arg(&bin),
        "--summary-json",
        arg(&sum),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains(&format!("rerun recording: {}", rrd.display())),
        "{stdout}"
    );
    let (header, records) = record::file::read(&bin).expect("recording");
    assert_eq!(records.len(), 200);
    let got = read_rrd(&rrd).expect("rrd decodes");
    assert_contract(&got, records.len());
    assert_eq!(got.properties["helirig/run_id"], header.run_id);

    let last = records.last().expect("records");
    let (tick, strip) = &got.last_strip[paths::VEHICLE_PATH];
    assert_eq!(
        *tick, last.tick as i64,
        "the newest path is at the last tick"
    );
    let end = strip.last().expect("points");
    let want = last.position_world_ft.map(|v| v as f32);
    assert_eq!(*end, want, "the flown path ends at the final position");
    let s = summary(&sum);
    for (i, v) in want.iter().enumerate() {
        let f = s["final_position_ft"][i].as_f64().expect("number");
        assert!(
            (f64::from(*v) - f).abs() <= 1e-3 * f.abs().max(1.0),
            "{i}: {v} vs {f}"
        );
    }
    let (_, target) = &got.last_strip[paths::REFERENCE_PATH];
    assert_eq!(target.last(), Some(&last.target_world_ft.map(|v| v as f32)));

    // Replay of the .bin: the same paths and rows.
    let replayed = dir.join("replay.rrd");
    let out = helirig(&["replay", arg(&bin), "--save", arg(&replayed)]);
    assert!(out.status.success(), "{}", text(&out));
    let again = read_rrd(&replayed).expect("replay decodes");
    assert_contract(&again, records.len());
    assert_eq!(
        again.last_strip[paths::VEHICLE_PATH],
        got.last_strip[paths::VEHICLE_PATH]
    );
    for p in paths::per_tick_series() {
        assert_eq!(again.temporal_rows[&p], got.temporal_rows[&p], "{p}");
    }
}

/// Rows per marker path of `kind`, one entry per marked plot.
fn mark_rows(rrd: &RrdSummary, kind: paths::Mark) -> Vec<usize> {
    paths::marked_plots()
        .iter()
        .map(|p| {
            rrd.temporal_rows
                .get(&paths::mark(p, kind))
                .copied()
                .unwrap_or(0)
        })
        .collect()
}

#[test]
fn swaps_faults_and_restarts_are_on_the_controller_lane_and_marked_on_the_plots() {
    let _machine = crate::common::shared();
    let dir = scratch("rerun-timeline");
    let rrd = dir.join("run.rrd");
    let out = helirig(&[
        "run",
        "--lockstep",
        "--duration",
        "6",
        "--quiet",
        "--no-keys",
        "--swap-at",
        "2:hinf",
        "--fault",
        "kill:controller@4",
        "--save",
        arg(&rrd),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let got = read_rrd(&rrd).expect("rrd decodes");
    assert_contract(&got, 600);
    let lane = &got.states[paths::CONTROLLER_ACTIVE];
    assert_eq!(lane, &["lqi", "hinf", "hinf down", "hinf"], "{lane:?}");
    let plots = paths::marked_plots().len();
    assert_eq!(
        mark_rows(&got, paths::Mark::Swap),
        vec![1; plots],
        "the flip"
    );
    // The kill, and the death it caused.
    assert_eq!(mark_rows(&got, paths::Mark::Fault), vec![2; plots]);
    assert_eq!(mark_rows(&got, paths::Mark::Restart), vec![1; plots]);
    assert_eq!(mark_rows(&got, paths::Mark::Dropout), vec![0; plots]);
    assert_eq!(got.states[paths::SENSORS_DROPOUT], ["ok"]);
    // Calm air and servos without dynamics: the air and the servo demand hold (a few rows).
    for p in [
        paths::gust("w"),
        paths::wind("north"),
        paths::servo_demand("col"),
    ] {
        let rows = got.temporal_rows[&p];
        assert!(rows < 60, "{p}: {rows} rows in calm air");
    }
}

#[test]
fn a_sensor_dropout_is_an_event_where_it_starts_and_where_it_ends() {
    let _machine = crate::common::shared();
    let dir = scratch("rerun-dropout");
    let rrd = dir.join("run.rrd");
    let out = helirig(&[
        "run",
        "--scenario",
        "gusty-helix",
        "--lockstep",
        "--duration",
        "42",
        "--quiet",
        "--no-keys",
        "--save",
        arg(&rrd),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let got = read_rrd(&rrd).expect("rrd decodes");
    assert_contract(&got, 4200);
    // gusty-helix drops all three channels from 40 s to 41 s.
    assert_eq!(got.states[paths::SENSORS_DROPOUT], ["ok", "u v w", "ok"]);
    let dropouts: Vec<&String> = got.texts[paths::EVENTS]
        .iter()
        .filter(|t| t.starts_with("sensor dropout"))
        .collect();
    assert_eq!(
        dropouts,
        [
            "sensor dropout: u v w",
            "sensor dropout over: u v w (after 1.00 s)"
        ]
    );
    let plots = paths::marked_plots().len();
    assert_eq!(mark_rows(&got, paths::Mark::Dropout), vec![2; plots]);
    assert_eq!(got.states[paths::CONTROLLER_ACTIVE], ["lqi"]);
    // Turbulence on every axis every tick; the servos' lag shows their demand apart from what
    // they applied.
    for axis in ["u", "v", "w"] {
        let rows = got.temporal_rows[&paths::gust(axis)];
        assert!(rows > 4000, "gust {axis}: {rows} rows of 4200");
    }
    for input in ["lat", "lon", "ped", "col"] {
        let rows = got.temporal_rows[&paths::servo_demand(input)];
        assert!(rows > 100, "{input} servo demand: {rows} rows of 4200");
    }
}

#[test]
fn sink_flags_are_exclusive_and_spawn_without_a_viewer_says_how_to_install_it() {
    let _machine = crate::common::shared();
    let out = helirig(&["run", "--spawn", "--save", "x.rrd", "--duration", "1"]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let dir = scratch("rerun-spawn");
    let out = crate::common::helirig_command_rerun(&[
        "run",
        "--lockstep",
        "--duration",
        "0.1",
        "--spawn",
    ])
    .current_dir(&dir)
    .env("PATH", "")
    .output()
    .expect("binary runs");
    assert!(!out.status.success(), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("pip install rerun-sdk==0.36.3"), "{err}");
}

#[test]
fn without_a_sink_flag_the_run_goes_to_a_listening_viewer_or_under_runs() {
    let _machine = crate::common::shared();
    let dir = scratch("rerun-auto");
    let out = crate::common::helirig_command_rerun(&[
        "run",
        "--lockstep",
        "--duration",
        "0.5",
        "--quiet",
    ])
    .current_dir(&dir)
    .output()
    .expect("binary runs");
    assert!(out.status.success(), "{}", text(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    if let Some(line) = stdout.lines().find(|l| l.starts_with("rerun recording: ")) {
        let rel = line.trim_start_matches("rerun recording: ");
        assert!(
            rel.starts_with("runs/helix-") && rel.ends_with(".rrd"),
            "{rel}"
        );
        let got = read_rrd(&dir.join(rel)).expect("rrd decodes");
        assert_contract(&got, 50);
    } else {
        // A viewer was listening on the default port on this machine.
        assert!(stdout.contains("rerun: streamed to viewer at"), "{stdout}");
    }
    // Rerun's own switch turns the stream off.
    let quiet = scratch("rerun-off");
    let out = crate::common::helirig_command_rerun(&[
        "run",
        "--lockstep",
        "--duration",
        "0.5",
        "--quiet",
    ])
    .current_dir(&quiet)
    .env("RERUN", "off")
    .output()
    .expect("binary runs");
    assert!(out.status.success(), "{}", text(&out));
    assert!(!quiet.join("runs").exists(), "RERUN=off writes nothing");
}
