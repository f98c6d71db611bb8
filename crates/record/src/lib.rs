//! One tick of a run as recorded ([`TickRecord`]: what the loop saw and did), and the
//! `--record` file that holds a run's ticks ([`file`](mod@file): its writer and its public
//! reader). The in-process loop produces records directly; the multi-process supervisor
//! assembles them from the samples it subscribes to. [`EventKind`] names what its events are.

pub mod file;

/// What kind of thing happened in a run, for whoever shows its events (the supervisor hands
/// them out; the Rerun stream puts the safety net's on an entity of its own).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EventKind {
    /// The run started or stopped.
    Run,
    /// A swap started, happened or was refused.
    Swap,
    /// A fault was injected.
    Fault,
    /// A node died, or was restarted.
    Death,
    /// The safety net: its fallback started, or it tripped.
    Safety,
    /// Anything else (a key pressed).
    Note,
}

use serde::{Deserialize, Serialize};

/// Number of plant states recorded.
pub const N_STATES: usize = plant::model::N_STATES;

/// One tick.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TickRecord {
    /// Tick index k.
    pub tick: u64,
    /// k·Ts, s.
    pub sim_time_s: f64,
    /// Body-frame velocity reference `[u_r, v_r, w_r]` sent with the tick (world frame: the
    /// guidance output; body frame: the trajectory's velocity), ft/s.
    pub reference_ftps: [f64; 3],
    /// Measured `y = Hx + v`, ft/s.
    pub measured_ftps: [f64; 3],
    /// True state x\[k\].
    pub true_state: [f64; N_STATES],
    /// Estimate x̂\[k|k\].
    pub estimate: [f64; N_STATES],
    /// The command the active controller sent for tick k, rad (already limited to ±30°).
    pub command_rad: [f64; 4],
    /// What the controller's law asked for before its ±30° limit, rad (the paper's "control
    /// effort", which for LQGI exceeds the limits).
    pub demand_rad: [f64; 4],
    /// What the plant applied over tick k, rad.
    pub applied_rad: [f64; 4],
    /// The plant held the previous command (no fresh one in time).
    pub held: bool,
    /// Bit i: input i was clipped by the plant.
    pub saturated_mask: u32,
    /// The controller whose command was applied (wire id).
    pub controller_id: u32,
    /// Vehicle position (north, east, down) at tick k, ft.
    pub position_world_ft: [f64; 3],
    /// Attitude (φ, θ, ψ), rad.
    pub attitude_rad: [f64; 3],
    /// Target position (north, east, down) of the trajectory at tick k, ft.
    pub target_world_ft: [f64; 3],
    /// Tick sent → command applied, µs (0 where not measured: in-process, or a held tick).
    pub loop_latency_us: f64,
    /// Tick send time minus its deadline, µs (0 in lockstep and in-process).
    pub tick_jitter_us: f64,
    /// What the servos were asked for over tick k, rad (the command applied, or held).
    pub servo_demand_rad: [f64; 4],
    /// Bit i: servo i was at its rate limit over tick k.
    pub rate_limited_mask: u32,
    /// Bit i: channel i (u, v, w) of the measurement was dropped at tick k (a sensor dropout).
    pub dropped_mask: u32,
    /// The estimator's innovation at tick k (0 for a prediction), ft/s.
    pub innovation_ftps: [f64; 3],
    /// Its normalized innovation squared νᵀ S⁻¹ ν (0 for a prediction).
    pub nis: f64,
    /// Turbulence and discrete gusts of tick k, body axes, ft/s.
    pub gust_body_ftps: [f64; 3],
    /// Steady wind of tick k, north-east-down, ft/s.
    pub wind_ned_ftps: [f64; 3],
}
