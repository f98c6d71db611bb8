//! Scenario files: what to fly, with which controller, noise, swaps and faults. TOML read with
//! serde (`deny_unknown_fields`); every error names the file, line and field.

mod remote;
mod validate;
mod weights;
pub use validate::endpoint_problem;

use crate::controllers::NamedController;
use crate::guidance::GuidanceSettings;
use crate::safety::SafetySettings;
use crate::schedule::{FaultEntry, RestartPolicy, SwapEntry};
use crate::trajectory::Reference;
use atmosphere::AtmosphereSettings;
use controller::{DesignWeights, Kind};
use plant::sensor::SensorBankSettings;
use plant::servo::ServoBankSettings;
use scheduling::RealtimeSettings;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use toml::Spanned;

/// The shipped scenarios, built into the binary so a name works from anywhere.
pub const SHIPPED: [(&str, &str); 3] = [
    ("helix", include_str!("../../../../scenarios/helix.toml")),
    ("steps", include_str!("../../../../scenarios/steps.toml")),
    (
        "gusty-helix",
        include_str!("../../../../scenarios/gusty-helix.toml"),
    ),
];

/// The scenario flown when none is named.
pub const DEFAULT_SCENARIO: &str = "helix";

/// The most ticks a run may have: 2^53, the largest count whose every `k as f64` is exact.
pub const MAX_TICKS: u64 = 1 << 53;

/// A scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name (used in recording file names).
    pub name: String,
    /// One sentence on what it flies.
    pub description: String,
    /// Model name or path (default: `r50-cruise`, the model the paper flies).
    #[serde(default = "default_model")]
    pub model: String,
    /// Flight duration, s.
    pub duration_s: Spanned<f64>,
    /// Seed of the run's one noise generator.
    #[serde(default)]
    pub seed: u64,
    /// Loop sample time, s (the paper's 0.01 s).
    #[serde(default = "default_ts")]
    pub ts_s: Spanned<f64>,
    /// The controller at the start.
    #[serde(default)]
    pub controller: ControllerSettings,
    /// Noise injected by the supervisor.
    #[serde(default)]
    pub noise: NoiseSettings,
    /// The Kalman filter.
    #[serde(default)]
    pub estimator: EstimatorSettings,
    /// The trajectory and the frame it is read in (`[reference]`).
    pub reference: Spanned<Reference>,
    /// The outer position loop of world-frame guidance (`[guidance]`; defaults documented in
    /// [`GuidanceSettings`]).
    #[serde(default)]
    pub guidance: Option<Spanned<GuidanceSettings>>,
    /// Design weights (defaults: the paper's).
    #[serde(default)]
    pub weights: DesignWeights,
    /// Scheduled controller swaps (`[[swap]]`: `at_s` in s, `to` a kind or a declared name).
    #[serde(default)]
    pub swap: Vec<Spanned<SwapEntry>>,
    /// Injected faults (`[[fault]]`: `kind` kill|drop|nan|delay, `target`, `at_s` s,
    /// `for_s` s, `ticks`).
    #[serde(default)]
    pub fault: Vec<Spanned<FaultEntry>>,
    /// How dead nodes are restarted (`[restart]`: `attempts`, `backoff_ticks` in ticks).
    #[serde(default)]
    pub restart: RestartPolicy,
    /// Named controller programs (`[controllers.NAME] command = [...]`, `measures`).
    #[serde(default)]
    pub controllers: BTreeMap<String, Spanned<NamedController>>,
    /// Real-time scheduling (`[realtime]`: `enabled`, `priority`, `supervisor_priority`,
    /// `lock_memory`, `[realtime.cpus]`).
    #[serde(default = "default_realtime")]
    pub realtime: Spanned<RealtimeSettings>,
    /// The air the run flies in (`[atmosphere]`: steady wind, turbulence, `[[atmosphere.gust]]`;
    /// docs/atmosphere.md). Default: calm air.
    #[serde(default)]
    pub atmosphere: Option<Spanned<AtmosphereSettings>>,
    /// The servos between the commands and the plant's inputs (`[servo.lat]` … `[servo.col]`:
    /// lag, rate limit, delay, position limit, dead zone). Default: ideal (the command, clipped at
    /// ±30°).
    #[serde(default)]
    pub servo: ServoBankSettings,
    /// The sensors of u, v, w (`[sensor.u]` …: bias, drift, quantization, latency, dropout).
    /// Default: ideal (the true value plus the run's white noise).
    #[serde(default)]
    pub sensor: SensorBankSettings,
    /// Relative ranges that widen groups of the model's parameters (`[uncertainty]`: `all`,
    /// `control` or a model section, each a half-width in [0, 1)): read by `helirig robust`
    /// only; every other verb flies the nominal model. Default: none beyond the model file's.
    #[serde(default)]
    pub uncertainty: Option<Spanned<crate::uncertainty::UncertaintySettings>>,
    /// The safety net (`[safety]`: the envelope's limits, the warm fallback, the policy).
    /// Absent: none.
    #[serde(default)]
    pub safety: Option<Spanned<SafetySettings>>,
}

fn default_realtime() -> Spanned<RealtimeSettings> {
    Spanned::new(0..0, RealtimeSettings::default())
}

fn default_model() -> String {
    plant::source::DEFAULT_MODEL.to_owned()
}

fn default_ts() -> Spanned<f64> {
    Spanned::new(0..0, 0.01)
}

/// The controller at the start of the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSettings {
    /// Which design.
    #[serde(default = "default_kind")]
    pub kind: Kind,
    /// Hold the integrators while an input saturates (off reproduces the paper exactly).
    #[serde(default = "yes")]
    pub anti_windup: bool,
    /// Initialize a controller that takes over (swap, restart) bumplessly from the last
    /// applied input (off: it starts at zero state, for comparison).
    #[serde(default = "yes")]
    pub bumpless: bool,
    /// An external controller program and its arguments, started instead of `helirig node
    /// controller` for the initial controller (see README "Writing your own controller").
    #[serde(default)]
    pub command: Option<Vec<String>>,
    /// A `[controllers.NAME]` entry to start with instead of `kind` (`run --controller NAME`).
    #[serde(default)]
    pub named: Option<String>,
    /// Run the controller on another host, behind `helirig bridge --remote --listen ENDPOINT`
    /// there: its Zenoh endpoint, `tls/HOST:PORT` (or plain `tcp/…`, `udp/…` for loopback
    /// tests) (`run --remote-controller`).
    #[serde(default)]
    pub remote: Option<String>,
    /// The TLS files of a `tls/` remote (`[controller.tls] ca`, `cert`, `key`: paths relative
    /// to the scenario file; `run --tls-ca/--tls-cert/--tls-key`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tls: Option<wire::remote::TlsFiles>,
}

fn default_kind() -> Kind {
    Kind::Lqi
}
fn yes() -> bool {
    true
}

impl Default for ControllerSettings {
    fn default() -> Self {
        Self {
            kind: default_kind(),
            anti_windup: true,
            bumpless: true,
            command: None,
            named: None,
            remote: None,
            tls: None,
        }
    }
}

/// Where process noise enters the plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseEntry {
    /// At the four inputs (Γ = G).
    Inputs,
    /// On all thirteen states (Γ = I).
    AllStates,
}

/// Noise settings. Defaults follow docs/model.md's reading of the paper's section 4.2:
/// "the sensors highly corrupted with noise" → measurement σ = 1 ft/s, process σ = 9×10⁻⁴.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSettings {
    /// Inject noise at all.
    #[serde(default = "yes")]
    pub enabled: bool,
    /// Measurement noise σ on u, v, w, ft/s.
    #[serde(default = "default_measurement_sigma")]
    pub measurement_sigma_ftps: [f64; 3],
    /// Process noise σ per channel (rad at the inputs, or state units on all states).
    #[serde(default = "default_process_sigma")]
    pub process_sigma: f64,
    /// Where process noise enters.
    #[serde(default = "default_entry")]
    pub process_entry: NoiseEntry,
    /// Measurement σ the Kalman design assumes, if deliberately different from the injected one.
    #[serde(default)]
    pub design_measurement_sigma_ftps: Option<[f64; 3]>,
    /// Process σ the Kalman design assumes, if deliberately different.
    #[serde(default)]
    pub design_process_sigma: Option<f64>,
}

fn default_measurement_sigma() -> [f64; 3] {
    [1.0; 3]
}
fn default_process_sigma() -> f64 {
    9e-4
}
fn default_entry() -> NoiseEntry {
    NoiseEntry::Inputs
}

impl Default for NoiseSettings {
    fn default() -> Self {
        Self {
            enabled: true,
            measurement_sigma_ftps: default_measurement_sigma(),
            process_sigma: default_process_sigma(),
            process_entry: default_entry(),
            design_measurement_sigma_ftps: None,
            design_process_sigma: None,
        }
    }
}

/// Kalman filter mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EstimatorMode {
    /// Constant steady-state gain.
    SteadyState,
    /// Covariance recursion every tick.
    TimeVarying,
}

/// Estimator settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EstimatorSettings {
    /// Gain mode (default steady state, as the paper).
    #[serde(default = "default_mode")]
    pub mode: EstimatorMode,
}

fn default_mode() -> EstimatorMode {
    EstimatorMode::SteadyState
}

impl Default for EstimatorSettings {
    fn default() -> Self {
        Self {
            mode: default_mode(),
        }
    }
}

/// A scenario file that could not be used (the same error as a model file's).
pub type ScenarioError = plant::source::ConfigFileError;

impl Scenario {
    /// Loads a shipped scenario by name, or a file by path. Returns it and the name to show.
    ///
    /// # Errors
    /// [`ScenarioError`] naming file, line and field.
    pub fn load(name_or_path: &str) -> Result<(Self, String), ScenarioError> {
        if let Some((name, text)) = SHIPPED.iter().find(|(n, _)| *n == name_or_path) {
            let shown = format!("scenarios/{name}.toml (built in)");
            return Ok((Self::parse(text, &shown)?, shown));
        }
        let text = ScenarioError::read("scenario", name_or_path)?;
        Ok((Self::parse(&text, name_or_path)?, name_or_path.to_owned()))
    }

    /// Parses and validates scenario text; `path` is for messages.
    ///
    /// # Errors
    /// [`ScenarioError::Parse`] and [`ScenarioError::Invalid`].
    pub fn parse(text: &str, path: &str) -> Result<Self, ScenarioError> {
        let mut s: Self = toml::from_str(text).map_err(|e| ScenarioError::toml(text, path, &e))?;
        let base_dir = std::path::Path::new(path)
            .parent()
            .unwrap_or(std::path::Path::new("."));
        let checked = s.check(text, base_dir);
        checked.map_err(|(field, span, message)| {
            ScenarioError::invalid(text, path, &field, span.start, message)
        })?;
        Ok(s)
    }

    /// The declared controllers (`[controllers.NAME]`), without their spans.
    pub(crate) fn declared_controllers(&self) -> BTreeMap<String, NamedController> {
        self.controllers
            .iter()
            .map(|(n, c)| (n.clone(), c.get_ref().clone()))
            .collect()
    }

    /// Duration, s.
    pub fn duration_s(&self) -> f64 {
        *self.duration_s.get_ref()
    }

    /// Sample time, s.
    pub fn ts_s(&self) -> f64 {
        *self.ts_s.get_ref()
    }

    /// The trajectory.
    pub fn reference(&self) -> &Reference {
        self.reference.get_ref()
    }

    /// The `[uncertainty]` groups (none if the scenario has no such table).
    pub fn uncertainty(&self) -> crate::uncertainty::UncertaintySettings {
        self.uncertainty
            .as_ref()
            .map(|u| u.get_ref().clone())
            .unwrap_or_default()
    }

    /// The guidance settings (defaults if the scenario has no `[guidance]`).
    pub fn guidance(&self) -> GuidanceSettings {
        self.guidance
            .as_ref()
            .map_or_else(GuidanceSettings::default, |g| *g.get_ref())
    }

    /// Number of ticks of the run: `round(duration / Ts)`.
    pub fn ticks(&self) -> u64 {
        (self.duration_s() / self.ts_s()).round() as u64
    }
}
