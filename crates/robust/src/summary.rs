//! Per design, what a sweep's samples add up to: the stable fractions (at the sweep's ranges
//! and at every parameter ±10, 20, 30 %), the distributions of the flights' position error and
//! input use, the worst sample with its parameter values, and the smallest critical scaling.
//! Computed from the per-sample results alone, in sample order, so merged shards give the
//! numbers of one run bit for bit.

use crate::json_f64;
use crate::sampling::{Draws, JUDGED_LEVELS};
use crate::sweep::SampleResult;
use controller::Kind;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Mean and order statistics of a sample of values (nearest-rank percentiles).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Distribution {
    /// How many values.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Smallest.
    pub min: f64,
    /// 5th percentile.
    pub p5: f64,
    /// Median.
    pub median: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest.
    pub max: f64,
}

impl Distribution {
    /// The distribution of `values` (`None` if empty).
    ///
    /// ```
    /// let d = robust::summary::Distribution::of(&[3.0, 1.0, 2.0, 4.0]).expect("values");
    /// assert_eq!((d.min, d.median, d.max, d.mean), (1.0, 2.0, 4.0, 2.5));
    /// ```
    pub fn of(values: &[f64]) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let rank = |p: f64| v[((p * n as f64).ceil() as usize).clamp(1, n) - 1];
        Some(Self {
            count: n,
            mean: values.iter().sum::<f64>() / n as f64,
            min: v[0],
            p5: rank(0.05),
            median: rank(0.5),
            p95: rank(0.95),
            max: v[n - 1],
        })
    }
}

/// The stable fraction with every identified parameter ±`level`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LevelFraction {
    /// The relative half-width (0.1 is ±10 %).
    pub level: f64,
    /// Fraction of the samples on which the closed loop is stable.
    pub stable_fraction: f64,
}

/// The worst sample of a design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WorstSample {
    /// Its index.
    pub sample: usize,
    /// Why it is the worst: the most unstable, or (none unstable) the largest position error.
    pub why: String,
    /// Largest |pole| of the closed loop.
    pub spectral_radius: f64,
    /// Its flight's RMS position error, ft (`None`: unstable, not flown).
    pub position_rms_ft: Option<f64>,
    /// Its parameter values (`section.name` → value).
    pub values: BTreeMap<String, f64>,
}

/// What a sweep found for one design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignSummary {
    /// The design.
    pub design: Kind,
    /// Samples judged.
    pub samples: usize,
    /// Samples on which the closed loop is stable.
    pub stable: usize,
    /// `stable / samples`.
    pub stable_fraction: f64,
    /// The stable fraction at each of [`JUDGED_LEVELS`].
    pub stable_at_levels: Vec<LevelFraction>,
    /// Flown samples that diverged nonetheless (expected 0: stability and flight agree).
    pub diverged_flights: usize,
    /// RMS position error of the flights, ft.
    pub position_rms_ft: Option<Distribution>,
    /// RMS input demand of the flights, deg.
    pub input_rms_deg: Option<Distribution>,
    /// Largest |input demand| of the flights, deg.
    pub input_max_deg: Option<Distribution>,
    /// The smallest critical scaling over the samples (∞: none lost stability up to the
    /// bisection's end).
    #[serde(with = "json_f64")]
    pub critical_scale: f64,
    /// The sample that has it.
    pub critical_sample: Option<usize>,
    /// The worst sample.
    pub worst: Option<WorstSample>,
}

impl DesignSummary {
    /// The summary of `kind`'s results among `results`, with `draws` for the parameter values.
    pub fn of(kind: Kind, results: &[SampleResult], draws: &Draws) -> Self {
        let rs: Vec<&SampleResult> = results.iter().filter(|r| r.design == kind).collect();
        let n = rs.len();
        let frac = |count: usize| if n == 0 { 0.0 } else { count as f64 / n as f64 };
        let stable = rs.iter().filter(|r| r.stable).count();
        let stable_at_levels = JUDGED_LEVELS
            .iter()
            .enumerate()
            .map(|(i, &level)| LevelFraction {
                level,
                stable_fraction: frac(rs.iter().filter(|r| r.stable_at_levels[i]).count()),
            })
            .collect();
        let flights: Vec<_> = rs.iter().filter_map(|r| r.flight).collect();
        let dist = |f: fn(&crate::sweep::FlightMetrics) -> f64| {
            Distribution::of(&flights.iter().map(f).collect::<Vec<_>>())
        };
        let critical = rs
            .iter()
            .min_by(|a, b| a.critical_scale.total_cmp(&b.critical_scale))
            .filter(|r| r.critical_scale.is_finite());
        Self {
            design: kind,
            samples: n,
            stable,
            stable_fraction: frac(stable),
            stable_at_levels,
            diverged_flights: flights.iter().filter(|f| f.diverged).count(),
            position_rms_ft: dist(|f| f.position_rms_ft),
            input_rms_deg: dist(|f| f.input_rms_deg),
            input_max_deg: dist(|f| f.input_max_deg),
            critical_scale: critical.map_or(f64::INFINITY, |r| r.critical_scale),
            critical_sample: critical.map(|r| r.sample),
            worst: worst(&rs, draws),
        }
    }
}

/// The most unstable sample, or if every one is stable the flight with the largest position
/// error.
fn worst(rs: &[&SampleResult], draws: &Draws) -> Option<WorstSample> {
    let unstable = rs
        .iter()
        .filter(|r| !r.stable)
        .max_by(|a, b| a.spectral_radius.total_cmp(&b.spectral_radius));
    let (r, why) = match unstable {
        Some(r) => (r, "the most unstable sample (largest |pole|)"),
        None => (
            rs.iter().filter(|r| r.flight.is_some()).max_by(|a, b| {
                let e = |r: &SampleResult| r.flight.map_or(0.0, |f| f.position_rms_ft);
                e(a).total_cmp(&e(b))
            })?,
            "every sample stable: the largest RMS position error",
        ),
    };
    Some(WorstSample {
        sample: r.sample,
        why: why.to_owned(),
        spectral_radius: r.spectral_radius,
        position_rms_ft: r.flight.map(|f| f.position_rms_ft),
        values: draws.values(r.sample, 1.0),
    })
}
