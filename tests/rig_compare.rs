//! `helirig compare` end to end: every design flown by the rig on one scenario, each row the
//! same as a `helirig run --lockstep` of that design with the same seed, the limit verdict
//! computed from the run, the recordings written where asked.

mod common;

use common::{RunFiles, helirig, helirig_rerun, scratch, summary, text};

#[test]
fn compare_flies_every_design_like_run_does() {
    let dir = scratch("compare");
    let out = helirig(&["compare", "--duration", "5", "--json"]);
    assert!(out.status.success(), "{}", text(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let rows = v["rows"].as_array().expect("rows");
    let kinds: Vec<&str> = rows
        .iter()
        .map(|r| r["controller"].as_str().expect("kind"))
        .collect();
    assert_eq!(kinds, ["lqi", "lqgi", "h2", "hinf", "mixed"]);
    for r in rows {
        let s = &r["summary"];
        assert_eq!(
            (&s["ticks"], &s["held_ticks"]),
            (&500.into(), &0.into()),
            "{r}"
        );
        assert_eq!(s["controller"], r["controller"]);
        assert_eq!(s["mode"], "lockstep");
        let demand = &s["max_abs_demand_rad"];
        let largest = ["lat", "lon", "ped", "col"]
            .iter()
            .map(|k| demand[*k].as_f64().expect("demand"))
            .fold(0.0_f64, f64::max);
        assert_eq!(
            r["within_limits"],
            largest <= 30f64.to_radians(),
            "{}",
            r["controller"]
        );
        assert!(r["paper"]["remark"].as_str().is_some_and(|t| !t.is_empty()));
    }

    // The same design through `helirig run` (same scenario, seed, duration): the same flight.
    let files = RunFiles::new(&dir, "compare-h2");
    let run = helirig(&files.run_args(&["--lockstep", "--controller", "h2", "--duration", "5"]));
    assert!(run.status.success(), "{}", text(&run));
    let alone = summary(&files.summary);
    let row = &rows[2]["summary"];
    for key in ["rms_error", "max_abs_input_rad", "final_position_ft"] {
        assert_eq!(row[key], alone[key], "{key}");
    }
}

#[test]
fn compare_writes_one_recording_per_design_where_asked() {
    let dir = scratch("compare-save");
    let rrd_dir = dir.join("rrd");
    let out = helirig_rerun(&[
        "compare",
        "--duration",
        "1",
        "--save-dir",
        rrd_dir.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(table.contains("designs agree with the paper"), "{table}");
    for kind in ["lqi", "lqgi", "h2", "hinf", "mixed"] {
        let path = rrd_dir.join(format!("{kind}.rrd"));
        let rrd = supervisor::viz::inspect::read_rrd(&path).expect("a Rerun recording");
        assert_eq!(
            rrd.temporal_rows.get("velocity/u/true"),
            Some(&100),
            "{kind}"
        );
    }
}

#[test]
fn compare_names_a_bad_scenario_file() {
    let dir = scratch("compare-bad");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "zz = 1\n").expect("write");
    let out = helirig(&["compare", "--scenario", bad.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml:1"), "{err}");
}
