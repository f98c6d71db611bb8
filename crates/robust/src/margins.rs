//! Every stability margin of each design's discrete loop (z = e^{jωTs}), computed by
//! `lti::margins` on the loop of [`crate::loops`]: per loop broken at the plant input (lat,
//! lon, ped, col) and at the output (u, v, w), loop-at-a-time, the classical gain and phase
//! margins with their crossovers, the stability and delay margins and the disk margin; and per
//! side the simultaneous disk margin (μ upper bound with D-scaling over the frequency grid).
//! At the output of LQI, which measures all 13 states, only u, v, w are broken: the
//! simultaneous margin is μ of their 3×3 block of the output sensitivity, the other states'
//! loops closed.

use crate::RobustError;
use crate::json_f64;
use crate::loops::{DesignLoop, design_loop};
use controller::{Kind, RuntimeForm};
use lti::margins::{self, ClassicalMargins, DiskMargin, Side, SideMargins};
use scenario::Setup;
use serde::{Deserialize, Serialize};

/// Input names (plant inputs).
pub const INPUT_NAMES: [&str; 4] = ["lat", "lon", "ped", "col"];
/// Names of the output loops (u, v, w).
pub const OUTPUT_NAMES: [&str; 3] = ["u", "v", "w"];

/// Which side of the plant the loops are broken at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SideName {
    /// At the plant inputs (actuators).
    Input,
    /// At the plant outputs u, v, w (sensors).
    Output,
}

impl SideName {
    /// The word in tables.
    pub fn word(self) -> &'static str {
        match self {
            SideName::Input => "input",
            SideName::Output => "output",
        }
    }
}

/// A disk margin (loop-at-a-time or simultaneous).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Disk {
    /// The skew σ.
    pub skew: f64,
    /// The disk size α.
    #[serde(with = "json_f64")]
    pub alpha: f64,
    /// Smallest gain of the disk.
    #[serde(with = "json_f64")]
    pub gain_min: f64,
    /// Largest gain of the disk.
    #[serde(with = "json_f64")]
    pub gain_max: f64,
    /// Disk gain margin, dB (`min(1/gain_min, gain_max)`).
    #[serde(with = "json_f64")]
    pub gain_margin_db: f64,
    /// Disk phase margin, degrees.
    pub phase_margin_deg: f64,
    /// Critical frequency, rad/s.
    pub frequency_rad_s: f64,
}

impl From<&DiskMargin> for Disk {
    fn from(d: &DiskMargin) -> Self {
        Self {
            skew: d.skew,
            alpha: d.alpha,
            gain_min: d.gain_min,
            gain_max: d.gain_max,
            gain_margin_db: d.gain_margin_db(),
            phase_margin_deg: d.phase_margin_deg,
            frequency_rad_s: d.frequency_rad_s,
        }
    }
}

/// One loop's margins, loop-at-a-time (every other loop closed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LoopMargins {
    /// The loop: plant input (lat, lon, ped, col) or output (u, v, w) index.
    pub channel: usize,
    /// Its name.
    pub name: String,
    /// The worst gain margin (nearest 1), ∞ without a phase crossover.
    #[serde(with = "json_f64")]
    pub gain_margin: f64,
    /// Its phase-crossover frequency, rad/s.
    pub phase_crossover_rad_s: Option<f64>,
    /// The worst phase margin, degrees (∞ without a gain crossover).
    #[serde(with = "json_f64")]
    pub phase_margin_deg: f64,
    /// Its gain-crossover frequency, rad/s.
    pub gain_crossover_rad_s: Option<f64>,
    /// min over ω of |1 + L_j|.
    pub stability_margin: f64,
    /// Where, rad/s.
    pub stability_margin_rad_s: f64,
    /// The delay margin, s (∞ without a gain crossover).
    #[serde(with = "json_f64")]
    pub delay_margin_s: f64,
    /// The delay margin in samples of Ts.
    #[serde(with = "json_f64")]
    pub delay_margin_samples: f64,
    /// The loop's disk margin.
    pub disk: Disk,
}

impl LoopMargins {
    fn of(name: &str, c: &ClassicalMargins, d: &DiskMargin) -> Self {
        Self {
            channel: c.channel,
            name: name.to_owned(),
            gain_margin: c.gain_margin,
            phase_crossover_rad_s: c.phase_crossover_rad_s,
            phase_margin_deg: c.phase_margin_deg,
            gain_crossover_rad_s: c.gain_crossover_rad_s,
            stability_margin: c.stability_margin,
            stability_margin_rad_s: c.stability_margin_rad_s,
            delay_margin_s: c.delay_margin_s,
            delay_margin_samples: c.delay_margin_samples.unwrap_or(f64::NAN),
            disk: Disk::from(d),
        }
    }

    /// The gain margin in dB, `20·log10 GM` (negative: the loop goes unstable when its gain is
    /// reduced to GM).
    pub fn gain_margin_db(&self) -> f64 {
        20.0 * self.gain_margin.log10()
    }
}

/// The simultaneous disk margin of one side's loops.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Simultaneous {
    /// The disk every loop of the side may carry at once.
    pub disk: Disk,
    /// The peak of the μ upper bound over the frequencies evaluated (α = 1/μ).
    pub mu_peak: f64,
    /// The D scaling at the critical frequency.
    pub scaling: Vec<f64>,
    /// The margin for a full (coupled) complex perturbation, ≤ α.
    pub unstructured_alpha: f64,
    /// Frequencies at which the tight μ bound was computed.
    pub evaluations: usize,
}

/// Every margin at one side.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SideReport {
    /// Which side.
    pub side: SideName,
    /// Each loop's margins, loop-at-a-time.
    pub loops: Vec<LoopMargins>,
    /// The simultaneous margin of those loops.
    pub simultaneous: Simultaneous,
}

impl SideReport {
    fn of(side: SideName, names: &[&str], m: &SideMargins) -> Self {
        let loops = m
            .classical
            .iter()
            .zip(&m.disk)
            .zip(names)
            .map(|((c, d), n)| LoopMargins::of(n, c, d))
            .collect();
        let ml = &m.multiloop;
        Self {
            side,
            loops,
            simultaneous: Simultaneous {
                disk: Disk::from(&ml.disk),
                mu_peak: ml.mu_peak,
                scaling: ml.scaling.iter().copied().collect(),
                unstructured_alpha: ml.unstructured_alpha,
                evaluations: ml.evaluations,
            },
        }
    }

    /// The smallest loop-at-a-time disk margin α of the side and its loop.
    pub fn worst_loop(&self) -> Option<&LoopMargins> {
        self.loops
            .iter()
            .min_by(|a, b| a.disk.alpha.total_cmp(&b.disk.alpha))
    }

    /// The smallest delay margin of the side's loops, s.
    pub fn delay_margin_s(&self) -> f64 {
        self.loops
            .iter()
            .map(|l| l.delay_margin_s)
            .fold(f64::INFINITY, f64::min)
    }
}

/// Every margin of one design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignMargins {
    /// The design.
    pub design: Kind,
    /// The skew σ of every disk margin.
    pub skew: f64,
    /// States of the closed loop (plant + controller, and the Kalman filter for LQGI).
    pub closed_loop_states: usize,
    /// Largest |pole| of the closed loop.
    pub spectral_radius: f64,
    /// The loops broken at the plant inputs.
    pub input: SideReport,
    /// The loops broken at the plant outputs u, v, w.
    pub output: SideReport,
}

impl DesignMargins {
    /// The side.
    pub fn side(&self, side: SideName) -> &SideReport {
        match side {
            SideName::Input => &self.input,
            SideName::Output => &self.output,
        }
    }
}

/// Every margin of `kind`'s design on `setup`'s nominal plant, with skew `skew`.
///
/// # Errors
/// [`RobustError::Setup`] (the design), [`RobustError::Margins`] (an unstable loop, a
/// numerical failure).
pub fn design_margins(setup: &Setup, kind: Kind, skew: f64) -> Result<DesignMargins, RobustError> {
    form_margins(setup, kind, &setup.design(kind)?.form, skew)
}

/// [`design_margins`] of an already designed runtime `form` of `kind`.
///
/// # Errors
/// [`RobustError::Margins`].
pub fn form_margins(
    setup: &Setup,
    kind: Kind,
    form: &RuntimeForm,
    skew: f64,
) -> Result<DesignMargins, RobustError> {
    let lp = design_loop(setup, kind, form).map_err(|e| RobustError::margins(kind, e))?;
    loop_margins(&lp, skew)
}

/// Every margin of one loop (its input loops, its output loops `output_channels`).
///
/// # Errors
/// [`RobustError::Margins`].
pub fn loop_margins(lp: &DesignLoop, skew: f64) -> Result<DesignMargins, RobustError> {
    let err = |e| RobustError::margins(lp.kind, e);
    let (p, k) = (&lp.plant, &lp.controller);
    let stability = margins::closed_loop_stability(p, k).map_err(err)?;
    let input = margins::side_margins(p, k, Side::Input, skew).map_err(err)?;
    let output = margins::side_margins_channels(p, k, Side::Output, &lp.output_channels, skew)
        .map_err(err)?;
    Ok(DesignMargins {
        design: lp.kind,
        skew,
        closed_loop_states: stability.poles.len(),
        spectral_radius: stability.worst_pole.map_or(0.0, |z| z.norm()),
        input: SideReport::of(SideName::Input, &INPUT_NAMES, &input),
        output: SideReport::of(SideName::Output, &OUTPUT_NAMES, &output),
    })
}
