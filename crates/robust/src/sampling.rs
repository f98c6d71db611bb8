//! Drawing uncertain plants: a seeded Latin hypercube on the unit cube, one coordinate per
//! uncertain parameter, mapped onto the parameters' ranges, at any uniform scaling of the
//! ranges about the nominal values.
//!
//! * Latin hypercube (McKay, Beckman & Conover 1979): with N samples, each coordinate's [0, 1)
//!   is cut into N equal strata and every stratum holds exactly one sample; which sample gets
//!   which stratum is an independent random permutation per coordinate, the position in the
//!   stratum uniform. Each parameter's marginal is then stratified, unlike plain Monte Carlo.
//! * A unit point `c` gives parameter i the value `lo_i + c_i (hi_i − lo_i)`; at scaling s the
//!   value is `nominal_i + s (that − nominal_i)`: s = 1 is the range, s = 0 the nominal plant,
//!   s = 1.5 the ranges widened by half about the nominal (asymmetric ranges stay asymmetric).
//! * The whole draw is made from the seed for every shard, so a shard's sample k is the
//!   unsharded run's sample k.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use scenario::uncertainty::UncertainParam;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// N points of the unit cube in `dims` dimensions, Latin-hypercube stratified, from `seed`.
/// Row k is sample k; every value is in [0, 1).
///
/// ```
/// let pts = robust::sampling::latin_hypercube(4, 2, 7);
/// for d in 0..2 {
///     let mut strata: Vec<usize> = pts.iter().map(|p| (p[d] * 4.0) as usize).collect();
///     strata.sort();
///     assert_eq!(strata, [0, 1, 2, 3]);
/// }
/// ```
pub fn latin_hypercube(n: usize, dims: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut points = vec![vec![0.0; dims]; n];
    for d in 0..dims {
        let mut strata: Vec<usize> = (0..n).collect();
        // Fisher–Yates: a uniform permutation of the strata over the samples.
        for i in (1..n).rev() {
            let j = rng.random_range(0..=i);
            strata.swap(i, j);
        }
        for (point, stratum) in points.iter_mut().zip(strata) {
            let within: f64 = rng.random();
            // Below 1 even when `within` rounds the sum up.
            point[d] = ((stratum as f64 + within) / n as f64).min(1.0 - f64::EPSILON);
        }
    }
    points
}

/// The uncertain parameters and the unit draws of one sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Draws {
    /// The parameters, in the model file's order.
    pub params: Vec<UncertainParam>,
    /// The unit points, one per sample, one coordinate per parameter.
    pub unit: Vec<Vec<f64>>,
}

impl Draws {
    /// `n` Latin-hypercube draws of `params` from `seed`.
    pub fn new(params: Vec<UncertainParam>, n: usize, seed: u64) -> Self {
        let unit = latin_hypercube(n, params.len(), seed);
        Self { params, unit }
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.unit.len()
    }

    /// Whether there is no sample.
    pub fn is_empty(&self) -> bool {
        self.unit.is_empty()
    }

    /// Sample `k`'s parameter values (`section.name` → value) with the ranges scaled by
    /// `scale` about the nominal values.
    pub fn values(&self, k: usize, scale: f64) -> BTreeMap<String, f64> {
        self.params
            .iter()
            .zip(&self.unit[k])
            .map(|(p, &c)| (p.name.clone(), value_at(p, c, scale)))
            .collect()
    }

    /// The largest scaling at which every positive parameter (a time constant) stays above a
    /// tenth of its nominal value on every draw: the bisection's upper end is kept below it.
    pub fn positive_scale_limit(&self) -> f64 {
        self.params
            .iter()
            .filter(|p| p.positive && p.range[0] < p.nominal)
            .map(|p| 0.9 * p.nominal / (p.nominal - p.range[0]))
            .fold(f64::INFINITY, f64::min)
    }
}

/// Parameter `p` at unit coordinate `c`, its range scaled by `scale` about the nominal.
pub fn value_at(p: &UncertainParam, c: f64, scale: f64) -> f64 {
    let [lo, hi] = p.range;
    let v = lo + c * (hi - lo);
    p.nominal + scale * (v - p.nominal)
}

/// The relative half-widths the claim is judged at: every identified parameter ±10, 20, 30 %.
pub const JUDGED_LEVELS: [f64; 3] = [0.1, 0.2, 0.3];
