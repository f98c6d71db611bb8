"""The paper's LQI law as a helirig controller in Python (numpy only), with the gains of
`helirig design --controller lqi --json`: x_c ← A_c x_c + B_c e, u = sat(C_c x_c + D_c e),
e = [r; x] on the true state, the integrators held while an input saturates (anti-windup),
and bumpless start x_c = C_c⁺ (u_last − D_c e) when it takes over a running loop.

    helirig design --controller lqi --json > lqi.json
    # scenario:  [controllers.pylqi]
    #            command = ["python3", "examples/python/lqi.py", "--gains", "lqi.json"]
    helirig run --scenario my.toml --controller pylqi

The products are summed column by column, the order of nalgebra's matrix-vector product in
the built-in controller, so a lockstep run gives the built-in LQI's records to the last bit.
"""

import argparse
import json

import numpy as np

from helirig import LIMIT_RAD, Controller


def matvec(m, v):
    """m @ v summed over the columns in order (y = m₀v₀, then y += mⱼvⱼ), as nalgebra does."""
    y = m[:, 0] * v[0]
    for j in range(1, m.shape[1]):
        y = y + m[:, j] * v[j]
    return y


class Lqi(Controller):
    measures = "true_state"

    def __init__(self, args):
        super().__init__(args)
        p = argparse.ArgumentParser(prog="lqi.py")
        p.add_argument("--gains", required=True, help="helirig design --controller lqi --json")
        path = p.parse_args(args).gains
        with open(path, encoding="utf-8") as f:
            design = json.load(f)["controller"]
        if design["kind"] != "lqi" or design["measurement"] != "true_state":
            raise ValueError(f"{path}: not an LQI design on the true state")
        self.ac, self.bc, self.cc, self.dc = (
            np.array(design[k], dtype=float) for k in ("ac", "bc", "cc", "dc")
        )
        self.x_c = np.zeros(self.ac.shape[0])

    def bumpless(self, u_last_rad, tick, x):
        e = np.concatenate([tick.reference_body_ftps, x])
        target = u_last_rad - matvec(self.dc, e)
        self.x_c = np.linalg.lstsq(self.cc, target, rcond=None)[0]

    def step(self, tick, x):
        e = np.concatenate([tick.reference_body_ftps, x])
        demand = matvec(self.cc, self.x_c) + matvec(self.dc, e)
        if np.all(np.abs(demand) <= LIMIT_RAD):
            # Anti-windup: the LQI's states are all integrators; they hold while saturated.
            self.x_c = matvec(self.ac, self.x_c) + matvec(self.bc, e)
        return demand

    def state_norm(self):
        return float(np.linalg.norm(self.x_c))


if __name__ == "__main__":
    Lqi.main()
