//! The filter's prediction without a measurement (a sensor dropout) against the equations
//! written out here: x̂ = F x̂ + G u, no correction, innovation and NIS zero; in the
//! time-varying mode P grows while it predicts and shrinks at the next update; the NIS of an
//! update is νᵀ S⁻¹ ν with S = H P Hᵀ + V.

use super::*;
use lti::Domain;

fn plant() -> StateSpace {
    let m = |r, c, v: &[f64]| DMatrix::from_row_slice(r, c, v);
    StateSpace::new(
        m(2, 2, &[1.0, 0.01, 0.0, 0.98]),
        m(2, 1, &[0.0, 0.01]),
        m(1, 2, &[1.0, 0.0]),
        m(1, 1, &[0.0]),
        Domain::Discrete { ts_s: 0.01 },
    )
    .expect("a valid model")
}

fn noise() -> NoiseModel {
    NoiseModel {
        gamma: DMatrix::identity(2, 2),
        w: DMatrix::identity(2, 2) * 1e-4,
        v: DMatrix::identity(1, 1) * 0.25,
    }
}

fn filter(mode: FilterMode) -> (KalmanFilter, KalmanDesign) {
    let (p, n) = (plant(), noise());
    let d = design(&p, &n).expect("design");
    (KalmanFilter::new(&p, &n, &d, mode), d)
}

#[test]
fn a_prediction_is_f_x_plus_g_u_with_no_innovation() {
    let (mut f, _) = filter(FilterMode::SteadyState);
    let u = DVector::from_row_slice(&[2.0]);
    let first = f.step(&DVector::from_row_slice(&[1.5]), &u);
    let predicted = f.predict(&u);
    let want = plant().a() * &first.x_hat + plant().b() * &u;
    assert!((predicted.x_hat - want).norm() < 1e-15);
    assert_eq!(predicted.innovation, DVector::zeros(1));
    assert_eq!(predicted.nis, 0.0);
}

#[test]
fn the_nis_of_an_update_is_the_innovation_weighted_by_s_inverse() {
    let (mut f, d) = filter(FilterMode::SteadyState);
    let u = DVector::from_row_slice(&[0.0]);
    f.step(&DVector::from_row_slice(&[0.0]), &u);
    let out = f.step(&DVector::from_row_slice(&[0.7]), &u);
    let s = plant().c() * &d.p * plant().c().transpose() + &noise().v;
    let want = out.innovation[0] * out.innovation[0] / s[(0, 0)];
    assert!(
        (out.nis - want).abs() <= 1e-14 * want,
        "{} vs {want}",
        out.nis
    );
}

#[test]
fn time_varying_covariance_grows_while_predicting_and_shrinks_at_the_update() {
    let (mut f, _) = filter(FilterMode::TimeVarying);
    let u = DVector::from_row_slice(&[0.0]);
    let y = DVector::from_row_slice(&[0.0]);
    let settled = (0..500).map(|_| f.step(&y, &u)).last().expect("steps");
    let mut trace = settled.p_diag.sum();
    for _ in 0..50 {
        let p = f.predict(&u).p_diag.sum();
        assert!(p > trace, "P grows without measurements: {p} after {trace}");
        trace = p;
    }
    let back = f.step(&y, &u).p_diag.sum();
    assert!(back < trace, "the update shrinks P: {back} after {trace}");
}
