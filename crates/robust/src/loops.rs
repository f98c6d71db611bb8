//! Each design's discrete loop as `lti::margins` takes it: the plant P and the controller K
//! with `y = P u`, `u = K y` (K carries its own sign), built from the design's runtime form as
//! the in-process loop runs it (`supervisor::inproc`): the measurement of tick k, the command
//! of tick k from it, the Kalman filter pairing measurement k with command k−1.
//!
//! * LQI (`Feedback::TrueState`): P = (F, G, I₁₃, 0), the controller measures every state;
//!   K = (A_c, B_c,m, C_c, D_c,m), the columns of e after the reference (r = 0).
//! * LQGI (`Feedback::Estimate`): P = (F, G, H), and K is the Kalman filter and the form in
//!   one system from y to u, states `[x̂⁻; x_c]` (x̂⁻ = x̂[k|k−1]):
//!   `x̂ = (I − MH) x̂⁻ + M y`, `u = C_c x_c + D_c,m x̂`, `x̂⁻⁺ = F_n x̂ + G_n u`,
//!   `x_c⁺ = A_c x_c + B_c,m x̂`: the command is fed back inside K into the filter's prediction,
//!   so broken at the plant input the filter's copy of u is not perturbed. F_n, G_n, H, M are
//!   the nominal ones (the filter's), whatever plant P is.
//! * H2, H∞, mixed (`Feedback::Outputs`): P = (F, G, H), K = (A_c, B_c,m, C_c, D_c,m).
//!
//! The analysis is linear: the ±30° saturation and the anti-windup hold are not in it (the
//! margins are those of the loop while no input saturates), nor the time-varying gain of
//! `estimator.mode = "time_varying"` (the steady-state M is used).

use controller::{Feedback, Kind, RuntimeForm};
use lti::{Domain, LtiError, StateSpace};
use nalgebra::DMatrix;
use scenario::Setup;

/// Length of the reference at the front of e: the three body velocities.
const N_REFERENCE: usize = 3;

/// The outputs of P that are u, v, w (the sensed velocities), whatever P measures.
pub const VELOCITY_CHANNELS: [usize; 3] = [0, 1, 2];

/// One design's loop.
#[derive(Debug, Clone)]
pub struct DesignLoop {
    /// Which design.
    pub kind: Kind,
    /// The plant as the controller sees it: outputs x (LQI) or y = (u, v, w).
    pub plant: StateSpace,
    /// The controller, from P's outputs to P's inputs.
    pub controller: StateSpace,
    /// The plant outputs whose loops are analysed at the output side: u, v, w (the first
    /// three outputs, of x or of y).
    pub output_channels: Vec<usize>,
}

/// The loop of `kind`'s design on `setup`'s nominal plant.
///
/// # Errors
/// As [`design_loop_on`].
pub fn design_loop(setup: &Setup, kind: Kind, form: &RuntimeForm) -> Result<DesignLoop, LtiError> {
    design_loop_on(setup, kind, form, &setup.plant)
}

/// The loop of `kind`'s design (its runtime `form` and `setup`'s nominal Kalman filter) closed
/// around `plant` (F, G, H at the form's Ts: the nominal plant, or a perturbed one).
///
/// # Errors
/// [`LtiError::Shape`] if the form does not fit the plant.
pub fn design_loop_on(
    setup: &Setup,
    kind: Kind,
    form: &RuntimeForm,
    plant: &StateSpace,
) -> Result<DesignLoop, LtiError> {
    let domain = Domain::Discrete { ts_s: form.ts_s };
    let n_e = form.n_e();
    let bm = form.bc.columns(N_REFERENCE, n_e - N_REFERENCE).into_owned();
    let dm = form.dc.columns(N_REFERENCE, n_e - N_REFERENCE).into_owned();
    let (p, k) = match form.measurement {
        Feedback::TrueState => {
            let n = plant.n_states();
            let p = StateSpace::new(
                plant.a().clone(),
                plant.b().clone(),
                DMatrix::identity(n, n),
                DMatrix::zeros(n, plant.n_inputs()),
                domain,
            )?;
            (
                p,
                StateSpace::new(form.ac.clone(), bm, form.cc.clone(), dm, domain)?,
            )
        }
        Feedback::Outputs => (
            plant.clone(),
            StateSpace::new(form.ac.clone(), bm, form.cc.clone(), dm, domain)?,
        ),
        Feedback::Estimate => (plant.clone(), estimate_feedback(setup, form, &bm, &dm)?),
    };
    Ok(DesignLoop {
        kind,
        plant: p,
        controller: k,
        output_channels: VELOCITY_CHANNELS.to_vec(),
    })
}

/// The Kalman filter (nominal F, G, H, M of `setup`) and the form's law on x̂ as one system
/// from y to u; states `[x̂⁻; x_c]`.
fn estimate_feedback(
    setup: &Setup,
    form: &RuntimeForm,
    bm: &DMatrix<f64>,
    dm: &DMatrix<f64>,
) -> Result<StateSpace, LtiError> {
    let (f, g, h) = (setup.plant.a(), setup.plant.b(), setup.plant.c());
    let m = &setup.kalman.m;
    let n = f.nrows();
    let nc = form.n_states();
    let e = DMatrix::<f64>::identity(n, n) - m * h;
    let mut a = DMatrix::zeros(n + nc, n + nc);
    a.view_mut((0, 0), (n, n))
        .copy_from(&(f * &e + g * dm * &e));
    a.view_mut((0, n), (n, nc)).copy_from(&(g * &form.cc));
    a.view_mut((n, 0), (nc, n)).copy_from(&(bm * &e));
    a.view_mut((n, n), (nc, nc)).copy_from(&form.ac);
    let mut b = DMatrix::zeros(n + nc, m.ncols());
    b.view_mut((0, 0), (n, m.ncols()))
        .copy_from(&(f * m + g * dm * m));
    b.view_mut((n, 0), (nc, m.ncols())).copy_from(&(bm * m));
    let mut c = DMatrix::zeros(form.n_inputs(), n + nc);
    c.view_mut((0, 0), (form.n_inputs(), n))
        .copy_from(&(dm * &e));
    c.view_mut((0, n), (form.n_inputs(), nc))
        .copy_from(&form.cc);
    StateSpace::new(a, b, c, dm * m, Domain::Discrete { ts_s: form.ts_s })
}
