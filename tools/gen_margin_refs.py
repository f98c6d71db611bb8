#!/usr/bin/env python3
"""Frozen stability-margin references for `lti::margins`, from python-control (+ slycot).

Usage:
    venv/bin/python tools/gen_margin_refs.py > /tmp/margin_refs.rs
    venv/bin/python tools/gen_margin_refs.py --design design.json [--name HOVER]

(a venv with `pip install numpy scipy control slycot`; the versions used are printed first.)

Default mode: prints Rust literals for crates/lti/tests/lti/margins_refs/mod.rs (they go between the
`// ---- begin output of tools/gen_margin_refs.py ----` markers; the versions printed belong in
that file's header): the textbook loop L(s) = 25/(s³ + 10s² + 10s + 10) (continuous, and ZOH
at Ts = 0.01 s), and seeded random plant/controller pairs (continuous and discrete, 2–4 loops,
closed loop stable by construction).

Convention (as lti::margins): the loop is closed as y = P u, u = K y (positive
interconnection, K carries its own sign). Loop-at-a-time at plant input j: P's input j is cut,
every other loop stays closed, and the SISO transfer from P's input j to K's output j is T_j;
L_j = −T_j. It is built with python-control's series product and `feedback`: T_j is entry
(j, j) of feedback(K·P, E_j, sign=+1), E_j the identity with entry (j, j) zeroed. At plant
output j likewise with P·K. (control.interconnect would be the named-signal way, but it
linearizes the interconnection by finite differences and refuses algebraic loops — case R3 has
one; it is run as a cross-check where it works and its largest difference is printed.) The
closed-loop poles are those of feedback(P, K, sign=+1). The simultaneous (multi-loop) disk
margins use L_in = −K·P and L_out = −P·K.

What is computed, per loop, and what was done beyond calling python-control:

* `stability_margins(L_j, returnall=True)`: every phase crossover (GM) and gain crossover (PM)
  and the interior local minima of |1 + L_j| (SM). Continuous loops: method='poly' (exact
  polynomial roots). Discrete loops: the FRD method on the fine grid below, i.e.
  stability_margins(control.frd(L_j, omega)) — the polynomial method in z gives spurious
  roots from order ~10 on (case R5, order 18), and 'best' falls back to FRD on a coarse
  default grid — plus ω = 0 when L_j(1) < 0, which the polynomial method includes. Each
  crossover frequency is then polished with scipy.optimize.brentq on python-control's own
  frequency response of the state-space L_j (log|L_j| = 0 resp. Im L_j/|L_j| = 0, bracket
  ±1e-9 … ±1e-3 relative around python-control's root), the minima of |1 + L_j| with
  scipy.optimize.minimize_scalar (bounded, xatol 1e-13·ω); GM, PM, SM are re-evaluated there
  with python-control. The largest relative change the polishing made is printed as a
  comment. The worst GM (min |ln GM|) and PM (min |PM|) are selected as
  stability_margins(returnall=False) does.
* SM_hinf: the global minimum of |1 + L_j| (ends included, unlike python-control's SM) as
  1/‖S_j‖∞ from control.linfnorm (SLICOT AB13DD) of S_j = feedback(1, L_j), its frequency
  polished by minimize_scalar; the largest |SM_hinf·‖S_j‖∞ − 1| is printed.
* The delay margin is derived from the polished crossovers: min over gain crossovers of
  (PM mod 360°, in rad)/ω_c (python-control 0.10.2 has no delay margin).
* `disk_margins(L, omega, skew, returnall=True)` is grid-based: it is evaluated on a fine grid
  (ω = 0, then 1000 points/decade on 1e-4 … 1e4 rad/s, or 1e-4 … π/Ts), and the minimum of
  the disk margin α is refined with scipy.optimize.minimize_scalar (bounded on the
  neighbouring grid points, xatol 1e-13·ω), each evaluation being python-control's
  disk_margins at that single frequency; a minimum in the first or last grid interval that the
  end (ω = 0, or π/Ts) attains as well is reported at the end. DM, DGM (dB) and DPM (deg) are
  python-control's values there. With slycot, python-control computes α through AB13MD
  (Fan–Tits–Doyle μ upper bound), SISO loops included.

Design mode (--design FILE): FILE is a JSON object describing one discrete design:

    {
      "Ts": 0.01,                         sample time, s
      "F": [[...], ...],  "G": [[...]],   plant x[k+1] = F x[k] + G u[k]   (n×n, n×m)
      "H": [[...], ...],                  y[k] = H x[k] (+ J u[k])         (p×n)
      "J": [[...]],                       optional plant feedthrough, p×m (default 0)
      "Ac": [[...]], "Bc": [[...]],       controller ξ[k+1] = Ac ξ + Bc y   (q×q, q×p)
      "Cc": [[...]], "Dc": [[...]],       u[k] = Cc ξ + Dc y                (m×q, m×p)
      "output_channels": [0, 1, 2]        optional: the plant outputs whose loops are analysed
    }                                     (default: all; e.g. u, v, w of a state feedback)

The controller is realized as above: u = K y closes the loop with no further sign (a state
feedback u = −K x is given as Dc = −K with H = I). A static controller has q = 0: give "Ac" as
[] (or omit Ac, Bc, Cc). It prints python-control's loop-at-a-time margins at every plant
input and output (worst GM, wpc, PM, wgc, min|1 + L| over all ω, delay margin in s and
samples, disk margin α, DGM, DPM and its frequency, skew 0; every crossover in the literals),
and the simultaneous disk margins (at the outputs: of the `output_channels` loops, the other
outputs' loops closed), as Rust literals
(`const NAME_IN: &[Loop]`, ...) of the same form as the default mode, preceded by a readable
table in comments. The closed loop must be stable (checked; the script stops otherwise).
"""

import argparse
import json
import sys
import warnings

import numpy as np
import scipy
import scipy.linalg as sla
import scipy.optimize as so
import control as ct
import slycot

SEED = 20261219
EPS = np.finfo(float).eps
POINTS_PER_DECADE = 1000

# Largest relative change made by polishing, and largest SM vs AB13DD difference (comments).
STATS = {"polish": 0.0, "sm_vs_linfnorm": 0.0, "interconnect": 0.0}


# --------------------------------------------------------------------------- Rust literals
def fl(x):
    """A Rust f64 literal."""
    x = float(x)
    if np.isnan(x):
        return "f64::NAN"
    if np.isinf(x):
        return "f64::INFINITY" if x > 0 else "f64::NEG_INFINITY"
    return repr(x)


def mat(m):
    m = np.atleast_2d(np.asarray(m, dtype=float))
    if m.size == 0:
        return f"({m.shape[0]}, {m.shape[1]}, &[])"
    vals = ", ".join(fl(v) for v in m.ravel(order="C"))
    return f"({m.shape[0]}, {m.shape[1]}, &[{vals}])"


def arr(v):
    return "&[" + ", ".join(fl(x) for x in v) + "]"


def sys_lit(name, s):
    ts = 0.0 if s.isctime() else float(s.dt)
    a = s.A if s.nstates else np.zeros((0, 0))
    b = s.B if s.nstates else np.zeros((0, s.ninputs))
    c = s.C if s.nstates else np.zeros((s.noutputs, 0))
    print(f"const {name}: Sys = Sys {{ a: {mat(a)}, b: {mat(b)}, c: {mat(c)}, "
          f"d: {mat(s.D)}, ts_s: {fl(ts)} }};")


def loop_lit(r):
    return ("Loop { "
            f"wpc: {arr(r['wpc'])}, gm: {arr(r['gm'])}, wgc: {arr(r['wgc'])}, pm: {arr(r['pm'])}, "
            f"gm_worst: {fl(r['gm_worst'])}, wpc_worst: {fl(r['wpc_worst'])}, "
            f"pm_worst: {fl(r['pm_worst'])}, wgc_worst: {fl(r['wgc_worst'])}, "
            f"sm: {fl(r['sm'])}, wsm: {fl(r['wsm'])}, sm_hinf: {fl(r['sm_hinf'])}, "
            f"wsm_hinf: {fl(r['wsm_hinf'])}, delay_s: {fl(r['delay_s'])}, "
            f"disk: {disk_lit(r['disk'])} }}")


def disk_lit(d):
    return (f"Disk {{ skew: {fl(d['skew'])}, dm: {fl(d['dm'])}, dgm_db: {fl(d['dgm_db'])}, "
            f"dpm_deg: {fl(d['dpm_deg'])}, w: {fl(d['w'])} }}")


# --------------------------------------------------------------------------- loops
def loop_at_a_time(p, k, side, j):
    """L_j = −T_j with loop j cut at the plant input (side 'in') or output ('out').

    T_j is entry (j, j) of feedback(K·P, E, sign=+1) (input side) or feedback(P·K, E, +1)
    (output side), E the identity with its j-th diagonal entry zeroed: every other loop closed,
    loop j open, the signal injected at P's input j and read at K's output j (resp. injected at
    K's input j, read at P's output j).
    """
    n = p.ninputs if side == "in" else p.noutputs
    e = np.eye(n)
    e[j, j] = 0.0
    g = k * p if side == "in" else p * k
    t = ct.feedback(g, static(e, g.dt), sign=1)[j, j]
    return -ct.ss(t.A, t.B, t.C, t.D, p.dt)


def interconnect_check(p, k, side, j, lsys):
    """Largest relative difference of L_j built by control.interconnect (named signals; it
    linearizes by finite differences, and refuses algebraic loops) from the feedback form."""
    m, q = p.ninputs, p.noutputs
    u, y, v = ([f"{c}{i}" for i in range(r)] for c, r in (("u", m), ("y", q), ("v", m)))
    pn = ct.ss(p.A, p.B, p.C, p.D, p.dt, inputs=u, outputs=y, name="P")
    kn = ct.ss(k.A, k.B, k.C, k.D, k.dt, inputs=y, outputs=v, name="K")
    if side == "in":
        conn = [[f"P.u{i}", f"K.v{i}"] for i in range(m) if i != j]
        conn += [[f"K.y{i}", f"P.y{i}"] for i in range(q)]
        io = ([f"P.u{j}"], [f"K.v{j}"])
    else:
        conn = [[f"P.u{i}", f"K.v{i}"] for i in range(m)]
        conn += [[f"K.y{i}", f"P.y{i}"] for i in range(q) if i != j]
        io = ([f"K.y{j}"], [f"P.y{j}"])
    try:
        t = ct.interconnect([pn, kn], connections=conn, inplist=io[0], outlist=io[1])
    except RuntimeError:  # algebraic loop
        return
    t = -ct.ss(t.A, t.B, t.C, t.D, p.dt)
    for w in np.geomspace(0.01, 100.0 if p.isctime() else 0.99 * np.pi / p.dt, 7):
        a, b = resp(t, w), resp(lsys, w)
        STATS["interconnect"] = max(STATS["interconnect"], abs(a - b) / abs(b))


def closed_loop_poles(p, k):
    cl = ct.feedback(p, k, sign=1)
    return np.linalg.eigvals(cl.A) if cl.nstates else np.array([])


def require_stable(p, k):
    ev = closed_loop_poles(p, k)
    ok = np.all(ev.real < 0) if p.isctime() else np.all(np.abs(ev) < 1)
    if not ok:
        sys.exit(f"closed loop unstable: poles {ev}")


def resp(sys_, w):
    x = 1j * w if sys_.isctime() else np.exp(1j * w * sys_.dt)
    return complex(np.squeeze(sys_(x, warn_infinite=False)))


def grid(dt):
    """ω = 0 and a log grid from 1e-4 rad/s to 1e4 rad/s (continuous) or π/Ts (discrete)."""
    if dt is None or dt == 0:
        w = np.logspace(-4, 4, 8 * POINTS_PER_DECADE + 1)
    else:
        top = np.log10(np.pi / dt)
        w = np.logspace(-4, top, int((top + 4) * POINTS_PER_DECADE) + 1)
        w[-1] = np.pi / dt
    return np.concatenate([[0.0], w])


# --------------------------------------------------------------------------- classical
def polish_root(f, w0, wmax):
    if w0 == 0.0 or f(w0) == 0.0:
        return w0
    for rel in (1e-9, 1e-7, 1e-5, 1e-3):
        lo, hi = w0 * (1 - rel), min(w0 * (1 + rel), wmax)
        if f(lo) * f(hi) < 0:
            return so.brentq(f, lo, hi, xtol=1e-16 * w0, rtol=4 * EPS, maxiter=500)
    print(f"// warning: crossover at {w0!r} not bracketed, kept unpolished")
    return w0


def note(old, new):
    if np.isfinite(old) and np.isfinite(new) and new != 0:
        STATS["polish"] = max(STATS["polish"], abs(old - new) / abs(new))


def crossings(lsys):
    """python-control's crossovers: the polynomial method for continuous loops; for discrete
    ones the FRD method on the fine grid (the polynomial method in z gives spurious roots
    from order ~10 on), plus ω = 0 when L(1) < 0 (which the polynomial method includes)."""
    if lsys.isctime():
        return ct.stability_margins(lsys, returnall=True, method="poly")
    omega = grid(lsys.dt)[1:]
    gm, pm, sm, w180, wc, wstab = (
        np.atleast_1d(np.asarray(x, dtype=float))
        for x in ct.stability_margins(ct.frd(lsys, omega), returnall=True))
    l0 = resp(lsys, 0.0)
    if l0.real < 0 and abs(l0.imag) <= 1e-12 * abs(l0) and not np.any(w180 == 0.0):
        w180, gm = np.concatenate([[0.0], w180]), np.concatenate([[1 / abs(l0)], gm])
    return gm, pm, sm, w180, wc, wstab


def classical(lsys):
    dt = None if lsys.isctime() else lsys.dt
    wmax = np.inf if dt is None else np.pi / dt
    gm, pm, sm, w180, wc, wstab = crossings(lsys)
    w180 = np.atleast_1d(w180).astype(float)
    wc = np.atleast_1d(wc).astype(float)
    wstab = np.atleast_1d(wstab).astype(float)
    lf = lambda w: resp(lsys, w)
    wpc = [polish_root(lambda w: lf(w).imag / abs(lf(w)), w, wmax) for w in w180]
    wgc = [polish_root(lambda w: np.log(abs(lf(w))), w, wmax) for w in wc]
    gms = [1.0 / abs(lf(w)) for w in wpc]
    pms = [np.remainder(np.angle(lf(w), deg=True), 360.0) - 180.0 for w in wgc]
    for a, b in zip(list(w180) + list(wc) + list(np.atleast_1d(gm)) + list(np.atleast_1d(pm)),
                    wpc + wgc + gms + pms):
        note(a, b)
    order = np.argsort(wpc)
    wpc, gms = [wpc[i] for i in order], [gms[i] for i in order]
    order = np.argsort(wgc)
    wgc, pms = [wgc[i] for i in order], [pms[i] for i in order]
    if gms and not np.all(np.isinf(gms)):
        i = int(np.argmin(np.abs(np.log(gms))))
        gm_worst, wpc_worst = gms[i], wpc[i]
    else:
        gm_worst, wpc_worst = np.inf, np.nan
    if pms:
        i = int(np.argmin(np.abs(pms)))
        pm_worst, wgc_worst = pms[i], wgc[i]
    else:
        pm_worst, wgc_worst = np.inf, np.nan
    # python-control's stability margin: its interior local minima of |1 + L|, polished.
    d1 = lambda w: abs(1.0 + lf(w))
    sms, wss = [], []
    for w in wstab:
        wb = min_near(d1, w, wmax)
        sms.append(d1(wb))
        wss.append(wb)
        note(w, wb)
    sm, wsm = (min(sms), wss[int(np.argmin(sms))]) if sms else (np.inf, np.nan)
    # The global minimum, endpoints included: 1/‖S‖∞ by control.linfnorm (SLICOT AB13DD).
    s = ct.feedback(ct.ss([], [], [], [[1.0]], lsys.dt), lsys)
    g, wg = ct.linfnorm(s)
    wg = min(float(wg), wmax)
    wb = min_near(d1, wg, wmax) if 0 < wg < wmax else wg
    sm_h, wsm_h = (d1(wb), wb) if d1(wb) < 1 / g else (1 / g, wg)
    STATS["sm_vs_linfnorm"] = max(STATS["sm_vs_linfnorm"], abs(sm_h * g - 1.0))
    delays = [np.deg2rad(np.remainder(p_, 360.0)) / w for p_, w in zip(pms, wgc) if w > 0]
    delay = min(delays) if delays else np.inf
    return dict(wpc=wpc, gm=gms, wgc=wgc, pm=pms, gm_worst=gm_worst, wpc_worst=wpc_worst,
                pm_worst=pm_worst, wgc_worst=wgc_worst, sm=sm, wsm=wsm, sm_hinf=sm_h,
                wsm_hinf=wsm_h, delay_s=delay)


def min_near(f, w, wmax):
    """scipy's bounded minimizer on ω(1 ± 1e-3) (clipped at wmax), xatol 1e-13·ω."""
    if np.isinf(w):
        return w
    if dt_fold(w, wmax) != w:
        w = dt_fold(w, wmax)
    hi = min(w * (1 + 1e-3), wmax)
    r = so.minimize_scalar(f, bounds=(min(w * (1 - 1e-3), hi), hi), method="bounded",
                           options={"xatol": 1e-13 * max(w, 1e-300), "maxiter": 500})
    return r.x if r.fun < f(w) else w


def dt_fold(w, wmax):
    """A discrete frequency beyond Nyquist folded back (|L| is symmetric about it)."""
    if np.isinf(wmax) or w <= wmax:
        return w
    th = np.remainder(w * np.pi / wmax, 2 * np.pi)
    return (2 * np.pi - th if th > np.pi else th) * wmax / np.pi


# --------------------------------------------------------------------------- disk margins
def disk(lsys, skew):
    omega = grid(None if lsys.isctime() else lsys.dt)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        dm = ct.disk_margins(lsys, omega, skew=skew, returnall=True)[0]
        i = int(np.argmin(dm))
        if i in (0, len(omega) - 1):
            print(f"// note: disk-margin minimum at the grid's end, ω = {omega[i]!r}")
        lo, hi = omega[max(i - 1, 0)], omega[min(i + 1, len(omega) - 1)]
        f = lambda w: ct.disk_margins(lsys, np.array([w]), skew=skew, returnall=True)[0][0]
        r = so.minimize_scalar(f, bounds=(lo, hi), method="bounded",
                               options={"xatol": 1e-13 * max(omega[i], omega[1]),
                                        "maxiter": 500})
        w = r.x if r.fun < dm[i] else omega[i]
        # A minimum in the first or last grid interval that the end attains as well (α is
        # flat there: the optimizer stops anywhere in it) is reported at the end.
        for end, near in ((omega[0], omega[1]), (omega[-1], omega[-2])):
            if min(end, near) <= w <= max(end, near) and f(end) <= f(w) * (1 + 1e-13):
                w = end
        d, g, p_ = ct.disk_margins(lsys, np.array([w]), skew=skew, returnall=True)
    return dict(skew=skew, dm=d[0], dgm_db=g[0], dpm_deg=p_[0], w=w)


def loops(p, k, side, skew=0.0, channels=None):
    n = p.ninputs if side == "in" else p.noutputs
    out = []
    for j in (range(n) if channels is None else channels):
        lj = loop_at_a_time(p, k, side, j)
        interconnect_check(p, k, side, j, lj)
        r = classical(lj)
        r["disk"] = disk(lj, skew)
        out.append(r)
    return out


def mimo_disk(p, k, side, skew=0.0, channels=None):
    """The simultaneous disk margin of the loops `channels` at `side` (default: all), the
    side's other loops closed: with G = K·P (input) or P·K (output) and E the identity with the
    entries of `channels` zeroed, L_J = −(feedback(G, E, sign=+1) restricted to J × J), so that
    (I + L_J)⁻¹ is the J × J block of the side's sensitivity."""
    n = p.ninputs if side == "in" else p.noutputs
    g = k * p if side == "in" else p * k
    if channels is None or list(channels) == list(range(n)):
        return disk(-g, skew)
    e = np.eye(n)
    for j in channels:
        e[j, j] = 0.0
    t = ct.feedback(g, static(e, g.dt), sign=1)
    t = ct.ss(t.A, t.B[:, channels], t.C[channels, :], t.D[np.ix_(channels, channels)], p.dt)
    return disk(-t, skew)


# --------------------------------------------------------------------------- cases
rng = np.random.default_rng(SEED)


def stable_c(n, margin=0.3):
    a = rng.standard_normal((n, n))
    return a - (np.max(np.linalg.eigvals(a).real) + margin) * np.eye(n)


def with_lags(a, b, c, tau):
    """Plant followed by second-order actuator lags 1/(τs + 1)² on each input."""
    n, m = b.shape
    lag = np.array([[-1 / tau, 0.0], [1 / tau, -1 / tau]])
    al = np.zeros((n + 2 * m, n + 2 * m))
    al[:n, :n] = a
    bl = np.zeros((n + 2 * m, m))
    for i in range(m):
        s = n + 2 * i
        al[s:s + 2, s:s + 2] = lag
        al[:n, s + 1] = b[:, i]
        bl[s, i] = 1 / tau
    cl = np.hstack([c, np.zeros((c.shape[0], 2 * m))])
    return al, bl, cl


def static(dmat, dt):
    return ct.ss(np.zeros((0, 0)), np.zeros((0, dmat.shape[1])),
                 np.zeros((dmat.shape[0], 0)), dmat, dt)


def lqg(a, b, c, dt):
    n, m = b.shape
    q = c.shape[0]
    if dt is None:
        kx = ct.lqr(a, b, np.eye(n), np.eye(m))[0]
        lo = ct.lqr(a.T, c.T, np.eye(n), np.eye(q))[0].T
    else:
        kx = ct.dlqr(a, b, np.eye(n), np.eye(m))[0]
        lo = ct.dlqr(a.T, c.T, np.eye(n), np.eye(q))[0].T
    return ct.ss(a - b @ kx - lo @ c, lo, -kx, np.zeros((m, q)), dt)


def cases():
    out = []
    # Textbook loop, P = L, K = −1 (negative unity feedback).
    pt = ct.ss(ct.tf([25.0], [1.0, 10.0, 10.0, 10.0]))
    out.append(("TEXT_C", pt, static(-np.eye(1), None), "textbook loop, continuous"))
    out.append(("TEXT_D", ct.c2d(pt, 0.01, "zoh"), static(-np.eye(1), 0.01),
                "textbook loop, ZOH at Ts = 0.01 s"))
    # R1: continuous, 2×2, stable random plant with actuator lags, static K = −κ·P(0)⁻¹.
    a, b, c = stable_c(4), rng.standard_normal((4, 2)), rng.standard_normal((2, 4))
    a, b, c = with_lags(a, b, c, 0.2)
    p = ct.ss(a, b, c, np.zeros((2, 2)))
    k = static(-2.0 * np.linalg.inv(p.dcgain()), None)
    out.append(("R1", p, k, "continuous, 2 in / 2 out, lags, static K = −2·P(0)⁻¹"))
    # R2: continuous, 3×3, unstable random plant, observer-based LQG controller.
    a = rng.standard_normal((5, 5))
    b, c = rng.standard_normal((5, 3)), rng.standard_normal((3, 5))
    p = ct.ss(a, b, c, np.zeros((3, 3)))
    out.append(("R2", p, lqg(a, b, c, None), "continuous, 3 in / 3 out, unstable plant, LQG"))
    # R3: continuous, 2 in / 3 out, D_P ≠ 0, static K with every entry nonzero.
    a, b, c = stable_c(3, 0.5), rng.standard_normal((3, 2)), rng.standard_normal((3, 3))
    a, b, c = with_lags(a, b, c, 0.1)
    p = ct.ss(a, b, c, 0.1 * rng.standard_normal((3, 2)))
    k = static(-0.8 * np.linalg.pinv(p.dcgain()) + 0.05 * rng.standard_normal((2, 3)), None)
    out.append(("R3", p, k, "continuous, 2 in / 3 out, D_P ≠ 0, static K"))
    # R4: discrete (Ts = 0.02), 2 in / 4 out (all states measured), DLQR state feedback.
    ts = 0.02
    a, b = rng.standard_normal((4, 4)), rng.standard_normal((4, 2))
    pc = ct.ss(a, b, np.eye(4), np.zeros((4, 2)))
    p = ct.c2d(pc, ts, "zoh")
    kx = ct.dlqr(p.A, p.B, np.eye(4), np.eye(2))[0]
    out.append(("R4", p, static(-kx, ts), "discrete Ts = 0.02, 2 in / 4 out, DLQR u = −Kx"))
    # R5: discrete (Ts = 0.01), 3×3 with lags, discrete LQG controller.
    ts = 0.01
    a, b, c = stable_c(3, 0.2), rng.standard_normal((3, 3)), rng.standard_normal((3, 3))
    a, b, c = with_lags(a, b, c, 0.05)
    p = ct.c2d(ct.ss(a, b, c, np.zeros((3, 3))), ts, "zoh")
    out.append(("R5", p, lqg(p.A, p.B, p.C, ts), "discrete Ts = 0.01, 3 in / 3 out, LQG"))
    return out


def emit(name, p, k, title, skews=(0.0,)):
    require_stable(p, k)
    print(f"// {name}: {title}")
    sys_lit(f"{name}_P", p)
    sys_lit(f"{name}_K", k)
    for side in ("in", "out"):
        rs = loops(p, k, side)
        print(f"const {name}_{side.upper()}: &[Loop] = &[")
        for r in rs:
            print(f"    {loop_lit(r)},")
        print("];")
        if len(rs) > 1:
            print(f"const {name}_{side.upper()}_MIMO: Disk = {disk_lit(mimo_disk(p, k, side))};")
    extra = [s for s in skews if s != 0.0]
    if extra:
        lj = loop_at_a_time(p, k, "in", 0)
        print(f"const {name}_SKEWED: &[Disk] = &[")
        for s in extra:
            print(f"    {disk_lit(disk(lj, s))},")
        print("];")


def versions():
    print(f"// python {sys.version.split()[0]}, numpy {np.__version__}, scipy {scipy.__version__}, "
          f"control {ct.__version__}, slycot {slycot.__version__}")


def default_mode():
    versions()
    print(f"// seed {SEED}; grid {POINTS_PER_DECADE} points/decade")
    for name, p, k, title in cases():
        skews = (0.0, 0.5, -0.5, 1.0, -1.0) if name.startswith("TEXT") else (0.0,)
        emit(name, p, k, title, skews)
    print(f"// largest relative change by polishing python-control's crossovers and minima: "
          f"{STATS['polish']:.1e}")
    print(f"// largest |SM·‖S‖∞ − 1| against control.linfnorm (AB13DD): "
          f"{STATS['sm_vs_linfnorm']:.1e}")
    print(f"// largest relative difference of L_j(jω) built by control.interconnect: "
          f"{STATS['interconnect']:.1e}")


def design_mode(path, name):
    with open(path) as f:
        d = json.load(f)
    ts = float(d["Ts"])
    fm, gm_ = np.array(d["F"], float), np.array(d["G"], float)
    hm = np.array(d["H"], float)
    jm = np.array(d.get("J", np.zeros((hm.shape[0], gm_.shape[1]))), float)
    p = ct.ss(fm, gm_, hm, jm, ts)
    dc = np.atleast_2d(np.array(d["Dc"], float))
    ac = np.array(d.get("Ac", []), float)
    if ac.size == 0:
        k = static(dc, ts)
    else:
        k = ct.ss(ac, np.array(d["Bc"], float), np.array(d["Cc"], float), dc, ts)
    require_stable(p, k)
    versions()
    out_ch = d.get("output_channels")
    for side, label in (("in", "plant inputs"), ("out", "plant outputs")):
        chans = out_ch if side == "out" else None
        rs = loops(p, k, side, channels=chans)
        print(f"// {name} loop-at-a-time margins at the {label} (skew 0):")
        print("//  loop        GM  wpc rad/s    PM deg  wgc rad/s  min|1+L|   delay s"
              "  delay smp     DM  DGM dB  DPM deg  wdm rad/s")
        for j, r in zip(chans if chans is not None else range(len(rs)), rs):
            dk = r["disk"]
            print(f"//  {j:4d} {r['gm_worst']:9.4g} {r['wpc_worst']:10.4g} {r['pm_worst']:9.4g} "
                  f"{r['wgc_worst']:10.4g} {r['sm_hinf']:9.4g} {r['delay_s']:9.4g} "
                  f"{r['delay_s'] / ts:10.4g} {dk['dm']:6.4f} {dk['dgm_db']:7.3f} "
                  f"{dk['dpm_deg']:8.3f} {dk['w']:10.4g}")
        print(f"const {name}_{side.upper()}: &[Loop] = &[")
        for r in rs:
            print(f"    {loop_lit(r)},")
        print("];")
        if len(rs) > 1:
            mimo = mimo_disk(p, k, side, channels=chans)
            print(f"const {name}_{side.upper()}_MIMO: Disk = {disk_lit(mimo)};")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--design", help="JSON file with one discrete design (see the docstring)")
    ap.add_argument("--name", default="DESIGN", help="prefix of the printed constants")
    args = ap.parse_args()
    if args.design:
        design_mode(args.design, args.name)
    else:
        default_mode()


if __name__ == "__main__":
    main()
