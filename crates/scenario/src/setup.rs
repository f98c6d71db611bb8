//! The effective configuration of a run (scenario + command-line overrides) and everything
//! built from it: the discrete model, the designs, the node logic and the run's disturbances
//! (noise, air, sensor draws). The supervisor, every node process and the in-process loop build
//! from the same `RunConfig`, so they compute identical matrices.

use crate::disturbance::Disturbances;
use crate::file::{
    ControllerSettings, EstimatorMode, EstimatorSettings, MAX_TICKS, NoiseEntry, NoiseSettings,
    Scenario,
};
use crate::guidance::{Guidance, GuidanceSettings};
use crate::noise::NoiseSource;
use crate::schedule::{FaultEntry, RestartPolicy, SwapEntry};
use crate::trajectory::Reference;
use atmosphere::{AirContext, Atmosphere, AtmosphereError, AtmosphereSettings};
use controller::{Design, DesignWeights, DiscreteController, Kind, RuntimeForm};
use estimator::{FilterMode, KalmanDesign, KalmanFilter, NoiseModel};
use lti::{LtiError, StateSpace};
use nalgebra::DMatrix;
use plant::sensor::SensorBankSettings;
use plant::servo::ServoBankSettings;
use plant::sim::{INPUT_LIMIT_RAD, PlantSim, ProcessNoiseEntry};
use plant::sim::{InstrumentError, Instruments};
use plant::{ModelFileError, R50Model};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Everything a run needs to know, after overrides; passed to node processes as JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    /// Scenario name (for file names and the recording).
    pub scenario: String,
    /// Model name or path.
    pub model: String,
    /// Sample time, s.
    pub ts_s: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// Noise seed.
    pub seed: u64,
    /// Starting controller.
    pub controller: ControllerSettings,
    /// Noise.
    pub noise: NoiseSettings,
    /// Estimator.
    pub estimator: EstimatorSettings,
    /// The trajectory and its frame.
    pub reference: Reference,
    /// The outer position loop (world frame).
    #[serde(default)]
    pub guidance: GuidanceSettings,
    /// Design weights.
    pub weights: DesignWeights,
    /// Scheduled swaps (scenario, then `--swap-at`).
    #[serde(default)]
    pub swaps: Vec<SwapEntry>,
    /// Injected faults (scenario, then `--fault`).
    #[serde(default)]
    pub faults: Vec<FaultEntry>,
    /// Restart policy for dead nodes.
    #[serde(default)]
    pub restart: RestartPolicy,
    /// Named controller programs (`[controllers.NAME]`).
    #[serde(default)]
    pub controllers: std::collections::BTreeMap<String, crate::controllers::NamedController>,
    /// Real-time scheduling (scenario `[realtime]`, then `--rt-priority` / `--no-rt`).
    #[serde(default)]
    pub realtime: scheduling::RealtimeSettings,
    /// The air (scenario `[atmosphere]`; default calm).
    #[serde(default)]
    pub atmosphere: AtmosphereSettings,
    /// The servos (scenario `[servo.*]`; default ideal).
    #[serde(default)]
    pub servos: ServoBankSettings,
    /// The sensors (scenario `[sensor.*]`; default ideal).
    #[serde(default)]
    pub sensors: SensorBankSettings,
    /// The flown plant's parameters where they differ from the model file's (`section.name` →
    /// value; `helirig robust`'s uncertain plants): applied to the plant the flight steps
    /// ([`Setup::plant_sim`]) only, never to the designs or the Kalman filter, which stay
    /// those of the nominal model. Empty: the nominal plant flies.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub plant_overrides: BTreeMap<String, f64>,
    /// The safety net (scenario `[safety]`, or `run --safety`; default none).
    #[serde(default)]
    pub safety: Option<crate::safety::SafetySettings>,
}

impl RunConfig {
    /// The scenario's settings, before any override.
    pub fn from_scenario(s: &Scenario) -> Self {
        Self {
            scenario: s.name.clone(),
            model: s.model.clone(),
            ts_s: s.ts_s(),
            duration_s: s.duration_s(),
            seed: s.seed,
            controller: s.controller.clone(),
            noise: s.noise.clone(),
            estimator: s.estimator.clone(),
            reference: s.reference().clone(),
            guidance: s.guidance(),
            weights: s.weights.clone(),
            swaps: s.swap.iter().map(|w| w.get_ref().clone()).collect(),
            faults: s.fault.iter().map(|f| f.get_ref().clone()).collect(),
            restart: s.restart,
            controllers: s.declared_controllers(),
            realtime: s.realtime.get_ref().clone(),
            atmosphere: s
                .atmosphere
                .as_ref()
                .map(|a| a.get_ref().clone())
                .unwrap_or_default(),
            servos: s.servo.clone(),
            sensors: s.sensor.clone(),
            plant_overrides: BTreeMap::new(),
            safety: s.safety.as_ref().map(|x| x.get_ref().clone()),
        }
    }

    /// Number of ticks: `round(duration / Ts)`.
    pub fn ticks(&self) -> u64 {
        (self.duration_s / self.ts_s).round() as u64
    }

    /// Why the run cannot be flown as configured, if so: more than `MAX_TICKS` ticks, where
    /// `k · Ts` (the sim time every sample carries) would no longer be exact.
    pub fn problem(&self) -> Option<String> {
        let ticks = self.duration_s / self.ts_s;
        (ticks.is_nan() || ticks > MAX_TICKS as f64).then(|| {
            format!(
                "duration {} s is {ticks:.3e} ticks of {} s; at most {MAX_TICKS} (2^53, where the \
                 sim time k·Ts stops being exact: about {:.1e} years at 100 Hz)",
                self.duration_s,
                self.ts_s,
                MAX_TICKS as f64 * 0.01 / 3.156e7
            )
        })
    }

    /// The guidance law of the run: the trajectory's frame and the position loop.
    pub fn guidance_law(&self) -> Guidance {
        Guidance::new(self.reference.frame(), self.guidance, self.ts_s)
    }
}

/// Why a run could not be set up.
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// The model file.
    #[error(transparent)]
    Model(#[from] ModelFileError),
    /// A design or discretization failed.
    #[error("{what}: {source}")]
    Design {
        /// Which design.
        what: String,
        /// The numerical error.
        source: LtiError,
    },
    /// The atmosphere's settings or filters (boxed: the error stays small on the happy path).
    #[error(transparent)]
    Atmosphere(Box<AtmosphereError>),
    /// A servo's or a sensor's settings.
    #[error(transparent)]
    Instruments(Box<InstrumentError>),
    /// `plant_overrides` names no parameter of the model, or gives a value it cannot take.
    #[error("the flown plant's parameters: {0}")]
    PlantOverride(String),
}

impl From<AtmosphereError> for SetupError {
    fn from(e: AtmosphereError) -> Self {
        SetupError::Atmosphere(Box::new(e))
    }
}

impl From<InstrumentError> for SetupError {
    fn from(e: InstrumentError) -> Self {
        SetupError::Instruments(Box::new(e))
    }
}

impl SetupError {
    /// Whether the user's input (a model file, a setting) is at fault rather than the numerics.
    pub fn is_user_error(&self) -> bool {
        matches!(
            self,
            SetupError::Model(_) | SetupError::Instruments(_) | SetupError::PlantOverride(_)
        ) || matches!(self, SetupError::Atmosphere(e) if matches!(**e, AtmosphereError::Settings(_)))
    }
}

/// The built pieces of a run.
#[derive(Debug, Clone)]
pub struct Setup {
    /// The effective configuration.
    pub config: RunConfig,
    /// The model (nominal: the model file's values).
    pub model: R50Model,
    /// The model file's parameters: nominal values and their ranges.
    pub params: plant::ModelParams,
    /// Where the model file came from (for display).
    pub model_shown: String,
    /// The nominal discrete plant (F, G, H) at Ts, which the designs and the Kalman filter are
    /// built on.
    pub plant: StateSpace,
    /// The discrete plant the flight steps: `plant`, or the model with
    /// `config.plant_overrides` applied.
    pub plant_flown: StateSpace,
    /// The noise model the Kalman filter is designed for.
    pub noise_model: NoiseModel,
    /// The steady-state Kalman design.
    pub kalman: KalmanDesign,
    /// The plant at rest, with its servos, sensors and the air's entry (cloned per flight).
    plant_at_rest: PlantSim,
}

impl Setup {
    /// Loads the model, discretizes it and designs the Kalman filter.
    ///
    /// # Errors
    /// [`SetupError`].
    pub fn new(config: &RunConfig) -> Result<Self, SetupError> {
        let (params, model_shown) = plant::load_model(&config.model)?;
        let design_err = |what: &str| {
            let what = what.to_owned();
            move |source| SetupError::Design { what, source }
        };
        let model = R50Model::from_params(&params).map_err(design_err("model"))?;
        let plant = model
            .discretize(config.ts_s)
            .map_err(design_err("discretization"))?;
        let n = &config.noise;
        let gamma = process_entry(n.process_entry).gamma(&plant);
        let process_sigma = n.design_process_sigma.unwrap_or(n.process_sigma);
        let meas_sigma = n
            .design_measurement_sigma_ftps
            .unwrap_or(n.measurement_sigma_ftps);
        let q = gamma.ncols();
        let noise_model = NoiseModel {
            gamma,
            w: DMatrix::identity(q, q) * process_sigma.powi(2),
            v: DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
                3,
                meas_sigma.iter().map(|s| s * s),
            )),
        };
        let kalman = estimator::kalman::design(&plant, &noise_model)
            .map_err(design_err("Kalman filter design"))?;
        let (plant_flown, plant_at_rest) = flown_plant(config, &params, &model, &plant)?;
        let setup = Self {
            config: config.clone(),
            model,
            params,
            model_shown,
            plant,
            plant_flown,
            noise_model,
            kalman,
            plant_at_rest,
        };
        // The atmosphere's filters are built (and its settings checked) before anything flies.
        setup.atmosphere()?;
        Ok(setup)
    }

    /// This setup flying another plant: the nominal designs and Kalman filter, and the model
    /// with `overrides` (`section.name` → value) applied to the plant the flight steps. Cheaper
    /// than [`Setup::new`] with the overrides in the configuration (nothing is redesigned), and
    /// equal to it.
    ///
    /// # Errors
    /// [`SetupError::PlantOverride`] for an unknown parameter or a bad value, and the model's
    /// discretization errors.
    pub fn with_plant_overrides(
        &self,
        overrides: BTreeMap<String, f64>,
    ) -> Result<Self, SetupError> {
        let mut out = self.clone();
        out.config.plant_overrides = overrides;
        (out.plant_flown, out.plant_at_rest) =
            flown_plant(&out.config, &self.params, &self.model, &self.plant)?;
        Ok(out)
    }

    /// The run's atmosphere, `None` in calm air (no wind, turbulence or gust).
    ///
    /// # Errors
    /// [`SetupError::Atmosphere`].
    pub fn atmosphere(&self) -> Result<Option<Atmosphere>, SetupError> {
        let a = &self.config.atmosphere;
        if a.turbulence.is_none() && a.gusts.is_empty() && a.wind_ned_ftps == [0.0; 3] {
            return Ok(None);
        }
        let context = AirContext {
            seed: self.config.seed,
            ts_s: self.config.ts_s,
            trim_airspeed_ftps: self.model.trim_ftps[0],
        };
        Ok(Some(Atmosphere::new(a, context)?))
    }

    /// Everything the ticks of this run carry from outside the loop, in draw order.
    ///
    /// # Errors
    /// [`SetupError::Atmosphere`].
    pub fn disturbances(&self) -> Result<Disturbances, SetupError> {
        let c = &self.config;
        Ok(Disturbances::new(
            self.noise_source(),
            self.atmosphere()?,
            &c.sensors,
            (c.seed, c.ts_s),
        ))
    }

    /// Designs controller `kind` on this run's plant and weights.
    ///
    /// # Errors
    /// [`SetupError::Design`].
    pub fn design(&self, kind: Kind) -> Result<Design, SetupError> {
        let n = &self.config.noise;
        let input = controller::robust::DesignInput {
            continuous: &self.model.continuous,
            discrete: &self.plant,
            process_sigma: n.design_process_sigma.unwrap_or(n.process_sigma),
            measurement_sigma_ftps: n
                .design_measurement_sigma_ftps
                .unwrap_or(n.measurement_sigma_ftps),
        };
        controller::design::design(kind, &input, &self.config.weights).map_err(|source| {
            SetupError::Design {
                what: format!("{kind} design"),
                source,
            }
        })
    }

    /// A running controller of `kind`, at zero state.
    ///
    /// # Errors
    /// [`SetupError::Design`].
    pub fn controller(&self, kind: Kind) -> Result<DiscreteController, SetupError> {
        self.controller_of(kind, self.design(kind)?.form)
    }

    /// A running controller of an already designed `form` of `kind`, at zero state: the
    /// run's input limit and anti-windup, as [`Setup::controller`] gives them.
    ///
    /// # Errors
    /// [`SetupError::Design`] if the form is inconsistent.
    pub fn controller_of(
        &self,
        kind: Kind,
        form: RuntimeForm,
    ) -> Result<DiscreteController, SetupError> {
        DiscreteController::new(form, INPUT_LIMIT_RAD, self.config.controller.anti_windup).map_err(
            |e| SetupError::Design {
                what: format!("{kind} runtime form"),
                source: e.0,
            },
        )
    }

    /// The Kalman filter at x̂[0|−1] = 0.
    pub fn filter(&self) -> KalmanFilter {
        let mode = match self.config.estimator.mode {
            EstimatorMode::SteadyState => FilterMode::SteadyState,
            EstimatorMode::TimeVarying => FilterMode::TimeVarying,
        };
        KalmanFilter::new(&self.plant, &self.noise_model, &self.kalman, mode)
    }

    /// The plant at rest, with the run's servos, sensors and the air's entry.
    pub fn plant_sim(&self) -> PlantSim {
        self.plant_at_rest.clone()
    }

    /// The run's noise source (the injected σ, not the design's).
    pub fn noise_source(&self) -> NoiseSource {
        let n = &self.config.noise;
        let channels = self.plant_sim().n_process_noise();
        NoiseSource::new(
            self.config.seed,
            vec![n.process_sigma; channels],
            n.measurement_sigma_ftps,
            n.enabled,
        )
    }
}

/// The plant a flight of `config` steps: its discrete model and the plant at rest with the
/// run's servos, sensors and the air's entry. Without overrides, the nominal `model` and
/// `plant` (discretized once, so a nominal run flies bit for bit as before).
fn flown_plant(
    config: &RunConfig,
    params: &plant::ModelParams,
    model: &R50Model,
    plant: &StateSpace,
) -> Result<(StateSpace, PlantSim), SetupError> {
    let design_err = |what: &'static str| {
        move |source| SetupError::Design {
            what: what.to_owned(),
            source,
        }
    };
    let perturbed;
    let (model, discrete) = if config.plant_overrides.is_empty() {
        (model, plant.clone())
    } else {
        let p = params
            .with_values(&config.plant_overrides)
            .map_err(SetupError::PlantOverride)?;
        perturbed = R50Model::from_params(&p).map_err(design_err("flown model"))?;
        let d = perturbed
            .discretize(config.ts_s)
            .map_err(design_err("flown model's discretization"))?;
        (&perturbed, d)
    };
    let gust_input = model
        .discretize_gust_input(config.ts_s)
        .map_err(design_err("the air's entry"))?;
    let instruments = Instruments {
        servos: config.servos.clone(),
        sensors: config.sensors.clone(),
    };
    let at_rest = PlantSim::new(&discrete, process_entry(config.noise.process_entry))
        .with_instruments(gust_input, &instruments)?;
    Ok((discrete, at_rest))
}

fn process_entry(e: NoiseEntry) -> ProcessNoiseEntry {
    match e {
        NoiseEntry::Inputs => ProcessNoiseEntry::Inputs,
        NoiseEntry::AllStates => ProcessNoiseEntry::AllStates,
    }
}
