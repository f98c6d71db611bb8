"""An LQI controller that designs its own gain at start-up with python-control: the model
comes from `helirig model --json` (F, G, H at Ts), the plant is augmented with the tracking
integrators z[k+1] = z[k] + Ts (r − H x[k]) (the paper's §3.1), and `control.dlqr` gives
K = [Kx Kz] for the weights Q = diag(Hᵀ Qy H, Qz), R (the paper's eq. 24 by default).
Runtime: u = −Kx x − Kz z, integrators held while an input saturates, bumpless start
z = (−Kz)⁺ (u_last + Kx x).

    # scenario:  [controllers.dlqr]
    #            command = ["python3", "examples/python/dlqr.py", "--helirig", "target/release/helirig"]
"""

import argparse
import json
import subprocess
import sys

import control
import numpy as np

from helirig import LIMIT_RAD, Controller


def augmented(model):
    """(F_a, G_a, H) of the integrator-augmented plant from the `model` JSON object."""
    f, g, h = (np.array(model[k], dtype=float) for k in ("f", "g", "c"))
    n, m, p = f.shape[0], g.shape[1], h.shape[0]
    fa = np.zeros((n + p, n + p))
    fa[:n, :n] = f
    fa[n:, :n] = -model["ts"] * h
    fa[n:, n:] = np.eye(p)
    ga = np.vstack([g, np.zeros((p, m))])
    return fa, ga, h


class Dlqr(Controller):
    measures = "true_state"

    def __init__(self, args):
        super().__init__(args)
        p = argparse.ArgumentParser(prog="dlqr.py")
        p.add_argument("--helirig", default="helirig", help="the helirig binary")
        p.add_argument("--model", default="r50-cruise", help="a shipped model or a model file")
        p.add_argument("--qy", type=float, nargs=3, default=[0.1, 0.1, 0.1])
        p.add_argument("--qz", type=float, nargs=3, default=[0.1, 0.1, 0.1])
        p.add_argument("--r", type=float, nargs=4, default=[2.0, 2.0, 35.0, 1.0])
        a = p.parse_args(args)
        out = subprocess.run([a.helirig, "model", "--model", a.model, "--json"],
                             check=True, capture_output=True, text=True)
        model = json.loads(out.stdout)["model"]
        fa, ga, h = augmented(model)
        n = h.shape[1]
        q = np.zeros_like(fa)
        q[:n, :n] = h.T @ np.diag(a.qy) @ h
        q[n:, n:] = np.diag(a.qz)
        k, _, poles = control.dlqr(fa, ga, q, np.diag(a.r))
        if np.max(np.abs(poles)) >= 1.0:
            raise ValueError(f"dlqr gave an unstable loop (|pole| = {np.max(np.abs(poles))})")
        self.kx, self.kz = k[:, :n], k[:, n:]
        self.h, self.ts = h, model["ts"]
        self.z = np.zeros(h.shape[0])
        print(f"dlqr.py: K {k.shape} from python-control {control.__version__}, "
              f"largest |pole| {np.max(np.abs(poles)):.6f}", file=sys.stderr)

    def bumpless(self, u_last_rad, tick, x):
        self.z = np.linalg.lstsq(-self.kz, u_last_rad + self.kx @ x, rcond=None)[0]

    def step(self, tick, x):
        demand = -self.kx @ x - self.kz @ self.z
        if np.all(np.abs(demand) <= LIMIT_RAD):
            self.z = self.z + self.ts * (tick.reference_body_ftps - self.h @ x)
        return demand

    def state_norm(self):
        return float(np.linalg.norm(self.z))


if __name__ == "__main__":
    Dlqr.main()
