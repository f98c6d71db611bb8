//! The comparison's report, built from its runs' raw results alone (so that merged shards give
//! the very report of an unsharded run): the verdict table, every design's spread per stage,
//! and every run's metrics. `compare --json` prints it; `--report DIR` writes it as
//! `report.json`.

use super::{Campaign, RunResult};
use crate::findings::metrics::{DEFINITIONS, RunMetrics};
use crate::findings::spread::Spread;
use crate::findings::{FindingRow, SeedFlights, Stage, judge, judge::Verdict};
use controller::Kind;
use serde::{Deserialize, Serialize};

/// Version of the report's keys (README "Comparing the designs").
pub(crate) const REPORT_FORMAT: u32 = 1;

/// The paper the findings are from.
pub(crate) const PAPER: &str = "Mahmoud & Koesdwiady (2012), Improved digital tracking controller \
                         design for pilot-scale unmanned helicopter, §4 and Fig. 12";

/// A metric's name and definition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Definition {
    /// Key.
    pub name: String,
    /// In words.
    pub definition: String,
}

/// What was flown.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Flights {
    /// The steps scenario's name.
    pub steps_scenario: String,
    /// The helix scenario's name.
    pub helix_scenario: String,
    /// Model (name or path).
    pub model: String,
    /// Steps duration, s.
    pub steps_duration_s: f64,
    /// Helix duration, s.
    pub helix_duration_s: f64,
    /// Noise injected.
    pub noise: bool,
    /// The seeds.
    pub seeds: Vec<u64>,
    /// `rig` or `inproc`.
    pub engine: String,
    /// The stages, each flown by every design on every seed.
    pub stages: Vec<Stage>,
    /// Height above ground of the turbulence stages, ft.
    #[serde(default)]
    pub turbulence_altitude_ft: f64,
}

/// One design on one stage, over the seeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignStage {
    /// Stage.
    pub stage: Stage,
    /// Design.
    pub controller: Kind,
    /// RMS error u, v, w, ft/s.
    pub rms_error_ftps: [Option<Spread>; 3],
    /// Largest |demand| over the four inputs, deg.
    pub max_abs_demand_deg: Option<Spread>,
    /// Seeds on which the demand stayed within ±30°.
    pub within_limits_seeds: usize,
    /// Fraction of ticks with an input clipped.
    pub saturated_fraction: Option<Spread>,
    /// RMS horizontal position error, ft.
    pub position_rms_horizontal_ft: Option<Spread>,
    /// Final horizontal position error, ft.
    pub position_final_horizontal_ft: Option<Spread>,
}

/// One run's metrics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRow {
    /// Seed.
    pub seed: u64,
    /// Stage.
    pub stage: Stage,
    /// Design.
    pub controller: Kind,
    /// Metrics.
    pub metrics: RunMetrics,
    /// The safety net's default monitor on it.
    #[serde(default)]
    pub safety: Option<super::safety::SafetyCheck>,
}

/// The report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// `REPORT_FORMAT`.
    pub format: u32,
    /// `PAPER`.
    pub paper: String,
    /// What was flown.
    pub flights: Flights,
    /// Every metric's definition.
    pub definitions: Vec<Definition>,
    /// The verdict table, one row per finding.
    pub findings: Vec<FindingRow>,
    /// Findings on which the project agrees with the paper.
    pub agree: usize,
    /// Findings judged.
    pub judged: usize,
    /// Every design on every stage, over the seeds.
    pub designs: Vec<DesignStage>,
    /// Every run.
    pub runs: Vec<RunRow>,
}

fn spread(
    results: &[RunResult],
    stage: Stage,
    kind: Kind,
    f: impl Fn(&RunMetrics) -> Option<f64>,
) -> Option<Spread> {
    let values: Vec<f64> = results
        .iter()
        .filter(|r| r.key.stage == stage && r.key.controller == kind)
        .filter_map(|r| f(&r.metrics))
        .collect();
    Spread::of(&values)
}

fn design_stage(results: &[RunResult], stage: Stage, kind: Kind) -> DesignStage {
    let s = |f: &dyn Fn(&RunMetrics) -> Option<f64>| spread(results, stage, kind, f);
    DesignStage {
        stage,
        controller: kind,
        rms_error_ftps: [
            s(&|m| Some(m.rms_error_ftps.u)),
            s(&|m| Some(m.rms_error_ftps.v)),
            s(&|m| Some(m.rms_error_ftps.w)),
        ],
        max_abs_demand_deg: s(&|m| Some(m.max_abs_demand_all_deg)),
        within_limits_seeds: results
            .iter()
            .filter(|r| r.key.stage == stage && r.key.controller == kind)
            .filter(|r| r.metrics.within_limits)
            .count(),
        saturated_fraction: s(&|m| Some(m.saturated_fraction)),
        position_rms_horizontal_ft: s(&|m| Some(m.position_error_ft.rms_horizontal)),
        position_final_horizontal_ft: s(&|m| Some(m.position_error_ft.final_horizontal)),
    }
}

impl Report {
    /// The report of `results` (every run of `campaign`, in run order).
    pub fn new(campaign: &Campaign, results: &[RunResult]) -> Self {
        let seeds = campaign.seed_list();
        let per_seed: Vec<SeedFlights> = (0..seeds.len() as u64)
            .map(|i| {
                results
                    .iter()
                    .filter(|r| r.key.seed_index == i)
                    .map(|r| ((r.key.stage, r.key.controller), r.metrics.clone()))
                    .collect()
            })
            .collect();
        let findings = judge(&per_seed);
        let count = |v: Verdict| findings.iter().filter(|f| f.verdict == v).count();
        let designs = campaign
            .stages()
            .into_iter()
            .flat_map(|stage| Kind::ALL.iter().map(move |&k| (stage, k)))
            .map(|(stage, k)| design_stage(results, stage, k))
            .collect();
        Self {
            format: REPORT_FORMAT,
            paper: PAPER.to_owned(),
            flights: Flights {
                steps_scenario: campaign.steps.scenario.clone(),
                helix_scenario: campaign.helix.scenario.clone(),
                model: campaign.steps.model.clone(),
                steps_duration_s: campaign.steps.duration_s,
                helix_duration_s: campaign.helix.duration_s,
                noise: campaign.steps.noise.enabled,
                seeds,
                engine: campaign.engine.name().to_owned(),
                stages: campaign.stages(),
                turbulence_altitude_ft: campaign.turbulence_altitude_ft,
            },
            definitions: DEFINITIONS
                .iter()
                .map(|(n, d)| Definition {
                    name: (*n).to_owned(),
                    definition: (*d).to_owned(),
                })
                .collect(),
            agree: count(Verdict::Agree),
            judged: count(Verdict::Agree) + count(Verdict::Disagree),
            findings,
            designs,
            runs: results
                .iter()
                .map(|r| RunRow {
                    seed: r.key.seed,
                    stage: r.key.stage,
                    controller: r.key.controller,
                    metrics: r.metrics.clone(),
                    safety: r.safety.clone(),
                })
                .collect(),
        }
    }
}

/// The report directory could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A file or the directory.
    #[error("{path}: cannot write")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// A figure.
    #[error(transparent)]
    Plot(#[from] plots::PlotError),
}

/// Writes `dir/report.json`, `dir/report.md` and `dir/figures/*.{png,svg}` (figures from the
/// first seed's traces in `results`); `command` is named on the page as what made it. Returns
/// the PNG files written.
///
/// # Errors
/// [`ReportError`].
pub fn write_dir(
    dir: &std::path::Path,
    report: &Report,
    results: &[RunResult],
    command: &str,
) -> Result<Vec<std::path::PathBuf>, ReportError> {
    let io = |path: &std::path::Path| {
        let path = path.to_owned();
        move |source| ReportError::Io { path, source }
    };
    let figures = dir.join("figures");
    std::fs::create_dir_all(&figures).map_err(io(&figures))?;
    let json = serde_json::to_string_pretty(report).unwrap_or_default() + "\n";
    let path = dir.join("report.json");
    std::fs::write(&path, json).map_err(io(&path))?;
    let pngs = super::figures::write(&figures, report, results)?;
    let names: Vec<String> = pngs
        .iter()
        .filter_map(|p| p.file_name()?.to_str().map(|n| format!("figures/{n}")))
        .collect();
    let path = dir.join("report.md");
    std::fs::write(&path, super::markdown::page(report, &names, command)).map_err(io(&path))?;
    Ok(pngs)
}
