//! A batch of ticks as columns: each time series is one chunk per batch (`send_columns`), with
//! a row per tick, or (the series that hold their value, [`crate::held`]) a row where the value
//! changes.

use super::held::{Held, NearLimit};
use super::paths;
use plant::model::ix;
use record::TickRecord;
use rerun::{RecordingStream, RecordingStreamError, Scalars, TimeColumn};
use std::collections::BTreeMap;

type Sent = Result<(), RecordingStreamError>;

/// The time columns of `records`.
pub(super) fn index<'a>(records: impl Iterator<Item = &'a TickRecord> + Clone) -> [TimeColumn; 2] {
    [
        TimeColumn::new_duration_secs(paths::SIM_TIME, records.clone().map(|r| r.sim_time_s)),
        TimeColumn::new_sequence(paths::TICK, records.map(|r| r.tick as i64)),
    ]
}

fn column(rec: &RecordingStream, path: &str, index: &[TimeColumn; 2], values: Vec<f64>) -> Sent {
    rec.send_columns(
        path,
        index.clone(),
        Scalars::new(values).columns_of_unit_batches()?,
    )
}

/// The column state kept across batches.
#[derive(Debug, Default)]
pub(super) struct Columns {
    held: BTreeMap<String, Held>,
    /// Per input, the upper and the lower limit.
    near: [[NearLimit; 2]; 4],
    misses: u64,
}

impl Columns {
    /// Sends every time series of the batch `b`.
    pub(super) fn send(&mut self, rec: &RecordingStream, b: &[TickRecord]) -> Sent {
        let index = index(b.iter());
        velocities(rec, b, &index)?;
        tracking(rec, b, &index)?;
        self.inputs(rec, b, &index)?;
        self.air(rec, b)?;
        self.timing(rec, b, &index)
    }

    /// `values` (one per record of `b`) where they change.
    fn held(
        &mut self,
        rec: &RecordingStream,
        path: &str,
        b: &[TickRecord],
        values: &[f64],
    ) -> Sent {
        let rows = self.held.entry(path.to_owned()).or_default().rows(values);
        let index = index(rows.iter().map(|&i| &b[i]));
        column(rec, path, &index, rows.iter().map(|&i| values[i]).collect())
    }

    /// The applied inputs, and each limit where the input is near it.
    fn inputs(&mut self, rec: &RecordingStream, b: &[TickRecord], index: &[TimeColumn; 2]) -> Sent {
        let limit = paths::INPUT_LIMIT_DEG;
        for (i, input) in paths::INPUTS.iter().enumerate() {
            let applied: Vec<f64> = b.iter().map(|r| r.applied_rad[i].to_degrees()).collect();
            column(rec, &paths::control(input), index, applied.clone())?;
            for (side, (hi, signed)) in [(true, limit), (false, -limit)].into_iter().enumerate() {
                let near = &mut self.near[i][side];
                let line: Vec<f64> = b
                    .iter()
                    .zip(&applied)
                    .map(|(r, &u)| near.value(r.sim_time_s, u, signed))
                    .collect();
                self.held(rec, &paths::control_limit(input, hi), b, &line)?;
            }
            let demand: Vec<f64> = b
                .iter()
                .zip(&applied)
                .map(|(r, &u)| servo_demand_shown(r.servo_demand_rad[i].to_degrees(), u))
                .collect();
            self.held(rec, &paths::servo_demand(input), b, &demand)?;
        }
        Ok(())
    }

    /// The gusts and the steady wind (held: the air is calm, or the wind steady, in most runs).
    fn air(&mut self, rec: &RecordingStream, b: &[TickRecord]) -> Sent {
        for (a, axis) in paths::AXES.iter().enumerate() {
            let gust = col(b, |r| r.gust_body_ftps[a]);
            self.held(rec, &paths::gust(axis), b, &gust)?;
        }
        // A wind axis is drawn where it blows: three zero lines would cover the gusts' in
        // calm air (and a run without wind has none).
        for (a, axis) in paths::POSITION_AXES.iter().enumerate() {
            let wind = col(b, |r| {
                let w = r.wind_ned_ftps[a];
                if w == 0.0 { f64::NAN } else { w }
            });
            self.held(rec, &paths::wind(axis), b, &wind)?;
        }
        Ok(())
    }

    /// Loop latency every tick; the tick jitter and the running count of deadline misses where
    /// they change.
    fn timing(&mut self, rec: &RecordingStream, b: &[TickRecord], index: &[TimeColumn; 2]) -> Sent {
        let latency = b.iter().map(|r| r.loop_latency_us).collect();
        column(rec, &paths::timing("loop_latency_us"), index, latency)?;
        let jitter: Vec<f64> = b.iter().map(|r| r.tick_jitter_us).collect();
        self.held(rec, &paths::timing("tick_jitter_us"), b, &jitter)?;
        let mut misses = self.misses;
        let cumulative: Vec<f64> = b
            .iter()
            .map(|r| {
                misses += u64::from(r.held);
                misses as f64
            })
            .collect();
        self.misses = misses;
        self.held(rec, &paths::timing("deadline_misses"), b, &cumulative)
    }
}

/// The servo demand is drawn where it differs from the applied input by more than this, deg:
/// closer, its thin line is hidden under the applied one's, and a run without servo dynamics
/// (demand = applied) costs two rows a batch instead of one a tick.
const SERVO_SHOWN_DEG: f64 = 0.01;

/// The servo demand's value at a tick: `demand_deg`, or NaN (a gap) within [`SERVO_SHOWN_DEG`]
/// of `applied_deg`.
fn servo_demand_shown(demand_deg: f64, applied_deg: f64) -> f64 {
    if (demand_deg - applied_deg).abs() > SERVO_SHOWN_DEG {
        demand_deg
    } else {
        f64::NAN
    }
}

fn col(b: &[TickRecord], f: impl Fn(&TickRecord) -> f64) -> Vec<f64> {
    b.iter().map(f).collect()
}

/// The velocity plots: reference, true, estimated and measured, and the estimator's error.
fn velocities(rec: &RecordingStream, b: &[TickRecord], index: &[TimeColumn; 2]) -> Sent {
    for (a, axis) in paths::AXES.iter().enumerate() {
        let state = [ix::U, ix::V, ix::W][a];
        let path = |s: &str| paths::velocity(axis, s);
        column(
            rec,
            &path("reference"),
            index,
            col(b, |r| r.reference_ftps[a]),
        )?;
        column(rec, &path("true"), index, col(b, |r| r.true_state[state]))?;
        column(rec, &path("estimate"), index, col(b, |r| r.estimate[state]))?;
        let measured = col(b, |r| r.measured_ftps[a]);
        column(rec, &paths::sensor(axis, "measured"), index, measured)?;
        let error = col(b, |r| r.estimate[state] - r.true_state[state]);
        column(rec, &paths::estimator_error(axis), index, error)?;
    }
    Ok(())
}

/// The world-frame position error and the heading.
fn tracking(rec: &RecordingStream, b: &[TickRecord], index: &[TimeColumn; 2]) -> Sent {
    for (a, axis) in paths::POSITION_AXES.iter().enumerate() {
        let error = col(b, |r| r.position_world_ft[a] - r.target_world_ft[a]);
        column(rec, &paths::position_error(axis), index, error)?;
    }
    let heading = col(b, |r| r.attitude_rad[2].to_degrees());
    column(rec, paths::HEADING, index, heading)
}
