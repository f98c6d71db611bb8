//! `helirig compare`: every built-in design flown on the paper's two stages (the velocity steps
//! and the helix, body-frame references as in the paper, and the helix once more as a
//! world-frame target) over a list of seeds, judged against the paper's findings
//! ([`crate::findings`]). Runs go in parallel, each a rig in lockstep or the same loop in one
//! process; a shard of the seed list writes raw results that [`shard::merge`] combines into the
//! same report.

pub mod engine;
pub mod figures;
pub mod markdown;
pub mod report;
pub mod safety;
pub mod series;
pub mod shard;
pub mod table;
pub mod turbulence;

use crate::findings::{RunMetrics, Stage};
use controller::Kind;
use scenario::RunConfig;
use serde::{Deserialize, Serialize};

pub use engine::{CompareError, fly};
pub use report::Report;
pub use shard::Shard;

/// How each run is flown.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// The multi-process rig in lockstep (plant, estimator and controller processes).
    #[default]
    Rig,
    /// The same loop stepped in one process ([`supervisor::inproc`]): bit-for-bit the rig's
    /// records, for large sweeps.
    Inproc,
}

impl Engine {
    /// The name on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Engine::Rig => "rig",
            Engine::Inproc => "inproc",
        }
    }
}

/// What a comparison flies: both stages' configurations and the seeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Campaign {
    /// The velocity steps (flown with body-frame references).
    pub steps: RunConfig,
    /// The helix (flown with body-frame references, and as a world-frame target).
    pub helix: RunConfig,
    /// The first seed; the others follow it.
    pub first_seed: u64,
    /// How many seeds.
    pub seeds: u64,
    /// How the runs are flown.
    pub engine: Engine,
    /// Turbulence levels the world-frame helix is flown in as well (beyond the paper; empty:
    /// calm air only).
    #[serde(default)]
    pub turbulence: Vec<atmosphere::Intensity>,
    /// The height above ground of those flights, ft (MIL-F-8785C's σ and L depend on it).
    #[serde(default = "default_turbulence_altitude")]
    pub turbulence_altitude_ft: f64,
}

/// Height of the turbulence stages when none is given, ft: low altitude, where the R-50 flies
/// (`scenarios/gusty-helix.toml` says why).
pub const DEFAULT_TURBULENCE_ALTITUDE_FT: f64 = 100.0;

fn default_turbulence_altitude() -> f64 {
    DEFAULT_TURBULENCE_ALTITUDE_FT
}

/// One run of a comparison.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct RunKey {
    /// Position of the seed in the campaign's seed list.
    pub seed_index: u64,
    /// The seed.
    pub seed: u64,
    /// The stage.
    pub stage: Stage,
    /// The design.
    pub controller: Kind,
}

/// What one run produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Which run.
    pub key: RunKey,
    /// Its metrics.
    pub metrics: RunMetrics,
    /// The decimated time series, for the figures (first seed only).
    pub trace: Option<series::Trace>,
    /// What the safety net's default envelope monitor made of it.
    #[serde(default)]
    pub safety: Option<safety::SafetyCheck>,
}

impl Campaign {
    /// The seeds, in order.
    pub(crate) fn seed_list(&self) -> Vec<u64> {
        (0..self.seeds).map(|i| self.first_seed + i).collect()
    }

    /// The stages flown: the paper's, then the turbulence levels asked for, light to severe.
    pub fn stages(&self) -> Vec<Stage> {
        let mut stages = Stage::PAPER.to_vec();
        stages.extend(
            Stage::ALL
                .into_iter()
                .filter(|s| s.turbulence().is_some_and(|t| self.turbulence.contains(&t))),
        );
        stages
    }

    /// The configuration of one run: the stage's scenario in the stage's frame (and, for a
    /// turbulence stage, the helix's air replaced by Dryden turbulence of that level), the
    /// design, the seed; scheduled swaps and faults removed (a comparison flies each design
    /// alone).
    pub fn config(&self, stage: Stage, kind: Kind, seed: u64) -> RunConfig {
        let base = match stage {
            Stage::Steps => &self.steps,
            _ => &self.helix,
        };
        let mut c = base.clone();
        c.reference.set_frame(stage.frame());
        if let Some(level) = stage.turbulence() {
            c.atmosphere = atmosphere::AtmosphereSettings {
                altitude_ft: Some(self.turbulence_altitude_ft),
                turbulence: Some(atmosphere::TurbulenceSettings {
                    model: atmosphere::SpectrumModel::Dryden,
                    intensity: Some(level),
                    sigma_ftps: None,
                    scale_length_ft: None,
                    roll_rate: false,
                }),
                ..atmosphere::AtmosphereSettings::default()
            };
        }
        c.controller.kind = kind;
        c.controller.command = None;
        c.controller.named = None;
        c.seed = seed;
        c.swaps.clear();
        c.faults.clear();
        c
    }

    /// Every run of `shard`, seed by seed, each seed's stages and designs in order.
    pub fn runs(&self, shard: Shard) -> Vec<RunKey> {
        let seeds = self.seed_list();
        shard
            .slice(seeds.len())
            .flat_map(|i| {
                self.stages().into_iter().flat_map(move |stage| {
                    Kind::ALL
                        .into_iter()
                        .map(move |controller| (i, stage, controller))
                })
            })
            .map(|(i, stage, controller)| RunKey {
                seed_index: i as u64,
                seed: seeds[i],
                stage,
                controller,
            })
            .collect()
    }
}
