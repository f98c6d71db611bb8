//! The run summary of the `--summary-json` contract, and the tracking metrics computed from the
//! tick records.

use crate::record::TickRecord;
use serde::{Deserialize, Serialize};

/// Per-axis values on u, v, w.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Uvw {
    /// Forward.
    pub u: f64,
    /// Lateral.
    pub v: f64,
    /// Vertical.
    pub w: f64,
}

/// Per-input values.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Lateral cyclic.
    pub lat: f64,
    /// Longitudinal cyclic.
    pub lon: f64,
    /// Pedal.
    pub ped: f64,
    /// Collective.
    pub col: f64,
}

/// Tracking and effort metrics of a list of ticks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// RMS of r − (true u, v, w), ft/s.
    pub rms_error: Uvw,
    /// Largest |applied input|, rad.
    pub max_abs_input_rad: Inputs,
    /// Largest |demand| of the control law before its ±30° limit, rad.
    pub max_abs_demand_rad: Inputs,
    /// Fraction of ticks on which any input was clipped.
    pub saturated_fraction: f64,
    /// Ticks on which the plant held a command.
    pub held_ticks: u64,
    /// Position at the last tick, ft.
    pub final_position_ft: [f64; 3],
}

impl Metrics {
    /// Computes the metrics.
    pub fn of(records: &[TickRecord]) -> Self {
        let n = records.len().max(1) as f64;
        let mut sq = [0.0; 3];
        let mut max_in = [0.0_f64; 4];
        let mut max_demand = [0.0_f64; 4];
        let mut saturated = 0u64;
        let mut held_ticks = 0u64;
        for r in records {
            for (i, s) in sq.iter_mut().enumerate() {
                *s += (r.reference_ftps[i] - r.true_state[i]).powi(2);
            }
            for i in 0..4 {
                max_in[i] = max_in[i].max(r.applied_rad[i].abs());
                max_demand[i] = max_demand[i].max(r.demand_rad[i].abs());
            }
            let limit = plant::sim::INPUT_LIMIT_RAD;
            saturated +=
                u64::from(r.saturated_mask != 0 || r.demand_rad.iter().any(|u| u.abs() > limit));
            held_ticks += u64::from(r.held);
        }
        let inputs = |a: [f64; 4]| Inputs {
            lat: a[0],
            lon: a[1],
            ped: a[2],
            col: a[3],
        };
        Self {
            rms_error: Uvw {
                u: (sq[0] / n).sqrt(),
                v: (sq[1] / n).sqrt(),
                w: (sq[2] / n).sqrt(),
            },
            max_abs_input_rad: inputs(max_in),
            max_abs_demand_rad: inputs(max_demand),
            saturated_fraction: saturated as f64 / n,
            held_ticks,
            final_position_ft: records.last().map_or([0.0; 3], |r| r.position_world_ft),
        }
    }
}

/// p50, p99 and max of a sample of values.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Percentiles {
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest.
    pub max: f64,
}

impl Percentiles {
    /// Percentiles (nearest rank) of `values`; all zero for an empty sample.
    pub fn of(values: &[f64]) -> Self {
        if values.is_empty() {
            return Self::default();
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let rank = |p: f64| v[((p * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
        Self {
            p50: rank(0.50),
            p99: rank(0.99),
            max: v[v.len() - 1],
        }
    }
}

/// One swap of the active controller (or a refused attempt).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SwapSummary {
    /// Tick from which the new controller was active (or the request tick, if refused).
    pub tick: u64,
    /// Kind before.
    pub from: String,
    /// Kind requested.
    pub to: String,
    /// Whether it happened.
    pub ok: bool,
    /// Why not, or "ok".
    pub reason: String,
    /// Who asked: `scheduled` (scenario or `--swap-at`), `remote` (`helirig swap`), `key`.
    #[serde(default)]
    pub origin: String,
    /// Largest change of the applied input across the flip tick, rad (`None` if refused).
    pub jump_rad: Option<f64>,
}

/// Percentiles of each part of the loop latency (see `rig::assemble::Hops`), µs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct HopLatency {
    /// Tick sent → the plant's Truth sent (one hop and the plant's step).
    pub tick_to_plant: Percentiles,
    /// Truth sent → the active command sent (the controller's hop, LQGI: and the estimator's).
    pub plant_to_command: Percentiles,
    /// Command sent → applied by the plant (one hop).
    pub command_to_plant: Percentiles,
}

impl HopLatency {
    /// Percentiles of `hops`.
    pub fn of(hops: &[crate::rig::assemble::Hops]) -> Self {
        let part = |f: fn(&crate::rig::assemble::Hops) -> f64| {
            Percentiles::of(&hops.iter().map(f).collect::<Vec<f64>>())
        };
        Self {
            tick_to_plant: part(|h| h.tick_to_plant_us),
            plant_to_command: part(|h| h.plant_to_command_us),
            command_to_plant: part(|h| h.command_to_plant_us),
        }
    }
}

/// The `--summary-json` contract of DESIGN.md, plus a few descriptive keys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Ticks recorded.
    pub ticks: u64,
    /// Ticks at which the plant applied a held command.
    pub held_ticks: u64,
    /// Commands that did not reach the plant before the next tick was due.
    pub deadline_misses: u64,
    /// Samples refused, each once, by the node that would have used them: wrong run token,
    /// non-finite, out of range, a controller id the supervisor did not start, or a command for
    /// the wrong tick (commands are judged by the plant, measurements by the estimator and the
    /// controllers, estimates by the controllers). The break-down is in `nodes`.
    pub rejected_samples: u64,
    /// Swaps.
    pub swaps: Vec<SwapSummary>,
    /// Node restarts.
    pub restarts: u64,
    /// Controller kind active at the end.
    pub controller: String,
    /// Noise seed.
    pub seed: u64,
    /// RMS tracking error, ft/s.
    pub rms_error: Uvw,
    /// Largest applied input, rad.
    pub max_abs_input_rad: Inputs,
    /// Largest control-law demand before the ±30° limit, rad.
    pub max_abs_demand_rad: Inputs,
    /// Fraction of ticks with an input at its limit.
    pub saturated_fraction: f64,
    /// Tick sent → command applied, µs.
    pub loop_latency_us: Percentiles,
    /// Tick send time − deadline, µs (zero in lockstep).
    pub tick_jitter_us: Percentiles,
    /// The loop latency split at its process hops, µs.
    #[serde(default)]
    pub hop_latency_us: HopLatency,
    /// Wall-clock time of the flight, s.
    pub wall_time_s: f64,
    /// Ticks per wall-clock second.
    pub ticks_per_s: f64,
    /// Vehicle position at the end, ft.
    pub final_position_ft: [f64; 3],
    /// `lockstep` or `real_time`.
    pub mode: String,
    /// The run id.
    pub run_id: String,
    /// Scenario name.
    pub scenario: String,
    /// Records with a part missing.
    pub incomplete_records: u64,
    /// Ended early by Ctrl-C / SIGTERM.
    pub interrupted: bool,
    /// Ended early because a node died.
    pub fatal: Option<String>,
    /// Every node process of the run, restarted and swapped-out ones included: the counters it
    /// printed at exit, its exit status and whether the supervisor had to kill it.
    #[serde(default)]
    pub nodes: Vec<serde_json::Value>,
    /// Real-time scheduling: the kernel, and what each process actually got.
    #[serde(default)]
    pub realtime: crate::realtime::RealtimeSummary,
}

/// Each node's counters with how it ended, for [`RunSummary::nodes`].
pub fn node_reports(exits: &[crate::rig::children::NodeExit]) -> Vec<serde_json::Value> {
    exits
        .iter()
        .map(|e| {
            let mut v = e
                .counters
                .clone()
                .filter(serde_json::Value::is_object)
                .unwrap_or_else(|| serde_json::json!({ "node": e.name }));
            v["exit"] = e.status.map(|s| s.to_string()).into();
            v["killed"] = e.killed.into();
            v
        })
        .collect()
}

/// Sums the `rejected` counters the nodes printed at exit.
pub fn rejected_total(exits: &[crate::rig::children::NodeExit]) -> u64 {
    exits
        .iter()
        .filter_map(|e| e.counters.as_ref()?.get("rejected")?.as_u64())
        .sum()
}
