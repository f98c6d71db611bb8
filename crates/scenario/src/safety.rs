//! The `[safety]` section of a scenario: the envelope a flight must stay in while a controller
//! flies, the warm fallback controller that takes over when it leaves it, and what happens to
//! the controller that tripped it. Absent: no safety net (the run is as before). Every limit has
//! a default, documented with its reason; `docs/swaps-and-faults.md` ("The safety net") has the
//! whole story and the measured margins of today's nominal flights.

use controller::Kind;
use serde::{Deserialize, Serialize};

/// What the monitor does on a breach.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TripAction {
    /// A bumpless swap to the warm fallback: it flies the first tick the supervisor sends after
    /// the breached record is in (two ticks after that record).
    #[default]
    Fallback,
    /// Stop the run (the plant holds nothing: the run ends at that tick, reported as fatal).
    Hold,
}

/// What becomes of the controller that tripped the monitor.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OffenderPolicy {
    /// Stopped and reaped, as a swapped-out controller.
    #[default]
    Stop,
    /// Kept running in the fallback's slot (its commands recorded, never applied) until the
    /// operator swaps or the run ends.
    Keep,
}

/// `[safety]`: the limits of the envelope, the fallback and the policy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SafetySettings {
    /// The built-in design pre-started as a warm shadow, flown when a limit is breached.
    /// Default LQI: the paper's baseline, a state feedback that needs neither the estimator nor
    /// the measurements (so a sensor fault does not take the fallback with it).
    #[serde(default = "default_fallback")]
    pub fallback: Kind,
    /// What a breach does. Default `fallback`.
    #[serde(default)]
    pub action: TripAction,
    /// What becomes of the offending controller. Default `stop`.
    #[serde(default)]
    pub offender: OffenderPolicy,
    /// |φ| and |θ| at most this, deg. Default 30: the linear model is a small-angle
    /// perturbation model about trim (sin θ ≈ θ within 5 % up to 30°), so beyond it the
    /// simulation itself stops being meaningful; today's nominal flights (five designs, the
    /// steps and both helices, eight seeds) peak at 13.1°.
    #[serde(default = "default_attitude")]
    pub max_attitude_deg: f64,
    /// |reference − true velocity| on u, v and w at most this, ft/s. Default 15: three times the
    /// helix's 5 ft/s speed, and about three times the largest error of today's nominal flights
    /// (5.2 ft/s, a transient of the paper's velocity steps).
    #[serde(default = "default_velocity_error")]
    pub max_velocity_error_ftps: f64,
    /// Horizontal distance from the target, world frame, at most this, ft. Default 30: over
    /// four times the largest of today's nominal flights (6.8 ft, in the helix's start-up
    /// transient; their rms is about 2.3 ft); unused for body-frame references (there is no
    /// target position).
    #[serde(default = "default_position_error")]
    pub max_position_error_ft: f64,
    /// How long any input may stay at its position limit without a break, s. Default 2: a
    /// saturated loop is open; two seconds is about twice the slowest velocity loop's rise time.
    #[serde(default = "default_saturated")]
    pub max_saturated_s: f64,
    /// The mean NIS (normalized innovation squared, χ² with 3 degrees of freedom per update) over
    /// the last `window_s`, at most this. Default 12: four times its expectation of 3. When the
    /// filter's model is right, 100 updates' mean is χ²(300)/100: above 4.0 with probability
    /// 8·10⁻⁵ (about once in 12 000 windows, which is what today's 120 nominal flights show:
    /// their largest is 4.01), above 12 with probability 10⁻¹⁰⁷ (SciPy 1.17 `chi2.sf`). So 12
    /// is an estimator whose model no longer describes the flight (a sensor fault, a plant far
    /// from the model), not bad luck.
    #[serde(default = "default_nis")]
    pub max_mean_nis: f64,
    /// The window of the NIS mean and of the held-tick count, s. Default 1.
    #[serde(default = "default_window")]
    pub window_s: f64,
    /// Ticks the plant held within the last `window_s`, at most this. Default 10 (10 % of a
    /// second at 100 Hz): an occasional miss on a busy machine is survivable, a controller that
    /// misses every tenth deadline is not controlling.
    #[serde(default = "default_held")]
    pub max_held_ticks: u64,
    /// Seconds after the start during which the monitor watches only the attitude and the
    /// commands, not the tracking limits: the start-up transient of the estimator and the
    /// loops. Default 2. (An operator's swap is bumpless and is watched at once; a fallback
    /// that has just taken over gets 10 s to recover, watched only for broken commands.)
    #[serde(default = "default_grace")]
    pub grace_s: f64,
}

fn default_fallback() -> Kind {
    Kind::Lqi
}
fn default_attitude() -> f64 {
    30.0
}
fn default_velocity_error() -> f64 {
    15.0
}
fn default_position_error() -> f64 {
    30.0
}
fn default_saturated() -> f64 {
    2.0
}
fn default_nis() -> f64 {
    12.0
}
fn default_window() -> f64 {
    1.0
}
fn default_held() -> u64 {
    10
}
fn default_grace() -> f64 {
    2.0
}

impl Default for SafetySettings {
    fn default() -> Self {
        Self {
            fallback: default_fallback(),
            action: TripAction::default(),
            offender: OffenderPolicy::default(),
            max_attitude_deg: default_attitude(),
            max_velocity_error_ftps: default_velocity_error(),
            max_position_error_ft: default_position_error(),
            max_saturated_s: default_saturated(),
            max_mean_nis: default_nis(),
            window_s: default_window(),
            max_held_ticks: default_held(),
            grace_s: default_grace(),
        }
    }
}

impl SafetySettings {
    /// What is wrong with the settings, if anything: (field, message).
    pub fn problem(&self) -> Option<(&'static str, String)> {
        let positive = [
            ("max_attitude_deg", self.max_attitude_deg),
            ("max_velocity_error_ftps", self.max_velocity_error_ftps),
            ("max_position_error_ft", self.max_position_error_ft),
            ("max_saturated_s", self.max_saturated_s),
            ("max_mean_nis", self.max_mean_nis),
            ("window_s", self.window_s),
        ];
        for (field, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Some((field, format!("{v} must be positive and finite")));
            }
        }
        if !(self.grace_s.is_finite() && self.grace_s >= 0.0) {
            return Some(("grace_s", format!("{} must be ≥ 0", self.grace_s)));
        }
        if self.max_attitude_deg > 90.0 {
            return Some((
                "max_attitude_deg",
                format!("{} is beyond 90°", self.max_attitude_deg),
            ));
        }
        None
    }
}
