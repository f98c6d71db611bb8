//! Run statistics accumulated tick by tick in constant memory: the tracking metrics as running
//! sums and maxima ([`TickStats`]), and timing percentiles from a fixed log-bucket histogram
//! (`wire::latency::LogHistogram`). A run of a day holds as little as a run of a second.

use crate::summary::{Inputs, Metrics, Percentiles, PositionError, Uvw};
use record::TickRecord;
use wire::latency::LogHistogram;

/// p50, p99 and the maximum of `h` (all zero when empty).
pub(crate) fn percentiles(h: &LogHistogram) -> Percentiles {
    if h.is_empty() {
        return Percentiles::default();
    }
    Percentiles {
        p50: h.percentile(0.50),
        p99: h.percentile(0.99),
        max: h.max(),
    }
}

/// The tracking metrics of a run, taken in one tick record at a time.
#[derive(Debug, Clone, Default)]
pub struct TickStats {
    n: u64,
    sq_error: [f64; 3],
    max_input: [f64; 4],
    max_demand: [f64; 4],
    saturated: u64,
    held: u64,
    sq_horizontal: f64,
    sq_vertical: f64,
    max_horizontal_all: f64,
    max_horizontal_after: f64,
    rate_limited: [u64; 4],
    dropped: [u64; 3],
    last: Option<TickRecord>,
}

/// How often the servos and the sensors acted, in ticks.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct InstrumentTicks {
    /// Ticks each servo (lat, lon, ped, col) spent at its rate limit.
    pub rate_limited: [u64; 4],
    /// Ticks each sensor (u, v, w) delivered nothing (a dropout, or its latency filling).
    pub dropped: [u64; 3],
}

/// Horizontal and vertical parts of the position error of one record, ft.
fn position_error(r: &TickRecord) -> (f64, f64) {
    let d: [f64; 3] = std::array::from_fn(|i| r.position_world_ft[i] - r.target_world_ft[i]);
    (d[0].hypot(d[1]), d[2])
}

impl TickStats {
    /// Takes in one record.
    pub fn push(&mut self, r: &TickRecord) {
        self.n += 1;
        for (i, s) in self.sq_error.iter_mut().enumerate() {
            *s += (r.reference_ftps[i] - r.true_state[i]).powi(2);
        }
        for i in 0..4 {
            self.max_input[i] = self.max_input[i].max(r.applied_rad[i].abs());
            self.max_demand[i] = self.max_demand[i].max(r.demand_rad[i].abs());
        }
        let limit = plant::sim::INPUT_LIMIT_RAD;
        self.saturated +=
            u64::from(r.saturated_mask != 0 || r.demand_rad.iter().any(|u| u.abs() > limit));
        self.held += u64::from(r.held);
        for (i, n) in self.rate_limited.iter_mut().enumerate() {
            *n += u64::from(r.rate_limited_mask & (1 << i) != 0);
        }
        for (i, n) in self.dropped.iter_mut().enumerate() {
            *n += u64::from(r.dropped_mask & (1 << i) != 0);
        }
        let (h, v) = position_error(r);
        self.sq_horizontal += h * h;
        self.sq_vertical += v * v;
        self.max_horizontal_all = self.max_horizontal_all.max(h);
        if r.sim_time_s >= crate::summary::POSITION_MAX_AFTER_S {
            self.max_horizontal_after = self.max_horizontal_after.max(h);
        }
        self.last = Some(r.clone());
    }

    /// Records taken in.
    pub fn ticks(&self) -> u64 {
        self.n
    }

    /// Records on which the plant held a command.
    pub fn held(&self) -> u64 {
        self.held
    }

    /// The newest record.
    pub fn last(&self) -> Option<&TickRecord> {
        self.last.as_ref()
    }

    /// How often the servos and the sensors acted.
    pub fn instruments(&self) -> InstrumentTicks {
        InstrumentTicks {
            rate_limited: self.rate_limited,
            dropped: self.dropped,
        }
    }

    /// The metrics so far.
    pub fn metrics(&self) -> Metrics {
        let n = self.n.max(1) as f64;
        let inputs = |a: [f64; 4]| Inputs {
            lat: a[0],
            lon: a[1],
            ped: a[2],
            col: a[3],
        };
        let long_enough = self
            .last
            .as_ref()
            .is_some_and(|r| r.sim_time_s >= crate::summary::POSITION_MAX_AFTER_S);
        let (final_horizontal, final_vertical) =
            self.last.as_ref().map_or((0.0, 0.0), position_error);
        Metrics {
            rms_error: Uvw {
                u: (self.sq_error[0] / n).sqrt(),
                v: (self.sq_error[1] / n).sqrt(),
                w: (self.sq_error[2] / n).sqrt(),
            },
            max_abs_input_rad: inputs(self.max_input),
            max_abs_demand_rad: inputs(self.max_demand),
            saturated_fraction: self.saturated as f64 / n,
            held_ticks: self.held,
            final_position_ft: self.last.as_ref().map_or([0.0; 3], |r| r.position_world_ft),
            position_error_ft: PositionError {
                rms_horizontal: (self.sq_horizontal / n).sqrt(),
                max_horizontal: if long_enough {
                    self.max_horizontal_after
                } else {
                    self.max_horizontal_all
                },
                final_horizontal,
                rms_vertical: (self.sq_vertical / n).sqrt(),
                final_vertical,
            },
        }
    }
}

/// One tick's loop latency split where the samples carry send stamps (`CLOCK_MONOTONIC`, one
/// clock for every process of the machine); the three parts add up to the loop latency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hops {
    /// Tick sent by the supervisor → Truth k sent by the plant: one hop (wake, receive) and the
    /// plant's step.
    pub tick_to_plant_us: f64,
    /// Truth k sent → Command k sent: the controller's hop (LQGI: the estimator's too) and the
    /// compute between.
    pub plant_to_command_us: f64,
    /// Command k sent → applied by the plant: one hop.
    pub command_to_plant_us: f64,
}

/// The timing of a run's ticks, in histograms (`wire::latency::LogHistogram`), µs.
#[derive(Debug, Clone, Default)]
pub struct TimingStats {
    /// Tick sent → command applied, of every applied tick.
    pub loop_latency_us: LogHistogram,
    /// Tick send time − deadline, of every recorded tick (real time).
    pub tick_jitter_us: LogHistogram,
    /// The loop latency's first hop: tick sent → the plant's Truth sent.
    pub tick_to_plant_us: LogHistogram,
    /// Truth sent → the active command sent.
    pub plant_to_command_us: LogHistogram,
    /// Command sent → applied by the plant.
    pub command_to_plant_us: LogHistogram,
}

impl TimingStats {
    /// Takes in a record's latency (if it was measured) and jitter.
    pub fn push(&mut self, r: &TickRecord) {
        if r.loop_latency_us > 0.0 {
            self.loop_latency_us.record(r.loop_latency_us);
        }
        self.tick_jitter_us.record(r.tick_jitter_us);
    }

    /// Takes in one tick's latency split at its hops.
    pub(crate) fn push_hops(&mut self, h: &Hops) {
        self.tick_to_plant_us.record(h.tick_to_plant_us);
        self.plant_to_command_us.record(h.plant_to_command_us);
        self.command_to_plant_us.record(h.command_to_plant_us);
    }

    /// The hop split as percentiles.
    pub(crate) fn hop_latency(&self) -> crate::summary::HopLatency {
        crate::summary::HopLatency {
            tick_to_plant: percentiles(&self.tick_to_plant_us),
            plant_to_command: percentiles(&self.plant_to_command_us),
            command_to_plant: percentiles(&self.command_to_plant_us),
        }
    }
}
