//! Run statistics accumulated tick by tick in constant memory: the tracking metrics as running
//! sums and maxima ([`TickStats`]), and timing percentiles from a fixed log-bucket histogram
//! ([`LogHistogram`]). A run of a day holds as little as a run of a second.

use crate::record::TickRecord;
use crate::summary::{Inputs, Metrics, Percentiles, PositionError, Uvw};

/// Sub-buckets per factor of two in [`LogHistogram`].
const BUCKETS_PER_OCTAVE: usize = 128;
/// log2 of the smallest value the histogram resolves (2⁻¹⁰ ≈ 0.001, in the values' unit).
const MIN_LOG2: i32 = -10;
/// Octaves covered above the smallest value: up to 2³⁸ ≈ 2.7·10¹¹ (76 hours in µs).
const OCTAVES: usize = 48;

/// A histogram of non-negative values with logarithmic buckets: 128 per factor of two from
/// 2⁻¹⁰ to 2³⁸ (6144 counters, 48 KiB). A percentile is reported as its bucket's geometric
/// middle, capped at the exact maximum, so for values in that range it is within
/// 2^(1/256) − 1 ≈ 0.27 % of the exact nearest-rank percentile; smaller values (and negative
/// ones) count as 0, larger ones fall in the top bucket. The maximum is exact.
#[derive(Debug, Clone)]
pub struct LogHistogram {
    counts: Vec<u64>,
    below: u64,
    n: u64,
    max: f64,
}

impl Default for LogHistogram {
    fn default() -> Self {
        Self {
            counts: vec![0; BUCKETS_PER_OCTAVE * OCTAVES],
            below: 0,
            n: 0,
            max: 0.0,
        }
    }
}

impl LogHistogram {
    /// Counts `value` (NaN is ignored).
    pub fn record(&mut self, value: f64) {
        if value.is_nan() {
            return;
        }
        self.n += 1;
        self.max = self.max.max(value);
        let position = (value.log2() - f64::from(MIN_LOG2)) * BUCKETS_PER_OCTAVE as f64;
        if position < 0.0 || value <= 0.0 {
            self.below += 1;
            return;
        }
        let i = (position.floor() as usize).min(self.counts.len() - 1);
        self.counts[i] += 1;
    }

    /// Values counted.
    pub fn len(&self) -> u64 {
        self.n
    }

    /// True if nothing was counted.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The nearest-rank `p` percentile (0 < p ≤ 1), within the error bound of the type doc.
    pub(crate) fn percentile(&self, p: f64) -> f64 {
        if self.n == 0 {
            return 0.0;
        }
        let rank = ((p * self.n as f64).ceil() as u64).clamp(1, self.n);
        if rank <= self.below {
            return 0.0;
        }
        let mut seen = self.below;
        for (i, c) in self.counts.iter().enumerate() {
            seen += c;
            if seen >= rank {
                let middle = (i as f64 + 0.5) / BUCKETS_PER_OCTAVE as f64 + f64::from(MIN_LOG2);
                return middle.exp2().min(self.max);
            }
        }
        self.max
    }

    /// p50, p99 and the maximum (all zero when empty).
    pub(crate) fn percentiles(&self) -> Percentiles {
        if self.n == 0 {
            return Percentiles::default();
        }
        Percentiles {
            p50: self.percentile(0.50),
            p99: self.percentile(0.99),
            max: self.max,
        }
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
    last: Option<TickRecord>,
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

/// The timing of a run's ticks, in histograms ([`LogHistogram`]), µs.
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
    pub(crate) fn push_hops(&mut self, h: &crate::rig::assembler::Hops) {
        self.tick_to_plant_us.record(h.tick_to_plant_us);
        self.plant_to_command_us.record(h.plant_to_command_us);
        self.command_to_plant_us.record(h.command_to_plant_us);
    }

    /// The hop split as percentiles.
    pub(crate) fn hop_latency(&self) -> crate::summary::HopLatency {
        crate::summary::HopLatency {
            tick_to_plant: self.tick_to_plant_us.percentiles(),
            plant_to_command: self.plant_to_command_us.percentiles(),
            command_to_plant: self.command_to_plant_us.percentiles(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn exact(values: &mut [f64], p: f64) -> f64 {
        values.sort_by(f64::total_cmp);
        let rank = ((p * values.len() as f64).ceil() as usize).clamp(1, values.len());
        values[rank - 1]
    }

    #[test]
    fn percentiles_are_within_the_documented_bound_of_the_exact_ones() {
        // A log-uniform sample over six decades, like loop latencies from 1 µs to 1 s.
        let mut values: Vec<f64> = (0..20_000)
            .map(|i| 10f64.powf(6.0 * ((i * 7919) % 20_000) as f64 / 20_000.0))
            .collect();
        let mut h = LogHistogram::default();
        for v in &values {
            h.record(*v);
        }
        let bound = 2f64.powf(1.0 / 256.0) - 1.0;
        for p in [0.01, 0.5, 0.9, 0.99, 0.999] {
            let want = exact(&mut values, p);
            let got = h.percentile(p);
            assert!(
                ((got - want) / want).abs() <= bound,
                "p{p}: {got} vs {want}"
            );
        }
        assert_eq!(h.percentiles().max, 1e6_f64.min(values[values.len() - 1]));
    }

    #[test]
    fn zeros_and_the_maximum_are_exact_and_the_order_holds() {
        let mut h = LogHistogram::default();
        for _ in 0..60 {
            h.record(0.0);
        }
        for v in [5.0, 7.5, 1234.5] {
            h.record(v);
        }
        let p = h.percentiles();
        assert_eq!(p.p50, 0.0);
        assert_eq!(p.max, 1234.5);
        assert!(p.p50 <= p.p99 && p.p99 <= p.max);
        assert_eq!(
            LogHistogram::default().percentiles(),
            Percentiles::default()
        );
    }

    #[test]
    fn the_histogram_does_not_grow() {
        let mut h = LogHistogram::default();
        let before = h.counts.len();
        for i in 0..1_000_000u64 {
            h.record(i as f64 * 1e-3);
        }
        assert_eq!(h.counts.len(), before);
        assert_eq!(h.len(), 1_000_000);
    }
}
