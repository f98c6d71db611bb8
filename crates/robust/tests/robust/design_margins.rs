//! Each design's margins on the nominal helix loop: invariants that hold for any loop, closed
//! forms of the disk's gain and phase, two independent routes to the same number, and (in
//! `design_refs`) python-control's values on the same loops.

use crate::common::setup;
use controller::Kind;
use robust::margins::{DesignMargins, design_margins};

fn all(skew: f64) -> Vec<DesignMargins> {
    let s = setup();
    Kind::ALL
        .iter()
        .map(|&k| design_margins(&s, k, skew).expect("margins"))
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

#[test]
fn the_simultaneous_margin_is_at_most_every_loop_at_a_time_margin() {
    for m in all(0.0) {
        for side in [&m.input, &m.output] {
            let sim = &side.simultaneous;
            assert!(sim.disk.alpha > 0.0, "{} {:?}", m.design, side.side);
            for l in &side.loops {
                assert!(
                    sim.disk.alpha <= l.disk.alpha * (1.0 + 1e-9),
                    "{} {:?} {}: simultaneous {} > loop {}",
                    m.design,
                    side.side,
                    l.name,
                    sim.disk.alpha,
                    l.disk.alpha
                );
            }
            // A full complex perturbation is a larger set than a diagonal one.
            assert!(sim.unstructured_alpha <= sim.disk.alpha * (1.0 + 1e-9));
            assert!(rel(sim.disk.alpha, 1.0 / sim.mu_peak) < 1e-9);
        }
    }
}

#[test]
fn a_balanced_disk_gives_its_closed_form_gains_and_phase() {
    // σ = 0: gains [(2 − α)/(2 + α), (2 + α)/(2 − α)] and phase ±2·atan(α/2) (Seiler et al.
    // 2020, eq. 9–10); α ≥ 2 makes the upper gain unbounded.
    for m in all(0.0) {
        for l in m.input.loops.iter().chain(&m.output.loops) {
            let a = l.disk.alpha;
            assert!(
                rel(l.disk.gain_min, (2.0 - a) / (2.0 + a)) < 1e-12,
                "{}",
                l.name
            );
            if a < 2.0 {
                assert!(
                    rel(l.disk.gain_max, (2.0 + a) / (2.0 - a)) < 1e-12,
                    "{}",
                    l.name
                );
            }
            let phase = (2.0 * (a / 2.0).atan()).to_degrees();
            assert!(rel(l.disk.phase_margin_deg, phase) < 1e-9, "{}", l.name);
        }
    }
}

#[test]
fn a_skew_of_one_is_the_stability_margin_and_delays_are_counted_in_samples() {
    // σ = 1: α = 1/‖S_j‖∞ = min over ω of |1 + L_j|, which the classical analysis finds on its
    // own (its minimum search), so the two routes must meet.
    let ts = setup().config.ts_s;
    for m in all(1.0) {
        for l in m.input.loops.iter().chain(&m.output.loops) {
            assert!(
                rel(l.disk.alpha, l.stability_margin) < 1e-6,
                "{} {}: disk {} against min|1+L| {}",
                m.design,
                l.name,
                l.disk.alpha,
                l.stability_margin
            );
            if l.delay_margin_s.is_finite() {
                assert!(rel(l.delay_margin_samples, l.delay_margin_s / ts) < 1e-12);
            }
        }
    }
}
