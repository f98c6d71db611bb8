//! Stability margins of a feedback loop of a plant P and a controller K: classical gain,
//! phase, stability and delay margins loop-at-a-time, loop-at-a-time disk margins, and
//! simultaneous (multi-loop) disk margins through an upper bound on the structured singular
//! value μ.
//!
//! # Conventions
//!
//! * P has m inputs and p outputs, K has p inputs and m outputs; both are [`StateSpace`] in the
//!   same [`Domain`](crate::Domain) (continuous, or discrete with the same sample time).
//!   Discrete systems are evaluated on z = e^{jωTs}, ω ∈ [0, π/Ts].
//! * The loop is closed as `y = P u`, `u = K y`: a **positive** interconnection. K carries its
//!   own sign, as a controller realization does (a state feedback `u = −K_x x` is given as the
//!   static K = −K_x, with P's outputs the states).
//! * Broken at the plant input the loop transfer is `L_in = −K P` (m×m), at the plant output
//!   `L_out = −P K` (p×p). The closed loop is stable iff det(I + L) has the right winding, so
//!   the usual negative-feedback margins apply to L; `S = (I + L)⁻¹`, `T = L(I + L)⁻¹`.
//! * **Loop-at-a-time**: loop j is cut at plant input j ([`Side::Input`]) or plant output j
//!   ([`Side::Output`]) while every other loop stays closed; `L_j` is the SISO loop transfer seen
//!   there (−1 × the transfer from the cut's plant side to its controller side), and
//!   `1/(1 + L_j) = [(I + L)⁻¹]_jj`.
//! * **Disk margins** (Seiler, Packard & Gahinet, "An introduction to disk margins", IEEE
//!   Control Systems Magazine 40(5), 2020): a loop tolerates every gain f in the disk
//!   `f = (1 + (1 − σ)/2·δ)/(1 − (1 + σ)/2·δ)`, |δ| < α, with skew σ (0: balanced,
//!   1: `α = 1/‖S‖∞`, −1: `α = 1/‖T‖∞`); `α = 1/‖S + (σ − 1)/2‖∞` for one loop and
//!   `α = 1/sup_ω μ_Δ(S(jω) + (σ − 1)/2·I)` for simultaneous independent gains in all loops
//!   (Δ complex diagonal); for a subset J of one side's loops (the others closed),
//!   `α = 1/sup_ω μ_Δ(S_JJ(jω) + (σ − 1)/2·I)` ([`multiloop_disk_margin_channels`]).
//! * Units are in the names: frequencies `_rad_s`, phases `_deg`, delays `_s` and `_samples`.
//!
//! Every analysis first checks that the closed loop is stable ([`closed_loop_stability`]) and
//! returns [`LtiError::UnstableClosedLoop`](crate::LtiError::UnstableClosedLoop) otherwise:
//! margins of an unstable loop are not meaningful.

mod classical;
mod disk;
mod freq;
mod interconnect;
mod mu;
mod multiloop;

pub use classical::{
    ClassicalMargins, GainCrossover, PhaseCrossover, classical_margins, classical_margins_all,
};
pub use disk::{DiskMargin, disk_margin, disk_margins};
pub use interconnect::{
    ClosedLoopStability, closed_loop, closed_loop_stability, loop_transfer, sensitivity,
};
pub use mu::{MuBound, mu_upper_bound};
pub use multiloop::{MultiloopDiskMargin, multiloop_disk_margin, multiloop_disk_margin_channels};

use crate::{Result, StateSpace};
use nalgebra::{Complex, DMatrix};

/// The frequency response of `sys` at ω (rad/s): `C(zI − A)⁻¹B + D` at z = jω (continuous) or
/// z = e^{jωTs} (discrete; exactly −1 at the Nyquist frequency π/Ts), `D` at ω = ∞: the
/// evaluation every margin here is computed from, for plotting a loop (a Nyquist curve of
/// [`loop_transfer`]).
///
/// # Errors
/// [`LtiError::Singular`](crate::LtiError::Singular) at a pole on the imaginary axis or the
/// unit circle.
///
/// ```
/// use lti::{Domain, StateSpace, margins::frequency_response};
/// use nalgebra::DMatrix;
/// let one = |v: f64| DMatrix::from_element(1, 1, v);
/// // 1/(s + 1) at 1 rad/s is 1/(1 + j) = (1 − j)/2.
/// let g = StateSpace::continuous(one(-1.0), one(1.0), one(1.0))?;
/// let h = frequency_response(&g, 1.0)?[(0, 0)];
/// assert!((h.re - 0.5).abs() < 1e-15 && (h.im + 0.5).abs() < 1e-15);
/// // Discrete z/(z − ½) (A = ½, B = ½, C = 1, D = 1) at π/Ts is −1/(−1.5) = 2/3.
/// let d = StateSpace::new(one(0.5), one(0.5), one(1.0), one(1.0), Domain::Discrete { ts_s: 0.1 })?;
/// let h = frequency_response(&d, std::f64::consts::PI / 0.1)?[(0, 0)];
/// assert!((h.re - 2.0 / 3.0).abs() < 1e-15 && h.im.abs() < 1e-15);
/// # Ok::<(), lti::LtiError>(())
/// ```
pub fn frequency_response(sys: &StateSpace, w_rad_s: f64) -> Result<DMatrix<Complex<f64>>> {
    freq::response(sys, w_rad_s)
}

/// The frequency grid the margins search on for `models` (all in one domain): logarithmic,
/// 50 points per decade, from the smallest pole frequency ÷ 10⁴ to the largest × 10⁴
/// (continuous) or to π/Ts (discrete, included), with each pole's |s| and |Im s| ± ½, 1, 2 ×
/// |Re s| (s = ln z/Ts) added; increasing, positive.
///
/// # Errors
/// [`LtiError::NoConvergence`](crate::LtiError::NoConvergence) if a model's eigenvalues are
/// not found.
///
/// ```
/// use lti::{Domain, StateSpace, margins::frequency_grid};
/// use nalgebra::DMatrix;
/// let one = |v: f64| DMatrix::from_element(1, 1, v);
/// let d = StateSpace::new(one(0.5), one(1.0), one(1.0), one(0.0), Domain::Discrete { ts_s: 0.01 })?;
/// let w = frequency_grid(&[&d])?;
/// assert_eq!(w.last().copied(), Some(std::f64::consts::PI / 0.01));
/// assert!(w.windows(2).all(|p| p[0] < p[1]) && w[0] > 0.0);
/// assert!(w.iter().any(|x| (x - 0.5f64.ln().abs() / 0.01).abs() < 1e-9), "the pole's frequency");
/// # Ok::<(), lti::LtiError>(())
/// ```
pub fn frequency_grid(models: &[&StateSpace]) -> Result<Vec<f64>> {
    let domain = models
        .first()
        .map_or(crate::Domain::Continuous, |m| m.domain());
    Ok(freq::grid(domain, &freq::features(models)?))
}

/// Where the loops are broken.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// At the plant inputs (m loops, `L_in = −K P`).
    Input,
    /// At the plant outputs (p loops, `L_out = −P K`).
    Output,
}

/// Every margin at one side of the plant: per loop (loop-at-a-time) and simultaneous.
#[derive(Debug, Clone, PartialEq)]
pub struct SideMargins {
    /// Which side.
    pub side: Side,
    /// The loops analysed (plant input or output indices, increasing): every loop of the side,
    /// or the subset given to [`side_margins_channels`].
    pub channels: Vec<usize>,
    /// Classical margins of each loop, loop-at-a-time.
    pub classical: Vec<ClassicalMargins>,
    /// Disk margin of each loop, loop-at-a-time.
    pub disk: Vec<DiskMargin>,
    /// The simultaneous disk margin of the loops `channels` (all loops of the side, or the
    /// subset), the side's other loops closed.
    pub multiloop: MultiloopDiskMargin,
}

/// All margins at one side: [`classical_margins_all`], [`disk_margins`] and
/// [`multiloop_disk_margin`] with skew `skew`, every loop of the side.
///
/// # Errors
/// As those functions.
///
/// ```
/// use lti::{StateSpace, margins::{Side, side_margins}};
/// use nalgebra::DMatrix;
/// let one = |v: f64| DMatrix::from_element(1, 1, v);
/// // P = 2/s, K = −1: L = 2/s, phase margin 90° at 2 rad/s, no phase crossover.
/// let p = StateSpace::continuous(one(0.0), one(1.0), one(2.0))?;
/// let k = StateSpace::new(DMatrix::zeros(0, 0), DMatrix::zeros(0, 1), DMatrix::zeros(1, 0), one(-1.0), lti::Domain::Continuous)?;
/// let all = side_margins(&p, &k, Side::Input, 0.0)?;
/// assert!((all.classical[0].phase_margin_deg - 90.0).abs() < 1e-9);
/// assert!(all.classical[0].gain_margin.is_infinite());
/// # Ok::<(), lti::LtiError>(())
/// ```
pub fn side_margins(p: &StateSpace, k: &StateSpace, side: Side, skew: f64) -> Result<SideMargins> {
    let (m, q) = interconnect::check_pair(p, k)?;
    let all: Vec<usize> = (0..if side == Side::Input { m } else { q }).collect();
    side_margins_channels(p, k, side, &all, skew)
}

/// [`side_margins`] of the loops `channels` only: their classical and disk margins
/// loop-at-a-time (every other loop closed, as always) and their simultaneous margin
/// ([`multiloop_disk_margin_channels`]: the side's other loops closed and unperturbed).
///
/// # Errors
/// [`LtiError::Argument`](crate::LtiError::Argument) for a bad channel list (empty, not
/// increasing, out of range), and as [`side_margins`].
///
/// ```
/// use lti::{StateSpace, margins::{Side, side_margins_channels}};
/// use nalgebra::DMatrix;
/// // P = I/s (2 loops, gains 1 and 3), K = −I: loop 1 alone, PM 90° at 3 rad/s.
/// let p = StateSpace::continuous(DMatrix::zeros(2, 2), DMatrix::identity(2, 2), DMatrix::from_diagonal(&nalgebra::dvector![1.0, 3.0]))?;
/// let k = StateSpace::new(DMatrix::zeros(0, 0), DMatrix::zeros(0, 2), DMatrix::zeros(2, 0), -DMatrix::identity(2, 2), lti::Domain::Continuous)?;
/// let one = side_margins_channels(&p, &k, Side::Output, &[1], 0.0)?;
/// assert_eq!(one.channels, vec![1]);
/// assert!((one.classical[0].gain_crossover_rad_s.expect("a crossover") - 3.0).abs() < 1e-12);
/// # Ok::<(), lti::LtiError>(())
/// ```
pub fn side_margins_channels(
    p: &StateSpace,
    k: &StateSpace,
    side: Side,
    channels: &[usize],
    skew: f64,
) -> Result<SideMargins> {
    let multiloop = multiloop_disk_margin_channels(p, k, side, channels, skew)?;
    let classical = channels
        .iter()
        .map(|&j| classical_margins(p, k, side, j))
        .collect::<Result<Vec<_>>>()?;
    let disk = channels
        .iter()
        .map(|&j| disk_margin(p, k, side, j, skew))
        .collect::<Result<Vec<_>>>()?;
    Ok(SideMargins {
        side,
        channels: channels.to_vec(),
        classical,
        disk,
        multiloop,
    })
}
