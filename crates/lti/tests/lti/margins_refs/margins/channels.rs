//! The simultaneous margin of a subset of one side's loops (`multiloop_disk_margin_channels`,
//! `side_margins_channels`): all loops give the whole side's margin, one loop its
//! loop-at-a-time margin, a subset lies between the whole side's and each of its loops', its
//! μ peak is that of the sensitivity block written out independently, and bad lists are
//! refused.

use super::{gain, rel, response, tf};
use lti::margins::{
    Side, disk_margin, disk_margins, mu_upper_bound, multiloop_disk_margin,
    multiloop_disk_margin_channels, side_margins, side_margins_channels,
};
use lti::{Domain, LtiError, StateSpace};
use nalgebra::{Complex, DMatrix};

/// The frozen cases with at least three loops at a side: R2 (3×3), R3 (3 outputs), R4 (4
/// outputs: a state feedback measuring every state), R5 (3×3).
fn cases() -> Vec<(&'static str, StateSpace, StateSpace)> {
    use super::super::{R2_K, R2_P, R3_K, R3_P, R4_K, R4_P, R5_K, R5_P};
    vec![
        ("R2", R2_P.ss(), R2_K.ss()),
        ("R3", R3_P.ss(), R3_K.ss()),
        ("R4", R4_P.ss(), R4_K.ss()),
        ("R5", R5_P.ss(), R5_K.ss()),
    ]
}

fn count(p: &StateSpace, side: Side) -> usize {
    match side {
        Side::Input => p.n_inputs(),
        Side::Output => p.n_outputs(),
    }
}

/// Every subset of 0..n with at least two members, as increasing lists.
fn subsets(n: usize) -> Vec<Vec<usize>> {
    (1u32..(1 << n))
        .map(|mask| (0..n).filter(|i| mask & (1 << i) != 0).collect::<Vec<_>>())
        .filter(|s| s.len() >= 2)
        .collect()
}

#[test]
fn all_channels_are_the_whole_side_and_one_channel_is_loop_at_a_time() -> Result<(), LtiError> {
    for (name, p, k) in cases() {
        for side in [Side::Input, Side::Output] {
            let n = count(&p, side);
            let all: Vec<usize> = (0..n).collect();
            let whole = multiloop_disk_margin(&p, &k, side, 0.0)?;
            let listed = multiloop_disk_margin_channels(&p, &k, side, &all, 0.0)?;
            assert_eq!(whole, listed, "{name} {side:?}");
            assert_eq!(side_margins(&p, &k, side, 0.0)?.channels, all);
            for j in 0..n {
                let one = multiloop_disk_margin_channels(&p, &k, side, &[j], 0.0)?;
                let single = disk_margin(&p, &k, side, j, 0.0)?;
                assert!(
                    rel(one.disk.alpha, single.alpha) < 1e-9,
                    "{name} {side:?} loop {j}: {} vs {}",
                    one.disk.alpha,
                    single.alpha
                );
            }
        }
    }
    Ok(())
}

#[test]
fn a_subset_lies_between_the_whole_side_and_each_of_its_loops() -> Result<(), LtiError> {
    for (name, p, k) in cases() {
        for side in [Side::Input, Side::Output] {
            for skew in [0.0, 0.5] {
                let whole = multiloop_disk_margin(&p, &k, side, skew)?.disk.alpha;
                let each = disk_margins(&p, &k, side, skew)?;
                for set in subsets(count(&p, side)) {
                    let sub = multiloop_disk_margin_channels(&p, &k, side, &set, skew)?;
                    let smallest = set
                        .iter()
                        .map(|&j| each[j].alpha)
                        .fold(f64::INFINITY, f64::min);
                    let alpha = sub.disk.alpha;
                    // Fewer loops perturbed: a larger (or equal) margin than the whole side's.
                    assert!(
                        alpha >= whole * (1.0 - 1e-9),
                        "{name} {side:?} {set:?}: {alpha} < whole {whole}"
                    );
                    assert!(
                        alpha <= smallest * (1.0 + 1e-12),
                        "{name} {side:?} {set:?}: {alpha} > {smallest}"
                    );
                    assert!(alpha >= sub.unstructured_alpha * (1.0 - 1e-10));
                }
            }
        }
    }
    Ok(())
}

/// S at the output of `y = P u`, `u = K y` at ω, written out: (I − P K)⁻¹.
fn output_sensitivity(p: &StateSpace, k: &StateSpace, w: f64) -> DMatrix<Complex<f64>> {
    let g = response(p, w) * response(k, w);
    let n = g.nrows();
    (DMatrix::<Complex<f64>>::identity(n, n) - g)
        .try_inverse()
        .expect("a well-posed loop")
}

#[test]
fn the_peak_is_mu_of_the_sensitivity_block_written_out() -> Result<(), LtiError> {
    for (name, p, k) in cases() {
        let n = p.n_outputs();
        for set in subsets(n) {
            let sub = multiloop_disk_margin_channels(&p, &k, Side::Output, &set, 0.0)?;
            let w = sub.disk.frequency_rad_s;
            let s = output_sensitivity(&p, &k, w);
            let mut block = s.select_rows(&set).select_columns(&set);
            for i in 0..set.len() {
                block[(i, i)] -= Complex::new(0.5, 0.0);
            }
            let mu = mu_upper_bound(&block)?.upper;
            assert!(
                rel(sub.mu_peak, mu) < 1e-9,
                "{name} {set:?} at {w} rad/s: {} vs {mu}",
                sub.mu_peak
            );
        }
    }
    Ok(())
}

#[test]
fn side_margins_of_a_subset_are_those_loops_margins() -> Result<(), LtiError> {
    let (p, k) = (super::super::R4_P.ss(), super::super::R4_K.ss());
    let sub = side_margins_channels(&p, &k, Side::Output, &[0, 2], 0.0)?;
    let whole = side_margins(&p, &k, Side::Output, 0.0)?;
    assert_eq!(sub.channels, vec![0, 2]);
    assert_eq!(
        sub.classical,
        vec![whole.classical[0].clone(), whole.classical[2].clone()]
    );
    assert_eq!(sub.disk, vec![whole.disk[0], whole.disk[2]]);
    assert_eq!(
        sub.multiloop,
        multiloop_disk_margin_channels(&p, &k, Side::Output, &[0, 2], 0.0)?
    );
    Ok(())
}

#[test]
fn decoupled_loops_subset_margin_is_its_smallest_loop_margin() -> Result<(), LtiError> {
    // diag(2/(s + 1), 25/(s³ + 10s² + 10s + 10), 4/(s² + 0.4s + 1)) with K = −I.
    let parts = [
        tf(&[2.0], &[1.0, 1.0]),
        tf(&[25.0], &[1.0, 10.0, 10.0, 10.0]),
        tf(&[4.0], &[1.0, 0.4, 1.0]),
    ];
    let n: usize = parts.iter().map(StateSpace::n_states).sum();
    let (mut a, mut b, mut c) = (
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, 3),
        DMatrix::zeros(3, n),
    );
    let mut at = 0;
    for (j, s) in parts.iter().enumerate() {
        let ns = s.n_states();
        a.view_mut((at, at), (ns, ns)).copy_from(s.a());
        b.view_mut((at, j), (ns, 1)).copy_from(s.b());
        c.view_mut((j, at), (1, ns)).copy_from(s.c());
        at += ns;
    }
    let p = StateSpace::continuous(a, b, c)?;
    let k = gain(-DMatrix::identity(3, 3), Domain::Continuous);
    let one = gain(DMatrix::from_element(1, 1, -1.0), Domain::Continuous);
    let single: Vec<f64> = parts
        .iter()
        .map(|s| disk_margin(s, &one, Side::Input, 0, 0.0).map(|d| d.alpha))
        .collect::<Result<_, _>>()?;
    for set in [vec![0, 2], vec![0, 1], vec![1, 2]] {
        let want = set.iter().map(|&j| single[j]).fold(f64::INFINITY, f64::min);
        let got = multiloop_disk_margin_channels(&p, &k, Side::Output, &set, 0.0)?;
        assert!(
            rel(got.disk.alpha, want) < 1e-9,
            "{set:?}: {} vs {want}",
            got.disk.alpha
        );
    }
    Ok(())
}

#[test]
fn bad_channel_lists_are_refused() {
    let (p, k) = (super::super::R4_P.ss(), super::super::R4_K.ss());
    for bad in [&[][..], &[1, 1], &[2, 0], &[0, 4]] {
        let e = multiloop_disk_margin_channels(&p, &k, Side::Output, bad, 0.0);
        assert!(
            matches!(e, Err(LtiError::Argument { name, .. }) if name == "channels" || name == "channel"),
            "{bad:?}: {e:?}"
        );
    }
    let e = side_margins_channels(&p, &k, Side::Input, &[2], 0.0);
    assert!(matches!(e, Err(LtiError::Argument { .. })), "{e:?}");
}
