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
