//! `helirig bench` end to end, shortened: every part is measured and reported consistently
//! (no figure is judged against a time: a benchmark is not a test).

use crate::common::{helirig, text};

#[test]
fn bench_reports_every_part_of_the_budget() {
    let _machine = crate::common::shared();
    let out = helirig(&[
        "bench",
        "--json",
        "--lockstep-s",
        "2",
        "--real-time-s",
        "1",
        "--design-repeats",
        "1",
        "--load",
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
    // The lockstep floor: the ring's rate, and the ratio is the two figures' quotient.
    let ring = r["ring_laps_per_s"].as_f64().expect("ring");
    assert!(ring > 0.0, "{r}");
    let to_ring = r["lockstep_to_ring"].as_f64().expect("lockstep over ring");
    assert!(((to_ring - lockstep / ring) / to_ring).abs() < 1e-12, "{r}");
    assert_eq!(r["load"], 1);
    assert!(r["kernel"]["preempt_rt"].is_boolean(), "{r}");
    let parts = r["real_time"].as_array().expect("real-time runs");
    assert_eq!(parts.len(), 2, "with and without real-time scheduling: {r}");
    assert_eq!(parts[0]["rt_requested"], true);
    assert_eq!(parts[1]["rt_requested"], false);
    for part in parts {
        assert_eq!(part["ticks"], 100, "{part}");
        for key in ["loop_latency_us", "tick_jitter_us"] {
            let p = &part[key];
            let (p50, p99, max) = (
                p["p50"].as_f64().expect("p50"),
                p["p99"].as_f64().expect("p99"),
                p["max"].as_f64().expect("max"),
            );
            assert!(0.0 <= p50 && p50 <= p99 && p99 <= max, "{key}: {p}");
        }
        assert!(part["loop_latency_us"]["p50"].as_f64().expect("p50") > 0.0);
        assert!(part["deadline_misses"].as_u64().is_some());
        // The one-wake floor beside it: measured at the clock thread's policy, and the
        // ratios are the loop latency's percentiles over the floor's.
        let floor = &part["one_wake_floor_us"];
        let f = |k: &str| floor[k].as_f64().expect("floor percentile");
        assert!(
            0.0 <= f("p50") && f("p50") <= f("p99") && f("p99") <= f("max"),
            "{floor}"
        );
        for k in ["p50", "p99", "max"] {
            let ratio = part["loop_latency_to_floor"][k].as_f64().expect("ratio");
            let want = part["loop_latency_us"][k].as_f64().expect("latency") / f(k);
            assert!(((ratio - want) / want).abs() < 1e-12, "{k}: {part}");
        }
        let clock = part["scheduling"]["processes"][0]["policy"].clone();
        assert_eq!(part["one_wake_floor_granted"]["policy"], clock, "{part}");
        let procs = part["scheduling"]["processes"]
            .as_array()
            .expect("processes");
        assert_eq!(procs.len(), 4, "supervisor and three nodes: {part}");
        let all_fifo = procs.iter().all(|p| p["policy"] == "fifo");
        assert_eq!(part["rt_granted"], all_fifo, "{part}");
    }
    let normal = parts[1]["scheduling"]["processes"]
        .as_array()
        .expect("processes");
    assert!(
        normal.iter().all(|p| p["policy"] == "other"),
        "--no-rt part: {normal:?}"
    );
    assert_eq!(busy_processes(), 0, "the load is stopped with the bench");
}

/// The shortest bench that flies the safety net: one plain and one netted run of 1 s.
const SHORT_SAFETY_BENCH: &[&str] = &[
    "--lockstep-s",
    "1",
    "--real-time-s",
    "1",
    "--design-repeats",
    "1",
    "--scheduling",
    "other",
    "--safety",
];

#[test]
fn bench_flies_the_safety_net_right_after_the_same_run_without_it() {
    let _machine = crate::common::shared();
    let out = helirig(&[&["bench", "--json"], SHORT_SAFETY_BENCH].concat());
    assert!(out.status.success(), "{}", text(&out));
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    let parts = r["real_time"].as_array().expect("real-time runs");
    let nets: Vec<bool> = parts
        .iter()
        .map(|p| p["safety_net"].as_bool().expect("safety_net"))
        .collect();
    assert_eq!(
        nets,
        [false, true],
        "the plain run, then the same with the net: {r}"
    );
    for part in parts {
        assert_eq!(part["ticks"], 100, "{part}");
        assert!(part["loop_latency_us"]["p50"].as_f64().expect("p50") > 0.0);
    }
    // The text report puts the two side by side as a ratio.
    let out = helirig(&[&["bench"], SHORT_SAFETY_BENCH].concat());
    assert!(out.status.success(), "{}", text(&out));
    let report = String::from_utf8_lossy(&out.stdout);
    assert!(
        report.contains("with the safety net (warm fallback)")
            && report.contains("the safety net's cost: loop latency p50"),
        "{report}"
    );
}

/// How many `helirig busy` processes run on this machine.
fn busy_processes() -> usize {
    let exe = env!("CARGO_BIN_EXE_helirig");
    std::fs::read_dir("/proc")
        .map(|d| {
            d.filter_map(|e| std::fs::read(e.ok()?.path().join("cmdline")).ok())
                .filter(|c| c.starts_with(exe.as_bytes()) && c.ends_with(b"\0busy\0"))
                .count()
        })
        .unwrap_or(0)
}
