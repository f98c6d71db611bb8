"""The controller protocol's logic without IPC: pair Tick k with the measurement of tick k,
track the applied input while bumpless, know when the next real-time tick is due, and build
Command k. The twins of crates/controller/src/node.rs and crates/wire/src/anticipate.rs; `controller.py`
runs them on iceoryx2.
"""

import argparse
import os
import math

import numpy as np

from . import samples as s

#: The plant's input limit, rad (±30°, `plant::sim::INPUT_LIMIT_RAD`).
LIMIT_RAD = 30.0 * math.pi / 180.0
#: Real time: wake this long before a due tick and poll (`wire::anticipate::LEAD`), s.
LEAD_S = 250e-6
#: Real time: keep polling this long after the due time before blocking (`GRACE`), s.
GRACE_S = 250e-6
#: Lockstep: poll (yielding) this long before blocking (`LOCKSTEP_SPIN`), s.
LOCKSTEP_SPIN_S = 200e-6
#: Longest single blocking wait, so signals and a vanished parent are noticed, s.
POLL_TIMEOUT_S = 0.05

#: What a law can measure, and the topic it comes on.
SOURCES = {"true_state": "truth", "estimate": "estimate", "outputs": "measurement"}


class TickInfo:
    """What `step` is told about tick k."""

    __slots__ = ("k", "sim_time_s", "reference_body_ftps", "active", "lockstep")

    def __init__(self, tick: s.Tick, my_id: int):
        self.k = tick.header.tick
        self.sim_time_s = tick.header.sim_time_s
        self.reference_body_ftps = np.array(tick.reference_body_ftps[:], dtype=float)
        self.active = tick.active_controller_id == my_id
        self.lockstep = tick.is_lockstep()


class Pairing:
    """Pairs Tick k with the measurement of tick k (and, while tracking, Truth k), without
    IPC: the twin of `controller::node::ControllerNode` (unit-tested in tests/test_pairing.py)."""

    def __init__(self, my_id: int, token: int, measures: str, bumpless: bool):
        if measures not in SOURCES:
            raise ValueError(f"measures = {measures!r}; expected one of {', '.join(SOURCES)}")
        self.id, self.token, self.measures, self.bumpless = my_id, token, measures, bumpless
        self.tick = None  # the newest accepted Tick
        self.measured = None  # (k, numpy vector)
        self.applied = None  # (k, applied input of k-1)
        self.last_k = None
        self.was_active = False
        self.held_y = None  # the last delivered value of each measured channel
        self.counters = {"rejected": 0, "gaps": 0, "commands": 0, "held_measurements": 0}

    def _accept(self, header, finite: bool) -> bool:
        ok = header.run_token == self.token and finite
        if not ok:
            self.counters["rejected"] += 1
        return ok

    def tracking(self) -> bool:
        """Bumpless tracking is on until the first command at a tick where this id is active."""
        return self.bumpless and not self.was_active

    def on_tick(self, t: s.Tick) -> None:
        finite = s.is_finite([t.header.sim_time_s, *t.reference_body_ftps])
        if self._accept(t.header, finite):
            self.tick = t

    def on_truth(self, x: s.Truth) -> None:
        if self.measures != "true_state" and not self.tracking():
            return
        n = min(x.n_states, s.MAX_STATES)
        if not self._accept(x.header, s.is_finite([*x.x[:n], *x.applied_u_rad])):
            return
        if self.measures == "true_state":
            self.measured = (x.header.tick, np.array(x.x[:n], dtype=float))
        self.applied = (x.header.tick, np.array(x.applied_u_rad[:], dtype=float))

    def on_estimate(self, e: s.Estimate) -> None:
        n = min(e.n_states, s.MAX_STATES)
        if self.measures == "estimate" and self._accept(e.header, s.is_finite(e.x_hat[:n])):
            self.measured = (e.header.tick, np.array(e.x_hat[:n], dtype=float))

    def on_measurement(self, m: s.Measurement) -> None:
        if self.measures == "outputs" and self._accept(m.header, s.is_finite(m.y_body_ftps)):
            y = np.array(m.y_body_ftps[:], dtype=float)
            dropped = m.dropped_mask & ((1 << s.N_OUTPUTS) - 1)
            if dropped:
                # A sensor dropout: each dropped channel holds its last delivered value, as
                # the Rust controller node does (`controller::runtime::MeasurementHold`).
                last = self.held_y if self.held_y is not None else np.zeros(s.N_OUTPUTS)
                for i in range(s.N_OUTPUTS):
                    if dropped & (1 << i):
                        y[i] = last[i]
                self.counters["held_measurements"] += 1
            self.held_y = y
            self.measured = (m.header.tick, y)

    def ready(self):
        """`(tick, measured, u_last or None)` once tick k can be commanded, else None."""
        if self.tick is None or self.measured is None:
            return None
        k = self.tick.header.tick
        if self.measured[0] != k or (self.last_k is not None and k <= self.last_k):
            return None
        applied = self.applied[1] if self.applied and self.applied[0] == k else None
        if self.tracking() and applied is None:
            return None  # Truth k (sent with the measurement) carries the input of k-1
        return self.tick, self.measured[1], applied

    def commanded(self, k: int) -> None:
        """Counts the command of tick k."""
        if self.last_k is not None and k > self.last_k + 1:
            self.counters["gaps"] += 1
        self.last_k = k
        if self.tick.active_controller_id == self.id:
            self.was_active = True
        self.counters["commands"] += 1


class TickSchedule:
    """When the next real-time tick is due, from the ticks seen (`wire::TickSchedule`)."""

    def __init__(self):
        self.t0_ns = None
        self.ts_ns = None
        self.last = None

    def observe(self, t: s.Tick) -> None:
        if t.is_stop() or t.is_lockstep() or t.header.sent_mono_ns == 0:
            return
        sim_ns = round(t.header.sim_time_s * 1e9)
        offset = t.header.sent_mono_ns - sim_ns
        self.t0_ns = offset if self.t0_ns is None else min(self.t0_ns, offset)
        if self.last is not None and t.header.tick == self.last[0] + 1:
            self.ts_ns = sim_ns - self.last[1]
        self.last = (t.header.tick, sim_ns)

    def next_due_ns(self):
        if self.last is None or self.t0_ns is None or self.ts_ns is None:
            return None
        return self.t0_ns + self.last[1] + self.ts_ns


def command_for(tick: s.Tick, my_id: int, token: int, demand, state_norm: float) -> s.Command:
    """Command k: `u = clip(demand, ±LIMIT_RAD)`, the demand before the limit kept beside it."""
    demand = [float(v) for v in demand]
    if len(demand) != s.N_INPUTS:
        raise ValueError(f"step returned {len(demand)} inputs, expected {s.N_INPUTS}")
    c = s.Command()
    c.header.tick = tick.header.tick
    c.header.sim_time_s = tick.header.sim_time_s
    c.header.run_token = token
    for i, d in enumerate(demand):
        c.demand_rad[i] = d
        c.u_rad[i] = min(max(d, -LIMIT_RAD), LIMIT_RAD) if d == d else d
    c.internal_state_norm = float(state_norm)
    c.controller_id = my_id
    return c


#: The environment variable that carries the run token (never the command line, which every
#: user of the machine can read); `wire::TOKEN_ENV` in Rust.
TOKEN_ENV = "HELIRIG_RUN_TOKEN"


def parse_protocol_args(argv, environ=None):
    """`--run ID --id N` (appended by the supervisor) and the run token from `TOKEN_ENV`;
    the rest of `argv` is the law's."""
    p = argparse.ArgumentParser(add_help=False)
    p.add_argument("--run", required=True)
    p.add_argument("--id", required=True, type=int)
    known, rest = p.parse_known_args(argv)
    env = os.environ if environ is None else environ
    if TOKEN_ENV not in env:
        raise SystemExit(f"{TOKEN_ENV} is not set (the supervisor sets it for every node)")
    known.token = int(env[TOKEN_ENV])
    return known, rest
