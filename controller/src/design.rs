//! From a design request (kind + weights + model) to a runnable controller: the one entry point
//! the CLI, the supervisor and the controller node use.

use crate::lqi::{self, LqiWeights};
use crate::mixed::{self, MixedWeights};
pub use crate::robust::DesignInput;
use crate::robust::PlantWeights;
use crate::robust_design::{self, HinfWeights};
use crate::runtime::{Measurement, RuntimeForm};
use lti::LtiError;
use lti::synth::GeneralizedPlant;
use nalgebra::{Complex, DMatrix};
use serde::{Deserialize, Serialize};

/// The designs of the paper.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// Discrete LQI on the true state.
    Lqi,
    /// LQI gain on the Kalman estimate.
    Lqgi,
    /// H2-optimal output feedback.
    H2,
    /// H∞ (γ-suboptimal central) output feedback.
    Hinf,
    /// Mixed H2/H∞.
    Mixed,
}

impl Kind {
    /// Every kind, in the paper's order.
    pub const ALL: [Kind; 5] = [Kind::Lqi, Kind::Lqgi, Kind::H2, Kind::Hinf, Kind::Mixed];

    /// The name used on the command line and in files.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Lqi => "lqi",
            Kind::Lqgi => "lqgi",
            Kind::H2 => "h2",
            Kind::Hinf => "hinf",
            Kind::Mixed => "mixed",
        }
    }

    /// Parses a command-line name.
    pub fn parse(s: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.name() == s)
    }

    /// Stable numeric id carried in the wire samples.
    pub fn id(self) -> u32 {
        match self {
            Kind::Lqi => 1,
            Kind::Lqgi => 2,
            Kind::H2 => 3,
            Kind::Hinf => 4,
            Kind::Mixed => 5,
        }
    }
}

impl std::fmt::Display for Kind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// All design weights, as the scenario's `[weights]` table; each default is documented on its
/// field as the paper's or as helirig's choice.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignWeights {
    /// LQI / LQGI weights (paper eq. 24).
    #[serde(default)]
    pub lqi: LqiWeights,
    /// H2 generalized-plant weights (`[weights.h2]`; defaults: the LQI ones).
    #[serde(default)]
    pub h2: PlantWeights,
    /// H∞ weights and γ-iteration (`[weights.hinf]`).
    #[serde(default)]
    pub hinf: HinfWeights,
    /// Mixed H2/H∞ weights, α, β and method (`[weights.mixed]`).
    #[serde(default)]
    pub mixed: MixedWeights,
}

/// A compiled design with what the user is shown about it.
#[derive(Debug, Clone)]
pub struct Design {
    /// Which design.
    pub kind: Kind,
    /// The runtime form the controller node runs.
    pub form: RuntimeForm,
    /// A state-feedback gain where the design has one (`u = −K [x; z]`).
    pub k: Option<DMatrix<f64>>,
    /// Closed-loop eigenvalues (discrete, at the loop's Ts), sorted.
    pub closed_loop_eigenvalues: Vec<Complex<f64>>,
    /// γ of an H∞ or mixed design: the bound the controller was built for (H∞:
    /// `gamma_margin · γ_opt`; mixed: the chosen γ, or the LMI's bound).
    pub gamma: Option<f64>,
    /// γ_opt of the H∞ γ-iteration (feasible end of the bisection), where one was run.
    pub gamma_opt: Option<f64>,
    /// H2 norm of the design's closed loop (generalized plant), where defined.
    pub h2_norm: Option<f64>,
    /// H∞ norm of the design's closed loop (generalized plant), where defined.
    pub hinf_norm: Option<f64>,
    /// The continuous generalized plant of an H2 / H∞ / mixed design (norms are of
    /// `F_l(P, K)` with the continuous controller K, before Tustin).
    pub generalized_plant: Option<GeneralizedPlant>,
}

/// Designs `kind`. LQI / LQGI use the discrete plant; H2, H∞ and mixed are designed in
/// continuous time on the tracking generalized plant ([`crate::robust`]) and discretized by
/// Tustin at the loop's Ts. LQGI's closed-loop eigenvalues here are those of the LQI part; the
/// estimator's are reported by the estimator design (separation principle). Every design's
/// `closed_loop_eigenvalues` are of the discrete, unsaturated loop.
///
/// # Errors
/// The design's numerical errors (naming the failed condition), and the rejection of a
/// design whose discrete closed loop is not Schur stable.
pub fn design(
    kind: Kind,
    input: &DesignInput<'_>,
    weights: &DesignWeights,
) -> Result<Design, LtiError> {
    match kind {
        Kind::Lqi | Kind::Lqgi => {
            let d = lqi::design(input.discrete, &weights.lqi)?;
            let mut form = d.form;
            if kind == Kind::Lqgi {
                form.measurement = Measurement::Estimate;
            }
            Ok(Design {
                kind,
                form,
                k: Some(d.k),
                closed_loop_eigenvalues: d.closed_loop_eigenvalues,
                gamma: None,
                gamma_opt: None,
                h2_norm: None,
                hinf_norm: None,
                generalized_plant: None,
            })
        }
        Kind::H2 => robust_design::h2_design(input, &weights.h2),
        Kind::Hinf => robust_design::hinf_design(input, &weights.hinf),
        Kind::Mixed => mixed::mixed_design(input, &weights.mixed),
    }
}
