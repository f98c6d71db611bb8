//! The R-50 linear model assembled from a parameter file: continuous A (13×13), B (13×4),
//! C (3×13, outputs u, v, w) in the paper's state order, with named, unit-carrying states.

use crate::params::{ModelParams, StructureName};
use lti::{LtiError, StateSpace, c2d};
use nalgebra::DMatrix;

/// Which equations a model was assembled from.
pub type Structure = StructureName;

/// Number of states.
pub const N_STATES: usize = 13;
/// Number of inputs.
pub const N_INPUTS: usize = 4;
/// Number of measured outputs.
pub const N_OUTPUTS: usize = 3;

/// The paper's control limit, eq. (23): every input within ±30°.
pub const INPUT_LIMIT_RAD: f64 = 30.0 * std::f64::consts::PI / 180.0;

/// State names in the paper's eq. (7) order.
pub const STATE_NAMES: [&str; N_STATES] = [
    "u", "v", "w", "p", "q", "r", "phi", "theta", "a", "b", "c", "d", "r_fb",
];
/// State units, same order.
pub const STATE_UNITS: [&str; N_STATES] = [
    "ft/s", "ft/s", "ft/s", "rad/s", "rad/s", "rad/s", "rad", "rad", "rad", "rad", "rad", "rad",
    "rad/s",
];
/// Input names: lateral and longitudinal cyclic, pedal, collective (all rad).
pub const INPUT_NAMES: [&str; N_INPUTS] = ["lat", "lon", "ped", "col"];
/// Output names: body velocities (ft/s).
pub const OUTPUT_NAMES: [&str; N_OUTPUTS] = ["u", "v", "w"];

/// State indices, named.
#[allow(missing_docs)]
pub mod ix {
    pub const U: usize = 0;
    pub const V: usize = 1;
    pub const W: usize = 2;
    pub const P: usize = 3;
    pub const Q: usize = 4;
    pub const R: usize = 5;
    pub const PHI: usize = 6;
    pub const THETA: usize = 7;
    pub const A: usize = 8;
    pub const B: usize = 9;
    pub const C: usize = 10;
    pub const D: usize = 11;
    pub const R_FB: usize = 12;
    pub const LAT: usize = 0;
    pub const LON: usize = 1;
    pub const PED: usize = 2;
    pub const COL: usize = 3;
}

/// The assembled linear model.
#[derive(Debug, Clone)]
pub struct R50Model {
    /// Model name from the file.
    pub name: String,
    /// Provenance sentence from the file.
    pub source: String,
    /// Structure the equations follow.
    pub structure: Structure,
    /// Trim body velocity `[u0, v0, w0]`, ft/s.
    pub trim_ftps: [f64; 3],
    /// `ẋ = Ax + Bu`, `y = Cx` (D = 0).
    pub continuous: StateSpace,
}

impl R50Model {
    /// Assembles A, B, C from the parameters, in the τ-form of docs/model.md: the rotor
    /// equations `τf·a' = …` are divided by τf (and τs) so that A and B hold plain rates.
    /// Over 80 lines on purpose: one line per stability derivative, row by row as the
    /// equations of docs/model.md read, so each entry can be checked against its equation.
    ///
    /// # Errors
    /// Only if the parameters were not validated (non-finite values give [`LtiError::NonFinite`]).
    pub fn from_params(p: &ModelParams) -> Result<Self, LtiError> {
        use ix::*;
        let v = |s: &toml::Spanned<f64>| *s.get_ref();
        let g = v(&p.gravity_ftps2);
        let (u0, v0, w0) = (v(&p.trim.u0_ftps), v(&p.trim.v0_ftps), v(&p.trim.w0_ftps));
        let f = &p.fuselage;
        let ro = &p.rotor;
        let sb = &p.stabilizer_bar;
        let (tf, ts) = (v(&ro.tau_f_s), v(&sb.tau_s_s));
        let mut a = DMatrix::<f64>::zeros(N_STATES, N_STATES);
        let mut b = DMatrix::<f64>::zeros(N_STATES, N_INPUTS);

        // Translational dynamics with the trim coupling of u' = rv − qw + …, linearized about
        // (u0, v0, w0) with zero trim rates.
        a[(U, U)] = v(&f.xu);
        a[(U, THETA)] = -g;
        a[(U, A)] = v(&f.xa);
        a[(U, R)] += v0;
        a[(U, Q)] += -w0;
        a[(V, V)] = v(&f.yv);
        a[(V, PHI)] = g;
        a[(V, B)] = v(&f.yb);
        a[(V, P)] += w0;
        a[(V, R)] += -u0;
        a[(W, W)] = v(&p.heave.zw);
        a[(W, Q)] += u0;
        a[(W, P)] += -v0;
        b[(W, COL)] = v(&p.heave.zcol);
        // Rotational dynamics.
        a[(P, U)] = v(&f.lu);
        a[(P, V)] = v(&f.lv);
        a[(P, B)] = v(&f.lb);
        a[(Q, U)] = v(&f.mu);
        a[(Q, V)] = v(&f.mv);
        a[(Q, A)] = v(&f.ma);
        a[(R, R)] = v(&p.yaw.nr);
        a[(R, R_FB)] = v(&p.yaw.nrfb);
        b[(R, PED)] = v(&p.yaw.nped);
        a[(PHI, P)] = 1.0;
        a[(THETA, Q)] = 1.0;
        // Main-rotor flapping, τf a' = −a − τf q + Ab b + Ac c + Alat δlat + Alon δlon (and b).
        a[(A, A)] = -1.0 / tf;
        a[(A, Q)] = -1.0;
        a[(A, B)] = v(&ro.ab) / tf;
        a[(A, C)] = v(&ro.ac) / tf;
        b[(A, LAT)] = v(&ro.alat) / tf;
        b[(A, LON)] = v(&ro.alon) / tf;
        a[(B, B)] = -1.0 / tf;
        a[(B, P)] = -1.0;
        a[(B, A)] = v(&ro.ba) / tf;
        a[(B, D)] = v(&ro.bd) / tf;
        b[(B, LAT)] = v(&ro.blat) / tf;
        b[(B, LON)] = v(&ro.blon) / tf;
        // Stabilizer bar, τs c' = −c − τs q + Clon δlon, τs d' = −d − τs p + Dlat δlat.
        a[(C, C)] = -1.0 / ts;
        a[(C, Q)] = -1.0;
        b[(C, LON)] = v(&sb.clon) / ts;
        a[(D, D)] = -1.0 / ts;
        a[(D, P)] = -1.0;
        b[(D, LAT)] = v(&sb.dlat) / ts;
        // Yaw damper.
        a[(R_FB, R)] = v(&p.yaw.kr);
        a[(R_FB, R_FB)] = v(&p.yaw.krfb);
        // Hover-only coupling.
        if let Some(h) = &p.hover_coupling {
            a[(W, A)] = v(&h.za);
            a[(W, B)] = v(&h.zb);
            a[(W, R)] += v(&h.zr);
            a[(R, V)] = v(&h.nv);
            a[(R, P)] = v(&h.np);
            a[(R, W)] = v(&h.nw);
            b[(R, COL)] = v(&h.ncol);
        }
        let mut c = DMatrix::<f64>::zeros(N_OUTPUTS, N_STATES);
        c[(0, U)] = 1.0;
        c[(1, V)] = 1.0;
        c[(2, W)] = 1.0;
        Ok(Self {
            name: p.name.clone(),
            source: p.source.clone(),
            structure: *p.structure.get_ref(),
            trim_ftps: [u0, v0, w0],
            continuous: StateSpace::continuous(a, b, c)?,
        })
    }

    /// The zero-order-hold discrete model `x[k+1] = F x[k] + G u[k]`, `y = H x` at `ts_s`.
    ///
    /// # Errors
    /// [`LtiError::SampleTime`] for a bad sample time.
    pub fn discretize(&self, ts_s: f64) -> Result<StateSpace, LtiError> {
        c2d::zoh(&self.continuous, ts_s)
    }

    /// How the air's velocity `v_air` (body axes: u, v, w) enters the continuous model,
    /// `B_g = −A E` (13×3, E the columns of u, v, w): the aerodynamic forces and moments act on
    /// the air-relative velocity `x − E·v_air` (docs/model.md, "Gusts"). In this model's
    /// structure the columns u, v, w of A hold only stability derivatives (Xu, Yv, Zw, Lu, Lv,
    /// Mu, Mv and, in the hover coupling, Nv, Nw): gravity and the trim coupling sit in the
    /// columns of φ, θ, p, q, r, so no kinematic term is fed by the gust.
    pub fn gust_input(&self) -> DMatrix<f64> {
        -self.continuous.a().columns(ix::U, N_OUTPUTS).into_owned()
    }

    /// `G_g`, the zero-order-hold discretization at `ts_s` of [`R50Model::gust_input`] (the air
    /// held over the sample, as the input is): `x[k+1] = F x[k] + G u[k] + G_g v_air[k]`.
    /// Computed on its own, so `F` and `G` stay exactly those of [`R50Model::discretize`].
    ///
    /// # Errors
    /// [`LtiError::SampleTime`] for a bad sample time.
    pub fn discretize_gust_input(&self, ts_s: f64) -> Result<DMatrix<f64>, LtiError> {
        let c = &self.continuous;
        let gusts = StateSpace::continuous(c.a().clone(), self.gust_input(), c.c().clone())?;
        Ok(c2d::zoh_blocks(&gusts, ts_s)?.1)
    }
}
