//! `helirig bench` end to end, shortened: every part is measured and reported consistently
//! (no figure is judged against a time: a benchmark is not a test).

mod common;

use common::{helirig, text};

#[test]
fn bench_reports_every_part_of_the_budget() {
    let out = helirig(&[
        "bench",
        "--json",
        "--lockstep-s",
        "2",
        "--real-time-s",
        "1",
        "--design-repeats",
        "1",
    ]);
    assert!(out.status.success(), "{}", text(&out));
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let designs: Vec<&str> = r["designs"]
        .as_array()
        .expect("designs")
        .iter()
        .map(|d| {
            let ms = d["median_ms"].as_f64().expect("median");
            assert!(ms.is_finite() && ms > 0.0, "{d}");
            assert!(d["min_ms"].as_f64().expect("min") <= ms, "{d}");
            d["design"].as_str().expect("name")
        })
        .collect();
    assert_eq!(
        designs,
        ["model+zoh+kalman", "lqi", "lqgi", "h2", "hinf", "mixed"]
    );
    let inproc = r["in_process_ticks_per_s"].as_f64().expect("in-process");
    let lockstep = r["lockstep_ticks_per_s"].as_f64().expect("lockstep");
    assert!(inproc > 0.0 && lockstep > 0.0, "{r}");
    let ratio = r["lockstep_ratio"].as_f64().expect("ratio");
    assert!(((ratio - lockstep / inproc) / ratio).abs() < 1e-12, "{r}");
    assert_eq!(r["real_time_ticks"], 100);
    for key in ["loop_latency_us", "tick_jitter_us"] {
        let p = &r[key];
        let (p50, p99, max) = (
            p["p50"].as_f64().expect("p50"),
            p["p99"].as_f64().expect("p99"),
            p["max"].as_f64().expect("max"),
        );
        assert!(0.0 <= p50 && p50 <= p99 && p99 <= max, "{key}: {p}");
    }
    assert!(r["loop_latency_us"]["p50"].as_f64().expect("p50") > 0.0);
    assert!(r["deadline_misses"].as_u64().is_some());
}
