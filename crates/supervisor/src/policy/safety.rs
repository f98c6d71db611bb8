//! The envelope monitor of the safety net as a state machine: each finished tick record goes in,
//! a breach (which limit, its value, the bound, the tick) comes out, at most once until the
//! monitor is re-armed. The rig acts on it (`rig/safety.rs`: the bumpless swap to the warm
//! fallback, or the end of the run); the in-process loop can run the same monitor over its
//! records, which is how today's nominal flights are shown to raise no false alarm.
//!
//! ```text
//!  Armed ──record within every limit──▶ Armed
//!    │ record past a limit (after the grace for the tracking limits)
//!    ▼
//!  Tripped ──rearm(k, grace) (the fallback takes over; the operator swaps)──▶ Armed
//! ```

use record::TickRecord;
use scenario::safety::SafetySettings;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

use plant::model::INPUT_LIMIT_RAD;
/// Largest |command| a sane controller sends, rad (what the plant refuses outright).
use plant::node::MAX_SANE_COMMAND_RAD;

/// Which limit was breached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// A command of the active controller non-finite or beyond 10 rad (the plant refuses it).
    BadCommand,
    /// |φ| or |θ| beyond `max_attitude_deg`.
    Attitude,
    /// |reference − true velocity| on an axis beyond `max_velocity_error_ftps`.
    VelocityError,
    /// Horizontal distance from the target beyond `max_position_error_ft` (world frame).
    PositionError,
    /// An input at its position limit (±30°) for longer than `max_saturated_s`.
    Saturation,
    /// The mean NIS over the window beyond `max_mean_nis`.
    Innovation,
    /// More held ticks in the window than `max_held_ticks`.
    HeldTicks,
}

impl Limit {
    /// The name in the summary and the events.
    pub fn name(self) -> &'static str {
        match self {
            Limit::Attitude => "attitude",
            Limit::VelocityError => "velocity_error",
            Limit::PositionError => "position_error",
            Limit::Saturation => "saturation",
            Limit::Innovation => "innovation",
            Limit::HeldTicks => "held_ticks",
            Limit::BadCommand => "bad_command",
        }
    }
}

/// A breach of the envelope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Breach {
    /// The tick of the record that breached it.
    pub tick: u64,
    /// Which limit.
    pub limit: Limit,
    /// The value that breached it (deg, ft/s, ft, s, NIS, ticks, rad).
    pub value: f64,
    /// The bound it breached.
    pub bound: f64,
}

/// The monitor.
#[derive(Debug, Clone)]
pub struct SafetyMonitor {
    settings: SafetySettings,
    ts_s: f64,
    /// The wire id of the controller flying (its commands are checked).
    active_id: u32,
    world_frame: bool,
    /// Records of earlier ticks belong to the controller flying before the last re-arm.
    armed_from: u64,
    /// The attitude limit is watched from this tick on (0 at the start: no grace).
    hard_from: u64,
    /// Ticks of the tracking limits' grace: they are watched from this tick on.
    watch_from: u64,
    tripped: bool,
    /// Consecutive saturated ticks per input.
    saturated: [u64; 4],
    /// (tick, NIS) of the updates in the window.
    nis: VecDeque<(u64, f64)>,
    nis_sum: f64,
    /// Ticks held in the window.
    held: VecDeque<u64>,
    /// The largest reading of each limit, indexed by `Limit as usize`.
    peaks: [f64; 7],
}

/// The largest value each limit read over a run: how close it came.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Peaks {
    /// Largest |φ| or |θ|, deg.
    pub attitude_deg: f64,
    /// Largest velocity tracking error on an axis, ft/s (after the grace).
    pub velocity_error_ftps: f64,
    /// Largest horizontal distance from the target, ft (world frame, after the grace).
    pub position_error_ft: f64,
    /// Longest time an input stayed at its limit, s.
    pub saturated_s: f64,
    /// Largest mean NIS over the window.
    pub mean_nis: f64,
    /// Most held ticks in the window.
    pub held_ticks: f64,
    /// Largest |command| of the active controller, rad.
    pub command_rad: f64,
}

impl SafetyMonitor {
    /// A monitor of `settings` at tick period `ts_s`; `world_frame`: the flight has a target
    /// position (the position limit applies); `active_id`: the controller flying first. Armed,
    /// with the grace from tick 0.
    pub fn new(settings: &SafetySettings, ts_s: f64, world_frame: bool, active_id: u32) -> Self {
        let mut m = Self {
            settings: settings.clone(),
            ts_s,
            active_id,
            world_frame,
            armed_from: 0,
            hard_from: 0,
            watch_from: 0,
            tripped: false,
            saturated: [0; 4],
            nis: VecDeque::new(),
            nis_sum: 0.0,
            held: VecDeque::new(),
            peaks: [0.0; 7],
        };
        let grace = (settings.grace_s / ts_s).round() as u64;
        m.rearm(0, grace, active_id);
        m.hard_from = 0;
        m
    }

    /// Arms the monitor again from tick `k` for controller `active_id` (a new controller
    /// flies): records before `k` are the old controller's and ignored; every limit but a bad
    /// command is watched from `k + grace_ticks` on (a fallback's recovery: it takes over a
    /// flight already past a limit); the windows are emptied.
    pub fn rearm(&mut self, k: u64, grace_ticks: u64, active_id: u32) {
        self.tripped = false;
        self.active_id = active_id;
        self.armed_from = k;
        self.hard_from = k + grace_ticks;
        self.watch_from = k + grace_ticks;
        self.saturated = [0; 4];
        self.nis.clear();
        self.nis_sum = 0.0;
        self.held.clear();
    }

    /// Whether a breach has been reported and the monitor not re-armed since.
    pub fn tripped(&self) -> bool {
        self.tripped
    }

    /// Takes in the record of tick `r.tick`; the first breach it finds, once.
    pub fn check(&mut self, r: &TickRecord) -> Option<Breach> {
        if self.tripped || r.tick < self.armed_from {
            return None;
        }
        self.update_windows(r);
        let readings = self.readings(r);
        for (limit, value, _) in readings.iter().flatten() {
            let peak = &mut self.peaks[*limit as usize];
            *peak = peak.max(*value);
        }
        // A NaN reading is a breach: "within" is `value <= bound` and nothing else.
        let within = |value: f64, bound: f64| value.partial_cmp(&bound).is_some_and(|o| o.is_le());
        let breach = readings
            .into_iter()
            .flatten()
            .find(|(_, value, bound)| !within(*value, *bound))
            .map(|(limit, value, bound)| breach(r, limit, value, bound));
        self.tripped = breach.is_some();
        breach
    }

    /// The largest value each limit has read so far in the run (what a nominal flight's
    /// margins are; a limit not yet watched reads 0).
    pub fn peaks(&self) -> Peaks {
        let p = |l: Limit| self.peaks[l as usize];
        Peaks {
            attitude_deg: p(Limit::Attitude),
            velocity_error_ftps: p(Limit::VelocityError),
            position_error_ft: p(Limit::PositionError),
            saturated_s: p(Limit::Saturation),
            mean_nis: p(Limit::Innovation),
            held_ticks: p(Limit::HeldTicks),
            command_rad: p(Limit::BadCommand),
        }
    }

    /// Takes in a command as it arrives (run token already checked): one of the active
    /// controller that the plant would refuse — non-finite, or beyond 10 rad — is a breach at
    /// once, whichever command of that tick the plant ends up applying (a broken law cannot be
    /// told from a corrupted sample).
    pub fn check_command(
        &mut self,
        controller_id: u32,
        tick: u64,
        u_rad: &[f64; 4],
    ) -> Option<Breach> {
        if self.tripped || controller_id != self.active_id {
            return None;
        }
        let worst = worst_abs(u_rad);
        if worst <= MAX_SANE_COMMAND_RAD {
            return None;
        }
        self.tripped = true;
        Some(Breach {
            tick,
            limit: Limit::BadCommand,
            value: worst,
            bound: MAX_SANE_COMMAND_RAD,
        })
    }

    fn update_windows(&mut self, r: &TickRecord) {
        // At the limit: clamped by the plant, or already clamped by the controller itself (a
        // law that saturates its own output never shows in the plant's mask).
        let at_limit = INPUT_LIMIT_RAD * (1.0 - 1e-9);
        for (i, n) in self.saturated.iter_mut().enumerate() {
            let saturated = r.saturated_mask & (1 << i) != 0 || r.applied_rad[i].abs() >= at_limit;
            *n = if saturated { *n + 1 } else { 0 };
        }
        let window = (self.settings.window_s / self.ts_s).round().max(1.0) as u64;
        let oldest = (r.tick + 1).saturating_sub(window);
        // A predicted estimate (a dropout) has no innovation: it is not a χ² draw.
        if r.dropped_mask == 0 {
            self.nis.push_back((r.tick, r.nis));
            self.nis_sum += r.nis;
        }
        while self.nis.front().is_some_and(|(k, _)| *k < oldest) {
            if let Some((_, v)) = self.nis.pop_front() {
                self.nis_sum -= v;
            }
        }
        if r.held {
            self.held.push_back(r.tick);
        }
        while self.held.front().is_some_and(|k| *k < oldest) {
            self.held.pop_front();
        }
    }

    /// Each limit's (limit, value, bound) on record `r`, in the order they are checked;
    /// `None` where the limit is not watched at this tick (the grace, the body frame, a
    /// window not yet half full). A broken command is watched always.
    fn readings(&self, r: &TickRecord) -> [Option<(Limit, f64, f64)>; 7] {
        let s = &self.settings;
        let hard = r.tick >= self.hard_from;
        let watched = r.tick >= self.watch_from;
        let command = worst_abs(&r.command_rad).max(worst_abs(&r.demand_rad));
        let attitude_deg = r.attitude_rad[0]
            .abs()
            .max(r.attitude_rad[1].abs())
            .to_degrees();
        let velocity_error = (0..3)
            .map(|i| (r.reference_ftps[i] - r.true_state[i]).abs())
            .fold(0.0, f64::max);
        let position_error = (r.position_world_ft[0] - r.target_world_ft[0])
            .hypot(r.position_world_ft[1] - r.target_world_ft[1]);
        let saturated_s = *self.saturated.iter().max().unwrap_or(&0) as f64 * self.ts_s;
        let window = (s.window_s / self.ts_s).round().max(1.0) as usize;
        // The mean over at least half a window of updates: a few draws say little.
        let full = self.nis.len() * 2 >= window;
        let mean_nis = self.nis_sum / self.nis.len().max(1) as f64;
        let held = self.held.len() as f64;
        [
            Some((Limit::BadCommand, command, MAX_SANE_COMMAND_RAD)),
            hard.then_some((Limit::Attitude, attitude_deg, s.max_attitude_deg)),
            watched.then_some((
                Limit::VelocityError,
                velocity_error,
                s.max_velocity_error_ftps,
            )),
            (watched && self.world_frame).then_some((
                Limit::PositionError,
                position_error,
                s.max_position_error_ft,
            )),
            watched.then_some((Limit::Saturation, saturated_s, s.max_saturated_s)),
            (watched && full).then_some((Limit::Innovation, mean_nis, s.max_mean_nis)),
            watched.then_some((Limit::HeldTicks, held, s.max_held_ticks as f64)),
        ]
    }
}

/// The largest |u|, infinite if any is not finite.
fn worst_abs(u_rad: &[f64; 4]) -> f64 {
    u_rad
        .iter()
        .map(|u| {
            if u.is_finite() {
                u.abs()
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max)
}

fn breach(r: &TickRecord, limit: Limit, value: f64, bound: f64) -> Breach {
    Breach {
        tick: r.tick,
        limit,
        value,
        bound,
    }
}

#[cfg(test)]
mod tests;
