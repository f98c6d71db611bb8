//! From a design request (kind + weights + model) to a runnable controller: the one entry point
//! the CLI, the supervisor and the controller node use.

use crate::h2_hinf::{self, HinfWeights};
pub use crate::kind::{Design, Kind};
use crate::lqi::{self, LqiWeights};
use crate::mixed::{self, MixedWeights};
pub use crate::robust::DesignInput;
use crate::robust::PlantWeights;
use crate::runtime::Feedback;
use lti::LtiError;
use serde::{Deserialize, Serialize};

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

/// A named group of weights: `table.field` and its values.
type Named<'a> = (&'static str, &'a [f64]);

impl DesignWeights {
    /// The first weight that is not a finite number, as `table.field` (`lqi.qy`) with a
    /// message: a NaN reached the nodes' configuration as JSON `null`, which they cannot read
    /// (found by fuzzing the scenario file).
    pub fn problem(&self) -> Option<(String, String)> {
        let (l, h, x, m) = (&self.lqi, &self.h2, &self.hinf, &self.mixed);
        let one = core::slice::from_ref;
        let named: [Named<'_>; 21] = [
            ("lqi.qy", &l.qy),
            ("lqi.qz", &l.qz),
            ("lqi.r", &l.r),
            ("h2.qy", &h.qy),
            ("h2.qz", &h.qz),
            ("h2.r", &h.r),
            ("h2.z_noise_ft", one(&h.z_noise_ft)),
            ("hinf.qy", &x.qy),
            ("hinf.qz", &x.qz),
            ("hinf.r", &x.r),
            ("hinf.z_noise_ft", one(&x.z_noise_ft)),
            ("hinf.gamma_margin", one(&x.gamma_margin)),
            ("hinf.gamma_rel_tol", one(&x.gamma_rel_tol)),
            ("mixed.qy", &m.qy),
            ("mixed.qz", &m.qz),
            ("mixed.r", &m.r),
            ("mixed.z_noise_ft", one(&m.z_noise_ft)),
            ("mixed.alpha", one(&m.alpha)),
            ("mixed.beta", one(&m.beta)),
            ("mixed.gamma_margin", one(&m.gamma_margin)),
            ("mixed.gamma_rel_tol", one(&m.gamma_rel_tol)),
        ];
        named
            .iter()
            .find(|(_, values)| !values.iter().all(|v| v.is_finite()))
            .map(|(field, _)| {
                (
                    (*field).to_owned(),
                    "must be finite numbers (no nan or inf)".to_owned(),
                )
            })
    }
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
                form.measurement = Feedback::Estimate;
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
        Kind::H2 => h2_hinf::h2_design(input, &weights.h2),
        Kind::Hinf => h2_hinf::hinf_design(input, &weights.hinf),
        Kind::Mixed => mixed::mixed_design(input, &weights.mixed),
    }
}
