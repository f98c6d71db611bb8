//! Kalman filter design (steady state, from the dual DARE) and the filter itself.
//!
//! Model: `x[k+1] = F x[k] + G u[k] + Γ w[k]`, `y[k] = H x[k] + v[k]`, `w ~ N(0, W)`,
//! `v ~ N(0, V)`, white and independent.
//!
//! Gains, named as in Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, §9.4:
//! - `P`: the steady **prior** covariance, `P = FPFᵀ − FPHᵀ(HPHᵀ + V)⁻¹HPFᵀ + ΓWΓᵀ` (the paper's
//!   eq. in section 3.2), from the DARE of the dual pair `(Fᵀ, Hᵀ)`;
//! - `M = PHᵀ(HPHᵀ + V)⁻¹`: the **filter** (measurement-update) gain,
//!   `x̂[k|k] = x̂[k|k−1] + M (y[k] − H x̂[k|k−1])` — MATLAB `kalman`'s `M`;
//! - `L = F M`: the **predictor** gain, `x̂[k+1|k] = F x̂[k|k−1] + G u[k] + L (y[k] − H x̂[k|k−1])`
//!   — MATLAB `kalman`'s `L`, and what python-control's `dlqe` returns.

use lti::{LtiError, StateSpace, check};
use nalgebra::{DMatrix, DVector};

/// Noise model of the filter design.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseModel {
    /// How process noise enters the state, n×q (Γ = G for noise at the inputs, or I).
    pub gamma: DMatrix<f64>,
    /// Process-noise covariance W, q×q.
    pub w: DMatrix<f64>,
    /// Measurement-noise covariance V, p×p (must be positive definite).
    pub v: DMatrix<f64>,
}

/// The steady-state design.
#[derive(Debug, Clone)]
pub struct KalmanDesign {
    /// Steady prior covariance P (n×n).
    pub p: DMatrix<f64>,
    /// Steady posterior covariance `(I − MH) P` (n×n).
    pub p_post: DMatrix<f64>,
    /// Filter gain M (n×p).
    pub m: DMatrix<f64>,
    /// Predictor gain L = F M (n×p).
    pub l: DMatrix<f64>,
}

/// Designs the steady-state filter.
///
/// # Errors
/// [`LtiError::Domain`] for a continuous plant, [`LtiError::Shape`] for noise matrices that do
/// not fit, and the DARE's errors (e.g. `(F, H)` not detectable).
pub fn design(plant: &StateSpace, noise: &NoiseModel) -> Result<KalmanDesign, LtiError> {
    plant.ts_s().ok_or(LtiError::Domain {
        operation: "Kalman design",
        expected: "discrete",
    })?;
    let (n, p) = (plant.n_states(), plant.n_outputs());
    let q = noise.gamma.ncols();
    check::shape("Γ", &noise.gamma, n, q, "states × process-noise channels")?;
    check::shape("W", &noise.w, q, q, "process-noise channels, square")?;
    check::shape("V", &noise.v, p, p, "outputs, square")?;
    let (f, h) = (plant.a(), plant.c());
    let qn = &noise.gamma * &noise.w * noise.gamma.transpose();
    let sol = lti::dare::dare(&f.transpose(), &h.transpose(), &qn, &noise.v, None)?;
    let p_prior = sol.x;
    let s = h * &p_prior * h.transpose() + &noise.v;
    let s_inv = s
        .try_inverse()
        .ok_or(LtiError::Singular { name: "HPHᵀ + V" })?;
    let m = &p_prior * h.transpose() * s_inv;
    let l = f * &m;
    let p_post = (DMatrix::identity(n, n) - &m * h) * &p_prior;
    Ok(KalmanDesign {
        p: p_prior,
        p_post,
        m,
        l,
    })
}

/// S⁻¹ = (H P Hᵀ + V)⁻¹, the innovation covariance's inverse (zero if it is singular, which a
/// positive definite V rules out).
fn innovation_inverse(h: &DMatrix<f64>, p: &DMatrix<f64>, v: &DMatrix<f64>) -> DMatrix<f64> {
    let s = h * p * h.transpose() + v;
    let n = s.nrows();
    s.try_inverse().unwrap_or_else(|| DMatrix::zeros(n, n))
}

/// How the filter computes its gain each step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FilterMode {
    /// The constant steady-state gain M.
    SteadyState,
    /// The time-varying gain from the covariance recursion (Joseph form), started at the
    /// steady prior P.
    TimeVarying,
}

/// One filter update's output.
#[derive(Debug, Clone, PartialEq)]
pub struct FilterOutput {
    /// Posterior estimate x̂[k|k].
    pub x_hat: DVector<f64>,
    /// Diagonal of the posterior covariance.
    pub p_diag: DVector<f64>,
    /// Innovation y\[k\] − H x̂[k|k−1] (zero for a prediction without measurement).
    pub innovation: DVector<f64>,
    /// Normalized innovation squared νᵀ S⁻¹ ν, S = H P[k|k−1] Hᵀ + V (0 for a prediction).
    pub nis: f64,
}

/// The running filter.
#[derive(Debug, Clone)]
pub struct KalmanFilter {
    f: DMatrix<f64>,
    g: DMatrix<f64>,
    h: DMatrix<f64>,
    qn: DMatrix<f64>,
    v: DMatrix<f64>,
    m: DMatrix<f64>,
    mode: FilterMode,
    x_post: DVector<f64>,
    p_prior: DMatrix<f64>,
    p_post: DMatrix<f64>,
    /// S⁻¹ of the current prior (constant in steady state).
    s_inv: DMatrix<f64>,
    started: bool,
    /// Reused between steps so that a steady-state step allocates only its output (each
    /// product by `mul_to`, which is what `*` does: the bits of the plain expressions).
    scratch: Scratch,
}

/// Buffers of one step's products.
#[derive(Debug, Clone)]
struct Scratch {
    /// x̂[k|k−1] (n).
    x_prior: DVector<f64>,
    /// A product with n entries.
    state: DVector<f64>,
    /// A product with p entries.
    output: DVector<f64>,
}

impl KalmanFilter {
    /// A filter for `plant` with the given design, started at x̂[0|−1] = 0.
    pub fn new(
        plant: &StateSpace,
        noise: &NoiseModel,
        design: &KalmanDesign,
        mode: FilterMode,
    ) -> Self {
        Self {
            f: plant.a().clone(),
            g: plant.b().clone(),
            h: plant.c().clone(),
            qn: &noise.gamma * &noise.w * noise.gamma.transpose(),
            v: noise.v.clone(),
            m: design.m.clone(),
            mode,
            x_post: DVector::zeros(plant.n_states()),
            p_prior: design.p.clone(),
            p_post: design.p_post.clone(),
            s_inv: innovation_inverse(plant.c(), &design.p, &noise.v),
            started: false,
            scratch: Scratch {
                x_prior: DVector::zeros(plant.n_states()),
                state: DVector::zeros(plant.n_states()),
                output: DVector::zeros(plant.n_outputs()),
            },
        }
    }

    /// The update for tick k: predict with the command of tick k−1 (`u_prev_rad`; ignored at the
    /// first call, where the prior is x̂[0|−1] = 0), then correct with `y[k]`.
    pub fn step(&mut self, y: &DVector<f64>, u_prev_rad: &DVector<f64>) -> FilterOutput {
        self.predict_prior(u_prev_rad);
        if self.mode == FilterMode::TimeVarying {
            let s = &self.h * &self.p_prior * self.h.transpose() + &self.v;
            // V is positive definite, so S is; keep the previous gain if round-off says otherwise.
            if let Some(chol) = s.clone().cholesky() {
                self.m = (chol.solve(&(&self.h * &self.p_prior))).transpose();
                self.s_inv = chol.inverse();
            }
            let n = self.x_post.len();
            let i_mh = DMatrix::identity(n, n) - &self.m * &self.h;
            self.p_post =
                &i_mh * &self.p_prior * i_mh.transpose() + &self.m * &self.v * self.m.transpose();
        }
        let sc = &mut self.scratch;
        // ν = y − H x̂⁻; x̂ = x̂⁻ + M ν; NIS = νᵀ S⁻¹ ν.
        self.h.mul_to(&sc.x_prior, &mut sc.output);
        let innovation = y - &sc.output;
        self.m.mul_to(&innovation, &mut sc.state);
        self.x_post.copy_from(&sc.x_prior);
        self.x_post += &sc.state;
        self.s_inv.mul_to(&innovation, &mut sc.output);
        let nis = innovation.dot(&sc.output);
        FilterOutput {
            x_hat: self.x_post.clone(),
            p_diag: self.p_post.diagonal(),
            innovation,
            nis,
        }
    }

    /// The estimate for tick k when its measurement was dropped: the prediction with the
    /// command of tick k−1, no correction (x̂[k|k] = x̂[k|k−1]; P[k|k] = P[k|k−1] in the
    /// time-varying mode, which then grows while the dropout lasts).
    pub fn predict(&mut self, u_prev_rad: &DVector<f64>) -> FilterOutput {
        self.predict_prior(u_prev_rad);
        if self.mode == FilterMode::TimeVarying {
            self.p_post = self.p_prior.clone();
        }
        self.x_post.copy_from(&self.scratch.x_prior);
        FilterOutput {
            x_hat: self.x_post.clone(),
            p_diag: self.p_post.diagonal(),
            innovation: DVector::zeros(self.h.nrows()),
            nis: 0.0,
        }
    }

    /// x̂[k|k−1] into the scratch (and, time-varying, P[k|k−1]) from the last posterior and
    /// `u_prev_rad`.
    fn predict_prior(&mut self, u_prev_rad: &DVector<f64>) {
        let sc = &mut self.scratch;
        if self.started {
            self.f.mul_to(&self.x_post, &mut sc.x_prior);
            self.g.mul_to(u_prev_rad, &mut sc.state);
            sc.x_prior += &sc.state;
        } else {
            sc.x_prior.fill(0.0);
        }
        if self.started && self.mode == FilterMode::TimeVarying {
            self.p_prior = &self.f * &self.p_post * self.f.transpose() + &self.qn;
        }
        self.started = true;
    }

    /// Sets the estimate (used when a restarted estimator picks up a running loop).
    pub fn reset_to(&mut self, x_hat: DVector<f64>) {
        self.x_post = x_hat;
        self.started = true;
    }
}

#[cfg(test)]
mod tests;
