//! Velocity references in body axes: the paper's stage-1 steps and stage-2 helix, plus the
//! integration of the reference at zero attitude that draws the target path.

use serde::{Deserialize, Serialize};

/// One entry of a step schedule: from `at_s` on, the reference is these velocities.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// Time the step takes effect, s.
    pub at_s: f64,
    /// Forward body velocity u, ft/s.
    pub u_ftps: f64,
    /// Lateral body velocity v, ft/s.
    pub v_ftps: f64,
    /// Vertical body velocity w (positive down), ft/s.
    pub w_ftps: f64,
}

/// The reference trajectory (perturbations about the model's trim velocity).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum Reference {
    /// `u_r = V cos ωt`, `v_r = V sin ωt`, `w_r = −climb` (the paper's stage 2). The paper gives
    /// no numbers for the helix: the shipped scenario's values are helirig's choice.
    Helix {
        /// V, ft/s.
        speed_ftps: f64,
        /// One turn takes this long, s (ω = 2π / period).
        period_s: f64,
        /// Climb rate, ft/s (w_r = −climb: body z points down).
        climb_ftps: f64,
    },
    /// Piecewise-constant velocities (the paper's stage 1); zero before the first step.
    Steps {
        /// The schedule, in time order.
        steps: Vec<Step>,
    },
}

impl Reference {
    /// The reference `[u_r, v_r, w_r]` (ft/s) at time `t_s`.
    pub fn at(&self, t_s: f64) -> [f64; 3] {
        match self {
            Reference::Helix {
                speed_ftps,
                period_s,
                climb_ftps,
            } => {
                let wt = std::f64::consts::TAU / period_s * t_s;
                [speed_ftps * wt.cos(), speed_ftps * wt.sin(), -climb_ftps]
            }
            Reference::Steps { steps } => steps
                .iter()
                .rev()
                .find(|s| s.at_s <= t_s)
                .map_or([0.0; 3], |s| [s.u_ftps, s.v_ftps, s.w_ftps]),
        }
    }

    /// What is wrong with the parameters, if anything (field name, message).
    pub fn problem(&self) -> Option<(&'static str, String)> {
        match self {
            Reference::Helix {
                speed_ftps,
                period_s,
                climb_ftps,
            } => {
                if !(period_s.is_finite() && *period_s > 0.0) {
                    Some((
                        "period_s",
                        format!("{period_s} must be a positive number of seconds"),
                    ))
                } else if !speed_ftps.is_finite() || !climb_ftps.is_finite() {
                    Some(("speed_ftps", "speed and climb must be finite".to_owned()))
                } else {
                    None
                }
            }
            Reference::Steps { steps } => {
                for pair in steps.windows(2) {
                    if pair[1].at_s < pair[0].at_s {
                        return Some((
                            "steps",
                            format!("at_s = {} comes after {}", pair[1].at_s, pair[0].at_s),
                        ));
                    }
                }
                steps
                    .iter()
                    .find(|s| {
                        ![s.at_s, s.u_ftps, s.v_ftps, s.w_ftps]
                            .iter()
                            .all(|v| v.is_finite())
                    })
                    .map(|s| {
                        (
                            "steps",
                            format!("step at {} s has a non-finite value", s.at_s),
                        )
                    })
            }
        }
    }
}

/// The target path: the reference velocity integrated at zero attitude (world = body axes).
#[derive(Debug, Clone, Default)]
pub struct TargetPath {
    position_world_ft: [f64; 3],
}

impl TargetPath {
    /// Current target position (north, east, down), ft.
    pub fn position_world_ft(&self) -> [f64; 3] {
        self.position_world_ft
    }

    /// Advances one sample with the reference of that sample (forward Euler, as the plant).
    pub fn advance(&mut self, reference_ftps: [f64; 3], ts_s: f64) {
        for (p, v) in self.position_world_ft.iter_mut().zip(reference_ftps) {
            *p += ts_s * v;
        }
    }
}
