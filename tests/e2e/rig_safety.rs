//! The safety net end to end: a running but wrong controller — the shipped Python LQI with its
//! gains negated, or with its lateral and longitudinal outputs swapped (a wiring bug) —
//! swapped in live at 30 s trips the envelope monitor; the warm fallback (the built-in LQI)
//! takes over bumplessly in the first tick after and brings the helix back; lockstep stays
//! deterministic. The same LQI with ten times its gains keeps flying the helix (LQ state
//! feedback keeps its stability under any gain increase) and the monitor stays quiet. A NaN
//! command trips it at once; `action = "hold"` stops the run instead. The Python cases are
//! skipped (one line) without `HELIRIG_PYTHON`.

use crate::common::python::{fly, python, repo};
use crate::common::{RunFiles, helirig, scratch, text, without_timing};
use record::TickRecord;
use std::path::Path;

/// How the shipped LQI's gains are broken.
#[derive(Clone, Copy)]
enum Bug {
    /// C_c and D_c scaled by this factor (−1: negated).
    Gain(f64),
    /// The δlat and δlon rows of C_c and D_c swapped.
    SwappedLatLon,
}

/// The LQI gains of `helirig design`, broken by `bug`.
fn broken_gains(dir: &Path, bug: Bug) -> String {
    let out = helirig(&["design", "--controller", "lqi", "--json"]);
    assert!(out.status.success(), "{}", text(&out));
    let mut design: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    for key in ["cc", "dc"] {
        let rows = design["controller"][key].as_array_mut().expect("rows");
        match bug {
            Bug::Gain(gain) => {
                for v in rows.iter_mut().flat_map(|r| r.as_array_mut().expect("row")) {
                    *v = serde_json::json!(v.as_f64().expect("number") * gain);
                }
            }
            Bug::SwappedLatLon => rows.swap(0, 1),
        }
    }
    let path = dir.join("broken-lqi.json");
    std::fs::write(&path, design.to_string()).expect("write gains");
    path.display().to_string()
}

/// The helix with `[safety]` (defaults but `extra`) and the bad controller declared.
fn scenario(dir: &Path, py: &str, gains: &str, extra: &str) -> String {
    let bad = vec![
        py.to_owned(),
        repo("examples/python/lqi.py"),
        "--gains".into(),
        gains.to_owned(),
    ];
    let text_in = format!(
        "{}\n[controllers.badlqi]\ncommand = {bad:?}\nmeasures = \"true_state\"\n\n[safety]\n{extra}\n",
        include_str!("../../scenarios/helix.toml")
    );
    let path = dir.join("safety.toml");
    std::fs::write(&path, text_in).expect("write scenario");
    path.display().to_string()
}

struct Tripped {
    summary: serde_json::Value,
    records: Vec<TickRecord>,
}

fn fly_bad(name: &str, bug: Bug) -> Option<Tripped> {
    let py = python()?;
    let dir = scratch(name);
    let gains = broken_gains(&dir, bug);
    let scen = scenario(&dir, &py, &gains, "");
    let files = RunFiles::new(&dir, name);
    let summary = fly(
        &files,
        &[
            "--scenario",
            &scen,
            "--lockstep",
            "--duration",
            "60",
            "--swap-at",
            "30:badlqi",
        ],
    );
    let (_, records) = record::file::read(&files.record).expect("recording");
    Some(Tripped { summary, records })
}

/// Ticks from the flip to the trip within which a flight-away must be caught (2 s).
const TRIP_WITHIN_TICKS: u64 = 200;
/// Largest change of an applied input from the offender's last tick to the fallback's first,
/// rad: the takeover continues the applied input (its offset decays over 0.1 s), so only the
/// roundoff of the offset is left.
const TAKEOVER_JUMP_RAD: f64 = 1e-9;
/// Largest change of an applied input per tick in the fallback's first 0.5 s, rad (the offset
/// handing over at 1 − e^(−0.1) ≈ 10 % a tick, and the design's own correction).
const TAKEOVER_RATE_RAD: f64 = 0.15;
/// The helix is recovered: the horizontal position error stays under this, ft …
const RECOVERED_FT: f64 = 5.0;
/// … from this many seconds after the takeover to the end of the flight.
const RECOVERED_AFTER_S: f64 = 15.0;

/// The trip, the fallback's first ticks and the recovery of one flight.
fn assert_caught(label: &str, t: &Tripped) {
    let s = &t.summary;
    let swap = &s["swaps"][0];
    assert_eq!(
        (swap["to"].as_str(), swap["ok"].as_bool()),
        (Some("badlqi"), Some(true)),
        "{s}"
    );
    let trips = s["safety"]["trips"].as_array().expect("trips");
    assert_eq!(trips.len(), 1, "{label}: one trip: {trips:?}");
    let trip = &trips[0];
    assert_eq!(
        (trip["from"].as_str(), trip["to"].as_str()),
        (Some("badlqi"), Some("lqi"))
    );
    let flip = swap["tick"].as_u64().expect("flip tick");
    let tripped_at = trip["tick"].as_u64().expect("trip tick");
    assert!(
        tripped_at > flip && tripped_at < flip + TRIP_WITHIN_TICKS,
        "{label}: {trip}, flip {flip}"
    );
    // The fallback flies from the first tick the supervisor sends after it has seen the
    // breached record (Truth k+1 completes record k): two ticks after that record.
    let r = &t.records;
    let offender = r[tripped_at as usize].controller_id;
    let fb = r
        .iter()
        .position(|x| x.tick > tripped_at && x.controller_id != offender)
        .expect("the fallback flew");
    assert_eq!(
        r[fb].tick,
        tripped_at + 2,
        "{label}: the fallback's first tick"
    );
    let step = |i: usize| {
        (0..4)
            .map(|j| (r[i].applied_rad[j] - r[i - 1].applied_rad[j]).abs())
            .fold(0.0, f64::max)
    };
    let jump = step(fb);
    let rate = (fb + 1..fb + 50).map(step).fold(0.0, f64::max);
    let recovered_from = fb + (RECOVERED_AFTER_S / 0.01) as usize;
    let worst = r[recovered_from..]
        .iter()
        .map(|x| {
            (x.position_world_ft[0] - x.target_world_ft[0])
                .hypot(x.position_world_ft[1] - x.target_world_ft[1])
        })
        .fold(0.0, f64::max);
    let under = r[fb..]
        .iter()
        .rposition(|x| {
            (x.position_world_ft[0] - x.target_world_ft[0])
                .hypot(x.position_world_ft[1] - x.target_world_ft[1])
                >= RECOVERED_FT
        })
        .map_or(0.0, |i| (i + 1) as f64 * 0.01);
    eprintln!(
        "trip table | {label} | {} | {:.3} (bound {}) | {} ticks after the flip | first |Δu| \
         {jump:.1e} rad | largest |Δu|/tick in 0.5 s {rate:.3} rad | under {RECOVERED_FT} ft \
         for good {under:.1} s after the takeover | worst from {RECOVERED_AFTER_S} s \
         {worst:.2} ft |",
        trip["limit"].as_str().unwrap_or("?"),
        trip["value"].as_f64().unwrap_or(f64::NAN),
        trip["bound"],
        tripped_at - flip,
    );
    assert!(
        jump <= TAKEOVER_JUMP_RAD,
        "{label}: bumpless takeover, |Δu| = {jump} rad"
    );
    assert!(
        rate <= TAKEOVER_RATE_RAD,
        "{label}: smooth handover, {rate} rad a tick"
    );
    assert!(
        worst < RECOVERED_FT,
        "{label}: the helix is recovered, worst {worst} ft"
    );
}

#[test]
fn a_python_lqi_with_negated_gains_trips_and_the_fallback_recovers_the_helix() {
    let _machine = crate::common::shared();
    let Some(first) = fly_bad("safety-negated", Bug::Gain(-1.0)) else {
        return;
    };
    assert_caught("gains ×(−1)", &first);
    // Lockstep is deterministic with the safety net: the same flight again, record for record.
    let again = fly_bad("safety-negated-again", Bug::Gain(-1.0)).expect("python");
    assert_eq!(
        without_timing(&first.records),
        without_timing(&again.records),
        "the same trip, the same records"
    );
}

#[test]
fn a_python_lqi_with_its_lateral_and_longitudinal_outputs_swapped_trips_and_is_recovered() {
    let _machine = crate::common::shared();
    if let Some(t) = fly_bad("safety-swapped", Bug::SwappedLatLon) {
        assert_caught("δlat ↔ δlon", &t);
    }
}

/// Ten times the gains is not a wrong controller for this LQI: it keeps the helix within
/// 1 ft, and the monitor rightly stays quiet (a false alarm would take a good law away).
#[test]
fn a_python_lqi_with_ten_times_its_gains_keeps_the_helix_and_does_not_trip() {
    let _machine = crate::common::shared();
    let Some(t) = fly_bad("safety-times-ten", Bug::Gain(10.0)) else {
        return;
    };
    let s = &t.summary;
    assert_eq!(s["swaps"][0]["ok"], true, "{s}");
    assert_eq!(
        s["safety"]["trips"].as_array().map(Vec::len),
        Some(0),
        "{s}"
    );
    let flip = s["swaps"][0]["tick"].as_u64().expect("flip") as usize;
    let worst = t.records[flip..]
        .iter()
        .map(|x| {
            (x.position_world_ft[0] - x.target_world_ft[0])
                .hypot(x.position_world_ft[1] - x.target_world_ft[1])
        })
        .fold(0.0, f64::max);
    eprintln!("gains ×10: largest horizontal error after the flip {worst:.2} ft, no trip");
    assert!(worst < 1.0, "{worst}");
}

#[test]
fn a_nan_command_trips_at_once_and_hold_stops_the_run() {
    let _machine = crate::common::shared();
    let dir = scratch("safety-nan");
    let files = RunFiles::new(&dir, "safety-nan");
    let out = crate::common::helirig_rerun(&files.run_args(&[
        "--lockstep",
        "--duration",
        "20",
        "--safety",
        "--fault",
        "nan:command@12",
    ]));
    assert!(out.status.success(), "{}", text(&out));
    let s = crate::common::summary(&files.summary);
    let trip = &s["safety"]["trips"][0];
    assert_eq!(trip["limit"], "bad_command", "{s}");
    assert!(
        trip["tick"]
            .as_u64()
            .is_some_and(|k| (1200..1203).contains(&k)),
        "{trip}"
    );
    assert_eq!(
        (trip["from"].as_str(), trip["to"].as_str()),
        (Some("lqi"), Some("lqi"))
    );
    assert_eq!(s["ticks"], 2000, "the fallback flew the rest: {s}");
    // The operator sees it in Rerun, on the safety net's own entity.
    let rrd = viz::inspect::read_rrd(&files.rrd).expect("readable .rrd");
    let safety = &rrd.texts[viz::paths::SAFETY_EVENTS];
    assert!(
        safety[0].contains("fallback lqi") && safety[0].contains("warm"),
        "{safety:?}"
    );
    assert!(
        safety
            .iter()
            .any(|t| t.contains("bad_command") && t.contains("the fallback")),
        "{safety:?}"
    );

    // offender = "keep": the LQI that "sent" the NaN stays up in the fallback's slot, its
    // commands never applied, until the end of the run.
    let kept = dir.join("keep.toml");
    let helix = include_str!("../../scenarios/helix.toml");
    std::fs::write(&kept, format!("{helix}\n[safety]\noffender = \"keep\"\n")).expect("write");
    let files = RunFiles::new(&dir, "safety-keep");
    let out = helirig(&files.run_args(&[
        "--scenario",
        kept.to_str().expect("utf-8"),
        "--lockstep",
        "--duration",
        "20",
        "--fault",
        "nan:command@12",
    ]));
    assert!(out.status.success(), "{}", text(&out));
    let s = crate::common::summary(&files.summary);
    assert_eq!(
        s["safety"]["trips"].as_array().map(Vec::len),
        Some(1),
        "{s}"
    );
    let first = s["nodes"]
        .as_array()
        .and_then(|n| n.iter().find(|n| n["node"] == "controller-1"))
        .expect("controller-1");
    // Kept, commanding to the end: a stopped offender sends about 12 commands, a kept one
    // nearly 2,000. In lockstep nothing waits for a kept offender (its commands are never
    // applied), so it may skip a tick when its queue runs ahead of it (CI saw 1,997 and 3 gaps).
    let commands = first["commands"].as_u64().expect("commands");
    assert!(
        (1000..=2000).contains(&commands),
        "kept, commanding to the end: {first}"
    );
    assert_eq!(first["killed"], false, "{first}");

    // action = "hold": the same NaN stops the run, reported as fatal.
    let held = dir.join("hold.toml");
    std::fs::write(&held, format!("{helix}\n[safety]\naction = \"hold\"\n")).expect("write");
    let files = RunFiles::new(&dir, "safety-hold");
    let out = helirig(&files.run_args(&[
        "--scenario",
        held.to_str().expect("utf-8"),
        "--lockstep",
        "--duration",
        "20",
        "--fault",
        "nan:command@12",
    ]));
    assert!(!out.status.success(), "hold ends the run: {}", text(&out));
    let s = crate::common::summary(&files.summary);
    assert!(
        s["fatal"]
            .as_str()
            .is_some_and(|f| f.contains("action = hold")),
        "{s}"
    );
    assert_eq!(s["safety"]["trips"][0]["to"], "none");
    assert!(s["ticks"].as_u64().is_some_and(|t| t < 1300), "{s}");
}
