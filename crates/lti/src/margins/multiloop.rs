//! Simultaneous (multi-loop) disk margins: independent disk gains in every loop at one side at
//! once, `α = 1/sup_ω μ_Δ(S(jω) + (σ − 1)/2·I)`, with μ bounded above by D-scaling.

use super::{
    Side,
    classical::sensitivity_peak,
    disk::{DiskMargin, shifted, skew_offset},
    freq,
    interconnect::{check_channel, check_pair, require_stable, sensitivity, sensitivity_entry},
    mu::{mu_upper_bound, osborne_bound},
};
use crate::{Domain, LtiError, Result, StateSpace, norms};
use nalgebra::DVector;

/// Grid points whose bound is within this fraction of the best are refined too (at most
/// [`MAX_REFINED`] of them).
const REFINE_WITHIN: f64 = 0.9;
const MAX_REFINED: usize = 5;

/// A simultaneous disk margin and how it was found.
#[derive(Debug, Clone, PartialEq)]
pub struct MultiloopDiskMargin {
    /// The margin: α = 1/μ_peak, gain interval, phase margin (each loop's gain may be any
    /// point of the disk independently), and the critical frequency.
    pub disk: DiskMargin,
    /// `sup_ω` of the μ upper bound over the frequencies evaluated.
    pub mu_peak: f64,
    /// The D scaling at the critical frequency (positive, last entry 1).
    pub scaling: DVector<f64>,
    /// `1/‖S + (σ − 1)/2·I‖∞`: the margin for a full (coupled) complex perturbation, ≤ α.
    pub unstructured_alpha: f64,
    /// Frequencies at which the tight μ bound was computed (grid and refinement).
    pub evaluations: usize,
}

/// The simultaneous disk margin of all loops at `side`, with skew `skew`.
///
/// * `α = 1/sup_ω μ_Δ(M(jω))`, `M = S + (σ − 1)/2·I`, S the sensitivity at `side`
///   ([`sensitivity`]: m×m at the input, p×p at the output), Δ = diag(δ₁, …) complex: every
///   loop may carry its own gain from the disk of [`DiskMargin`] at the same time.
/// * Algorithm: μ is bounded above by [`mu_upper_bound`] (D-scaling: Osborne start, then a
///   convex minimization over D). Frequencies: a log grid (50 per decade, as the classical
///   margins), ω = 0, ∞ (continuous), the closed-loop pole frequencies and resonance shapes,
///   the peak of σ̄(M) and each loop's own disk-margin peak. At every point the cheap bound
///   σ̄ at Osborne's D is computed; the tight bound in decreasing order of it, until the cheap
///   bound falls below the best tight value (branch and bound: nothing skipped could be
///   larger). The best grid points (within 90 % of the peak, at most 5) are then refined by
///   golden section between their grid neighbours.
/// * Guarantee: since any D bounds μ from above, α is a **guaranteed lower bound** on the
///   simultaneous disk margin at the frequencies evaluated ("up to the grid": a peak narrower
///   than the grid spacing away from every pole frequency could be missed). For up to three
///   loops the D-scaling bound equals μ. α ≤ every loop-at-a-time [`super::disk_margin`]
///   (those peaks are on the grid and σ̄(DMD⁻¹) ≥ |M_jj|) and ≥ `unstructured_alpha`.
/// * Reference: Seiler, Packard & Gahinet, "An introduction to disk margins", IEEE CSM 40(5)
///   (2020), §"Multiloop disk margins"; python-control's `disk_margins` (SLICOT AB13MD per
///   grid frequency) computes the same bound.
///
/// # Errors
/// As [`super::disk_margin`], and [`crate::LtiError::NoConvergence`] (SVD).
///
/// ```
/// use lti::{Domain, StateSpace, margins::{Side, disk_margins, multiloop_disk_margin}};
/// use nalgebra::DMatrix;
/// // Two decoupled loops 2/(s + 1) and 5/(s + 1)(s + 2): the simultaneous margin is the
/// // smaller of the two loop-at-a-time margins.
/// let a = DMatrix::from_row_slice(3, 3, &[-1.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, -2.0]);
/// let b = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
/// let c = DMatrix::from_row_slice(2, 3, &[2.0, 0.0, 0.0, 0.0, 5.0, 0.0]);
/// let p = StateSpace::continuous(a, b, c)?;
/// let k = StateSpace::new(DMatrix::zeros(0, 0), DMatrix::zeros(0, 2), DMatrix::zeros(2, 0), -DMatrix::identity(2, 2), Domain::Continuous)?;
/// let each = disk_margins(&p, &k, Side::Input, 0.0)?;
/// let all = multiloop_disk_margin(&p, &k, Side::Input, 0.0)?;
/// let smallest = each.iter().map(|d| d.alpha).fold(f64::INFINITY, f64::min);
/// assert!((all.disk.alpha - smallest).abs() < 1e-9 * smallest);
/// # Ok::<(), lti::LtiError>(())
/// ```
pub fn multiloop_disk_margin(
    p: &StateSpace,
    k: &StateSpace,
    side: Side,
    skew: f64,
) -> Result<MultiloopDiskMargin> {
    let (m_in, q_out) = check_pair(p, k)?;
    let loops = if side == Side::Input { m_in } else { q_out };
    let all: Vec<usize> = (0..loops).collect();
    multiloop_disk_margin_channels(p, k, side, &all, skew)
}

/// The simultaneous disk margin of the loops `channels` at `side`, every other loop at that
/// side closed and unperturbed, with skew `skew`.
///
/// * `α = 1/sup_ω μ_Δ(M_JJ(jω))`: `M_JJ` is the block of `S + (σ − 1)/2·I` on the rows and
///   columns `channels` (J). The loop broken at J with the other loops closed has
///   `(I + L_J)⁻¹ = S_JJ` (the block of the whole side's sensitivity), so a disk gain in each
///   loop of J at once is tolerated iff `det(I − M_JJ Δ) ≠ 0` for the Δ of the disk. Use:
///   a controller that measures more than the outputs of interest (a state feedback measures
///   every state; perturb only the sensed ones).
/// * `channels` must be non-empty, strictly increasing and below the number of loops at
///   `side`; all of them gives [`multiloop_disk_margin`], one gives that loop's
///   loop-at-a-time [`super::disk_margin`] (up to the grid: its peak is on it).
/// * Algorithm, guarantee and reference: as [`multiloop_disk_margin`], on `M_JJ` (the grid
///   adds each loop of J's own disk-margin peak).
///
/// # Errors
/// [`crate::LtiError::Argument`] for a bad channel list, and as [`multiloop_disk_margin`].
///
/// ```
/// use lti::{Domain, StateSpace, margins::{Side, disk_margins, multiloop_disk_margin_channels}};
/// use nalgebra::DMatrix;
/// // Three decoupled loops 1/(s + 1), 4/(s + 1), 9/(s + 1) with K = −I: the simultaneous
/// // margin of loops 0 and 1 alone is the smaller of their two loop-at-a-time margins.
/// let a = -DMatrix::identity(3, 3);
/// let c = DMatrix::from_diagonal(&nalgebra::dvector![1.0, 4.0, 9.0]);
/// let p = StateSpace::continuous(a, DMatrix::identity(3, 3), c)?;
/// let k = StateSpace::new(DMatrix::zeros(0, 0), DMatrix::zeros(0, 3), DMatrix::zeros(3, 0), -DMatrix::identity(3, 3), Domain::Continuous)?;
/// let each = disk_margins(&p, &k, Side::Output, 0.0)?;
/// let two = multiloop_disk_margin_channels(&p, &k, Side::Output, &[0, 1], 0.0)?;
/// assert!((two.disk.alpha - each[1].alpha).abs() < 1e-9 * each[1].alpha);
/// # Ok::<(), lti::LtiError>(())
/// ```
pub fn multiloop_disk_margin_channels(
    p: &StateSpace,
    k: &StateSpace,
    side: Side,
    channels: &[usize],
    skew: f64,
) -> Result<MultiloopDiskMargin> {
    let offset = skew_offset(skew)?;
    let (m_in, q_out) = check_pair(p, k)?;
    check_channels(side, channels, m_in, q_out)?;
    require_stable("multi-loop disk margin", p, k)?;
    let m = shifted(&block(&sensitivity(p, k, side)?, channels)?, offset)?;
    let unstructured = norms::hinf_norm_stable(&m)?;
    let mut extra = vec![0.0, unstructured.peak_frequency_rad_s];
    for &j in channels {
        let mj = shifted(&sensitivity_entry(p, k, side, j)?, offset)?;
        extra.push(sensitivity_peak(&mj)?.0);
    }
    let mut grid = freq::grid(m.domain(), &freq::features(&[&m])?);
    if m.domain() == Domain::Continuous {
        extra.push(f64::INFINITY);
    }
    grid.extend(extra.into_iter().filter(|w| *w >= 0.0));
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    let mut search = Search {
        m: &m,
        evaluations: 0,
    };
    let tight = search.branch_and_bound(&grid)?;
    let (w_peak, mu_peak) = search.refine(&grid, &tight)?;
    let scaling = mu_upper_bound(&freq::response(&m, w_peak)?)?.scaling;
    let alpha = if mu_peak > 0.0 {
        1.0 / mu_peak
    } else {
        f64::INFINITY
    };
    Ok(MultiloopDiskMargin {
        disk: DiskMargin::from_alpha(alpha, skew, w_peak),
        mu_peak,
        scaling,
        unstructured_alpha: 1.0 / unstructured.value,
        evaluations: search.evaluations,
    })
}

/// Checks a channel list: non-empty, strictly increasing, each a loop at `side`.
fn check_channels(side: Side, channels: &[usize], m: usize, q: usize) -> Result<()> {
    let bad = |value: f64, reason: &'static str| {
        Err(LtiError::Argument {
            name: "channels",
            value,
            reason,
        })
    };
    if channels.is_empty() {
        return bad(0.0, "must name at least one loop");
    }
    if let Some(w) = channels.windows(2).find(|w| w[1] <= w[0]) {
        return bad(w[1] as f64, "must be strictly increasing (each loop once)");
    }
    for &j in channels {
        check_channel(side, j, m, q)?;
    }
    Ok(())
}

/// The block of a square system on the inputs and outputs `channels`.
fn block(sys: &StateSpace, channels: &[usize]) -> Result<StateSpace> {
    StateSpace::new(
        sys.a().clone(),
        sys.b().select_columns(channels),
        sys.c().select_rows(channels),
        sys.d().select_rows(channels).select_columns(channels),
        sys.domain(),
    )
}

struct Search<'a> {
    m: &'a StateSpace,
    evaluations: usize,
}

impl Search<'_> {
    /// The tight μ upper bound of M(jω).
    fn mu(&mut self, w: f64) -> Result<f64> {
        self.evaluations += 1;
        Ok(mu_upper_bound(&freq::response(self.m, w)?)?.upper)
    }

    /// Tight bounds at the grid points that could hold the peak: (grid index, value).
    fn branch_and_bound(&mut self, grid: &[f64]) -> Result<Vec<(usize, f64)>> {
        let mut cheap = Vec::with_capacity(grid.len());
        for (i, &w) in grid.iter().enumerate() {
            cheap.push((i, osborne_bound(&freq::response(self.m, w)?)?));
        }
        cheap.sort_by(|a, b| b.1.total_cmp(&a.1));
        let mut tight: Vec<(usize, f64)> = Vec::new();
        let mut best = f64::NEG_INFINITY;
        for (i, bound) in cheap {
            if bound <= best {
                break;
            }
            let v = self.mu(grid[i])?;
            best = best.max(v);
            tight.push((i, v));
        }
        Ok(tight)
    }

    /// Golden-section refinement around the best tight grid points; returns (ω, μ) of the peak.
    fn refine(&mut self, grid: &[f64], tight: &[(usize, f64)]) -> Result<(f64, f64)> {
        let mut order = tight.to_vec();
        order.sort_by(|a, b| b.1.total_cmp(&a.1));
        let Some(&(i0, v0)) = order.first() else {
            return Ok((0.0, 0.0));
        };
        let mut best = (grid[i0], v0);
        for &(i, v) in order.iter().take(MAX_REFINED) {
            if v < REFINE_WITHIN * v0 || grid[i].is_infinite() {
                continue;
            }
            let lo = grid[i.saturating_sub(1)];
            let hi = grid[(i + 1).min(grid.len() - 1)].min(freq::top(self.m.domain()));
            if !(hi.is_finite() && hi > lo) {
                continue;
            }
            let mut f = |w: f64| self.mu(w);
            let (w, val) = freq::golden_max(&mut f, lo, hi, lo > 0.0)?;
            if val > best.1 {
                best = (w, val);
            }
        }
        Ok(best)
    }
}
