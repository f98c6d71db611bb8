//! The discrete algebraic Riccati equation (LQR / Kalman filter design) by the
//! structure-preserving doubling algorithm with Newton–Hewer refinement.

use crate::{LtiError, Result, check, dense, lyap};
use nalgebra::{Complex, DMatrix};

const EQUATION: &str = "DARE";
/// Iteration cap of the doubling algorithm (it converges quadratically: ~10–30 steps).
const SDA_MAX_ITER: usize = 100;
/// Newton–Hewer refinement steps after the doubling algorithm.
const NEWTON_STEPS: usize = 2;

/// The stabilizing solution of a DARE and what was checked about it.
#[derive(Debug, Clone, PartialEq)]
pub struct DareSolution {
    /// X = Xᵀ (n×n), the stabilizing solution.
    pub x: DMatrix<f64>,
    /// K = (BᵀXB + R)⁻¹(BᵀXA + Sᵀ) (m×n); `u = −Kx` is the optimal state feedback.
    pub k: DMatrix<f64>,
    /// Eigenvalues of A − BK.
    pub closed_loop_eigenvalues: Vec<Complex<f64>>,
    /// Spectral radius of A − BK (< 1).
    pub spectral_radius: f64,
    /// Relative residual `‖res‖_F / ((‖A‖_F² + 1)‖X‖_F + ‖AᵀXB + S‖_F‖K‖_F + ‖Q‖_F)`
    /// (normwise, as for backward-stable Riccati solvers; Higham, "Accuracy and Stability of
    /// Numerical Algorithms", §16; SLICOT SB02RD).
    pub residual_rel: f64,
    /// Doubling iterations used.
    pub iterations: usize,
}

/// Solves `AᵀXA − X − (AᵀXB + S)(BᵀXB + R)⁻¹(BᵀXA + Sᵀ) + Q = 0` for the stabilizing X.
///
/// * Shapes: A n×n, B n×m, Q n×n symmetric, R m×m symmetric positive definite, S n×m
///   (`None` means 0). The usual assumptions: (A, B) stabilizable, `[Q S; Sᵀ R] ⪰ 0`, and no
///   unobservable mode of (A − BR⁻¹Sᵀ, Q − SR⁻¹Sᵀ) on the unit circle.
/// * Returns X and `K = (BᵀXB + R)⁻¹(BᵀXA + Sᵀ)`, so that A − BK is Schur stable.
/// * Kalman filter (dual form): the steady-state prediction covariance of
///   `x⁺ = Ax + w, y = Cx + v` with `E[wwᵀ] = W, E[vvᵀ] = V` is `dare(Aᵀ, Cᵀ, W, V, None).x`,
///   and the predictor gain is `kᵀ`.
/// * Algorithm: the cross term is eliminated (A ← A − BR⁻¹Sᵀ, Q ← Q − SR⁻¹Sᵀ), then the
///   structure-preserving doubling algorithm of Chu, Fan & Lin, "A structure-preserving doubling
///   algorithm for discrete-time algebraic Riccati equations", Linear Algebra Appl. 396 (2005)
///   (A₀ = A, G₀ = BR⁻¹Bᵀ, H₀ = Q; Aₖ₊₁ = Aₖ(I + GₖHₖ)⁻¹Aₖ, Gₖ₊₁ = Gₖ + Aₖ(I + GₖHₖ)⁻¹GₖAₖᵀ,
///   Hₖ₊₁ = Hₖ + AₖᵀHₖ(I + GₖHₖ)⁻¹Aₖ → X quadratically; A need not be invertible), then up to
///   two Newton–Hewer steps (Hewer, IEEE TAC 16 (1971)) in correction form: one discrete
///   Lyapunov equation `(A − BK)ᵀΔ(A − BK) − Δ + res(X) = 0` each, kept only if it lowers the
///   residual.
/// * Self-checks: relative residual ≤ 1e-9·n and spectral radius of A − BK below 1; X is
///   symmetric by construction (every doubling iterate is symmetrized).
///
/// # Errors
/// [`LtiError::Shape`], [`LtiError::NonFinite`], [`LtiError::Argument`] (Q or R not symmetric),
/// [`LtiError::NoSolution`] (R not positive definite; the doubling diverged, i.e. an unstable
/// mode is not stabilizable or the symplectic pencil has eigenvalues on the unit circle; the
/// limit does not stabilize), [`LtiError::NoConvergence`], [`LtiError::CheckFailed`].
///
/// ```
/// use nalgebra::DMatrix;
/// // Double integrator sampled at 1 s: A = [1 1; 0 1], B = [0.5; 1].
/// let a = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 1.0]);
/// let b = DMatrix::from_row_slice(2, 1, &[0.5, 1.0]);
/// let sol = lti::dare::dare(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1), None)?;
/// assert!(sol.spectral_radius < 1.0 && sol.residual_rel < 1e-12);
/// # Ok::<(), lti::LtiError>(())
/// ```
pub fn dare(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<DareSolution> {
    let n = check::square("A", a)?;
    let m = b.ncols();
    check::shape("B", b, n, m, "states × inputs")?;
    check::finite("A", a)?;
    check::finite("B", b)?;
    let q = dense::symmetric_input("Q", q, n, "states × states, symmetric")?;
    let r = dense::symmetric_input("R", r, m, "inputs × inputs, symmetric positive definite")?;
    let s = match s {
        Some(s) => {
            check::shape("S", s, n, m, "states × inputs")?;
            check::finite("S", s)?;
            s.clone()
        }
        None => DMatrix::zeros(n, m),
    };

    // Eliminate the cross term: Ã = A − BR⁻¹Sᵀ, Q̃ = Q − SR⁻¹Sᵀ, G = BR⁻¹Bᵀ.
    let rinv_st = dense::spd_solve(EQUATION, "R", &r, &s.transpose())?;
    let rinv_bt = dense::spd_solve(EQUATION, "R", &r, &b.transpose())?;
    let a_t = a - b * &rinv_st;
    let q_t = dense::symmetrize(&(&q - &s * &rinv_st));
    let g = dense::symmetrize(&(b * &rinv_bt));

    let (mut x, iterations) = doubling(&a_t, &g, &q_t)?;

    // Newton–Hewer refinement in correction form.
    let mut eval = Evaluation::new(a, b, &q, &r, &s, &x)?;
    for _ in 0..NEWTON_STEPS {
        if eval.residual_rel <= f64::EPSILON {
            break;
        }
        let ac = a - b * &eval.k;
        let Ok((delta, _)) = lyap::solve_discrete(&ac.transpose(), &eval.res) else {
            break;
        };
        let x_new = dense::symmetrize(&(&x + delta));
        let Ok(eval_new) = Evaluation::new(a, b, &q, &r, &s, &x_new) else {
            break;
        };
        if eval_new.residual_rel < eval.residual_rel {
            x = x_new;
            eval = eval_new;
        } else {
            break;
        }
    }

    dense::check_residual(EQUATION, eval.residual_rel, n)?;
    let ac = a - b * &eval.k;
    let closed_loop_eigenvalues = dense::eigenvalues("real Schur decomposition of A − BK", &ac)?;
    let spectral_radius = dense::spectral_radius(&closed_loop_eigenvalues);
    if spectral_radius.is_nan() || spectral_radius >= 1.0 {
        return Err(LtiError::NoSolution {
            equation: EQUATION,
            reason: format!(
                "no stabilizing solution: A − BK has spectral radius {spectral_radius} ≥ 1 \
                 (an unstable or unit-circle mode is not stabilizable, or not detectable from Q)"
            ),
        });
    }
    Ok(DareSolution {
        x,
        k: eval.k,
        closed_loop_eigenvalues,
        spectral_radius,
        residual_rel: eval.residual_rel,
        iterations,
    })
}

/// The doubling iteration; returns the limit of Hₖ and the iteration count.
fn doubling(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<(DMatrix<f64>, usize)> {
    let n = a.nrows();
    let mut ak = a.clone();
    let mut gk = g.clone();
    let mut hk = q.clone();
    let eye = DMatrix::<f64>::identity(n, n);
    let diverged = |why: &str| LtiError::NoSolution {
        equation: EQUATION,
        reason: format!(
            "no stabilizing solution found: the doubling algorithm broke down ({why}); an unstable \
             mode is not stabilizable, the symplectic pencil has eigenvalues on the unit circle, \
             or the problem is too ill-conditioned for double precision"
        ),
    };
    for it in 1..=SDA_MAX_ITER {
        let w = &eye + &gk * &hk;
        let mut rhs = DMatrix::<f64>::zeros(n, 2 * n);
        rhs.columns_mut(0, n).copy_from(&ak);
        rhs.columns_mut(n, n).copy_from(&gk);
        let sol = dense::solve("I + GₖHₖ", &w, &rhs)
            .map_err(|_| diverged("I + GₖHₖ singular to working precision"))?;
        let w_a = sol.columns(0, n);
        let w_g = sol.columns(n, n);
        let h_next = dense::symmetrize(&(&hk + ak.transpose() * (&hk * w_a)));
        let g_next = dense::symmetrize(&(&gk + &ak * (w_g * ak.transpose())));
        let a_next = &ak * w_a;
        if check::finite("H", &h_next).is_err() || check::finite("A", &a_next).is_err() {
            return Err(diverged("non-finite iterate"));
        }
        let change = dense::fro(&(&h_next - &hk));
        let size = dense::fro(&h_next);
        if size > 1e150 {
            return Err(diverged("‖Hₖ‖ unbounded"));
        }
        hk = h_next;
        gk = g_next;
        ak = a_next;
        if change <= 1e-14 * size || size == 0.0 {
            return Ok((hk, it));
        }
    }
    Err(LtiError::NoConvergence {
        algorithm: "DARE structure-preserving doubling",
        iterations: SDA_MAX_ITER,
    })
}

/// Gain, residual and relative residual of the DARE at a candidate X (original data).
struct Evaluation {
    k: DMatrix<f64>,
    res: DMatrix<f64>,
    residual_rel: f64,
}

impl Evaluation {
    fn new(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
        s: &DMatrix<f64>,
        x: &DMatrix<f64>,
    ) -> Result<Self> {
        let xb = x * b;
        let rr = dense::symmetrize(&(r + b.transpose() * &xb));
        let cross = a.transpose() * &xb + s; // AᵀXB + S
        let k = dense::spd_solve(EQUATION, "BᵀXB + R", &rr, &cross.transpose())?;
        let axa = a.transpose() * x * a;
        let ck = &cross * &k;
        let res = dense::symmetrize(&(&axa - x - &ck + q));
        let nx = dense::fro(x);
        let denom = (dense::fro(a).powi(2) + 1.0) * nx
            + dense::fro(&cross) * dense::fro(&k)
            + dense::fro(q);
        let residual_rel = if denom > 0.0 {
            dense::fro(&res) / denom
        } else {
            0.0
        };
        Ok(Self {
            k,
            res,
            residual_rel,
        })
    }
}
