//! The continuous algebraic Riccati equation `AᵀX + XA − XGX + Q = 0` (G possibly indefinite,
//! as in H∞ synthesis) by the Hamiltonian matrix sign function with Newton refinement, and the
//! LQR form built on it.

use crate::{LtiError, Result, check, dense, lyap};
use nalgebra::{Complex, DMatrix};

const EQUATION: &str = "CARE";
/// Iteration cap of the sign-function Newton iteration (typically 8–20 iterations).
const SIGN_MAX_ITER: usize = 100;
/// Newton refinement steps after the sign function.
const NEWTON_STEPS: usize = 2;
/// Largest relative asymmetry of the X read off the sign function before symmetrization.
const SYMMETRY_TOL: f64 = 1e-4;

/// The stabilizing solution of a CARE and what was checked about it.
#[derive(Debug, Clone, PartialEq)]
pub struct CareSolution {
    /// X = Xᵀ (n×n), the stabilizing solution: A − GX is Hurwitz.
    pub x: DMatrix<f64>,
    /// The LQR gain `K = R⁻¹(BᵀX + Sᵀ)` (m×n) from [`care`]; `None` from [`care_indefinite`].
    pub k: Option<DMatrix<f64>>,
    /// Eigenvalues of A − GX (= A − BK for [`care`]).
    pub closed_loop_eigenvalues: Vec<Complex<f64>>,
    /// Largest real part of the closed-loop eigenvalues (< 0).
    pub max_real_part: f64,
    /// Relative residual `‖AᵀX + XA − XGX + Q‖_F / (2‖A‖_F‖X‖_F + ‖G‖_F‖X‖_F² + ‖Q‖_F)`
    /// (normwise, as for backward-stable Riccati solvers; Higham, "Accuracy and Stability of
    /// Numerical Algorithms", §16; SLICOT SB02RD).
    pub residual_rel: f64,
    /// Sign-function iterations used.
    pub iterations: usize,
}

/// Solves `AᵀX + XA − (XB + S)R⁻¹(BᵀX + Sᵀ) + Q = 0` (continuous LQR) for the stabilizing X.
///
/// * Shapes: A n×n, B n×m, Q n×n symmetric, R m×m symmetric positive definite, S n×m
///   (`None` means 0). Assumptions: (A, B) stabilizable, no unobservable mode of
///   (A − BR⁻¹Sᵀ, Q − SR⁻¹Sᵀ) on the imaginary axis.
/// * Returns X and `K = R⁻¹(BᵀX + Sᵀ)` in [`CareSolution::k`]; `u = −Kx`, A − BK Hurwitz.
///   Kalman–Bucy filter (dual): `care(Aᵀ, Cᵀ, W, V, None)`, filter gain `kᵀ`.
/// * Algorithm: eliminate the cross term (A ← A − BR⁻¹Sᵀ, Q ← Q − SR⁻¹Sᵀ) and call
///   [`care_indefinite`] with G = BR⁻¹Bᵀ ⪰ 0, where the Newton refinement is Kleinman's
///   (Kleinman, IEEE TAC 13 (1968)).
///
/// # Errors
/// As [`care_indefinite`], plus `NoSolution` if R is not positive definite.
///
/// ```
/// use nalgebra::DMatrix;
/// // Double integrator, Q = I, R = 1: X = [√3 1; 1 √3].
/// let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
/// let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
/// let sol = lti::care::care(&a, &b, &DMatrix::identity(2, 2), &DMatrix::identity(1, 1), None)?;
/// assert!((sol.x[(0, 0)] - 3f64.sqrt()).abs() < 1e-12 && sol.max_real_part < 0.0);
/// # Ok::<(), lti::LtiError>(())
/// ```
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<CareSolution> {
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
    let rinv_st = dense::spd_solve(EQUATION, "R", &r, &s.transpose())?;
    let rinv_bt = dense::spd_solve(EQUATION, "R", &r, &b.transpose())?;
    let a_t = a - b * &rinv_st;
    let q_t = dense::symmetrize(&(&q - &s * &rinv_st));
    let g = dense::symmetrize(&(b * &rinv_bt));
    let mut sol = solve(&a_t, &g, &q_t)?;
    // K = R⁻¹(BᵀX + Sᵀ) = R⁻¹Bᵀ X + R⁻¹Sᵀ.
    sol.k = Some(&rinv_bt * &sol.x + rinv_st);
    Ok(sol)
}

/// Solves `AᵀX + XA − XGX + Q = 0` with G = Gᵀ of any inertia for the stabilizing X.
///
/// * Shapes: A, G, Q n×n; G and Q symmetric. H∞ synthesis uses
///   `G = B₂R⁻¹B₂ᵀ − γ⁻²B₁B₁ᵀ` (indefinite); LQR uses `G = BR⁻¹Bᵀ`.
/// * Algorithm: the matrix sign function of the Hamiltonian `H = [A −G; −Q −Aᵀ]` by Newton's
///   iteration `Z ← (Z/c + cZ⁻¹)/2` with determinantal scaling `c = |det Z|^{1/2n}` (Byers,
///   "Solving the algebraic Riccati equation with the matrix sign function", Linear Algebra
///   Appl. 85 (1987); Gardiner & Laub, Int. J. Control 44 (1986)); with `sign(H) = [W₁₁ W₁₂;
///   W₂₁ W₂₂]`, X is the least-squares solution of `[W₁₂; W₂₂ + I] X = −[W₁₁ + I; W₂₁]`
///   (stable invariant subspace). Then up to two Newton steps on the Riccati operator in
///   correction form, `(A − GX)ᵀΔ + Δ(A − GX) + res(X) = 0` (Kleinman's iteration when
///   G ⪰ 0), each kept only if it lowers the residual and A − GX stays stable.
/// * Self-checks: relative residual ≤ 1e-9·n; asymmetry of the sign-function X ≤ 1e-4 (before symmetrization and refinement);
///   A − GX Hurwitz.
///
/// # Errors
/// [`LtiError::Shape`], [`LtiError::NonFinite`], [`LtiError::Argument`] (G or Q not symmetric),
/// [`LtiError::NoSolution`] ("Hamiltonian has eigenvalues on the imaginary axis",
/// "no stabilizing solution: A − GX not stable", "X not symmetric"),
/// [`LtiError::CheckFailed`] (residual).
///
/// ```
/// use nalgebra::DMatrix;
/// // Scalar, G indefinite: 2·(−1)·x − (−3)x² + 1 = 0 → 3x² − 2x + 1 = 0 has no real root…
/// let one = |v: f64| DMatrix::from_element(1, 1, v);
/// assert!(lti::care::care_indefinite(&one(-1.0), &one(-3.0), &one(1.0)).is_err());
/// // …while G = −0.5: 0.5x² − 2x + 1 = 0, stabilizing root x = 2 − √2 (A − GX = −1 + x/2 < 0).
/// let sol = lti::care::care_indefinite(&one(-1.0), &one(-0.5), &one(1.0))?;
/// assert!((sol.x[(0, 0)] - (2.0 - 2f64.sqrt())).abs() < 1e-12);
/// # Ok::<(), lti::LtiError>(())
/// ```
pub fn care_indefinite(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Result<CareSolution> {
    let n = check::square("A", a)?;
    check::finite("A", a)?;
    let g = dense::symmetric_input("G", g, n, "states × states, symmetric")?;
    let q = dense::symmetric_input("Q", q, n, "states × states, symmetric")?;
    solve(a, &g, &q)
}

/// Core solver on checked, symmetric data.
/// On failure, looks at the Hamiltonian's spectrum: eigenvalues on the imaginary axis are the
/// usual cause, and the sign iteration can stagnate on a wrong ±1 split instead of failing.
fn solve(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<CareSolution> {
    solve_sign(a, g, q).map_err(|err| match imaginary_axis_eigenvalue(a, g, q) {
        Some(lambda) => LtiError::NoSolution {
            equation: EQUATION,
            reason: format!("Hamiltonian has eigenvalues on the imaginary axis (λ = {lambda})"),
        },
        None => err,
    })
}

/// An eigenvalue of `H = [A −G; −Q −Aᵀ]` with |Re λ| ≤ 1e-7·‖H_σ‖_F (above the √ε·‖H‖
/// perturbation of a defective imaginary pair under unstructured QR), if any. `H_σ =
/// [A −σG; −Q/σ −Aᵀ]` is H balanced by the similarity diag(I, σI) of [`equilibration`]: the
/// threshold must not scale with a ‖G‖ of 1e20 that the balancing removes (H∞ at tiny γ).
fn imaginary_axis_eigenvalue(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Option<Complex<f64>> {
    let n = a.nrows();
    let sigma = equilibration(a, g, q);
    let mut h = DMatrix::<f64>::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-g * sigma));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q / sigma));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let thr = 1e-7 * h.norm();
    let eigs = dense::eigenvalues("real Schur decomposition of the Hamiltonian", &h).ok()?;
    eigs.into_iter().find(|e| e.re.abs() <= thr)
}

/// The σ of the equilibrated equation `AᵀY + YA − Y(σG)Y + Q/σ = 0` (X = σY): `√(‖Q‖/‖G‖)`
/// when both are nonzero (‖σG‖ = ‖Q/σ‖), else the one nonzero term brought to ‖A‖ (Q = 0
/// arises in H∞ synthesis with G ~ γ⁻² huge), else 1.
fn equilibration(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> f64 {
    let (na, ng, nq) = (dense::fro(a), dense::fro(g), dense::fro(q));
    let na = if na > 0.0 { na } else { 1.0 };
    let sigma = match (ng > 0.0, nq > 0.0) {
        (true, true) => (nq / ng).sqrt(),
        (true, false) => na / ng,
        (false, true) => nq / na,
        (false, false) => 1.0,
    };
    if sigma.is_finite() && sigma > 0.0 {
        sigma
    } else {
        1.0
    }
}

/// The sign-function solver proper.
fn solve_sign(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<CareSolution> {
    let n = a.nrows();
    // Equilibrate: X = σY with AᵀY + YA − Y(σG)Y + Q/σ = 0.
    let sigma = equilibration(a, g, q);
    let (gs, qs) = (g * sigma, q / sigma);
    // J·H = [−Q −Aᵀ; −A G] is symmetric for the Hamiltonian H = [A −G; −Q −Aᵀ].
    let mut jh = DMatrix::<f64>::zeros(2 * n, 2 * n);
    jh.view_mut((0, 0), (n, n)).copy_from(&(-&qs));
    jh.view_mut((0, n), (n, n)).copy_from(&(-a.transpose()));
    jh.view_mut((n, 0), (n, n)).copy_from(&(-a));
    jh.view_mut((n, n), (n, n)).copy_from(&gs);
    let (jw, iterations) = sign_symmetric(&jh)?;
    // sign(H) = J⁻¹·(J sign(H)) = −J·JW = [−JW₂₁ −JW₂₂; JW₁₁ JW₁₂].
    let mut w = DMatrix::<f64>::zeros(2 * n, 2 * n);
    w.view_mut((0, 0), (n, n))
        .copy_from(&(-jw.view((n, 0), (n, n))));
    w.view_mut((0, n), (n, n))
        .copy_from(&(-jw.view((n, n), (n, n))));
    w.view_mut((n, 0), (n, n))
        .copy_from(&jw.view((0, 0), (n, n)));
    w.view_mut((n, n), (n, n))
        .copy_from(&jw.view((0, n), (n, n)));
    // sign(H)² = I and trace sign(H) = 0 (n stable, n unstable eigenvalues) must hold.
    let eye2 = DMatrix::<f64>::identity(2 * n, 2 * n);
    let involution = (&w * &w - &eye2).norm() / w.norm_squared().max(1.0);
    if !(involution <= 1e-8 && w.trace().abs() < 0.5) {
        return Err(LtiError::NoSolution {
            equation: EQUATION,
            reason: format!(
                "Hamiltonian has eigenvalues on the imaginary axis (sign(H)² − I is {involution:e}, \
                 trace sign(H) = {:e})",
                w.trace()
            ),
        });
    }

    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::<f64>::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&w.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(w.view((n, n), (n, n)) + &eye));
    let mut rhs = DMatrix::<f64>::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(w.view((0, 0), (n, n)) + &eye)));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-w.view((n, 0), (n, n))));
    let x =
        dense::least_squares("[W₁₂; W₂₂ + I]", &lhs, &rhs).map_err(|_| LtiError::NoSolution {
            equation: EQUATION,
            reason:
                "no stabilizing solution: the stable invariant subspace of the Hamiltonian is not \
                 a graph [I; X] (Hamiltonian has eigenvalues on the imaginary axis or (A, G) is \
                 not stabilizable)"
                    .into(),
        })?;
    let x = x * sigma;
    let asym = dense::asymmetry(&x);
    if asym.is_nan() || asym > SYMMETRY_TOL {
        return Err(LtiError::NoSolution {
            equation: EQUATION,
            reason: format!("X not symmetric: relative asymmetry {asym:e} > {SYMMETRY_TOL:e}"),
        });
    }
    let mut x = dense::symmetrize(&x);
    let mut eval = Evaluation::new(a, g, q, &x);
    for _ in 0..NEWTON_STEPS {
        if eval.residual_rel <= f64::EPSILON {
            break;
        }
        let ac = a - g * &x;
        let Ok((delta, _)) = lyap::solve_continuous(&ac.transpose(), &eval.res) else {
            break;
        };
        let x_new = dense::symmetrize(&(&x + delta));
        let eval_new = Evaluation::new(a, g, q, &x_new);
        let stable = dense::eigenvalues("real Schur decomposition of A − GX", &(a - g * &x_new))
            .map(|e| dense::max_real_part(&e) < 0.0)
            .unwrap_or(false);
        if stable && eval_new.residual_rel < eval.residual_rel {
            x = x_new;
            eval = eval_new;
        } else {
            break;
        }
    }
    dense::check_residual(EQUATION, eval.residual_rel, n)?;
    let closed_loop_eigenvalues =
        dense::eigenvalues("real Schur decomposition of A − GX", &(a - g * &x))?;
    let max_real_part = dense::max_real_part(&closed_loop_eigenvalues);
    if max_real_part.is_nan() || max_real_part >= 0.0 {
        return Err(LtiError::NoSolution {
            equation: EQUATION,
            reason: format!(
                "no stabilizing solution: A − GX not stable (max real part {max_real_part:e}; \
                 ‖X‖_F = {:e}: for ‖X‖ ≳ 1e11 this can be loss of accuracy of the sign function)",
                dense::fro(&x)
            ),
        });
    }
    Ok(CareSolution {
        x,
        k: None,
        closed_loop_eigenvalues,
        max_real_part,
        residual_rel: eval.residual_rel,
        iterations,
    })
}

/// Matrix sign function of a Hamiltonian H by the scaled Newton iteration in Byers' symmetric
/// form: given `JH` (symmetric), iterates `W ← (W/c + c·JW⁻¹J)/2`, `W = J·Zₖ`, and returns
/// `J·sign(H)` and the iteration count.
fn sign_symmetric(jh: &DMatrix<f64>) -> Result<(DMatrix<f64>, usize)> {
    let dim = jh.nrows();
    let n = dim / 2;
    let on_axis = |detail: &str| LtiError::NoSolution {
        equation: EQUATION,
        reason: format!("Hamiltonian has eigenvalues on the imaginary axis ({detail})"),
    };
    let mut z = jh.clone();
    let mut scaling = true;
    let mut polish = false;
    for it in 1..=SIGN_MAX_ITER {
        let lu = dense::lu("sign-function iterate", &z)
            .map_err(|_| on_axis("singular sign-function iterate"))?;
        let m = lu
            .try_inverse()
            .ok_or_else(|| on_axis("singular sign-function iterate"))?;
        // J M J = [−M₂₂ M₂₁; M₁₂ −M₁₁] for J = [0 I; −I 0].
        let mut jmj = DMatrix::<f64>::zeros(dim, dim);
        jmj.view_mut((0, 0), (n, n))
            .copy_from(&(-m.view((n, n), (n, n))));
        jmj.view_mut((0, n), (n, n))
            .copy_from(&m.view((n, 0), (n, n)));
        jmj.view_mut((n, 0), (n, n))
            .copy_from(&m.view((0, n), (n, n)));
        jmj.view_mut((n, n), (n, n))
            .copy_from(&(-m.view((0, 0), (n, n))));
        let c = if scaling {
            let u = lu.u();
            let log_det = (0..dim).map(|i| u[(i, i)].abs().ln()).sum::<f64>();
            (log_det / dim as f64).exp()
        } else {
            1.0
        };
        let z_next = dense::symmetrize(&((&z / c + jmj * c) * 0.5));
        if check::finite("sign", &z_next).is_err() {
            return Err(on_axis("non-finite sign-function iterate"));
        }
        let change = (&z_next - &z).norm();
        let size = z_next.norm();
        z = z_next;
        if polish {
            return Ok((z, it));
        }
        if change <= 1e-2 * size {
            scaling = false; // quadratic convergence from here; scaling would only disturb it
        }
        if change <= 1e-10 * size {
            polish = true; // one more step squares the error
        }
    }
    Err(on_axis(&format!(
        "sign iteration did not converge in {SIGN_MAX_ITER} iterations"
    )))
}

/// Residual of the CARE at a candidate X.
struct Evaluation {
    res: DMatrix<f64>,
    residual_rel: f64,
}

impl Evaluation {
    fn new(a: &DMatrix<f64>, g: &DMatrix<f64>, q: &DMatrix<f64>, x: &DMatrix<f64>) -> Self {
        let xa = x * a;
        let xgx = x * g * x;
        let res = dense::symmetrize(&(&xa + xa.transpose() - &xgx + q));
        let nx = dense::fro(x);
        let denom = 2.0 * dense::fro(a) * nx + dense::fro(g) * nx * nx + dense::fro(q);
        let residual_rel = if denom > 0.0 {
            dense::fro(&res) / denom
        } else {
            0.0
        };
        Self { res, residual_rel }
    }
}
