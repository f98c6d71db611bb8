//! Stability by eigenvalues (lti's Schur form) checked two other ways: against the spectral
//! radius from powers of the closed-loop matrix (Gelfand's formula), and against flight — an
//! unstable sample diverges when flown, a stable one does not.

use crate::common::sweep;
use lti::margins::closed_loop;
use nalgebra::DMatrix;
use robust::loops::design_loop_on;
use robust::sweep::{FlightMetrics, Prepared};

/// ρ(A) = lim ‖A^k‖^(1/k), with k = 2^16 by repeated squaring, each square normalized (its
/// log norm carried) so that nothing overflows.
fn gelfand_radius(a: &DMatrix<f64>) -> f64 {
    let mut m = a.clone();
    let (mut log_norm, mut k) = (0.0_f64, 1.0_f64);
    let n0 = m.norm();
    m /= n0;
    log_norm += n0.ln();
    for _ in 0..16 {
        m = &m * &m;
        let n = m.norm();
        m /= n;
        log_norm = 2.0 * log_norm + n.ln();
        k *= 2.0;
    }
    (log_norm / k).exp()
}

fn radius_of(p: &Prepared, d: usize, plant: &lti::StateSpace) -> f64 {
    let (kind, form, _) = &p.designs[d];
    let lp = design_loop_on(&p.setup, *kind, form, plant).expect("loop");
    let cl = closed_loop(&lp.plant, &lp.controller).expect("closed loop");
    gelfand_radius(cl.a())
}

#[test]
fn eigenvalue_verdicts_match_the_spectral_radius_of_matrix_powers() {
    let s = sweep(6, 1.0);
    let p = s.prepare().expect("prepare");
    let (mut stable, mut unstable) = (0, 0);
    for k in 0..6 {
        for scale in [1.0, 3.0, p.max_scale] {
            let plant = p.plant_with(&p.draws.values(k, scale)).expect("plant");
            for d in 0..p.designs.len() {
                let (rho, is_stable) = p.stability(d, &plant).expect("stability");
                let gelfand = radius_of(&p, d, &plant);
                let rel = (gelfand - rho).abs() / rho;
                assert!(
                    rel < 2e-3,
                    "sample {k} ×{scale} design {d}: Schur {rho}, powers {gelfand}"
                );
                if (rho - 1.0).abs() > 2e-3 {
                    assert_eq!(is_stable, gelfand < 1.0, "sample {k} ×{scale} design {d}");
                }
                if is_stable {
                    stable += 1
                } else {
                    unstable += 1
                }
            }
        }
    }
    // The test means something only if both verdicts occur.
    assert!(
        stable > 0 && unstable > 0,
        "{stable} stable, {unstable} unstable"
    );
}

#[test]
fn an_unstable_sample_diverges_in_flight_and_a_stable_one_does_not() {
    let s = sweep(8, 60.0);
    let p = s.prepare().expect("prepare");
    let mut checked = 0;
    for d in 0..p.designs.len() {
        let Some((k, crit)) = (0..8)
            .map(|k| (k, p.critical_scale(d, k).expect("bisection")))
            .find(|(_, c)| c.is_finite())
        else {
            continue;
        };
        for (scale, want_stable) in [(0.8 * crit, true), (1.25 * crit, false)] {
            let values = p.draws.values(k, scale);
            let plant = p.plant_with(&values).expect("plant");
            let (rho, stable) = p.stability(d, &plant).expect("stability");
            assert_eq!(
                stable, want_stable,
                "design {d} sample {k} ×{scale}: |pole| {rho}"
            );
            let setup = p.setup.with_plant_overrides(values).expect("flown plant");
            let records =
                supervisor::inproc::fly_with(&setup, p.designs[d].2.clone(), setup.config.ticks())
                    .expect("flight");
            let f = FlightMetrics::of(&records);
            assert_eq!(
                f.diverged, !stable,
                "design {d} sample {k} ×{scale} (critical {crit}): |pole| {rho}, {f:?}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 4, "only {checked} flights checked");
}
