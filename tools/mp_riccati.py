"""Extended-precision (mpmath) refinement of CARE / DARE solutions: the arbiter of the peer
suite (tools/gen_peer_cases.py). Defect correction: the residual is evaluated in mpmath at
`DPS` digits on the exact binary data, the correction Δ solves the Newton (Kleinman / Hewer)
Lyapunov equation in double precision, and X is accumulated in mpmath; the error contracts by
about cond·ε per step, so a few steps give X to well below double precision."""

import mpmath
import numpy as np
import scipy.linalg as sla

DPS = 34
mpmath.mp.dps = DPS


def to_mp(m):
    m = np.atleast_2d(np.asarray(m, dtype=float))
    out = np.empty(m.shape, dtype=object)
    for idx, v in np.ndenumerate(m):
        out[idx] = mpmath.mpf(float(v))
    return out


def to_f(m):
    return np.array([[float(v) for v in row] for row in m], dtype=float)


def mp_solve(m, rhs):
    """m⁻¹ rhs in mpmath (m small: the inputs × inputs matrices)."""
    inv = mpmath.inverse(mpmath.matrix(m.tolist()))
    inv = np.array(inv.tolist(), dtype=object).reshape(m.shape)
    return inv @ rhs


def mp_fro(m):
    return float(mpmath.sqrt(sum(v * v for v in m.ravel())))


def care_residual(a, b, q, r, s, x):
    """Term-wise residual (matrix and relative size) of AᵀX + XA − (XB+S)R⁻¹(BᵀX+Sᵀ) + Q."""
    xa = x @ a
    w = x @ b + s
    quad = w @ mp_solve(r, w.T)
    res = xa + xa.T - quad + q
    terms = 2 * mp_fro(xa) + mp_fro(quad) + mp_fro(q)
    return res, mp_fro(res) / terms if terms > 0 else 0.0


def dare_residual(a, b, q, r, s, x):
    """Term-wise residual of AᵀXA − X − (AᵀXB+S)(R+BᵀXB)⁻¹(BᵀXA+Sᵀ) + Q, and the gain."""
    xb = x @ b
    cross = a.T @ xb + s
    k = mp_solve(r + b.T @ xb, cross.T)
    axa = a.T @ x @ a
    quad = cross @ k
    res = axa - x - quad + q
    terms = mp_fro(axa) + mp_fro(x) + mp_fro(quad) + mp_fro(q)
    return res, (mp_fro(res) / terms if terms > 0 else 0.0), k


def refine_care(a, b, q, r, s, x0, steps=8):
    """X of the CARE refined from x0; returns (X rounded to double, final term-wise residual)."""
    a_, b_, q_, r_, s_ = map(to_mp, (a, b, q, r, s))
    x = to_mp(x0)
    rel = None
    for _ in range(steps):
        res, rel = care_residual(a_, b_, q_, r_, s_, x)
        if rel < 1e-30:
            break
        xf = to_f(x)
        k = np.linalg.solve(np.atleast_2d(r), (xf @ b + s).T)
        ac = a - b @ k
        delta = sla.solve_continuous_lyapunov(ac.T, -to_f(res))
        delta = 0.5 * (delta + delta.T)
        x = x + to_mp(delta)
        x = (x + x.T) / 2
    _, rel = care_residual(a_, b_, q_, r_, s_, x)
    return to_f(x), rel


def refine_dare(a, b, q, r, s, x0, steps=8):
    """X of the DARE refined from x0; returns (X rounded to double, final term-wise residual)."""
    a_, b_, q_, r_, s_ = map(to_mp, (a, b, q, r, s))
    x = to_mp(x0)
    rel = None
    for _ in range(steps):
        res, rel, k = dare_residual(a_, b_, q_, r_, s_, x)
        if rel < 1e-30:
            break
        ac = a - b @ to_f(k)
        delta = sla.solve_discrete_lyapunov(ac.T, to_f(res))
        delta = 0.5 * (delta + delta.T)
        x = x + to_mp(delta)
        x = (x + x.T) / 2
    _, rel, _ = dare_residual(a_, b_, q_, r_, s_, x)
    return to_f(x), rel
