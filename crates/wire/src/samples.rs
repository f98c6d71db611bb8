//! The `#[repr(C)]` samples that cross process boundaries, with their fixed sizes checked at compile time.
//!
//! Every struct is laid out without implicit padding (explicit `_reserved` fields instead), so a
//! program in another language can mirror it field by field. Unused array slots are zero.

pub use crate::fixed_str::{decode_fixed_str, encode_fixed_str};
use iceoryx2::prelude::ZeroCopySend;

/// Version of the wire protocol. Bump it whenever a sample's layout or meaning changes; it is
/// stored as the `helirig.wire_version` attribute of every service and checked on open.
pub const WIRE_VERSION: u32 = 5;
// Version 2: `Tick::shadow_controller_id` (was reserved), fault flags and delay in `Tick::flags`.
// Version 3: `SwapRequest::command` (a controller program to swap to).
// Version 4: no layout change (the controller's exit report).
// Version 5: the air, the sensors and the fallback: `Tick::{sensor_dropout_mask,
// fallback_controller_id, gust_body_ftps, gust_roll_radps, wind_ned_ftps,
// sensor_drift_draws}`, `Measurement::dropped_mask`, `Truth::{servo_demand_rad,
// rate_limited_mask}` (was reserved), `Estimate::{flags, nis}` (`flags` was reserved).

/// Capacity of the state arrays in samples (the R-50 model has 13 states).
pub const MAX_STATES: usize = 16;

/// Number of control inputs: lateral cyclic, longitudinal cyclic, pedal, collective (rad).
pub const N_INPUTS: usize = 4;

/// Number of measured outputs: body velocities u, v, w (ft/s).
pub const N_OUTPUTS: usize = 3;

/// `Tick::flags` bit: the run is stopping; nodes finish this tick and exit.
pub const TICK_FLAG_STOP: u32 = 1 << 0;

/// `Tick::flags` bit: the run is in lockstep mode (no wall-clock deadlines).
pub const TICK_FLAG_LOCKSTEP: u32 = 1 << 1;

/// `Tick::flags` bit (fault injection): the plant publishes no Measurement for this tick.
pub const TICK_FLAG_DROP_MEASUREMENT: u32 = 1 << 2;

/// `Tick::flags` bits 8..16 (fault injection): the plant applies the active controller's command
/// of tick k − n instead of tick k (a transport delay of n ticks); 0 = no delay.
pub const TICK_DELAY_SHIFT: u32 = 8;

/// Mask of the delay field in `Tick::flags` (after shifting by [`TICK_DELAY_SHIFT`]).
pub const TICK_DELAY_MASK: u32 = 0xff;

/// `Estimate::flags` bit: the measurement of this tick was dropped (a sensor dropout), so the
/// estimate is the filter's prediction without a measurement update, and its innovation is 0.
pub const ESTIMATE_FLAG_PREDICTED: u32 = 1 << 0;

/// Capacity of the controller-kind string in swap requests (`"lqi"`, `"hinf"`, ...).
pub const KIND_LEN: usize = 16;

/// Capacity of the reason string in swap responses.
pub const REASON_LEN: usize = 96;

/// Capacity of the command line in swap requests (`helirig swap --to-command`).
pub const COMMAND_LEN: usize = 256;

fn all_finite(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite())
}

/// Common header of every sample.
#[derive(
    Debug, Clone, Copy, Default, PartialEq, ZeroCopySend, bytemuck::Pod, bytemuck::Zeroable,
)]
#[repr(C)]
#[type_name("helirig.SampleHeader")]
pub struct SampleHeader {
    /// Tick index k (t = k·Ts).
    pub tick: u64,
    /// Simulated time of the tick, s.
    pub sim_time_s: f64,
    /// CLOCK_MONOTONIC time at which the sample was sent, ns (see [`crate::clock::mono_now_ns`]).
    pub sent_mono_ns: u64,
    /// Per-run token issued by the supervisor; samples with another token are rejected.
    pub run_token: u64,
}

impl SampleHeader {
    /// A header for tick `tick` at `sim_time_s`, stamped with the current monotonic time.
    pub fn new(tick: u64, sim_time_s: f64, run_token: u64) -> Self {
        Self {
            tick,
            sim_time_s,
            sent_mono_ns: crate::clock::mono_now_ns(),
            run_token,
        }
    }

    /// Re-stamps `sent_mono_ns` with the current monotonic time (call right before sending).
    pub fn stamp(&mut self) {
        self.sent_mono_ns = crate::clock::mono_now_ns();
    }

    /// True if the floating-point fields are finite.
    pub fn is_finite(&self) -> bool {
        self.sim_time_s.is_finite()
    }
}

/// Supervisor → all: start of tick k (reference, injected noise, active controller).
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
#[type_name("helirig.Tick")]
pub struct Tick {
    /// Common header.
    pub header: SampleHeader,
    /// Velocity reference r_k in body axes (u, v, w), ft/s.
    pub reference_body_ftps: [f64; N_OUTPUTS],
    /// Process noise w_k; the first `process_noise_len` entries are used.
    pub process_noise: [f64; MAX_STATES],
    /// Measurement noise v_k on (u, v, w), ft/s.
    pub measurement_noise_ftps: [f64; N_OUTPUTS],
    /// Number of used entries in `process_noise` (N_INPUTS when noise enters at the inputs).
    pub process_noise_len: u32,
    /// Id of the controller whose commands the plant applies at this tick.
    pub active_controller_id: u32,
    /// Bit set of `TICK_FLAG_*` (and the command delay, see [`TICK_DELAY_SHIFT`]).
    pub flags: u32,
    /// Id of the second legitimate controller at this tick (the shadow during a swap, or the
    /// old controller until it has exited); 0 if none. Commands from any id other than the
    /// active and this one (and the fallback's) are rejected and counted.
    pub shadow_controller_id: u32,
    /// Bit i set: the sensor of channel i (u, v, w) delivers no value at this tick (a sensor
    /// dropout, decided by the supervisor); the plant flags it in the Measurement.
    pub sensor_dropout_mask: u32,
    /// Id of the warm fallback controller, running in shadow while another flies (the safety
    /// net); 0 if none. Its commands are legitimate but applied only once it is active.
    pub fallback_controller_id: u32,
    /// The air's velocity from turbulence and discrete gusts, body axes (u, v, w), ft/s, held
    /// over the tick; the plant's aerodynamics see `x − (gust + wind)`.
    pub gust_body_ftps: [f64; N_OUTPUTS],
    /// Roll-rate turbulence (the spanwise gradient of w), rad/s; carried for the record, not
    /// applied to this model (docs/atmosphere.md says why).
    pub gust_roll_radps: f64,
    /// Steady wind, the air's velocity over the ground in north-east-down axes, ft/s; the plant
    /// turns it into body axes with its own attitude.
    pub wind_ned_ftps: [f64; 3],
    /// Unit normal draws for the sensors' Gauss–Markov drift on (u, v, w) (the supervisor owns
    /// the run's randomness).
    pub sensor_drift_draws: [f64; N_OUTPUTS],
}

impl Tick {
    /// A tick with zero reference, noise and air.
    pub fn new(header: SampleHeader, active_controller_id: u32) -> Self {
        Self {
            header,
            reference_body_ftps: [0.0; N_OUTPUTS],
            process_noise: [0.0; MAX_STATES],
            measurement_noise_ftps: [0.0; N_OUTPUTS],
            process_noise_len: 0,
            active_controller_id,
            flags: 0,
            shadow_controller_id: 0,
            sensor_dropout_mask: 0,
            fallback_controller_id: 0,
            gust_body_ftps: [0.0; N_OUTPUTS],
            gust_roll_radps: 0.0,
            wind_ned_ftps: [0.0; 3],
            sensor_drift_draws: [0.0; N_OUTPUTS],
        }
    }

    /// The command delay of this tick, ticks (fault injection; 0 normally).
    pub fn command_delay(&self) -> u64 {
        u64::from((self.flags >> TICK_DELAY_SHIFT) & TICK_DELAY_MASK)
    }

    /// True if the plant must drop this tick's measurement (fault injection).
    pub fn drops_measurement(&self) -> bool {
        self.flags & TICK_FLAG_DROP_MEASUREMENT != 0
    }

    /// The used part of `process_noise` (clamped to `MAX_STATES`).
    pub fn process_noise(&self) -> &[f64] {
        &self.process_noise[..(self.process_noise_len as usize).min(MAX_STATES)]
    }

    /// True if the STOP flag is set.
    pub fn is_stop(&self) -> bool {
        self.flags & TICK_FLAG_STOP != 0
    }

    /// True if the run steps in lockstep (no real-time schedule).
    pub fn is_lockstep(&self) -> bool {
        self.flags & TICK_FLAG_LOCKSTEP != 0
    }

    /// True if every floating-point field is finite and `process_noise_len` is in range.
    pub fn is_finite(&self) -> bool {
        self.header.is_finite()
            && all_finite(&self.reference_body_ftps)
            && all_finite(&self.process_noise)
            && all_finite(&self.measurement_noise_ftps)
            && all_finite(&self.gust_body_ftps)
            && self.gust_roll_radps.is_finite()
            && all_finite(&self.wind_ned_ftps)
            && all_finite(&self.sensor_drift_draws)
            && (self.process_noise_len as usize) <= MAX_STATES
    }
}

/// Plant → estimator (and controllers): the sensors' outputs of y_k = H x_k + v_k (with their
/// bias, drift, quantization and latency), and which channels delivered nothing.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
#[type_name("helirig.Measurement")]
pub struct Measurement {
    /// Common header.
    pub header: SampleHeader,
    /// Measured body velocities (u, v, w), ft/s. A dropped channel carries the last value it
    /// delivered (0 before its first), never NaN: read `dropped_mask` first.
    pub y_body_ftps: [f64; N_OUTPUTS],
    /// Bit i set: channel i (u, v, w) delivered no value at this tick (a sensor dropout).
    pub dropped_mask: u32,
    /// Reserved, zero.
    pub _reserved: u32,
}

impl Measurement {
    /// A measurement with the given outputs, every channel delivered.
    pub fn new(header: SampleHeader, y_body_ftps: [f64; N_OUTPUTS]) -> Self {
        Self {
            header,
            y_body_ftps,
            dropped_mask: 0,
            _reserved: 0,
        }
    }

    /// Whether any channel delivered nothing at this tick.
    pub fn any_dropped(&self) -> bool {
        self.dropped_mask & ((1 << N_OUTPUTS) - 1) != 0
    }

    /// True if every floating-point field is finite.
    pub fn is_finite(&self) -> bool {
        self.header.is_finite() && all_finite(&self.y_body_ftps)
    }
}

/// Plant → supervisor (and full-state controllers): the true state and what was applied.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
#[type_name("helirig.Truth")]
pub struct Truth {
    /// Common header.
    pub header: SampleHeader,
    /// True state x_k; the first `n_states` entries are used.
    pub x: [f64; MAX_STATES],
    /// Vehicle position in the world frame (x, y, z), ft.
    pub position_world_ft: [f64; 3],
    /// Attitude (φ, θ, ψ), rad.
    pub attitude_rad: [f64; 3],
    /// Input applied over the last step (lat, lon, ped, col), rad: the servos' output, within
    /// their position limits.
    pub applied_u_rad: [f64; N_INPUTS],
    /// What the servos were asked for over the last step, rad: the command applied (or held).
    pub servo_demand_rad: [f64; N_INPUTS],
    /// Tick of the `Command` that `applied_u_rad` came from.
    pub applied_from_tick: u64,
    /// CLOCK_MONOTONIC time at which the plant applied that command, ns.
    pub applied_mono_ns: u64,
    /// Number of used entries in `x`.
    pub n_states: u32,
    /// 1 if the plant held the previous command (deadline miss or rejected command), else 0.
    pub held: u32,
    /// Bit i set if input i was at its position limit.
    pub saturated_mask: u32,
    /// Bit i set if servo i was at its rate limit.
    pub rate_limited_mask: u32,
}

impl Truth {
    /// A truth sample with the given state (truncated to `MAX_STATES`), everything else zero.
    pub fn new(header: SampleHeader, x: &[f64]) -> Self {
        let mut s = Self {
            header,
            x: [0.0; MAX_STATES],
            position_world_ft: [0.0; 3],
            attitude_rad: [0.0; 3],
            applied_u_rad: [0.0; N_INPUTS],
            servo_demand_rad: [0.0; N_INPUTS],
            applied_from_tick: 0,
            applied_mono_ns: 0,
            n_states: 0,
            held: 0,
            saturated_mask: 0,
            rate_limited_mask: 0,
        };
        let n = x.len().min(MAX_STATES);
        s.x[..n].copy_from_slice(&x[..n]);
        s.n_states = n as u32;
        s
    }

    /// The used part of `x`.
    pub fn x(&self) -> &[f64] {
        &self.x[..(self.n_states as usize).min(MAX_STATES)]
    }

    /// True if every floating-point field is finite and `n_states` is in range.
    pub fn is_finite(&self) -> bool {
        self.header.is_finite()
            && all_finite(&self.x)
            && all_finite(&self.position_world_ft)
            && all_finite(&self.attitude_rad)
            && all_finite(&self.applied_u_rad)
            && all_finite(&self.servo_demand_rad)
            && (self.n_states as usize) <= MAX_STATES
    }
}

/// Estimator → controllers: the Kalman estimate x̂_k.
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
#[type_name("helirig.Estimate")]
pub struct Estimate {
    /// Common header.
    pub header: SampleHeader,
    /// State estimate x̂_k; the first `n_states` entries are used.
    pub x_hat: [f64; MAX_STATES],
    /// Diagonal of the error covariance P_k.
    pub p_diag: [f64; MAX_STATES],
    /// Innovation y_k − H x̂_k⁻ on (u, v, w), ft/s (0 for a predicted estimate).
    pub innovation_ftps: [f64; N_OUTPUTS],
    /// Normalized innovation squared νᵀ S⁻¹ ν, S = H P⁻ Hᵀ + V (χ² with 3 degrees of freedom
    /// when the filter's model is right; 0 for a predicted estimate).
    pub nis: f64,
    /// Number of used entries in `x_hat` and `p_diag`.
    pub n_states: u32,
    /// Bit set of `ESTIMATE_FLAG_*`.
    pub flags: u32,
}

impl Estimate {
    /// An estimate with the given state and covariance diagonal (truncated to `MAX_STATES`).
    pub fn new(header: SampleHeader, x_hat: &[f64], p_diag: &[f64]) -> Self {
        let mut s = Self {
            header,
            x_hat: [0.0; MAX_STATES],
            p_diag: [0.0; MAX_STATES],
            innovation_ftps: [0.0; N_OUTPUTS],
            nis: 0.0,
            n_states: 0,
            flags: 0,
        };
        let n = x_hat.len().min(MAX_STATES);
        s.x_hat[..n].copy_from_slice(&x_hat[..n]);
        let m = p_diag.len().min(MAX_STATES);
        s.p_diag[..m].copy_from_slice(&p_diag[..m]);
        s.n_states = n as u32;
        s
    }

    /// The used part of `x_hat`.
    pub fn x_hat(&self) -> &[f64] {
        &self.x_hat[..(self.n_states as usize).min(MAX_STATES)]
    }

    /// True if every floating-point field is finite and `n_states` is in range.
    pub fn is_finite(&self) -> bool {
        self.header.is_finite()
            && all_finite(&self.x_hat)
            && all_finite(&self.p_diag)
            && all_finite(&self.innovation_ftps)
            && self.nis.is_finite()
            && (self.n_states as usize) <= MAX_STATES
    }

    /// Whether the estimate is a prediction without a measurement update (a dropout).
    pub fn is_predicted(&self) -> bool {
        self.flags & ESTIMATE_FLAG_PREDICTED != 0
    }
}

/// Controller → plant: the command u_k (several controllers publish; the plant applies the active one).
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
#[type_name("helirig.Command")]
pub struct Command {
    /// Common header.
    pub header: SampleHeader,
    /// Commanded inputs (lat, lon, ped, col), rad, before the plant's saturation.
    pub u_rad: [f64; N_INPUTS],
    /// What the control law asked for before the controller's own ±30° limit, rad.
    pub demand_rad: [f64; N_INPUTS],
    /// A norm of the controller's internal state (for bumpless-transfer consistency checks).
    pub internal_state_norm: f64,
    /// Id of the publishing controller (assigned by the supervisor).
    pub controller_id: u32,
    /// Reserved, zero.
    pub _reserved: u32,
}

impl Command {
    /// A command from controller `controller_id`.
    pub fn new(header: SampleHeader, controller_id: u32, u_rad: [f64; N_INPUTS]) -> Self {
        Self {
            header,
            u_rad,
            demand_rad: u_rad,
            internal_state_norm: 0.0,
            controller_id,
            _reserved: 0,
        }
    }

    /// True if every floating-point field is finite.
    pub fn is_finite(&self) -> bool {
        self.header.is_finite()
            && all_finite(&self.u_rad)
            && all_finite(&self.demand_rad)
            && self.internal_state_norm.is_finite()
    }
}

/// Size of [`SampleHeader`], bytes.
pub const SAMPLE_HEADER_SIZE: usize = 32;
/// Size of [`Tick`], bytes.
pub const TICK_SIZE: usize = 312;
/// Size of [`Measurement`], bytes.
pub const MEASUREMENT_SIZE: usize = 64;
/// Size of [`Truth`], bytes.
pub const TRUTH_SIZE: usize = 304;
/// Size of [`Estimate`], bytes.
pub const ESTIMATE_SIZE: usize = 328;
/// Size of [`Command`], bytes.
pub const COMMAND_SIZE: usize = 112;

const _: () = {
    use core::mem::{align_of, size_of};
    assert!(size_of::<SampleHeader>() == SAMPLE_HEADER_SIZE);
    assert!(size_of::<Tick>() == TICK_SIZE);
    assert!(size_of::<Measurement>() == MEASUREMENT_SIZE);
    assert!(size_of::<Truth>() == TRUTH_SIZE);
    assert!(size_of::<Estimate>() == ESTIMATE_SIZE);
    assert!(size_of::<Command>() == COMMAND_SIZE);
    assert!(align_of::<Tick>() == 8);
    assert!(align_of::<Measurement>() == 8);
    assert!(align_of::<Truth>() == 8);
    assert!(align_of::<Estimate>() == 8);
    assert!(align_of::<Command>() == 8);
};
