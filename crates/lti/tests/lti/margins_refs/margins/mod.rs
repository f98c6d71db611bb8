//! Shared helpers of the margins tests: literal systems, static gains, and the loop transfer,
//! frequency response and closed-loop A written out again here, independently of
//! `lti::margins`.

pub mod channels;
pub mod closed_form;
pub mod invariants;

use lti::margins::Side;
use lti::{Domain, StateSpace};
use nalgebra::{Complex, DMatrix};

/// `(rows, cols, row-major entries)`.
pub type Mat = (usize, usize, &'static [f64]);

/// A frozen state-space model; `ts_s = 0` is continuous.
pub struct Sys {
    pub a: Mat,
    pub b: Mat,
    pub c: Mat,
    pub d: Mat,
    pub ts_s: f64,
}

impl Sys {
    pub fn ss(&self) -> StateSpace {
        let domain = if self.ts_s == 0.0 {
            Domain::Continuous
        } else {
            Domain::Discrete { ts_s: self.ts_s }
        };
        StateSpace::new(mat(self.a), mat(self.b), mat(self.c), mat(self.d), domain)
            .expect("a valid frozen model")
    }
}

pub fn mat(x: Mat) -> DMatrix<f64> {
    DMatrix::from_row_slice(x.0, x.1, x.2)
}

/// A static gain `u = D y`.
pub fn gain(d: DMatrix<f64>, domain: Domain) -> StateSpace {
    let (r, c) = d.shape();
    StateSpace::new(
        DMatrix::zeros(0, 0),
        DMatrix::zeros(0, c),
        DMatrix::zeros(r, 0),
        d,
        domain,
    )
    .expect("a valid static gain")
}

/// A SISO model from its transfer function `num(s)/den(s)` (coefficients highest power
/// first, den monic of degree n > deg num): controllable canonical form.
pub fn tf(num: &[f64], den: &[f64]) -> StateSpace {
    let n = den.len() - 1;
    let mut a = DMatrix::zeros(n, n);
    for i in 0..n - 1 {
        a[(i, i + 1)] = 1.0;
    }
    for j in 0..n {
        a[(n - 1, j)] = -den[n - j];
    }
    let mut b = DMatrix::zeros(n, 1);
    b[(n - 1, 0)] = 1.0;
    let mut c = DMatrix::zeros(1, n);
    for (k, v) in num.iter().rev().enumerate() {
        c[(0, k)] = *v;
    }
    StateSpace::continuous(a, b, c).expect("a valid transfer function")
}

/// `|got − want| / |want|` (absolute when want = 0; 0 when both are the same infinity or both
/// NaN, ∞ when only one is NaN).
pub fn rel(got: f64, want: f64) -> f64 {
    if got == want || (got.is_nan() && want.is_nan()) {
        0.0
    } else if got.is_nan() || want.is_nan() {
        f64::INFINITY
    } else if want == 0.0 || !want.is_finite() {
        (got - want).abs()
    } else {
        (got - want).abs() / want.abs()
    }
}

/// The point jω or e^{jωTs}.
pub fn point(domain: Domain, w: f64) -> Complex<f64> {
    match domain {
        Domain::Continuous => Complex::new(0.0, w),
        Domain::Discrete { ts_s } => Complex::from_polar(1.0, w * ts_s),
    }
}

/// G(point) = C(zI − A)⁻¹B + D by nalgebra's complex LU.
pub fn response(sys: &StateSpace, w: f64) -> DMatrix<Complex<f64>> {
    let cx = |m: &DMatrix<f64>| m.map(|v| Complex::new(v, 0.0));
    let n = sys.n_states();
    if n == 0 {
        return cx(sys.d());
    }
    let z = point(sys.domain(), w);
    let zi_a = DMatrix::<Complex<f64>>::identity(n, n) * z - cx(sys.a());
    let x = zi_a.lu().solve(&cx(sys.b())).expect("not a pole");
    cx(sys.c()) * x + cx(sys.d())
}

/// The loop-at-a-time transfer from the Schur complement: with G = K P (input) or P K
/// (output), T = G_jj + G_jr (I − G_rr)⁻¹ G_rj and L_j = −T.
pub fn loop_at(p: &StateSpace, k: &StateSpace, side: Side, j: usize, w: f64) -> Complex<f64> {
    let (gp, gk) = (response(p, w), response(k, w));
    let g = match side {
        Side::Input => gk * gp,
        Side::Output => gp * gk,
    };
    let n = g.nrows();
    if n == 1 {
        return -g[(0, 0)];
    }
    let rest: Vec<usize> = (0..n).filter(|&i| i != j).collect();
    let g_rr = g.select_rows(&rest).select_columns(&rest);
    let g_rj = g.select_rows(&rest).select_columns(&[j]);
    let g_jr = g.select_rows(&[j]).select_columns(&rest);
    let eye = DMatrix::<Complex<f64>>::identity(n - 1, n - 1);
    let inner = (eye - g_rr).lu().solve(&g_rj).expect("loop well posed");
    -(g[(j, j)] + (g_jr * inner)[(0, 0)])
}

/// The closed-loop A of `y = P u`, `u = K y` for a strictly proper P (D_P = 0):
/// `[A_P + B_P D_K C_P, B_P C_K; B_K C_P, A_K]`.
pub fn closed_loop_a(p: &StateSpace, k: &StateSpace) -> DMatrix<f64> {
    assert!(p.d().iter().all(|v| *v == 0.0), "written for D_P = 0");
    let (np, nk) = (p.n_states(), k.n_states());
    let mut a = DMatrix::zeros(np + nk, np + nk);
    a.view_mut((0, 0), (np, np))
        .copy_from(&(p.a() + p.b() * k.d() * p.c()));
    a.view_mut((0, np), (np, nk)).copy_from(&(p.b() * k.c()));
    a.view_mut((np, 0), (nk, np)).copy_from(&(k.b() * p.c()));
    a.view_mut((np, np), (nk, nk)).copy_from(k.a());
    a
}

/// The smallest distance of an eigenvalue of `a` from the point jω (continuous) or e^{jωTs}
/// (discrete), relative to max(1, |point|).
pub fn distance_to(a: &DMatrix<f64>, domain: Domain, w: f64) -> f64 {
    let target = point(domain, w);
    let eigs = a.complex_eigenvalues();
    eigs.iter()
        .map(|z| (z - target).norm() / target.norm().max(1.0))
        .fold(f64::INFINITY, f64::min)
}

/// K with its output j (`Side::Input`) or input j (`Side::Output`) multiplied by `g`: the
/// gain of loop j scaled by g.
pub fn scale_loop(k: &StateSpace, side: Side, j: usize, g: f64) -> StateSpace {
    let (mut b, mut c, mut d) = (k.b().clone(), k.c().clone(), k.d().clone());
    match side {
        Side::Input => {
            c.row_mut(j).scale_mut(g);
            d.row_mut(j).scale_mut(g);
        }
        Side::Output => {
            b.column_mut(j).scale_mut(g);
            d.column_mut(j).scale_mut(g);
        }
    }
    StateSpace::new(k.a().clone(), b, c, d, k.domain()).expect("a valid scaled controller")
}

/// K followed (input side: on its output j) or preceded (output side: on its input j) by the
/// SISO system f: loop j then carries f.
pub fn insert(k: &StateSpace, side: Side, j: usize, f: &StateSpace) -> StateSpace {
    let (nk, nf) = (k.n_states(), f.n_states());
    let (m, p) = (k.n_outputs(), k.n_inputs());
    let (af, bf, cf, df) = (f.a(), f.b(), f.c(), f.d()[(0, 0)]);
    let mut a = DMatrix::zeros(nk + nf, nk + nf);
    let mut b = DMatrix::zeros(nk + nf, p);
    let mut c = DMatrix::zeros(m, nk + nf);
    let mut d = k.d().clone();
    a.view_mut((0, 0), (nk, nk)).copy_from(k.a());
    a.view_mut((nk, nk), (nf, nf)).copy_from(af);
    b.view_mut((0, 0), (nk, p)).copy_from(k.b());
    c.view_mut((0, 0), (m, nk)).copy_from(k.c());
    match side {
        Side::Input => {
            // x_f⁺ = A_f x_f + B_f u_K,j; u_j = C_f x_f + D_f u_K,j.
            a.view_mut((nk, 0), (nf, nk))
                .copy_from(&(bf * k.c().rows(j, 1)));
            b.view_mut((nk, 0), (nf, p))
                .copy_from(&(bf * k.d().rows(j, 1)));
            c.view_mut((j, 0), (1, nk))
                .copy_from(&(k.c().rows(j, 1) * df));
            c.view_mut((j, nk), (1, nf)).copy_from(cf);
            d.row_mut(j).scale_mut(df);
        }
        Side::Output => {
            // x_f⁺ = A_f x_f + B_f y_j; K sees C_f x_f + D_f y_j at its input j.
            b.view_mut((nk, j), (nf, 1)).copy_from(bf);
            let kb_j = k.b().columns(j, 1).into_owned();
            a.view_mut((0, nk), (nk, nf)).copy_from(&(&kb_j * cf));
            b.view_mut((0, j), (nk, 1)).copy_from(&(&kb_j * df));
            let kd_j = k.d().columns(j, 1).into_owned();
            c.view_mut((0, nk), (m, nf)).copy_from(&(&kd_j * cf));
            d.column_mut(j).scale_mut(df);
        }
    }
    StateSpace::new(a, b, c, d, k.domain()).expect("a valid augmented controller")
}
