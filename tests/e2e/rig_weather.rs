//! Weather, servos and sensors end to end (`scenarios/gusty-helix.toml`: moderate Dryden
//! turbulence, a 1−cos gust, servo lag and rate limit, a sensor bias and a 1 s dropout of all
//! three channels): the four-process rig in lockstep equals the in-process loop record for
//! record with all of it on, for a state-feedback and an output-feedback design; the summary
//! counts the dropout, the predicted estimates, the held measurements and the rate-limit time;
//! a turbulent flight's realized σ is the MIL-F-8785C one.

use crate::common::{assert_no_stale_resources, helirig, scratch, summary, text, without_timing};
use record::TickRecord;

/// `gusty-helix` flown by `kind` in lockstep for `duration_s` (with the rig), and the same in
/// one process.
fn both(
    name: &str,
    kind: &str,
    duration_s: f64,
) -> (serde_json::Value, Vec<TickRecord>, Vec<TickRecord>) {
    let dir = scratch(name);
    let (sum, rec) = (dir.join("summary.json"), dir.join("run.bin"));
    let duration = duration_s.to_string();
    let out = helirig(&[
        "run",
        "--scenario",
        "gusty-helix",
        "--lockstep",
        "--quiet",
        "--controller",
        kind,
        "--duration",
        &duration,
        "--summary-json",
        sum.to_str().expect("utf-8"),
        "--record",
        rec.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let (_, records) = record::file::read(&rec).expect("recording reads");
    let (scenario, _) = scenario::Scenario::load("gusty-helix").expect("shipped scenario");
    let mut config = scenario::RunConfig::from_scenario(&scenario);
    config.duration_s = duration_s;
    let kind = controller::Kind::parse(kind).expect("kind");
    config.controller.kind = kind;
    let setup = scenario::Setup::new(&config).expect("setup");
    let reference = supervisor::inproc::fly(&setup, kind, config.ticks()).expect("fly");
    (summary(&sum), records, reference)
}

fn assert_record_equal(kind: &str, rig: &[TickRecord], one_process: &[TickRecord]) {
    assert_eq!(rig.len(), one_process.len(), "{kind}: records");
    for (a, b) in without_timing(rig).iter().zip(one_process) {
        assert_eq!(
            a, b,
            "{kind}: tick {} differs from the in-process loop",
            a.tick
        );
    }
}

#[test]
fn with_air_servos_and_sensors_the_rig_equals_the_in_process_loop() {
    let _machine = crate::common::shared();
    // 45 s: through the dropout at 40-41 s; LQGI (the estimate) and H∞ (the held outputs).
    for kind in ["lqgi", "hinf"] {
        let (s, rig, one) = both(&format!("weather-{kind}"), kind, 45.0);
        assert_record_equal(kind, &rig, &one);
        assert!(
            rig.iter().any(|r| r.gust_body_ftps != [0.0; 3]),
            "{kind}: the air reached the records"
        );
        assert!(
            rig.iter()
                .flat_map(|r| r
                    .true_state
                    .iter()
                    .chain(&r.measured_ftps)
                    .chain(&r.estimate))
                .all(|v| v.is_finite()),
            "{kind}: no NaN through the dropout"
        );
        let dropped = rig.iter().filter(|r| r.dropped_mask == 0b111).count();
        assert_eq!(dropped, 100, "{kind}: 1 s of dropout at 100 Hz");
        let sensors = &s["sensors"];
        for axis in ["u", "v", "w"] {
            assert_eq!(sensors["dropouts"][axis], 100, "{kind}: {sensors}");
        }
        assert_eq!(sensors["predicted_estimates"], 100, "{kind}: {sensors}");
        let held = if kind == "hinf" { 100 } else { 0 };
        assert_eq!(sensors["held_measurements"], held, "{kind}: {sensors}");
        assert!(
            s["atmosphere"]["sigma_ftps"]["w"].as_f64().expect("σ_w") > 0.5,
            "{s}"
        );
        assert!(s["servos"]["rate_limited_s"].is_object(), "{s}");
        assert_no_stale_resources(s["run_id"].as_str().expect("run id"));
    }
}

/// LQGI on the gusty helix for `duration_s` in one process (the rig gives the same records,
/// above), with or without the sensors' 1 s dropout.
fn lqgi_gusty(duration_s: f64, dropout: bool) -> Vec<TickRecord> {
    let (scenario, _) = scenario::Scenario::load("gusty-helix").expect("shipped");
    let mut config = scenario::RunConfig::from_scenario(&scenario);
    config.duration_s = duration_s;
    config.controller.kind = controller::Kind::Lqgi;
    if !dropout {
        for s in [
            &mut config.sensors.u,
            &mut config.sensors.v,
            &mut config.sensors.w,
        ] {
            s.dropout = Default::default();
        }
    }
    let setup = scenario::Setup::new(&config).expect("setup");
    supervisor::inproc::fly(&setup, controller::Kind::Lqgi, config.ticks()).expect("fly")
}

#[test]
fn a_one_second_dropout_grows_the_estimate_error_and_it_recovers() {
    let _machine = crate::common::shared();
    // The same flight (same seed: the same turbulence, noise and bias) with and without the
    // dropout at 40-41 s: the estimate error the dropout adds is the difference of the two
    // flights' estimate errors of u, v, w. (The turbulence dominates the error itself: this
    // filter, designed for the paper's noise, does not know the air.)
    let (with, without) = (lqgi_gusty(50.0, true), lqgi_gusty(50.0, false));
    let added = |k: usize| -> f64 {
        (0..3)
            .map(|i| {
                let e = |r: &TickRecord| r.estimate[i] - r.true_state[i];
                (e(&with[k]) - e(&without[k])).powi(2)
            })
            .sum::<f64>()
            .sqrt()
    };
    assert!(
        (0..4000).all(|k| added(k) == 0.0),
        "the flights are the same before the dropout"
    );
    let (at_start, at_end) = (added(4005), added(4099));
    let (one_s, four_s) = (added(4200), added(4500));
    eprintln!(
        "estimate error added by the dropout: {at_start:.4} ft/s 50 ms in, {at_end:.4} at its \
         end, {one_s:.4} 1 s after, {four_s:.4} 4 s after"
    );
    assert!(
        at_end > 5.0 * at_start,
        "predicting alone, the error grows: {at_end} vs {at_start}"
    );
    assert!(
        four_s < 0.5 * at_end,
        "with measurements back it decays: {four_s} vs {at_end}"
    );
    assert!(
        with.iter()
            .flat_map(|r| r.estimate.iter().chain(&r.measured_ftps))
            .all(|v| v.is_finite()),
        "no NaN"
    );
    assert!(
        with[4000..4100]
            .iter()
            .all(|r| r.nis == 0.0 && r.dropped_mask == 0b111)
    );
    assert!(with[4100].dropped_mask == 0 && with[4100].nis > 0.0);
}

#[test]
fn the_summary_reports_the_sigma_the_records_hold() {
    let _machine = crate::common::shared();
    let dir = scratch("turbulence-sigma");
    let (sum, rec) = (dir.join("summary.json"), dir.join("run.bin"));
    let out = helirig(&[
        "run",
        "--scenario",
        "gusty-helix",
        "--lockstep",
        "--quiet",
        "--duration",
        "50",
        "--summary-json",
        sum.to_str().expect("utf-8"),
        "--record",
        rec.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let s = summary(&sum);
    let (_, records) = record::file::read(&rec).expect("recording reads");
    // Before the 1−cos gust (at 60 s) the records' air is the turbulence alone: its σ, computed
    // here from the records, is what the summary reports.
    for (i, axis) in ["u", "v", "w"].into_iter().enumerate() {
        let x: Vec<f64> = records.iter().map(|r| r.gust_body_ftps[i]).collect();
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let sigma = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
        let got = s["atmosphere"]["sigma_ftps"][axis].as_f64().expect("σ");
        assert!(
            (got - sigma).abs() <= 1e-6 * sigma,
            "{axis}: {got} vs {sigma}"
        );
        // Sanity against MIL-F-8785C at 100 ft, moderate: σ_w = 0.1·W20 = 5.06 ft/s, σ_u = σ_v =
        // σ_w / (0.177 + 0.000823·100)^0.4 = 8.5 ft/s. 50 s is only about 25 correlation
        // times of w (and 5 of u, v), so only the order of magnitude is checked here; the
        // atmosphere crate's tests check the variance over 10^6 samples.
        let w20 = 30.0 * 1852.0 / 3600.0 / 0.3048;
        let spec = if axis == "w" {
            0.1 * w20
        } else {
            0.1 * w20 / 0.2593f64.powf(0.4)
        };
        assert!(
            got > 0.3 * spec && got < 2.0 * spec,
            "{axis}: {got} vs {spec}"
        );
    }
}
