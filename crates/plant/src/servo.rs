//! Servo actuators between the controller's demand and the plant's input, one per input
//! (δlat, δlon, δped, δcol), as pure logic: transport delay, dead zone, first-order lag, rate
//! limit and position limit. Off by default: an ideal servo passes the demand, clipped at ±30°.
//!
//! Stage order, per tick k (docs/atmosphere.md):
//!
//! 1. **delay** N samples: the command link's latency. A delay commutes with every other
//!    (time-invariant) stage, so its place only matters for the initial state; first, its line
//!    holds demands and [`Servo::reset_to`] fills it with the held value (bumpless).
//! 2. **dead zone** ±h around zero on the demand (0 inside, shifted by h outside, continuous):
//!    the servo electronics' insensitivity to small commands, an input property.
//! 3. **lag** τ, exact for a demand held over the sample: `y = a y[k−1] + (1 − a) e[k]`,
//!    `a = e^{−Ts/τ}`.
//! 4. **rate limit** R on the output: `|y[k] − y[k−1]| ≤ R·Ts`. After the lag, as in JSBSim's
//!    FGActuator (lag → rate limit → … → clip): the motor's slew limit caps the shaft, so the
//!    output never moves faster than R, and a large step moves at exactly R. (Limiting the
//!    demand before the lag would let the output only approach R.)
//! 5. **position limit** ±L (the mechanical stop; at most the model's ±30°,
//!    [`crate::model::INPUT_LIMIT_RAD`]). The state kept is the clipped position, so nothing
//!    winds up beyond the stop.
//!
//! Timing: the value returned for tick k is applied by the plant over [t_k, t_{k+1}); with the
//! lag it is the lag's exact position at t_{k+1} for the demand held over that sample, so an
//! ideal servo (τ = 0, a = 0) applies the demand of tick k over tick k, as the plant does today,
//! and a servo with lag is credited with the position it reaches at the end of the sample (half
//! a sample ahead of the interval mean).

use crate::model::INPUT_LIMIT_RAD;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Longest transport delay accepted, samples (10 s at 100 Hz).
pub const MAX_DELAY_SAMPLES: usize = 1000;

/// One servo's settings; every default is the ideal servo.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoSettings {
    /// First-order lag time constant τ, s (bandwidth 1/τ rad/s). Default 0: no lag.
    #[serde(default)]
    pub lag_time_constant_s: f64,
    /// Output rate limit R, rad/s. Default none: unlimited.
    #[serde(default)]
    pub rate_limit_radps: Option<f64>,
    /// Transport delay, whole samples. Default 0.
    #[serde(default)]
    pub delay_samples: usize,
    /// Position limit L, rad, at most the model's ±30°. Default ±30° (the paper's eq. 23).
    #[serde(default = "default_position_limit")]
    pub position_limit_rad: f64,
    /// Dead zone half-width h around zero, rad. Default 0: none.
    #[serde(default)]
    pub deadband_half_width_rad: f64,
}

fn default_position_limit() -> f64 {
    INPUT_LIMIT_RAD
}

impl Default for ServoSettings {
    fn default() -> Self {
        Self {
            lag_time_constant_s: 0.0,
            rate_limit_radps: None,
            delay_samples: 0,
            position_limit_rad: INPUT_LIMIT_RAD,
            deadband_half_width_rad: 0.0,
        }
    }
}

/// The four servos, `[servo.lat]` … `[servo.col]`; each defaults to ideal.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServoBankSettings {
    /// Lateral cyclic δlat.
    #[serde(default)]
    pub lat: ServoSettings,
    /// Longitudinal cyclic δlon.
    #[serde(default)]
    pub lon: ServoSettings,
    /// Pedal δped.
    #[serde(default)]
    pub ped: ServoSettings,
    /// Collective δcol.
    #[serde(default)]
    pub col: ServoSettings,
}

/// A servo setting out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ServoError {
    /// A number outside its range, or not finite.
    #[error("servo.{servo}.{field} = {value} is not {expected}")]
    OutOfRange {
        /// Which servo (`"lat"`, …).
        servo: String,
        /// The key.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The range, in words.
        expected: &'static str,
    },
    /// The sample time is not positive and finite.
    #[error("servo sample time {ts_s} s is not positive and finite")]
    SampleTime {
        /// The rejected sample time, s.
        ts_s: f64,
    },
}

impl ServoSettings {
    /// Checks every range; `servo` names the servo in the error.
    ///
    /// # Errors
    /// [`ServoError::OutOfRange`] for the first bad value.
    pub fn validate(&self, servo: &str) -> Result<(), ServoError> {
        let check = |field, value: f64, ok: bool, expected| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(ServoError::OutOfRange {
                    servo: servo.to_string(),
                    field,
                    value,
                    expected,
                })
            }
        };
        let tau = self.lag_time_constant_s;
        check("lag_time_constant_s", tau, tau >= 0.0, "finite and ≥ 0")?;
        if let Some(r) = self.rate_limit_radps {
            check("rate_limit_radps", r, r > 0.0, "finite and > 0")?;
        }
        let n = self.delay_samples as f64;
        check(
            "delay_samples",
            n,
            self.delay_samples <= MAX_DELAY_SAMPLES,
            "≤ 1000",
        )?;
        let l = self.position_limit_rad;
        let within = l > 0.0 && l <= INPUT_LIMIT_RAD;
        check(
            "position_limit_rad",
            l,
            within,
            "within (0, π/6] (the model's ±30°)",
        )?;
        let h = self.deadband_half_width_rad;
        let dead = (0.0..l).contains(&h);
        check(
            "deadband_half_width_rad",
            h,
            dead,
            "≥ 0 and below position_limit_rad",
        )
    }
}

/// One servo's state.
#[derive(Debug, Clone)]
pub struct Servo {
    settings: ServoSettings,
    ts_s: f64,
    lag_a: f64,
    max_step_rad: f64,
    line: VecDeque<f64>,
    applied_rad: f64,
    ticks: u64,
    rate_limited_ticks: u64,
    position_limited_ticks: u64,
}

impl Servo {
    /// A servo at rest at 0 rad (its delay line full of zeros).
    ///
    /// # Errors
    /// [`ServoError`] for a bad setting or sample time; `name` names the servo.
    pub fn new(settings: &ServoSettings, ts_s: f64, name: &str) -> Result<Self, ServoError> {
        settings.validate(name)?;
        if !(ts_s.is_finite() && ts_s > 0.0) {
            return Err(ServoError::SampleTime { ts_s });
        }
        let tau = settings.lag_time_constant_s;
        let mut servo = Self {
            settings: settings.clone(),
            ts_s,
            lag_a: if tau > 0.0 { (-ts_s / tau).exp() } else { 0.0 },
            max_step_rad: settings
                .rate_limit_radps
                .map_or(f64::INFINITY, |r| r * ts_s),
            line: VecDeque::with_capacity(settings.delay_samples + 1),
            applied_rad: 0.0,
            ticks: 0,
            rate_limited_ticks: 0,
            position_limited_ticks: 0,
        };
        servo.reset_to(0.0);
        Ok(servo)
    }

    /// The ideal servo (every setting at its default: no lag, rate limit, delay or dead zone;
    /// ±30°) at rest: it applies the demand clipped at ±30°, as the plant did before servos.
    pub fn ideal(ts_s: f64) -> Self {
        Self {
            settings: ServoSettings::default(),
            ts_s,
            lag_a: 0.0,
            max_step_rad: f64::INFINITY,
            line: VecDeque::new(),
            applied_rad: 0.0,
            ticks: 0,
            rate_limited_ticks: 0,
            position_limited_ticks: 0,
        }
    }

    /// Bumpless start: the servo sits at `applied_rad` (clipped to its limit) with its delay
    /// line full of it, so holding that demand moves nothing.
    pub fn reset_to(&mut self, applied_rad: f64) {
        let limit = self.settings.position_limit_rad;
        self.applied_rad = applied_rad.clamp(-limit, limit);
        self.line.clear();
        self.line.extend(std::iter::repeat_n(
            self.applied_rad,
            self.settings.delay_samples,
        ));
    }

    /// Tick k: the position applied over this sample for `demand_rad` (finite; the plant node
    /// refuses non-finite commands before they get here).
    pub fn step(&mut self, demand_rad: f64) -> f64 {
        self.ticks += 1;
        self.line.push_back(demand_rad);
        let delayed = self.line.pop_front().unwrap_or(demand_rad);
        let h = self.settings.deadband_half_width_rad;
        let e = if delayed.abs() <= h {
            0.0
        } else {
            delayed - h * delayed.signum()
        };
        let previous = self.applied_rad;
        let mut y = self.lag_a * previous + (1.0 - self.lag_a) * e;
        if (y - previous).abs() > self.max_step_rad {
            y = previous + self.max_step_rad * (y - previous).signum();
            self.rate_limited_ticks += 1;
        }
        let limit = self.settings.position_limit_rad;
        if y.abs() > limit {
            y = y.clamp(-limit, limit);
            self.position_limited_ticks += 1;
        }
        self.applied_rad = y;
        y
    }

    /// The position applied at the last tick, rad.
    pub fn applied_rad(&self) -> f64 {
        self.applied_rad
    }

    /// The lag's per-sample coefficient a = e^{−Ts/τ} (0 without lag).
    pub fn lag_coefficient(&self) -> f64 {
        self.lag_a
    }

    /// Ticks stepped.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Ticks on which the rate limit acted.
    pub fn rate_limited_ticks(&self) -> u64 {
        self.rate_limited_ticks
    }

    /// Time spent rate-limited, s.
    pub fn rate_limited_s(&self) -> f64 {
        self.rate_limited_ticks as f64 * self.ts_s
    }

    /// Ticks on which the position limit acted.
    pub fn position_limited_ticks(&self) -> u64 {
        self.position_limited_ticks
    }
}

/// The four servos, in input order (δlat, δlon, δped, δcol).
#[derive(Debug, Clone)]
pub struct ServoBank {
    servos: [Servo; 4],
}

impl ServoBank {
    /// The bank at rest.
    ///
    /// # Errors
    /// The first servo's [`ServoError`].
    pub fn new(settings: &ServoBankSettings, ts_s: f64) -> Result<Self, ServoError> {
        Ok(Self {
            servos: [
                Servo::new(&settings.lat, ts_s, "lat")?,
                Servo::new(&settings.lon, ts_s, "lon")?,
                Servo::new(&settings.ped, ts_s, "ped")?,
                Servo::new(&settings.col, ts_s, "col")?,
            ],
        })
    }

    /// Four ideal servos at rest ([`Servo::ideal`]).
    pub fn ideal(ts_s: f64) -> Self {
        Self {
            servos: [
                Servo::ideal(ts_s),
                Servo::ideal(ts_s),
                Servo::ideal(ts_s),
                Servo::ideal(ts_s),
            ],
        }
    }

    /// Steps every servo with its demand.
    pub fn step(&mut self, demand_rad: [f64; 4]) -> [f64; 4] {
        let mut out = [0.0; 4];
        for ((o, s), d) in out.iter_mut().zip(self.servos.iter_mut()).zip(demand_rad) {
            *o = s.step(d);
        }
        out
    }

    /// Bumpless start of every servo at `applied_rad`.
    pub fn reset_to(&mut self, applied_rad: [f64; 4]) {
        for (s, a) in self.servos.iter_mut().zip(applied_rad) {
            s.reset_to(a);
        }
    }

    /// The servos, in input order.
    pub fn servos(&self) -> &[Servo; 4] {
        &self.servos
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_servo_is_ideal_up_to_the_30_degree_clip() {
        let mut s = Servo::new(&ServoSettings::default(), 0.01, "lat").expect("valid");
        for d in [0.1, -0.2, 0.3, 0.0] {
            assert_eq!(s.step(d), d);
        }
        assert_eq!(s.step(1.0), INPUT_LIMIT_RAD);
        assert_eq!(s.position_limited_ticks(), 1);
        assert_eq!(s.rate_limited_ticks(), 0);
    }

    #[test]
    fn settings_out_of_range_name_servo_and_key() {
        let bad = ServoSettings {
            position_limit_rad: 1.0,
            ..ServoSettings::default()
        };
        let e = Servo::new(&bad, 0.01, "col").expect_err("refused");
        assert!(
            e.to_string()
                .starts_with("servo.col.position_limit_rad = 1"),
            "{e}"
        );
        let bad = ServoSettings {
            rate_limit_radps: Some(-1.0),
            ..ServoSettings::default()
        };
        assert!(Servo::new(&bad, 0.01, "ped").is_err());
        assert!(Servo::new(&ServoSettings::default(), 0.0, "ped").is_err());
    }
}
