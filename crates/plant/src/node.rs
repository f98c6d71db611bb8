//! The plant node's logic, one tick at a time and without IPC: accept Tick k, answer with
//! Measurement k and Truth k, apply the active controller's Command k, hold on a miss, and
//! reject what must not be applied.

use crate::model::N_INPUTS;
use crate::sim::{AirInput, PlantSim, SensorInput};
use wire::{Command, Measurement, SampleHeader, Tick, Truth};

/// Largest |command| accepted at all, rad: anything beyond is a broken sender, not a command to
/// saturate (the plant saturates at ±30°).
pub const MAX_SANE_COMMAND_RAD: f64 = 10.0;

/// What the plant counted.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct PlantCounters {
    /// Samples refused: wrong run token, non-finite, out of range, a command from a controller
    /// id the supervisor did not start (neither active nor shadow at the latest tick), or a
    /// command of the active controller for a tick other than the pending one.
    pub rejected: u64,
    /// Of `rejected`: commands from an unknown controller id.
    pub foreign: u64,
    /// Of `rejected`: commands of the active controller for another tick (late after a hold,
    /// early, or a second one for a tick already applied).
    pub wrong_tick: u64,
    /// Ticks on which the last command was held.
    pub held: u64,
    /// Ticks for a tick already stepped (ignored).
    pub stale: u64,
    /// Ticks that did not follow the previous one (a gap in the tick sequence).
    pub gaps: u64,
}

/// What happened to a command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CommandOutcome {
    /// Applied for this tick.
    Applied(u64),
    /// From the tick's shadow (or retiring) controller: not applied, not an error.
    Shadow,
    /// Refused and counted: token, non-finite, range, unknown controller id, or wrong tick.
    Rejected,
}

#[derive(Debug, Clone)]
struct Pending {
    tick: u64,
    delay: u64,
    noise: Vec<f64>,
    air: AirInput,
}

/// Ticks of controller ids kept to judge a command by its own tick.
const ID_HISTORY: usize = 16;

/// Accepted commands kept for the command-delay fault (ticks).
const DELAY_HISTORY: usize = 256;

#[derive(Debug, Clone, Copy, Default)]
struct LastApplied {
    tick: u64,
    u_rad: [f64; N_INPUTS],
    demand_rad: [f64; N_INPUTS],
    held: bool,
    saturated_mask: u32,
    rate_limited_mask: u32,
    mono_ns: u64,
}

/// The plant node.
#[derive(Debug, Clone)]
pub struct PlantNode {
    sim: PlantSim,
    run_token: u64,
    pending: Option<Pending>,
    /// (tick, active id, shadow id, fallback id) of the latest ticks: a command is judged by
    /// the ids of its own tick (the new controller's late shadow command after a flip is not
    /// an error).
    ids: std::collections::VecDeque<(u64, u32, u32, u32)>,
    last: Option<LastApplied>,
    next_tick: u64,
    counters: PlantCounters,
    history: std::collections::VecDeque<(u64, [f64; N_INPUTS])>,
}

impl PlantNode {
    /// A plant node for the run with `run_token`.
    pub fn new(sim: PlantSim, run_token: u64) -> Self {
        Self {
            sim,
            run_token,
            pending: None,
            ids: std::collections::VecDeque::with_capacity(ID_HISTORY),
            last: None,
            next_tick: 0,
            counters: PlantCounters::default(),
            history: std::collections::VecDeque::with_capacity(DELAY_HISTORY),
        }
    }

    /// The run token this node accepts.
    pub fn run_token(&self) -> u64 {
        self.run_token
    }

    /// Counters so far.
    pub fn counters(&self) -> PlantCounters {
        self.counters
    }

    /// The simulation (for tests).
    pub fn sim(&self) -> &PlantSim {
        &self.sim
    }

    /// The tick whose command is awaited, if any.
    pub fn pending_tick(&self) -> Option<u64> {
        self.pending.as_ref().map(|p| p.tick)
    }

    /// Tick k arrived. A tick k−1 still unapplied is finished first by holding its command
    /// (a deadline miss). Returns Measurement k and Truth k (which reports what was applied at
    /// k−1), or `None` for a refused tick.
    pub fn on_tick(&mut self, tick: &Tick, now_ns: u64) -> Option<(Measurement, Truth)> {
        if tick.header.run_token != self.run_token || !tick.is_finite() {
            self.counters.rejected += 1;
            return None;
        }
        let k = tick.header.tick;
        if k < self.next_tick {
            self.counters.stale += 1;
            return None;
        }
        if k > self.next_tick {
            self.counters.gaps += 1;
        }
        self.hold_pending(now_ns);
        let header = SampleHeader::new(k, tick.header.sim_time_s, self.run_token);
        let sensors = SensorInput {
            drift_draws: tick.sensor_drift_draws,
            dropout_mask: tick.sensor_dropout_mask,
        };
        let measured = self.sim.measure(&tick.measurement_noise_ftps, &sensors);
        let mut measurement = Measurement::new(header, measured.y_ftps);
        measurement.dropped_mask = measured.dropped_mask;
        let truth = self.truth(header);
        if self.ids.len() == ID_HISTORY {
            self.ids.pop_front();
        }
        self.ids.push_back((
            k,
            tick.active_controller_id,
            tick.shadow_controller_id,
            tick.fallback_controller_id,
        ));
        self.pending = Some(Pending {
            tick: k,
            delay: tick.command_delay(),
            noise: tick.process_noise().to_vec(),
            air: AirInput {
                gust_body_ftps: tick.gust_body_ftps,
                wind_ned_ftps: tick.wind_ned_ftps,
            },
        });
        self.next_tick = k + 1;
        Some((measurement, truth))
    }

    /// A command arrived.
    pub fn on_command(&mut self, command: &Command, now_ns: u64) -> CommandOutcome {
        let sane = command
            .u_rad
            .iter()
            .all(|u| u.abs() <= MAX_SANE_COMMAND_RAD);
        if command.header.run_token != self.run_token || !command.is_finite() || !sane {
            self.counters.rejected += 1;
            return CommandOutcome::Rejected;
        }
        let id = command.controller_id;
        let (active_id, shadow_id, fallback_id) = self
            .ids
            .iter()
            .rev()
            .find(|(t, _, _, _)| *t == command.header.tick)
            .or(self.ids.back())
            .map_or((0, 0, 0), |(_, a, s, f)| (*a, *s, *f));
        if id == 0 || (id != active_id && id != shadow_id && id != fallback_id) {
            self.counters.rejected += 1;
            self.counters.foreign += 1;
            return CommandOutcome::Rejected;
        }
        if id != active_id {
            return CommandOutcome::Shadow;
        }
        let Some(pending) = self
            .pending
            .as_ref()
            .filter(|p| p.tick == command.header.tick)
        else {
            self.counters.rejected += 1;
            self.counters.wrong_tick += 1;
            return CommandOutcome::Rejected;
        };
        let k = pending.tick;
        let delay = pending.delay;
        if self.history.len() == DELAY_HISTORY {
            self.history.pop_front();
        }
        self.history.push_back((k, command.u_rad));
        if delay == 0 {
            self.apply(Some(command.u_rad), now_ns);
            return CommandOutcome::Applied(k);
        }
        // Command-delay fault: apply the command of tick k − n (held if there is none).
        let old = k.checked_sub(delay).and_then(|t| {
            self.history
                .iter()
                .find(|(tick, _)| *tick == t)
                .map(|(_, u)| *u)
        });
        self.apply(old, now_ns);
        CommandOutcome::Applied(k)
    }

    /// Ends the run: a pending tick is finished by holding. Returns the Truth of the state after
    /// the last tick (tick index one past it), so the recording has what was applied last.
    pub fn finish(&mut self, sim_time_s: f64, now_ns: u64) -> Truth {
        self.hold_pending(now_ns);
        let header = SampleHeader::new(self.next_tick, sim_time_s, self.run_token);
        self.truth(header)
    }

    /// Truth of the current state, with what was applied last.
    fn truth(&self, header: SampleHeader) -> Truth {
        let mut truth = Truth::new(header, self.sim.state().as_slice());
        truth.position_world_ft = self.sim.position_world_ft();
        truth.attitude_rad = self.sim.attitude_rad();
        if let Some(last) = self.last {
            truth.applied_u_rad = last.u_rad;
            truth.servo_demand_rad = last.demand_rad;
            truth.applied_from_tick = last.tick;
            truth.applied_mono_ns = last.mono_ns;
            truth.held = u32::from(last.held);
            truth.saturated_mask = last.saturated_mask;
            truth.rate_limited_mask = last.rate_limited_mask;
        }
        truth
    }

    fn hold_pending(&mut self, now_ns: u64) {
        if self.pending.is_some() {
            self.counters.held += 1;
            self.apply(None, now_ns);
        }
    }

    fn apply(&mut self, command: Option<[f64; N_INPUTS]>, now_ns: u64) {
        let Some(p) = self.pending.take() else { return };
        let applied = self.sim.apply(command, &p.noise, &p.air);
        self.last = Some(LastApplied {
            tick: p.tick,
            u_rad: applied.u_rad,
            demand_rad: applied.demand_rad,
            held: applied.held,
            saturated_mask: applied.saturated_mask,
            rate_limited_mask: applied.rate_limited_mask,
            mono_ns: now_ns,
        });
    }
}
