//! Velocity sensors on the measured channels (u, v, w) as pure logic: constant bias,
//! Gauss–Markov drift, quantization, latency and dropout. The random draws (drift noise, the
//! dropout uniform) come from the caller: the supervisor owns the run's randomness and sends
//! them in the tick. Off by default: an ideal sensor passes its input.
//!
//! Stage order, per tick k (docs/atmosphere.md):
//!
//! 1. **input**: the true value plus the run's white measurement noise v\[k\], as the plant
//!    forms it today (`PlantSim::measure`), so the existing draws stay as they are;
//! 2. **+ bias + drift b\[k\]**: errors of the transducer itself, where the quantity is sensed;
//! 3. **quantization** to the step q (mid-tread, nearest multiple, ties away from zero): the
//!    converter at the sensing element;
//! 4. **latency** N samples: the time the sample spends in processing and transport. A memoryless
//!    stage commutes with a delay, so quantizing before or after it gives the same samples; the
//!    first N ticks deliver nothing (marked dropped);
//! 5. **dropout** at delivery (a lost frame): scheduled windows or a per-sample probability,
//!    decided by [`is_dropped`]; a dropped tick delivers the last delivered value, flagged.
//!
//! Drift, exact discretization of `ḃ = −b/τ + w` with stationary σ:
//! `b[k+1] = φ b\[k\] + σ √(1 − φ²) n\[k\]`, `φ = e^{−Ts/τ}`, n\[k\] a unit normal; its stationary
//! variance is exactly σ² (`var = φ² var + σ²(1 − φ²)`).

use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Longest latency accepted, samples (10 s at 100 Hz).
pub const MAX_LATENCY_SAMPLES: usize = 1000;

/// One channel's settings; every default is the ideal sensor.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorSettings {
    /// Constant bias, ft/s. Default 0.
    #[serde(default)]
    pub bias_ftps: f64,
    /// Gauss–Markov drift. Default none.
    #[serde(default)]
    pub drift: Option<DriftSettings>,
    /// Quantization step q, ft/s. Default 0: none.
    #[serde(default)]
    pub quantization_ftps: f64,
    /// Latency, whole samples. Default 0.
    #[serde(default)]
    pub latency_samples: usize,
    /// Dropout. Default none.
    #[serde(default)]
    pub dropout: DropoutSettings,
}

/// First-order Gauss–Markov drift.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriftSettings {
    /// Correlation time τ, s. No default.
    pub time_constant_s: f64,
    /// Stationary σ, ft/s. No default.
    pub sigma_ftps: f64,
}

/// When samples are lost.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DropoutSettings {
    /// Scheduled outages, `[[sensor.u.dropout.windows]]`. Default none.
    #[serde(default)]
    pub windows: Vec<DropoutWindow>,
    /// Probability that any one sample is lost. Default 0.
    #[serde(default)]
    pub probability: f64,
}

/// A scheduled outage over `[start_s, end_s)` of run time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DropoutWindow {
    /// First instant lost, s.
    pub start_s: f64,
    /// First instant delivered again, s.
    pub end_s: f64,
}

/// The three channels, `[sensor.u]`, `[sensor.v]`, `[sensor.w]`; each defaults to ideal.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorBankSettings {
    /// Body u.
    #[serde(default)]
    pub u: SensorSettings,
    /// Body v.
    #[serde(default)]
    pub v: SensorSettings,
    /// Body w.
    #[serde(default)]
    pub w: SensorSettings,
}

/// A sensor setting out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SensorError {
    /// A number outside its range, or not finite.
    #[error("sensor.{channel}.{field} = {value} is not {expected}")]
    OutOfRange {
        /// Which channel (`"u"`, …).
        channel: String,
        /// The key.
        field: String,
        /// The value given.
        value: f64,
        /// The range, in words.
        expected: &'static str,
    },
    /// The sample time is not positive and finite.
    #[error("sensor sample time {ts_s} s is not positive and finite")]
    SampleTime {
        /// The rejected sample time, s.
        ts_s: f64,
    },
}

impl SensorSettings {
    /// Checks every range; `channel` names the channel in the error.
    ///
    /// # Errors
    /// [`SensorError::OutOfRange`] for the first bad value.
    pub fn validate(&self, channel: &str) -> Result<(), SensorError> {
        let check = |field: String, value: f64, ok: bool, expected| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(SensorError::OutOfRange {
                    channel: channel.to_string(),
                    field,
                    value,
                    expected,
                })
            }
        };
        check("bias_ftps".into(), self.bias_ftps, true, "finite")?;
        if let Some(d) = self.drift {
            let tau = d.time_constant_s;
            check(
                "drift.time_constant_s".into(),
                tau,
                tau > 0.0,
                "finite and > 0",
            )?;
            let s = d.sigma_ftps;
            check("drift.sigma_ftps".into(), s, s >= 0.0, "finite and ≥ 0")?;
        }
        let q = self.quantization_ftps;
        check("quantization_ftps".into(), q, q >= 0.0, "finite and ≥ 0")?;
        let n = self.latency_samples;
        check(
            "latency_samples".into(),
            n as f64,
            n <= MAX_LATENCY_SAMPLES,
            "≤ 1000",
        )?;
        let p = self.dropout.probability;
        let in_unit = (0.0..=1.0).contains(&p);
        check("dropout.probability".into(), p, in_unit, "within 0 ..= 1")?;
        for (i, w) in self.dropout.windows.iter().enumerate() {
            let key = |k: &str| format!("dropout.windows[{i}].{k}");
            check(
                key("start_s"),
                w.start_s,
                w.start_s >= 0.0,
                "finite and ≥ 0",
            )?;
            check(
                key("end_s"),
                w.end_s,
                w.end_s > w.start_s,
                "finite and > start_s",
            )?;
        }
        Ok(())
    }
}

/// Whether the sample delivered at `time_s` is lost: inside a window `[start_s, end_s)`, or
/// `uniform_draw < probability` (the draw uniform on [0, 1), from the caller).
pub fn is_dropped(time_s: f64, dropout: &DropoutSettings, uniform_draw: f64) -> bool {
    let scheduled = dropout
        .windows
        .iter()
        .any(|w| w.start_s <= time_s && time_s < w.end_s);
    scheduled || uniform_draw < dropout.probability
}

/// What a sensor delivered at one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorOutput {
    /// The measurement, ft/s; on a dropped tick the last delivered value (0 before any).
    pub measured_ftps: f64,
    /// True if nothing new was delivered (dropout, or latency not yet filled).
    pub dropped: bool,
}

/// One channel's state.
#[derive(Debug, Clone)]
pub struct Sensor {
    settings: SensorSettings,
    phi: f64,
    drift_gain: f64,
    drift_ftps: f64,
    line: VecDeque<f64>,
    last_delivered_ftps: f64,
}

impl Sensor {
    /// A sensor with zero drift and an empty latency line.
    ///
    /// # Errors
    /// [`SensorError`] for a bad setting or sample time; `channel` names the channel.
    pub fn new(settings: &SensorSettings, ts_s: f64, channel: &str) -> Result<Self, SensorError> {
        settings.validate(channel)?;
        if !(ts_s.is_finite() && ts_s > 0.0) {
            return Err(SensorError::SampleTime { ts_s });
        }
        let (phi, drift_gain) = settings.drift.map_or((0.0, 0.0), |d| {
            let phi = (-ts_s / d.time_constant_s).exp();
            (phi, d.sigma_ftps * (1.0 - phi * phi).sqrt())
        });
        Ok(Self {
            settings: settings.clone(),
            phi,
            drift_gain,
            drift_ftps: 0.0,
            line: VecDeque::with_capacity(settings.latency_samples + 1),
            last_delivered_ftps: 0.0,
        })
    }

    /// The ideal sensor (no bias, drift, quantization, latency or dropout): it delivers what
    /// it senses.
    pub fn ideal() -> Self {
        Self {
            settings: SensorSettings::default(),
            phi: 0.0,
            drift_gain: 0.0,
            drift_ftps: 0.0,
            line: VecDeque::new(),
            last_delivered_ftps: 0.0,
        }
    }

    /// Sets the drift b\[0\], e.g. σ·n for a stationary start (the caller draws n).
    pub fn set_drift_ftps(&mut self, drift_ftps: f64) {
        self.drift_ftps = drift_ftps;
    }

    /// The current drift b\[k\], ft/s.
    pub fn drift_ftps(&self) -> f64 {
        self.drift_ftps
    }

    /// The drift recursion's (φ, σ√(1 − φ²)).
    pub fn drift_coefficients(&self) -> (f64, f64) {
        (self.phi, self.drift_gain)
    }

    /// Tick k: senses `input_ftps` (true value plus white noise), advances the drift with the
    /// unit normal `drift_draw`, and delivers — unless `dropped` (from [`is_dropped`]).
    pub fn step(&mut self, input_ftps: f64, drift_draw: f64, dropped: bool) -> SensorOutput {
        let sensed = input_ftps + self.settings.bias_ftps + self.drift_ftps;
        let q = self.settings.quantization_ftps;
        let quantized = if q > 0.0 {
            q * (sensed / q).round()
        } else {
            sensed
        };
        self.drift_ftps = self.phi * self.drift_ftps + self.drift_gain * drift_draw;
        self.line.push_back(quantized);
        let delivered = if self.line.len() > self.settings.latency_samples {
            self.line.pop_front()
        } else {
            None
        };
        match delivered {
            Some(value) if !dropped => {
                self.last_delivered_ftps = value;
                SensorOutput {
                    measured_ftps: value,
                    dropped: false,
                }
            }
            _ => SensorOutput {
                measured_ftps: self.last_delivered_ftps,
                dropped: true,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_sensor_is_ideal() {
        let mut s = Sensor::new(&SensorSettings::default(), 0.01, "u").expect("valid");
        for x in [1.25, -3.5, 0.1] {
            assert_eq!(
                s.step(x, 0.7, false),
                SensorOutput {
                    measured_ftps: x,
                    dropped: false
                }
            );
        }
    }

    #[test]
    fn settings_out_of_range_name_channel_and_key() {
        let mut bad = SensorSettings::default();
        bad.dropout.windows.push(DropoutWindow {
            start_s: 2.0,
            end_s: 1.0,
        });
        let e = Sensor::new(&bad, 0.01, "w").expect_err("refused");
        assert!(
            e.to_string()
                .starts_with("sensor.w.dropout.windows[0].end_s = 1"),
            "{e}"
        );
        let bad = SensorSettings {
            drift: Some(DriftSettings {
                time_constant_s: 0.0,
                sigma_ftps: 1.0,
            }),
            ..SensorSettings::default()
        };
        assert!(Sensor::new(&bad, 0.01, "u").is_err());
    }
}
