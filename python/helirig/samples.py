"""ctypes mirrors of the `#[repr(C)]` samples of the Rust `wire` crate (crates/wire/src/samples.rs).

Each class has the Rust struct's fields in the Rust order with the same C types, and the
iceoryx2 type name of its Rust twin (`type_name()`), so iceoryx2 connects the two: it compares
the type name, size and alignment when a service is opened. `python/tests/test_layout.py`
checks every size, offset, field type and type name against what the helirig binary reports
(`helirig wire-layout`, computed there with `core::mem::offset_of!`).
"""

import ctypes

#: Version of the wire protocol (`wire::WIRE_VERSION`), the `helirig.wire_version` attribute.
WIRE_VERSION = 5
#: Capacity of the state arrays.
MAX_STATES = 16
#: Control inputs: lateral cyclic, longitudinal cyclic, pedal, collective (rad).
N_INPUTS = 4
#: Measured outputs: body velocities u, v, w (ft/s).
N_OUTPUTS = 3
#: Capacity of the controller-kind string of a swap request.
KIND_LEN = 16
#: Capacity of the reason string of a swap response.
REASON_LEN = 96
#: Capacity of the command line of a swap request (`helirig swap --to-command`).
COMMAND_LEN = 256

#: `Tick.flags`: the run is stopping; nodes finish this tick and exit.
TICK_FLAG_STOP = 1 << 0
#: `Tick.flags`: lockstep (no wall-clock deadlines).
TICK_FLAG_LOCKSTEP = 1 << 1
#: `Tick.flags` (fault injection): the plant publishes no Measurement for this tick.
TICK_FLAG_DROP_MEASUREMENT = 1 << 2
#: `Tick.flags` bits 8..16: command delay in ticks (fault injection).
TICK_DELAY_SHIFT = 8
#: Mask of the delay field after shifting.
TICK_DELAY_MASK = 0xFF
#: `Estimate.flags`: the measurement was dropped; the estimate is a prediction, no update.
ESTIMATE_FLAG_PREDICTED = 1 << 0

#: `Control.kind` values (`wire::ControlKind`).
CONTROL_STOP = 1

_f64 = ctypes.c_double
_u64 = ctypes.c_uint64
_u32 = ctypes.c_uint32
_u8 = ctypes.c_uint8


class _Sample(ctypes.Structure):
    """A wire sample: its iceoryx2 type name is `helirig.<class name>`, as in Rust."""

    @classmethod
    def type_name(cls) -> str:
        """The iceoryx2 type name (`#[type_name("helirig.…")]` of the Rust struct)."""
        return "helirig." + cls.__name__


class SampleHeader(_Sample):
    """Common header of every sample."""

    _fields_ = [
        ("tick", _u64),  # tick index k (t = k·Ts)
        ("sim_time_s", _f64),  # simulated time of the tick, s
        ("sent_mono_ns", _u64),  # CLOCK_MONOTONIC send time, ns
        ("run_token", _u64),  # per-run token; other tokens are rejected
    ]


class Tick(_Sample):
    """Supervisor → all: start of tick k (reference, injected noise, active controller)."""

    _fields_ = [
        ("header", SampleHeader),
        ("reference_body_ftps", _f64 * N_OUTPUTS),
        ("process_noise", _f64 * MAX_STATES),
        ("measurement_noise_ftps", _f64 * N_OUTPUTS),
        ("process_noise_len", _u32),
        ("active_controller_id", _u32),
        ("flags", _u32),
        ("shadow_controller_id", _u32),
        ("sensor_dropout_mask", _u32),  # bit i: channel i's sensor delivers nothing
        ("fallback_controller_id", _u32),  # the warm fallback's id, 0 if none
        ("gust_body_ftps", _f64 * N_OUTPUTS),  # turbulence + discrete gusts, body axes
        ("gust_roll_radps", _f64),  # roll-rate turbulence (recorded, not applied)
        ("wind_ned_ftps", _f64 * 3),  # steady wind, NED
        ("sensor_drift_draws", _f64 * N_OUTPUTS),  # unit normals for the sensors' drift
    ]

    def is_stop(self) -> bool:
        """True if the STOP flag is set."""
        return bool(self.flags & TICK_FLAG_STOP)

    def is_lockstep(self) -> bool:
        """True if the run steps in lockstep."""
        return bool(self.flags & TICK_FLAG_LOCKSTEP)


class Measurement(_Sample):
    """Plant → estimator and controllers: the sensors' outputs y_k (ft/s); bit i of
    `dropped_mask` set: channel i delivered nothing (its value is the last one delivered)."""

    _fields_ = [
        ("header", SampleHeader),
        ("y_body_ftps", _f64 * N_OUTPUTS),
        ("dropped_mask", _u32),
        ("_reserved", _u32),
    ]


class Truth(_Sample):
    """Plant → supervisor and full-state controllers: the true state and the applied input."""

    _fields_ = [
        ("header", SampleHeader),
        ("x", _f64 * MAX_STATES),
        ("position_world_ft", _f64 * 3),
        ("attitude_rad", _f64 * 3),
        ("applied_u_rad", _f64 * N_INPUTS),
        ("servo_demand_rad", _f64 * N_INPUTS),
        ("applied_from_tick", _u64),
        ("applied_mono_ns", _u64),
        ("n_states", _u32),
        ("held", _u32),
        ("saturated_mask", _u32),
        ("rate_limited_mask", _u32),
    ]


class Estimate(_Sample):
    """Estimator → controllers: the Kalman estimate x̂_k."""

    _fields_ = [
        ("header", SampleHeader),
        ("x_hat", _f64 * MAX_STATES),
        ("p_diag", _f64 * MAX_STATES),
        ("innovation_ftps", _f64 * N_OUTPUTS),
        ("nis", _f64),  # normalized innovation squared
        ("n_states", _u32),
        ("flags", _u32),  # ESTIMATE_FLAG_*
    ]


class Command(_Sample):
    """Controller → plant: the command u_k (rad) of controller `controller_id`."""

    _fields_ = [
        ("header", SampleHeader),
        ("u_rad", _f64 * N_INPUTS),
        ("demand_rad", _f64 * N_INPUTS),
        ("internal_state_norm", _f64),
        ("controller_id", _u32),
        ("_reserved", _u32),
    ]


class Control(_Sample):
    """Supervisor → nodes: a lifecycle order for one controller id (0: all)."""

    _fields_ = [
        ("header", SampleHeader),
        ("from_tick", _u64),
        ("kind", _u32),
        ("controller_id", _u32),
    ]


class SwapRequest(_Sample):
    """`helirig swap` → supervisor: swap to a controller (NUL-padded name or command line)."""

    _fields_ = [
        ("kind", _u8 * KIND_LEN),
        ("command", _u8 * COMMAND_LEN),
    ]


class SwapResponse(_Sample):
    """Supervisor → `helirig swap`: the outcome of a swap request."""

    _fields_ = [
        ("tick", _u64),
        ("from_kind", _u8 * KIND_LEN),
        ("to_kind", _u8 * KIND_LEN),
        ("reason", _u8 * REASON_LEN),
        ("ok", _u32),
        ("_reserved", _u32),
    ]


#: Every sample mirrored here, in the order of crates/wire/src/samples.rs.
ALL = [
    SampleHeader,
    Tick,
    Measurement,
    Truth,
    Estimate,
    Command,
    Control,
    SwapRequest,
    SwapResponse,
]


def copy(sample_ptr, cls):
    """A private copy of a received sample (the shared-memory slot is given back after)."""
    out = cls()
    ctypes.memmove(ctypes.byref(out), sample_ptr, ctypes.sizeof(cls))
    return out


def is_finite(values) -> bool:
    """True if every value is finite (NaN and ±inf are rejected, as the Rust nodes do)."""
    return all(v == v and v not in (float("inf"), float("-inf")) for v in values)
