//! The findings' metrics on synthetic records with a known answer: a second-order step response
//! (overshoot e^(−πζ/√(1−ζ²))), a constant error (steady state), errors confined to the paper's
//! windows (windowed rms), a demand past the limit; and verdicts counted over seeds.

use controller::Kind;
use record::TickRecord;
use study::findings::judge::Verdict;
use study::findings::{RunMetrics, SeedFlights, Stage, judge};

const TS_S: f64 = 0.01;

fn record(k: u64, reference: [f64; 3], velocity: [f64; 3]) -> TickRecord {
    let mut true_state = [0.0; 13];
    true_state[..3].copy_from_slice(&velocity);
    TickRecord {
        tick: k,
        sim_time_s: k as f64 * TS_S,
        reference_ftps: reference,
        measured_ftps: velocity,
        true_state,
        estimate: true_state,
        command_rad: [0.0; 4],
        demand_rad: [0.0; 4],
        applied_rad: [0.0; 4],
        held: false,
        saturated_mask: 0,
        controller_id: 1,
        position_world_ft: [0.0; 3],
        attitude_rad: [0.0; 3],
        target_world_ft: [0.0; 3],
        ..TickRecord::default()
    }
}

/// The unit step response of ω²/(s² + 2ζωs + ω²) at `t_s` ≥ 0.
fn second_order(zeta: f64, omega_n: f64, t_s: f64) -> f64 {
    let wd = omega_n * (1.0 - zeta * zeta).sqrt();
    let k = zeta / (1.0 - zeta * zeta).sqrt();
    1.0 - (-zeta * omega_n * t_s).exp() * ((wd * t_s).cos() + k * (wd * t_s).sin())
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

#[test]
fn overshoot_of_a_second_order_step_is_the_closed_form_one() {
    // ζ = 0.5, ω_d = π rad/s: the peak is at t_p = π/ω_d = 1 s, exactly on a tick.
    let zeta: f64 = 0.5;
    let omega_n = std::f64::consts::PI / (1.0 - zeta * zeta).sqrt();
    let want_pct = 100.0 * (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp();
    // u steps 0 → 4 ft/s at 10 s, w steps 0 → −2 ft/s at 30 s; v never steps.
    let records: Vec<TickRecord> = (0..5000)
        .map(|k| {
            let t = k as f64 * TS_S;
            let u = if t >= 10.0 { 4.0 } else { 0.0 };
            let w = if t >= 30.0 { -2.0 } else { 0.0 };
            let yu = if t >= 10.0 {
                u * second_order(zeta, omega_n, t - 10.0)
            } else {
                0.0
            };
            let yw = if t >= 30.0 {
                w * second_order(zeta, omega_n, t - 30.0)
            } else {
                0.0
            };
            record(k, [u, 0.0, w], [yu, 0.0, yw])
        })
        .collect();
    let m = RunMetrics::of(&records, TS_S);
    assert!(close(want_pct, 16.303_353_482_158_6, 1e-12), "{want_pct}");
    let u = m.overshoot_pct.u.expect("u steps");
    let w = m.overshoot_pct.w.expect("w steps");
    assert!(close(u, want_pct, 1e-9), "u {u} vs {want_pct}");
    assert!(close(w, want_pct, 1e-9), "w {w} vs {want_pct}");
    assert_eq!(m.overshoot_pct.v, None, "v never steps");
}

#[test]
fn steady_state_error_is_the_mean_error_over_the_last_part_of_each_step() {
    // Reference u: 5 ft/s from 10 s, 2 ft/s from 30 s to the end (50 s). The velocity is
    // 3 ft/s off for the first 2 s of each step (a transient, outside the last 5 s), then
    // 0.3 ft/s below in the first step and 0.1 ft/s above in the second: 0.2 on average.
    let records: Vec<TickRecord> = (0..5000)
        .map(|k| {
            let t = k as f64 * TS_S;
            let (r, off, start) = match t {
                t if t < 10.0 => (0.0, 0.0, 0.0),
                t if t < 30.0 => (5.0, -0.3, 10.0),
                _ => (2.0, 0.1, 30.0),
            };
            let y = if t >= 10.0 && t - start < 2.0 {
                r - 3.0
            } else {
                r + off
            };
            record(k, [r, 0.0, 0.0], [y, 0.0, 0.0])
        })
        .collect();
    let m = RunMetrics::of(&records, TS_S);
    let ss = m.steady_state_error_ftps;
    assert!(close(ss.u.expect("u"), 0.2, 1e-9), "{ss:?}");
    assert_eq!(ss.v, Some(0.0), "v holds its zero reference exactly");
}

#[test]
fn windowed_rms_sees_only_its_window() {
    // e_u = 1 over [10, 20) s, 2 over [70, 100] s, 0 elsewhere; 100 s at 100 Hz plus the end.
    let records: Vec<TickRecord> = (0..=10_000)
        .map(|k| {
            let t = k as f64 * TS_S;
            let e = if (10.0..20.0).contains(&t) {
                1.0
            } else if t >= 70.0 {
                2.0
            } else {
                0.0
            };
            record(k, [e, 0.0, 0.0], [0.0; 3])
        })
        .collect();
    let m = RunMetrics::of(&records, TS_S);
    assert_eq!(m.window_rms_u_ftps, vec![Some(1.0), Some(2.0)]);
    // Whole run: (1000·1 + 3001·4) / 10001 ticks.
    let whole = ((1000.0 + 3001.0 * 4.0) / 10_001.0_f64).sqrt();
    assert!(
        close(m.rms_error_ftps.u, whole, 1e-12),
        "{}",
        m.rms_error_ftps.u
    );
    let short = RunMetrics::of(&records[..1500], TS_S);
    assert_eq!(
        short.window_rms_u_ftps[1], None,
        "a 15 s run never reaches 70 s"
    );
}

#[test]
fn demand_past_the_limit_is_seen_in_degrees() {
    let mut records: Vec<TickRecord> = (0..100).map(|k| record(k, [0.0; 3], [0.0; 3])).collect();
    records[40].demand_rad = [0.0, 0.0, 0.0, 0.5];
    let within = RunMetrics::of(&records, TS_S);
    assert!(within.within_limits);
    records[60].demand_rad = [0.0, -0.6, 0.0, 0.0];
    let beyond = RunMetrics::of(&records, TS_S);
    assert!(!beyond.within_limits);
    assert!(close(
        beyond.max_abs_demand_deg.lon,
        0.6_f64.to_degrees(),
        1e-12
    ));
    assert!(close(
        beyond.max_abs_demand_all_deg,
        34.377_467_707_849_4,
        1e-12
    ));
}

/// One seed's flights where only LQI's steps demand is chosen; the others fly nothing at all.
fn flights(lqi_steps_demand_rad: f64) -> SeedFlights {
    let mut still: Vec<TickRecord> = (0..10).map(|k| record(k, [0.0; 3], [0.0; 3])).collect();
    let quiet = RunMetrics::of(&still, TS_S);
    still[3].demand_rad[0] = lqi_steps_demand_rad;
    let mut f = SeedFlights::new();
    for kind in Kind::ALL {
        for stage in Stage::ALL {
            f.insert((stage, kind), quiet.clone());
        }
    }
    f.insert((Stage::Steps, Kind::Lqi), RunMetrics::of(&still, TS_S));
    f
}

#[test]
fn a_verdict_is_the_fraction_of_seeds_on_which_the_test_holds() {
    let seeds = [flights(0.1), flights(0.7), flights(0.2)];
    let rows = judge(&seeds);
    let lqi = rows
        .iter()
        .find(|r| r.id == "lqi_within_limits")
        .expect("row");
    assert_eq!((lqi.seeds_holding, lqi.seeds_judged), (2, 3));
    assert_eq!(lqi.verdict, Verdict::Agree);
    let steps = &lqi.quantities[0].designs[0];
    assert_eq!(steps.design, Kind::Lqi);
    let mean = steps.spread.expect("spread").mean;
    assert!(close(mean, (0.1_f64 + 0.7 + 0.2).to_degrees() / 3.0, 1e-12));
    // Nothing flown steps: the overshoot finding cannot be judged.
    let h2 = rows
        .iter()
        .find(|r| r.id == "h2_overshoot_uv")
        .expect("row");
    assert_eq!(h2.verdict, Verdict::NotJudged);
    let lqgi = rows
        .iter()
        .find(|r| r.id == "lqgi_beyond_limits")
        .expect("row");
    assert_eq!((lqgi.seeds_holding, lqgi.verdict), (0, Verdict::Disagree));
}
