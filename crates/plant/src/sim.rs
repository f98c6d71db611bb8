//! The plant's logic, without IPC or clock: the discrete R-50 state, the servos between the
//! command and the input, process noise, the air (gusts and wind) through the aerodynamic
//! derivatives, the sensors between the state and the measurement, the zero-order hold of a
//! missed command, and the integration of position and attitude for the 3-D path.

use crate::model::{N_INPUTS, N_OUTPUTS, ix};
use crate::sensor::{Sensor, SensorBankSettings, SensorError};
use crate::servo::{ServoBank, ServoBankSettings, ServoError};
use lti::StateSpace;
use nalgebra::{DMatrix, DVector};

pub use crate::model::INPUT_LIMIT_RAD;

/// Where process noise enters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProcessNoiseEntry {
    /// At the inputs: Γ = G, one channel per input (the default).
    Inputs,
    /// On every state: Γ = I.
    AllStates,
}

impl ProcessNoiseEntry {
    /// Γ for a discrete plant.
    pub fn gamma(self, plant: &StateSpace) -> DMatrix<f64> {
        match self {
            Self::Inputs => plant.b().clone(),
            Self::AllStates => DMatrix::identity(plant.n_states(), plant.n_states()),
        }
    }
}

/// What the plant applied at one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Applied {
    /// The servos' output, applied over this sample, rad.
    pub u_rad: [f64; N_INPUTS],
    /// What the servos were asked for: the command (or the held one), rad.
    pub demand_rad: [f64; N_INPUTS],
    /// True if no fresh command arrived and the last one was held.
    pub held: bool,
    /// Bit i set when input i was at its position limit (±30° by default).
    pub saturated_mask: u32,
    /// Bit i set when servo i was at its rate limit.
    pub rate_limited_mask: u32,
}

/// The air over one tick, as the supervisor sends it: held over the sample.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AirInput {
    /// Turbulence and discrete gusts, body axes (u, v, w), ft/s.
    pub gust_body_ftps: [f64; 3],
    /// Steady wind, north-east-down, ft/s (turned into body axes with the plant's attitude).
    pub wind_ned_ftps: [f64; 3],
}

/// The sensors' part of one tick, as the supervisor sends it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SensorInput {
    /// Unit normal draws of the drift, (u, v, w).
    pub drift_draws: [f64; N_OUTPUTS],
    /// Bit i set: channel i delivers nothing at this tick.
    pub dropout_mask: u32,
}

/// What the sensors delivered at one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// The measurement (u, v, w), ft/s; a dropped channel carries its last delivered value.
    pub y_ftps: [f64; N_OUTPUTS],
    /// Bit i set: channel i delivered nothing new.
    pub dropped_mask: u32,
}

/// The plant's servos and sensors, as a run's configuration gives them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Instruments {
    /// `[servo.*]`.
    pub servos: ServoBankSettings,
    /// `[sensor.*]`.
    pub sensors: SensorBankSettings,
}

/// Servos or sensors that could not be built from their settings.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InstrumentError {
    /// A servo.
    #[error(transparent)]
    Servo(#[from] ServoError),
    /// A sensor.
    #[error(transparent)]
    Sensor(#[from] SensorError),
}

/// The plant's state between ticks.
#[derive(Debug, Clone)]
pub struct PlantSim {
    f: DMatrix<f64>,
    g: DMatrix<f64>,
    gamma: DMatrix<f64>,
    h: DMatrix<f64>,
    ts_s: f64,
    /// G_g: the air's entry (n×3), zero when the model gives none.
    gust: DMatrix<f64>,
    servos: ServoBank,
    sensors: [Sensor; N_OUTPUTS],
    x: DVector<f64>,
    position_world_ft: [f64; 3],
    psi_rad: f64,
    last_demand_rad: [f64; N_INPUTS],
    /// Reused between ticks so that a tick allocates nothing (each product is computed with
    /// `mul_to`, which is what `*` does, so the bits are those of the plain expression).
    scratch: Scratch,
}

/// Buffers of one tick's products.
#[derive(Debug, Clone)]
struct Scratch {
    /// x\[k+1\] while it is summed.
    next: DVector<f64>,
    /// One product of a matrix and a tick's vector (n).
    product: DVector<f64>,
    /// u\[k\] (4).
    u: DVector<f64>,
    /// w\[k\] (columns of Γ).
    w: DVector<f64>,
    /// The air in body axes (3).
    air: DVector<f64>,
    /// H x\[k\] (3).
    y: DVector<f64>,
}

impl Scratch {
    fn new(n_states: usize, n_noise: usize) -> Self {
        Self {
            next: DVector::zeros(n_states),
            product: DVector::zeros(n_states),
            u: DVector::zeros(N_INPUTS),
            w: DVector::zeros(n_noise),
            air: DVector::zeros(3),
            y: DVector::zeros(N_OUTPUTS),
        }
    }
}

impl PlantSim {
    /// A plant at rest (x = 0) at the origin, for the discrete model `plant` (F, G, H), with
    /// ideal servos and sensors and no entry for the air.
    pub fn new(plant: &StateSpace, noise_entry: ProcessNoiseEntry) -> Self {
        let ts_s = plant.ts_s().unwrap_or(0.01);
        let gamma = noise_entry.gamma(plant);
        Self {
            scratch: Scratch::new(plant.n_states(), gamma.ncols()),
            f: plant.a().clone(),
            g: plant.b().clone(),
            gamma,
            h: plant.c().clone(),
            ts_s,
            gust: DMatrix::zeros(plant.n_states(), 3),
            servos: ServoBank::ideal(ts_s),
            sensors: [Sensor::ideal(), Sensor::ideal(), Sensor::ideal()],
            x: DVector::zeros(plant.n_states()),
            position_world_ft: [0.0; 3],
            psi_rad: 0.0,
            last_demand_rad: [0.0; N_INPUTS],
        }
    }

    /// The same plant with the air entering through `gust_input` (G_g, n×3, from
    /// [`crate::R50Model::discretize_gust_input`]) and the servos and sensors of `instruments`.
    ///
    /// # Errors
    /// [`InstrumentError`] for a servo or sensor setting out of range.
    pub fn with_instruments(
        mut self,
        gust_input: DMatrix<f64>,
        instruments: &Instruments,
    ) -> Result<Self, InstrumentError> {
        let s = &instruments.sensors;
        self.gust = gust_input;
        self.servos = ServoBank::new(&instruments.servos, self.ts_s)?;
        self.sensors = [
            Sensor::new(&s.u, self.ts_s, "u")?,
            Sensor::new(&s.v, self.ts_s, "v")?,
            Sensor::new(&s.w, self.ts_s, "w")?,
        ];
        Ok(self)
    }

    /// The servos (their rate-limit time, for the summary).
    pub fn servos(&self) -> &ServoBank {
        &self.servos
    }

    /// Number of process-noise channels (columns of Γ).
    pub fn n_process_noise(&self) -> usize {
        self.gamma.ncols()
    }

    /// The true state x\[k\].
    pub fn state(&self) -> &DVector<f64> {
        &self.x
    }

    /// Position in the world frame (north, east, down), ft.
    pub fn position_world_ft(&self) -> [f64; 3] {
        self.position_world_ft
    }

    /// Attitude (φ, θ, ψ), rad; ψ is integrated from r.
    pub fn attitude_rad(&self) -> [f64; 3] {
        [self.x[ix::PHI], self.x[ix::THETA], self.psi_rad]
    }

    /// The input the servos applied last, rad.
    pub fn last_applied_rad(&self) -> [f64; N_INPUTS] {
        let s = self.servos.servos();
        [
            s[0].applied_rad(),
            s[1].applied_rad(),
            s[2].applied_rad(),
            s[3].applied_rad(),
        ]
    }

    /// Tick k's measurement: the sensors sense `H x[k] + v[k]` (v: the run's white noise, ft/s)
    /// with their bias, drift, quantization and latency, and deliver unless dropped out
    /// (`crate::sensor` has the stages). With ideal sensors it is `H x[k] + v[k]`.
    pub fn measure(&mut self, v_ftps: &[f64; N_OUTPUTS], sensors: &SensorInput) -> Measured {
        self.h.mul_to(&self.x, &mut self.scratch.y);
        let y = &self.scratch.y;
        let mut measured = Measured {
            y_ftps: [0.0; N_OUTPUTS],
            dropped_mask: 0,
        };
        for (i, sensor) in self.sensors.iter_mut().enumerate() {
            let dropped = sensors.dropout_mask & (1 << i) != 0;
            let out = sensor.step(y[i] + v_ftps[i], sensors.drift_draws[i], dropped);
            measured.y_ftps[i] = out.measured_ftps;
            if out.dropped {
                measured.dropped_mask |= 1 << i;
            }
        }
        measured
    }

    /// Ends tick k: the servos take `command` (`None` holds the last demand) and give the
    /// input u\[k\] (ideal servos: the command clipped at ±30°); steps
    /// `x[k+1] = F x[k] + G u[k] + Γ w[k] + G_g v_air[k]` with the air
    /// `v_air = gust + body_from_world·wind` at the attitude of x\[k\]; and integrates the
    /// position with the body velocity of x\[k\] rotated to the world frame (eq. 22), and ψ
    /// with r.
    ///
    /// `w` must have [`PlantSim::n_process_noise`] entries; extra entries are ignored and missing
    /// ones count as zero.
    pub fn apply(
        &mut self,
        command_rad: Option<[f64; N_INPUTS]>,
        w: &[f64],
        air: &AirInput,
    ) -> Applied {
        let held = command_rad.is_none();
        let demand = command_rad.unwrap_or(self.last_demand_rad);
        let (u, saturated_mask, rate_limited_mask) = self.actuate(demand);
        let v_air = self.air_body_ftps(air);
        let vel_body_ftps = [self.x[ix::U], self.x[ix::V], self.x[ix::W]];
        (self.position_world_ft, self.psi_rad) = advance_pose(
            self.position_world_ft,
            self.attitude_rad(),
            vel_body_ftps,
            self.x[ix::R],
            self.ts_s,
        );
        let sc = &mut self.scratch;
        for (i, wi) in sc.w.iter_mut().enumerate() {
            *wi = w.get(i).copied().unwrap_or(0.0);
        }
        sc.u.copy_from_slice(&u);
        // next = F x + G u + Γ w, summed in that order.
        self.f.mul_to(&self.x, &mut sc.next);
        self.g.mul_to(&sc.u, &mut sc.product);
        sc.next += &sc.product;
        self.gamma.mul_to(&sc.w, &mut sc.product);
        sc.next += &sc.product;
        // Calm air adds nothing: skipped, so that a run without an atmosphere steps exactly as
        // before the air had an entry.
        if v_air.iter().any(|v| *v != 0.0) {
            sc.air.copy_from_slice(&v_air);
            self.gust.mul_to(&sc.air, &mut sc.product);
            sc.next += &sc.product;
        }
        std::mem::swap(&mut self.x, &mut sc.next);
        self.last_demand_rad = demand;
        Applied {
            u_rad: u,
            demand_rad: demand,
            held,
            saturated_mask,
            rate_limited_mask,
        }
    }

    /// The servos' step for `demand`: the applied input and the masks of the inputs at their
    /// position and at their rate limit.
    fn actuate(&mut self, demand: [f64; N_INPUTS]) -> ([f64; N_INPUTS], u32, u32) {
        let before: [(u64, u64); N_INPUTS] = std::array::from_fn(|i| {
            let s = &self.servos.servos()[i];
            (s.position_limited_ticks(), s.rate_limited_ticks())
        });
        let u = self.servos.step(demand);
        let (mut saturated, mut rate_limited) = (0, 0);
        for (i, (s, (p0, r0))) in self.servos.servos().iter().zip(before).enumerate() {
            if s.position_limited_ticks() > p0 {
                saturated |= 1 << i;
            }
            if s.rate_limited_ticks() > r0 {
                rate_limited |= 1 << i;
            }
        }
        (u, saturated, rate_limited)
    }

    /// The air's velocity in body axes at the current attitude: the gust plus the wind turned
    /// from north-east-down into body axes (`body_from_world` = `world_from_body`ᵀ).
    fn air_body_ftps(&self, air: &AirInput) -> [f64; 3] {
        let mut v = air.gust_body_ftps;
        if air.wind_ned_ftps.iter().any(|w| *w != 0.0) {
            let world = world_from_body(self.attitude_rad());
            for (j, vj) in v.iter_mut().enumerate() {
                *vj += (0..3)
                    .map(|i| world[i][j] * air.wind_ned_ftps[i])
                    .sum::<f64>();
            }
        }
        v
    }
}
/// One sample of the path integration (eq. 22, forward Euler): the position moves by the body
/// velocity rotated to the world frame, ψ by the yaw rate. Returns (position, ψ) after `ts_s`.
///
/// The plant integrates with this function and the supervisor's guidance predicts the next
/// position with it, so both get the same bits.
pub fn advance_pose(
    position_world_ft: [f64; 3],
    attitude_rad: [f64; 3],
    vel_body_ftps: [f64; 3],
    yaw_rate_radps: f64,
    ts_s: f64,
) -> ([f64; 3], f64) {
    let world = world_from_body(attitude_rad);
    let mut position = position_world_ft;
    for (row, p) in world.iter().zip(position.iter_mut()) {
        *p += ts_s
            * (row[0] * vel_body_ftps[0] + row[1] * vel_body_ftps[1] + row[2] * vel_body_ftps[2]);
    }
    (position, attitude_rad[2] + ts_s * yaw_rate_radps)
}

/// Rotation from body to world (north-east-down) axes for Euler angles (φ, θ, ψ), the ZYX
/// sequence: `T = Rz(ψ) Ry(θ) Rx(φ)`, as rows.
pub fn world_from_body([phi, theta, psi]: [f64; 3]) -> [[f64; 3]; 3] {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    [
        [ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
        [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
        [-st, sf * ct, cf * ct],
    ]
}
