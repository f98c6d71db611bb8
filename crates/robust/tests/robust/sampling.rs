//! The Latin hypercube and the mapping onto the parameters' ranges.

use robust::sampling::{Draws, latin_hypercube, value_at};
use scenario::uncertainty::UncertainParam;

#[test]
fn every_stratum_of_every_coordinate_holds_one_sample() {
    for (n, dims) in [(1, 3), (7, 2), (50, 30), (200, 5)] {
        let pts = latin_hypercube(n, dims, 11);
        assert_eq!(pts.len(), n);
        for d in 0..dims {
            let mut strata: Vec<usize> = pts
                .iter()
                .map(|p| {
                    assert!((0.0..1.0).contains(&p[d]), "{}", p[d]);
                    (p[d] * n as f64) as usize
                })
                .collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..n).collect::<Vec<_>>(), "n {n}, coordinate {d}");
        }
    }
}

#[test]
fn the_seed_decides_the_draw() {
    assert_eq!(latin_hypercube(20, 4, 3), latin_hypercube(20, 4, 3));
    assert_ne!(latin_hypercube(20, 4, 3), latin_hypercube(20, 4, 4));
}

#[test]
fn the_mean_of_a_coordinate_is_near_one_half() {
    // Stratified: the mean of n points is within 1/(2n) of 1/2 (each stratum's point is
    // within 1/(2n) of its centre on average; the bound holds for any draw).
    let n = 100;
    for p in 0..4 {
        let pts = latin_hypercube(n, 4, 5);
        let mean = pts.iter().map(|x| x[p]).sum::<f64>() / n as f64;
        assert!((mean - 0.5).abs() <= 0.5 / n as f64, "{mean}");
    }
}

fn param(nominal: f64, range: [f64; 2]) -> UncertainParam {
    UncertainParam {
        name: "rotor.ab".into(),
        nominal,
        range,
        positive: false,
    }
}

#[test]
fn scaling_moves_a_value_about_its_nominal() {
    let p = param(-2.0, [-3.0, -1.5]);
    assert_eq!(value_at(&p, 0.0, 1.0), -3.0);
    assert_eq!(value_at(&p, 1.0, 1.0), -1.5);
    assert_eq!(value_at(&p, 0.25, 0.0), -2.0);
    // c = 0 at scale 2: twice as far below the nominal as the range's end.
    assert_eq!(value_at(&p, 0.0, 2.0), -4.0);
}

#[test]
fn a_time_constant_bounds_the_scaling() {
    let mut tau = param(0.1, [0.08, 0.12]);
    tau.positive = true;
    let d = Draws::new(vec![tau, param(1.0, [0.0, 2.0])], 3, 1);
    // 0.1 − s·0.02 ≥ 0.01 ⇔ s ≤ 4.5.
    assert!((d.positive_scale_limit() - 4.5).abs() < 1e-12);
    assert_eq!(d.len(), 3);
    assert_eq!(d.values(0, 0.0)["rotor.ab"], 1.0);
}
