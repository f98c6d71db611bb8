//! What a robustness sweep is ([`Sweep`]: the helix, the uncertain parameters, N, the seed,
//! the engine) and what it finds per sample and design ([`SampleResult`]): the closed loop's
//! stability by its eigenvalues on the sample's plant, at the sweep's ranges and at every
//! parameter ±10, 20, 30 %; the smallest scaling of the ranges along the sample's direction at
//! which the loop is unstable (bisection); and, if stable, the flight's position error and
//! input use ([`FlightMetrics`]).

use crate::RobustError;
use crate::json_f64;
use crate::loops::design_loop_on;
use crate::sampling::{Draws, JUDGED_LEVELS};
use controller::{DiscreteController, Kind, RuntimeForm};
use lti::StateSpace;
use lti::margins::closed_loop_stability;
use record::TickRecord;
use scenario::uncertainty::{UncertainParam, UncertaintySettings};
use scenario::{RunConfig, Setup};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// How the stable samples are flown.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// The loop in one process (`supervisor::inproc`), the default.
    #[default]
    Inproc,
    /// The multi-process rig in lockstep, the flown plant's parameters in its configuration.
    Rig,
}

impl Engine {
    /// The name on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Inproc => "inproc",
            Engine::Rig => "rig",
        }
    }
}

/// Largest scaling of the ranges the bisection looks at: beyond ±4× the ranges a plant is no
/// longer the identified one.
pub const MAX_SCALE: f64 = 4.0;
/// Bisection steps: the critical scaling to within `MAX_SCALE / 2¹²` ≈ 0.001.
const BISECTION_STEPS: u32 = 12;
/// A flight whose speed error exceeds this, ft/s, or whose state is not finite, has diverged:
/// the helix flies at 5 ft/s and the stable designs stay within a few ft/s of it.
pub const DIVERGED_SPEED_ERROR_FTPS: f64 = 50.0;

/// One robustness sweep (the same in every shard of it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sweep {
    /// The flight every sample flies (the helix; its seed is the noise's, the same for all).
    pub config: RunConfig,
    /// The scenario's `[uncertainty]`.
    pub uncertainty: UncertaintySettings,
    /// The uncertain parameters (model file ranges widened by `uncertainty`).
    pub params: Vec<UncertainParam>,
    /// N.
    pub samples: usize,
    /// The Latin hypercube's seed.
    pub seed: u64,
    /// How the stable samples fly.
    pub engine: Engine,
}

/// What one flight of a stable sample measured.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FlightMetrics {
    /// RMS distance to the target (horizontal and vertical), ft.
    pub position_rms_ft: f64,
    /// Largest distance to the target, ft.
    pub position_max_ft: f64,
    /// RMS of the four input demands, deg.
    pub input_rms_deg: f64,
    /// Largest |input demand|, deg.
    pub input_max_deg: f64,
    /// Fraction of ticks with an input clipped at ±30°.
    pub saturated_fraction: f64,
    /// Whether the flight diverged (speed error over [`DIVERGED_SPEED_ERROR_FTPS`], or not
    /// finite).
    pub diverged: bool,
}

impl FlightMetrics {
    /// The metrics of a flight's records.
    pub fn of(records: &[TickRecord]) -> Self {
        let mut sums = FlightSums::default();
        records.iter().for_each(|r| sums.add(r));
        sums.metrics()
    }
}

/// [`FlightMetrics`] accumulated tick by tick, so that an in-process flight keeps no records.
#[derive(Debug, Clone, Copy, Default)]
pub struct FlightSums {
    ticks: usize,
    pos_sq: f64,
    pos_max: f64,
    u_sq: f64,
    u_max: f64,
    saturated: usize,
    diverged: bool,
}

impl FlightSums {
    /// Adds one tick.
    pub fn add(&mut self, r: &TickRecord) {
        let d: f64 = (0..3)
            .map(|i| (r.position_world_ft[i] - r.target_world_ft[i]).powi(2))
            .sum();
        self.pos_sq += d;
        self.pos_max = self.pos_max.max(d.sqrt());
        for u in r.demand_rad {
            self.u_sq += u.to_degrees().powi(2);
            self.u_max = self.u_max.max(u.to_degrees().abs());
        }
        self.saturated += usize::from(r.saturated_mask != 0);
        let speed_error = (0..3)
            .map(|i| (r.reference_ftps[i] - r.true_state[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        // A NaN speed error (a non-finite state) counts as diverged.
        self.diverged |= speed_error.is_nan() || speed_error > DIVERGED_SPEED_ERROR_FTPS;
        self.ticks += 1;
    }

    /// The metrics of the ticks added.
    pub fn metrics(&self) -> FlightMetrics {
        let n = self.ticks.max(1) as f64;
        FlightMetrics {
            position_rms_ft: (self.pos_sq / n).sqrt(),
            position_max_ft: self.pos_max,
            input_rms_deg: (self.u_sq / (4.0 * n)).sqrt(),
            input_max_deg: self.u_max,
            saturated_fraction: self.saturated as f64 / n,
            diverged: self.diverged,
        }
    }
}

/// One sample's verdicts for one design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleResult {
    /// The sample's index.
    pub sample: usize,
    /// The design.
    pub design: Kind,
    /// Largest |pole| of the closed loop on the sample's plant.
    pub spectral_radius: f64,
    /// Whether every pole is inside the unit circle.
    pub stable: bool,
    /// Stability with every identified parameter ±10, 20, 30 % ([`JUDGED_LEVELS`]), the same
    /// unit draw.
    pub stable_at_levels: Vec<bool>,
    /// The smallest scaling of the ranges, along this sample's direction, at which the loop is
    /// unstable (∞: none up to the bisection's end).
    #[serde(with = "json_f64")]
    pub critical_scale: f64,
    /// The flight, if the sample is stable.
    pub flight: Option<FlightMetrics>,
}

/// A sweep made ready: the nominal setup, each design's runtime form and controller, the
/// draws at the sweep's ranges and at the judged levels.
pub struct Prepared {
    /// The nominal setup.
    pub setup: Setup,
    /// Each design of [`Kind::ALL`]: its runtime form and controller at zero state.
    pub designs: Vec<(Kind, RuntimeForm, DiscreteController)>,
    /// The draws of the sweep's parameters.
    pub draws: Draws,
    /// The draws of every identified parameter at each judged level.
    pub levels: Vec<Draws>,
    /// The bisection's upper end.
    pub max_scale: f64,
}

impl Sweep {
    /// The sweep of `config` (swaps, faults and named controllers removed: each design flies
    /// alone) with `uncertainty`'s ranges over the model file's: `samples` plants drawn from
    /// `seed`, flown by `engine`.
    ///
    /// # Errors
    /// [`RobustError::Setup`] if the model file cannot be read.
    pub fn new(
        mut config: RunConfig,
        uncertainty: UncertaintySettings,
        samples: usize,
        seed: u64,
        engine: Engine,
    ) -> Result<Self, RobustError> {
        config.controller.command = None;
        config.controller.named = None;
        config.swaps.clear();
        config.faults.clear();
        config.plant_overrides.clear();
        let (model, _) = plant::load_model(&config.model).map_err(scenario::SetupError::from)?;
        let params = uncertainty.ranges(&model);
        Ok(Self {
            config,
            uncertainty,
            params,
            samples,
            seed,
            engine,
        })
    }

    /// Builds the nominal setup and every design, and draws the samples.
    ///
    /// # Errors
    /// [`RobustError::Setup`]; [`RobustError::NothingUncertain`] without parameters.
    pub fn prepare(&self) -> Result<Prepared, RobustError> {
        if self.params.is_empty() {
            return Err(RobustError::NothingUncertain(format!(
                "scenario {:?}: no parameter of model {:?} has a range; give ranges in the model \
                 file or an [uncertainty] section (e.g. all = 0.2)",
                self.config.scenario, self.config.model
            )));
        }
        let setup = Setup::new(&self.config)?;
        let mut designs = Vec::new();
        for kind in Kind::ALL {
            // Designed once (the mixed design takes half a second): the controller is its form.
            let form = setup.design(kind)?.form;
            let controller = setup.controller_of(kind, form.clone())?;
            designs.push((kind, form, controller));
        }
        let draws = Draws::new(self.params.clone(), self.samples, self.seed);
        let levels = JUDGED_LEVELS
            .iter()
            .map(|&f| {
                Draws::new(
                    UncertaintySettings::all(f).ranges(&setup.params),
                    self.samples,
                    self.seed,
                )
            })
            .collect();
        let max_scale = MAX_SCALE.min(draws.positive_scale_limit());
        Ok(Prepared {
            setup,
            designs,
            draws,
            levels,
            max_scale,
        })
    }
}

impl Prepared {
    /// The discrete plant (F, G, H) with `values` in place of the nominal parameters.
    ///
    /// # Errors
    /// A sentence: a value the model cannot take, a failed discretization.
    pub fn plant_with(&self, values: &BTreeMap<String, f64>) -> Result<StateSpace, String> {
        let p = self.setup.params.with_values(values)?;
        let model = plant::R50Model::from_params(&p).map_err(|e| e.to_string())?;
        model
            .discretize(self.setup.config.ts_s)
            .map_err(|e| e.to_string())
    }

    /// The largest |pole| of design `d`'s loop around `plant`, and whether it is stable.
    ///
    /// # Errors
    /// A sentence (a shape mismatch, no Schur convergence).
    pub fn stability(&self, d: usize, plant: &StateSpace) -> Result<(f64, bool), String> {
        let (kind, form, _) = &self.designs[d];
        let lp = design_loop_on(&self.setup, *kind, form, plant).map_err(|e| e.to_string())?;
        let s = closed_loop_stability(&lp.plant, &lp.controller).map_err(|e| e.to_string())?;
        Ok((s.worst_pole.map_or(0.0, |z| z.norm()), s.stable))
    }

    /// Whether design `d` is stable on sample `k` at scaling `scale`.
    fn stable_at(&self, d: usize, k: usize, scale: f64) -> Result<bool, String> {
        let plant = self.plant_with(&self.draws.values(k, scale))?;
        Ok(self.stability(d, &plant)?.1)
    }

    /// The smallest scaling of sample `k`'s direction at which design `d` is unstable, by
    /// bisection on [0, max_scale] (∞ if stable at max_scale). The nominal (scaling 0) is
    /// stable; if stability is lost and regained along the way, the bisection finds one of the
    /// crossings, not necessarily the first.
    ///
    /// # Errors
    /// As [`Prepared::stability`].
    pub fn critical_scale(&self, d: usize, k: usize) -> Result<f64, String> {
        if self.stable_at(d, k, self.max_scale)? {
            return Ok(f64::INFINITY);
        }
        let (mut lo, mut hi) = (0.0, self.max_scale);
        for _ in 0..BISECTION_STEPS {
            let mid = 0.5 * (lo + hi);
            if self.stable_at(d, k, mid)? {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(hi)
    }

    /// Sample `k`'s plants: at the sweep's ranges, then at each judged level.
    ///
    /// # Errors
    /// [`RobustError::Sample`] (reported against the first design).
    pub fn plants(&self, k: usize) -> Result<(StateSpace, Vec<StateSpace>), RobustError> {
        let err = |reason| RobustError::Sample {
            sample: k,
            design: Kind::ALL[0],
            reason,
        };
        let plant = self.plant_with(&self.draws.values(k, 1.0)).map_err(err)?;
        let levels = self
            .levels
            .iter()
            .map(|l| self.plant_with(&l.values(k, 1.0)))
            .collect::<Result<_, _>>()
            .map_err(err)?;
        Ok((plant, levels))
    }

    /// Everything but the flight, for sample `k` and design `d`, on sample k's `plant` and
    /// `level_plants` ([`Prepared::plants`]).
    ///
    /// # Errors
    /// [`RobustError::Sample`].
    pub fn judge_sample(
        &self,
        d: usize,
        k: usize,
        plant: &StateSpace,
        level_plants: &[StateSpace],
    ) -> Result<SampleResult, RobustError> {
        let kind = self.designs[d].0;
        let err = |reason| RobustError::Sample {
            sample: k,
            design: kind,
            reason,
        };
        let (spectral_radius, stable) = self.stability(d, plant).map_err(err)?;
        let stable_at_levels = level_plants
            .iter()
            .map(|p| Ok(self.stability(d, p)?.1))
            .collect::<Result<_, String>>()
            .map_err(err)?;
        let critical_scale = self.critical_scale(d, k).map_err(err)?;
        Ok(SampleResult {
            sample: k,
            design: kind,
            spectral_radius,
            stable,
            stable_at_levels,
            critical_scale,
            flight: None,
        })
    }
}
