//! Guidance: each tick, the world-frame target becomes the body-frame velocity reference the
//! controllers track, through the vehicle's attitude and an outer position loop:
//!
//! ```text
//! v_ref_body = R_world_from_body(φ, θ, ψ)ᵀ · (v_target_world + clamp(K_p ∘ (p_target − p̂), ±c_max))
//! ```
//!
//! `p̂` and the attitude come from the newest Truth the supervisor holds (tick k−1 when tick k is
//! sent): the plant integrates the position by forward Euler from the state of tick k−1, so the
//! position at tick k is computed exactly with the plant's own step ([`plant::sim::advance_pose`]);
//! φ and θ are those of tick k−1 (10 ms old). The in-process loop feeds the same values, so the
//! lockstep rig and it stay bit-for-bit equal.
//!
//! Why the defaults: the outer loop must be clearly slower than every design's velocity loop,
//! or the two fight. The five designs' velocity step responses on this model (steps scenario,
//! noise off) reach 63 % of a u step in 0.83 s (H∞) to 1.68 s (LQI, LQGI), of a v step in
//! 0.54–1.19 s. `K_p = 0.18 /s` on every axis gives the position loop a 5.6 s time constant, 3.3
//! times the slowest of them. Alone, such a slow loop leaves the vehicle about 4 ft behind on
//! the helix (LQI, 100 s), because the velocity loop lags the turning target velocity; the
//! acceleration feed-forward of 0.8 s (about the fastest design's lag, so that no design is led
//! too much) halves that. `tests/guidance_defaults.rs` in the supervisor checks both ratios.

use crate::trajectory::{Frame, Target};
use plant::model::ix;
use serde::{Deserialize, Serialize};
use wire::Truth;

/// The outer position loop's settings (`[guidance]` in a scenario).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuidanceSettings {
    /// K_p on the north, east and down position error, 1/s.
    #[serde(default = "default_gain")]
    pub position_gain_per_s: [f64; 3],
    /// Acceleration feed-forward time, s: the target's acceleration times this is added to
    /// the velocity reference, so that a velocity loop lagging by about this much still flies
    /// the target's velocity (0 turns it off).
    #[serde(default = "default_lead")]
    pub acceleration_lead_s: f64,
    /// Largest velocity correction the position loop adds on an axis, ft/s (so that a large
    /// error, e.g. after a restart, asks for a bounded catch-up speed, not a jump).
    #[serde(default = "default_max_correction")]
    pub max_correction_ftps: f64,
}

fn default_gain() -> [f64; 3] {
    [0.18, 0.18, 0.18]
}

fn default_lead() -> f64 {
    0.8
}

fn default_max_correction() -> f64 {
    10.0
}

impl Default for GuidanceSettings {
    fn default() -> Self {
        Self {
            position_gain_per_s: default_gain(),
            acceleration_lead_s: default_lead(),
            max_correction_ftps: default_max_correction(),
        }
    }
}

impl GuidanceSettings {
    /// What is wrong with the settings, if anything (field, message).
    pub fn problem(&self) -> Option<(&'static str, String)> {
        if !self
            .position_gain_per_s
            .iter()
            .all(|k| k.is_finite() && *k >= 0.0)
        {
            return Some((
                "position_gain_per_s",
                "gains must be finite and non-negative (1/s)".to_owned(),
            ));
        }
        if !(self.acceleration_lead_s.is_finite() && self.acceleration_lead_s >= 0.0) {
            return Some((
                "acceleration_lead_s",
                "must be a finite, non-negative time (s)".to_owned(),
            ));
        }
        if !(self.max_correction_ftps.is_finite() && self.max_correction_ftps >= 0.0) {
            return Some((
                "max_correction_ftps",
                "must be a finite, non-negative speed (ft/s)".to_owned(),
            ));
        }
        None
    }
}

/// What guidance needs of the vehicle at one tick: a Truth's pose and motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehiclePose {
    /// The tick this pose is of.
    pub tick: u64,
    /// Position (north, east, down), ft.
    pub position_world_ft: [f64; 3],
    /// (φ, θ, ψ), rad.
    pub attitude_rad: [f64; 3],
    /// Body velocities (u, v, w), ft/s.
    pub vel_body_ftps: [f64; 3],
    /// Yaw rate r, rad/s.
    pub yaw_rate_radps: f64,
}

impl VehiclePose {
    /// The pose a Truth reports.
    pub fn from_truth(truth: &Truth) -> Self {
        Self::from_state(
            truth.header.tick,
            truth.position_world_ft,
            truth.attitude_rad,
            &truth.x,
        )
    }

    /// The pose of tick `tick` from the plant's state vector and integrated path.
    pub fn from_state(
        tick: u64,
        position_world_ft: [f64; 3],
        attitude_rad: [f64; 3],
        state: &[f64],
    ) -> Self {
        let at = |i: usize| state.get(i).copied().unwrap_or(0.0);
        Self {
            tick,
            position_world_ft,
            attitude_rad,
            vel_body_ftps: [at(ix::U), at(ix::V), at(ix::W)],
            yaw_rate_radps: at(ix::R),
        }
    }

    /// The position and attitude at tick `k` (≥ this pose's tick): the plant's own Euler steps
    /// at this pose's velocity (exact for k = tick + 1); φ and θ are kept.
    pub fn predicted(&self, k: u64, ts_s: f64) -> ([f64; 3], [f64; 3]) {
        let mut position = self.position_world_ft;
        let mut attitude = self.attitude_rad;
        // At most a second ahead: an older pose is stale and is not extrapolated further.
        for _ in 0..k.saturating_sub(self.tick).min(100) {
            let (p, psi) = plant::sim::advance_pose(
                position,
                attitude,
                self.vel_body_ftps,
                self.yaw_rate_radps,
                ts_s,
            );
            position = p;
            attitude[2] = psi;
        }
        (position, attitude)
    }
}

/// The guidance law of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guidance {
    frame: Frame,
    settings: GuidanceSettings,
    ts_s: f64,
}

impl Guidance {
    /// Guidance for a trajectory read in `frame`, at sample time `ts_s`.
    pub fn new(frame: Frame, settings: GuidanceSettings, ts_s: f64) -> Self {
        Self {
            frame,
            settings,
            ts_s,
        }
    }

    /// The body-frame velocity reference (u, v, w), ft/s, for tick `k` with `target` the
    /// trajectory at t_k and `pose` the newest known pose (`None` before the first Truth: the
    /// vehicle at rest at the origin, as the plant starts).
    pub fn body_reference(&self, k: u64, target: &Target, pose: Option<&VehiclePose>) -> [f64; 3] {
        if self.frame == Frame::Body {
            return target.velocity_ftps;
        }
        let (position, attitude) = pose.map_or(([0.0; 3], [0.0; 3]), |p| p.predicted(k, self.ts_s));
        let c_max = self.settings.max_correction_ftps;
        let mut v_world = [0.0; 3];
        for (axis, v) in v_world.iter_mut().enumerate() {
            let error_ft = target.position_world_ft[axis] - position[axis];
            let correction =
                (self.settings.position_gain_per_s[axis] * error_ft).clamp(-c_max, c_max);
            let lead = self.settings.acceleration_lead_s * target.acceleration_ftps2[axis];
            *v = target.velocity_ftps[axis] + lead + correction;
        }
        body_from_world(attitude, v_world)
    }
}

/// `R_world_from_body(φ, θ, ψ)ᵀ · v`: a world-frame vector in body axes.
pub fn body_from_world(attitude_rad: [f64; 3], v_world: [f64; 3]) -> [f64; 3] {
    let r = plant::sim::world_from_body(attitude_rad);
    let mut body = [0.0; 3];
    for (i, b) in body.iter_mut().enumerate() {
        *b = r[0][i] * v_world[0] + r[1][i] * v_world[1] + r[2][i] * v_world[2];
    }
    body
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(attitude_rad: [f64; 3], position_world_ft: [f64; 3]) -> VehiclePose {
        VehiclePose {
            tick: 0,
            position_world_ft,
            attitude_rad,
            vel_body_ftps: [0.0; 3],
            yaw_rate_radps: 0.0,
        }
    }

    fn world() -> Guidance {
        Guidance::new(Frame::World, GuidanceSettings::default(), 0.01)
    }

    #[test]
    fn at_zero_attitude_and_zero_error_the_target_velocity_passes_unchanged() {
        let target = Target {
            position_world_ft: [3.0, -2.0, 1.0],
            velocity_ftps: [4.0, -1.5, 0.25],
            ..Target::default()
        };
        let p = pose([0.0; 3], [3.0, -2.0, 1.0]);
        assert_eq!(
            world().body_reference(1, &target, Some(&p)),
            [4.0, -1.5, 0.25]
        );
    }

    #[test]
    fn a_vehicle_yawed_by_90_degrees_gets_its_reference_rotated_by_90_degrees() {
        // Heading east (ψ = +90°): a northward target velocity is to the vehicle's left (−v).
        let target = Target {
            position_world_ft: [0.0; 3],
            velocity_ftps: [5.0, 0.0, -1.0],
            ..Target::default()
        };
        let p = pose([0.0, 0.0, std::f64::consts::FRAC_PI_2], [0.0; 3]);
        let body = world().body_reference(1, &target, Some(&p));
        let want = [0.0, -5.0, -1.0];
        for (b, w) in body.iter().zip(want) {
            assert!((b - w).abs() < 1e-12, "{body:?} vs {want:?}");
        }
    }

    #[test]
    fn the_position_loop_adds_k_p_times_the_error_and_is_clamped() {
        let settings = GuidanceSettings {
            position_gain_per_s: [0.5, 0.2, 1.0],
            acceleration_lead_s: 0.0,
            max_correction_ftps: 3.0,
        };
        let g = Guidance::new(Frame::World, settings, 0.01);
        let target = Target {
            position_world_ft: [2.0, 100.0, -1.0],
            velocity_ftps: [1.0, 0.0, 0.0],
            ..Target::default()
        };
        let body = g.body_reference(1, &target, Some(&pose([0.0; 3], [0.0; 3])));
        // north: 1 + 0.5·2; east: 0.2·100 = 20 → clamped at 3; down: 1.0·(−1).
        assert_eq!(body, [2.0, 3.0, -1.0]);
    }

    #[test]
    fn body_frame_is_the_trajectory_velocity_whatever_the_attitude() {
        let g = Guidance::new(Frame::Body, GuidanceSettings::default(), 0.01);
        let target = Target {
            position_world_ft: [50.0, 0.0, 0.0],
            velocity_ftps: [1.0, 2.0, 3.0],
            ..Target::default()
        };
        let p = pose([0.3, -0.2, 1.0], [0.0; 3]);
        assert_eq!(g.body_reference(5, &target, Some(&p)), [1.0, 2.0, 3.0]);
    }

    #[test]
    fn the_predicted_position_is_the_plants_next_euler_step() {
        let p = VehiclePose {
            tick: 4,
            position_world_ft: [1.0, 2.0, 3.0],
            attitude_rad: [0.1, -0.05, 0.7],
            vel_body_ftps: [5.0, -1.0, 0.5],
            yaw_rate_radps: 0.2,
        };
        let (pos, att) = p.predicted(5, 0.01);
        let r = plant::sim::world_from_body(p.attitude_rad);
        for axis in 0..3 {
            let v: f64 = (0..3).map(|j| r[axis][j] * p.vel_body_ftps[j]).sum();
            assert!((pos[axis] - (p.position_world_ft[axis] + 0.01 * v)).abs() < 1e-12);
        }
        assert!((att[2] - (0.7 + 0.01 * 0.2)).abs() < 1e-15);
        assert_eq!(p.predicted(4, 0.01).0, p.position_world_ft);
    }

    #[test]
    fn body_from_world_inverts_world_from_body() {
        let att = [0.2, -0.3, 2.1];
        let v = [1.0, -2.0, 0.5];
        let b = body_from_world(att, v);
        let r = plant::sim::world_from_body(att);
        for (i, vi) in v.iter().enumerate() {
            let back: f64 = (0..3).map(|j| r[i][j] * b[j]).sum();
            assert!((back - vi).abs() < 1e-12);
        }
    }
}
