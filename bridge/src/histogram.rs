//! Latency percentiles in fixed memory: 1 µs bins up to [`RANGE_US`], a count above it and the
//! maximum, so a bridge that runs for hours keeps the same few kilobytes.

use serde::{Deserialize, Serialize};

/// Width of the binned range, µs (above it only the count and the maximum are kept).
pub const RANGE_US: usize = 20_000;

/// A latency histogram.
#[derive(Debug, Clone)]
pub struct Histogram {
    bins: Vec<u32>,
    above: u64,
    count: u64,
    max_us: f64,
}

impl Default for Histogram {
    fn default() -> Self {
        Self {
            bins: vec![0; RANGE_US],
            above: 0,
            count: 0,
            max_us: 0.0,
        }
    }
}

/// p50 / p99 / max of a histogram, µs (bin resolution: 1 µs, the bin's upper edge).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Percentiles {
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest value seen.
    pub max: f64,
    /// Values taken in.
    pub count: u64,
}

impl Histogram {
    /// Takes in one latency, µs (negative values count as 0).
    pub fn push(&mut self, us: f64) {
        let us = us.max(0.0);
        self.count += 1;
        self.max_us = self.max_us.max(us);
        match self.bins.get_mut(us as usize) {
            Some(b) => *b = b.saturating_add(1),
            None => self.above += 1,
        }
    }

    fn quantile(&self, q: f64) -> f64 {
        let rank = (q * self.count as f64).ceil().max(1.0) as u64;
        let mut seen = 0u64;
        for (i, n) in self.bins.iter().enumerate() {
            seen += u64::from(*n);
            if seen >= rank {
                return (i + 1) as f64;
            }
        }
        self.max_us
    }

    /// The percentiles so far (all zero before the first value).
    pub fn percentiles(&self) -> Percentiles {
        if self.count == 0 {
            return Percentiles::default();
        }
        Percentiles {
            p50: self.quantile(0.5).min(self.max_us.ceil()),
            p99: self.quantile(0.99).min(self.max_us.ceil()),
            max: self.max_us,
            count: self.count,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_of_a_known_spread() {
        let mut h = Histogram::default();
        // 0.5, 1.5, …, 99.5 µs: the 50th value lies in bin 49 (upper edge 50), the 99th in bin 98.
        for v in 1..=100 {
            h.push(f64::from(v) - 0.5);
        }
        let p = h.percentiles();
        assert_eq!((p.p50, p.p99, p.count), (50.0, 99.0, 100));
        assert_eq!(p.max, 99.5);
    }

    #[test]
    fn values_beyond_the_range_keep_the_maximum_and_the_memory_stays_fixed() {
        let mut h = Histogram::default();
        h.push(10.2);
        h.push(1e6);
        assert_eq!(h.percentiles().max, 1e6);
        assert_eq!(h.percentiles().p99, 1e6);
        assert_eq!(h.bins.len(), RANGE_US);
        assert_eq!(Histogram::default().percentiles(), Percentiles::default());
    }
}
