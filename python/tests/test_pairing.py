"""The protocol logic without IPC: Tick k is paired with the measurement of tick k only,
bumpless tracking waits for Truth k and ends at the first active tick, foreign or non-finite
samples are rejected and counted, commands are clipped to ±30° with the demand kept, and the
real-time schedule is learnt from the earliest tick (the cases of the Rust unit tests)."""

import math

import pytest

from helirig import logic
from helirig import samples as s

TOKEN = 42


def tick(k, active=1, token=TOKEN, sent_ns=0, lockstep=False, ref=(1.0, 2.0, 3.0)):
    t = s.Tick()
    t.header.tick, t.header.sim_time_s, t.header.run_token = k, k * 0.01, token
    t.header.sent_mono_ns = sent_ns
    t.reference_body_ftps[:] = ref
    t.active_controller_id = active
    t.flags = s.TICK_FLAG_LOCKSTEP if lockstep else 0
    return t


def truth(k, x=(0.5,) * 13, applied=(0.1, 0.2, 0.3, 0.4), token=TOKEN):
    x_ = s.Truth()
    x_.header.tick, x_.header.run_token = k, token
    x_.x[: len(x)] = x
    x_.n_states = len(x)
    x_.applied_u_rad[:] = applied
    return x_


def estimate(k, x_hat=(0.25,) * 13):
    e = s.Estimate()
    e.header.tick, e.header.run_token = k, TOKEN
    e.x_hat[: len(x_hat)] = x_hat
    e.n_states = len(x_hat)
    return e


def test_a_tick_is_commanded_only_with_the_measurement_of_that_tick():
    p = logic.Pairing(1, TOKEN, "true_state", bumpless=False)
    p.on_tick(tick(5))
    p.on_truth(truth(4))
    assert p.ready() is None, "Truth 4 does not go with Tick 5"
    p.on_truth(truth(5))
    t, m, u_last = p.ready()
    assert t.header.tick == 5 and len(m) == 13 and m[0] == 0.5
    assert list(u_last) == [0.1, 0.2, 0.3, 0.4]
    p.commanded(5)
    assert p.ready() is None, "one command per tick"
    assert p.counters == {"rejected": 0, "gaps": 0, "commands": 1, "held_measurements": 0}


def test_an_estimate_law_ignores_truth_states_and_counts_gaps():
    p = logic.Pairing(1, TOKEN, "estimate", bumpless=False)
    p.on_tick(tick(1))
    p.on_truth(truth(1))
    assert p.ready() is None
    p.on_estimate(estimate(1))
    assert p.ready()[1][0] == 0.25
    p.commanded(1)
    p.on_tick(tick(3))
    p.on_estimate(estimate(3))
    assert p.ready() is not None
    p.commanded(3)
    assert p.counters["gaps"] == 1


def test_foreign_tokens_and_non_finite_samples_are_rejected():
    p = logic.Pairing(1, TOKEN, "true_state", bumpless=False)
    p.on_tick(tick(1, token=7))
    p.on_tick(tick(1, ref=(math.nan, 0.0, 0.0)))
    p.on_truth(truth(1, x=(math.inf,) * 13))
    assert p.tick is None and p.measured is None
    assert p.counters["rejected"] == 3


def test_bumpless_tracking_waits_for_truth_and_ends_at_the_first_active_tick():
    p = logic.Pairing(2, TOKEN, "estimate", bumpless=True)
    p.on_tick(tick(10, active=1))
    p.on_estimate(estimate(10))
    assert p.ready() is None, "tracking needs the applied input of Truth 10"
    p.on_truth(truth(10))
    _, _, u_last = p.ready()
    assert u_last is not None
    p.commanded(10)
    assert p.tracking(), "still in shadow: tick 10 named controller 1 active"
    p.on_tick(tick(11, active=2))
    p.on_estimate(estimate(11))
    p.on_truth(truth(11))
    p.commanded(11)
    assert not p.tracking()
    p.on_tick(tick(12, active=2))
    p.on_estimate(estimate(12))
    assert p.ready() is not None, "after the flip no Truth is waited for"


def test_commands_are_clipped_and_keep_the_demand():
    c = logic.command_for(tick(3), 4, TOKEN, [1.0, -1.0, 0.1, -0.2], 2.5)
    lim = 30.0 * math.pi / 180.0
    assert list(c.u_rad) == [lim, -lim, 0.1, -0.2]
    assert list(c.demand_rad) == [1.0, -1.0, 0.1, -0.2]
    assert (c.header.tick, c.controller_id, c.header.run_token) == (3, 4, TOKEN)
    assert c.internal_state_norm == 2.5
    with pytest.raises(ValueError, match="expected 4"):
        logic.command_for(tick(3), 4, TOKEN, [0.0] * 3, 0.0)


def test_the_schedule_comes_from_the_earliest_tick_and_the_period():
    sch = logic.TickSchedule()
    assert sch.next_due_ns() is None
    sch.observe(tick(0, sent_ns=1_000_000_500))
    assert sch.next_due_ns() is None, "one tick gives no period"
    sch.observe(tick(1, sent_ns=1_010_300_000))
    sch.observe(tick(2, sent_ns=1_020_000_200))
    assert sch.next_due_ns() == 1_030_000_200
    sch.observe(tick(3, sent_ns=1_031_000_000))
    assert sch.next_due_ns() == 1_040_000_200, "a late tick does not move it"
    lock = logic.TickSchedule()
    for k in range(3):
        lock.observe(tick(k, sent_ns=1_000_000 + k, lockstep=True))
    assert lock.next_due_ns() is None


def test_the_supervisors_arguments_are_taken_and_the_rest_left_to_the_law():
    known, rest = logic.parse_protocol_args(
        ["--gains", "lqi.json", "--run", "r1", "--id", "3"], {logic.TOKEN_ENV: "9"}
    )
    assert (known.run, known.token, known.id) == ("r1", 9, 3)
    assert rest == ["--gains", "lqi.json"]


def test_an_unknown_measurement_source_is_refused():
    with pytest.raises(ValueError, match="measures"):
        logic.Pairing(1, TOKEN, "position", bumpless=False)


def test_an_outputs_law_holds_a_dropped_channel_at_its_last_delivered_value():
    p = logic.Pairing(1, TOKEN, "outputs", bumpless=False)
    m = s.Measurement()
    m.header.run_token = TOKEN
    m.header.tick = 1
    m.y_body_ftps[:] = [1.0, 2.0, 3.0]
    p.on_measurement(m)
    assert list(p.measured[1]) == [1.0, 2.0, 3.0]
    m.header.tick = 2
    m.y_body_ftps[:] = [9.0, 9.0, 9.0]
    m.dropped_mask = 0b010  # v dropped: held at 2.0, as controller::runtime::MeasurementHold
    p.on_measurement(m)
    assert list(p.measured[1]) == [9.0, 2.0, 9.0]
    assert p.counters["held_measurements"] == 1
