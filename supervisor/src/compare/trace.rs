//! The time series a comparison keeps of its first seed's runs, for the figures: every
//! [`TRACE_EVERY_TICKS`]-th tick of what the paper plots.

use crate::record::TickRecord;
use serde::{Deserialize, Serialize};

/// One sample is kept every this many ticks (10 Hz at the paper's 100 Hz: the loops' time
/// constants are 0.5 s and more, and a 100 s run stays 1000 points per series).
pub const TRACE_EVERY_TICKS: usize = 10;

/// A run's time series at [`TRACE_EVERY_TICKS`].
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Trace {
    /// Sim time, s.
    pub t_s: Vec<f64>,
    /// Velocity reference u, v, w, ft/s.
    pub reference_ftps: Vec<[f64; 3]>,
    /// True velocity u, v, w, ft/s.
    pub true_ftps: Vec<[f64; 3]>,
    /// The control law's demand before the ±30° limit, lat, lon, ped, col, deg.
    pub demand_deg: Vec<[f64; 4]>,
    /// Vehicle position north, east, down, ft.
    pub position_world_ft: Vec<[f64; 3]>,
    /// Target position north, east, down, ft.
    pub target_world_ft: Vec<[f64; 3]>,
}

impl Trace {
    /// Every [`TRACE_EVERY_TICKS`]-th record of `records`, and the last one.
    pub fn of(records: &[TickRecord]) -> Self {
        let mut t = Self::default();
        let last = records.len().saturating_sub(1);
        for (k, r) in records.iter().enumerate() {
            if k % TRACE_EVERY_TICKS != 0 && k != last {
                continue;
            }
            t.t_s.push(r.sim_time_s);
            t.reference_ftps.push(r.reference_ftps);
            t.true_ftps
                .push([r.true_state[0], r.true_state[1], r.true_state[2]]);
            t.demand_deg.push(r.demand_rad.map(f64::to_degrees));
            t.position_world_ft.push(r.position_world_ft);
            t.target_world_ft.push(r.target_world_ft);
        }
        t
    }
}
