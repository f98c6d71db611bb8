//! The safety net's default limits judged on a comparison's nominal flights: every run's
//! records go through the same envelope monitor the rig runs (`supervisor::policy::safety`,
//! default `[safety]`), and the report says how many tripped and how close the worst came to
//! each limit. A trip here is a false alarm: these are the designs flying what they were
//! designed for.

use super::report::Report;
use crate::findings::Stage;
use record::TickRecord;
use scenario::safety::SafetySettings;
use serde::{Deserialize, Serialize};
use supervisor::policy::safety::{Limit, Peaks, SafetyMonitor};

/// What the monitor made of one run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SafetyCheck {
    /// How close it came to each limit.
    pub peaks: Peaks,
    /// The first breach, if it tripped (a false alarm on a nominal flight).
    pub trip: Option<Trip>,
}

/// A breach of the envelope in a comparison run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Trip {
    /// The tick of the record that breached.
    pub tick: u64,
    /// Which limit.
    pub limit: Limit,
    /// Its value.
    pub value: f64,
    /// The bound.
    pub bound: f64,
}

/// Runs the default monitor over `records` (flown at `ts_s`; `world_frame`: the position limit
/// applies). The monitor keeps watching after a breach (re-armed at once, no grace), so the
/// peaks cover the whole flight.
pub fn check(records: &[TickRecord], ts_s: f64, world_frame: bool) -> SafetyCheck {
    let first_id = records.first().map_or(1, |r| r.controller_id);
    let mut monitor = SafetyMonitor::new(&SafetySettings::default(), ts_s, world_frame, first_id);
    let mut trip = None;
    for r in records {
        if let Some(b) = monitor.check(r) {
            trip.get_or_insert(Trip {
                tick: b.tick,
                limit: b.limit,
                value: b.value,
                bound: b.bound,
            });
            monitor.rearm(r.tick + 1, 0, r.controller_id);
        }
    }
    SafetyCheck {
        peaks: monitor.peaks(),
        trip,
    }
}

/// One stage of the report: runs, trips, and the largest peak of each limit over its runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SafetyRow {
    /// The stage.
    pub stage: Stage,
    /// Runs checked.
    pub runs: usize,
    /// Runs that tripped.
    pub trips: usize,
    /// The worst of each limit over the stage's runs and designs.
    pub worst: Peaks,
}

/// The rows of `r`, one per stage that has checked runs.
pub fn rows(r: &Report) -> Vec<SafetyRow> {
    r.flights
        .stages
        .iter()
        .filter_map(|&stage| {
            let checks: Vec<&SafetyCheck> = r
                .runs
                .iter()
                .filter(|row| row.stage == stage)
                .filter_map(|row| row.safety.as_ref())
                .collect();
            (!checks.is_empty()).then(|| SafetyRow {
                stage,
                runs: checks.len(),
                trips: checks.iter().filter(|c| c.trip.is_some()).count(),
                worst: checks
                    .iter()
                    .fold(Peaks::default(), |w, c| worst(w, c.peaks)),
            })
        })
        .collect()
}

fn worst(a: Peaks, b: Peaks) -> Peaks {
    Peaks {
        attitude_deg: a.attitude_deg.max(b.attitude_deg),
        velocity_error_ftps: a.velocity_error_ftps.max(b.velocity_error_ftps),
        position_error_ft: a.position_error_ft.max(b.position_error_ft),
        saturated_s: a.saturated_s.max(b.saturated_s),
        mean_nis: a.mean_nis.max(b.mean_nis),
        held_ticks: a.held_ticks.max(b.held_ticks),
        command_rad: a.command_rad.max(b.command_rad),
    }
}

/// The table's header and its rows as cells: stage, trips/runs, then each limit as
/// `worst / bound`.
pub fn table(r: &Report) -> Option<(Vec<String>, Vec<Vec<String>>)> {
    let rows = rows(r);
    if rows.is_empty() {
        return None;
    }
    let s = SafetySettings::default();
    let header = [
        "stage",
        "trips / runs",
        "attitude, deg",
        "velocity error, ft/s",
        "position error, ft",
        "saturated, s",
        "mean NIS",
        "held ticks",
    ]
    .map(str::to_owned)
    .to_vec();
    let cell = |v: f64, bound: f64| format!("{v:.2} / {bound}");
    let body = rows
        .iter()
        .map(|row| {
            let w = &row.worst;
            let position = if row.stage.frame() == scenario::trajectory::Frame::World {
                cell(w.position_error_ft, s.max_position_error_ft)
            } else {
                "—".to_owned()
            };
            vec![
                row.stage.name().to_owned(),
                format!("{} / {}", row.trips, row.runs),
                cell(w.attitude_deg, s.max_attitude_deg),
                cell(w.velocity_error_ftps, s.max_velocity_error_ftps),
                position,
                cell(w.saturated_s, s.max_saturated_s),
                cell(w.mean_nis, s.max_mean_nis),
                cell(w.held_ticks, s.max_held_ticks as f64),
            ]
        })
        .collect();
    Some((header, body))
}
