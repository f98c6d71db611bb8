//! The controller node's logic without IPC: pair the reference of Tick k with the measurement
//! of tick k (true state, estimate or outputs, per the design), step the controller, and emit
//! Command k.
//!
//! A controller started by a live swap (or a restart) runs with bumpless tracking: until it has
//! commanded a tick at which it is the active controller, it re-initializes its state before
//! every step so that its output matches the input the plant applied last
//! ([`DiscreteController::initialize_bumpless`], with `Truth::applied_u_rad`). Its first active
//! output therefore continues the old controller's input instead of jumping.
//!
//! The state alone cannot always match it: a design with fewer states than inputs (the LQI's
//! three integrators for four inputs) leaves a least-squares residual, large when the loop it
//! takes over is far from its own equilibrium (a fallback taking over a flight that is flying
//! away). So the residual of the first active tick is carried as an output offset that decays
//! with [`TAKEOVER_DECAY_S`]: the first active command equals the input applied last, and the
//! design's own output takes over within a few tenths of a second.

use crate::runtime::{DiscreteController, Feedback, MeasurementHold};
use nalgebra::DVector;
use wire::{Command, Estimate, Measurement, N_INPUTS, SampleHeader, Tick, Truth};

/// Time constant of the takeover offset's decay, s: short against the loop's slowest tracking
/// mode (seconds), long against a tick (10 ms), so the first ticks after a takeover change the
/// input by about a tenth of the residual each.
pub const TAKEOVER_DECAY_S: f64 = 0.1;

/// The output offset a takeover carries: the first active tick's residual and its sim time.
#[derive(Debug, Clone, PartialEq)]
struct Takeover {
    offset_rad: [f64; N_INPUTS],
    t0_s: f64,
}

/// What the controller counted.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct ControllerCounters {
    /// Samples refused: wrong run token, non-finite, wrong size.
    pub rejected: u64,
    /// Ticks skipped (the controller saw tick k+2 before finishing k+1).
    pub gaps: u64,
    /// Commands sent.
    pub commands: u64,
    /// Measurements with a dropped channel, held at its last delivered value (output-feedback
    /// designs).
    pub held_measurements: u64,
}

/// The controller node.
#[derive(Debug, Clone)]
pub struct ControllerNode {
    id: u32,
    run_token: u64,
    controller: DiscreteController,
    reference: Option<(u64, f64, [f64; 3])>,
    measured: Option<(u64, DVector<f64>)>,
    last_tick: Option<u64>,
    counters: ControllerCounters,
    bumpless: bool,
    was_active: bool,
    active_at: Option<(u64, u32)>,
    applied: Option<(u64, [f64; N_INPUTS])>,
    hold: MeasurementHold,
    takeover: Option<Takeover>,
}

impl ControllerNode {
    /// A controller node with wire id `id` for the run with `run_token`.
    pub fn new(controller: DiscreteController, id: u32, run_token: u64) -> Self {
        Self {
            id,
            run_token,
            controller,
            reference: None,
            measured: None,
            last_tick: None,
            counters: ControllerCounters::default(),
            bumpless: false,
            was_active: false,
            active_at: None,
            applied: None,
            hold: MeasurementHold::default(),
            takeover: None,
        }
    }

    /// Turns bumpless tracking on (for a controller that takes over a running loop).
    pub fn with_bumpless(mut self, on: bool) -> Self {
        self.bumpless = on;
        self
    }

    /// This controller's wire id.
    pub fn id(&self) -> u32 {
        self.id
    }

    /// Counters so far.
    pub fn counters(&self) -> ControllerCounters {
        self.counters
    }

    /// The run token this node accepts.
    pub fn run_token(&self) -> u64 {
        self.run_token
    }

    /// What this controller measures.
    pub fn source(&self) -> Feedback {
        self.controller.form().measurement
    }

    fn accept(&mut self, token: u64, finite: bool) -> bool {
        let ok = token == self.run_token && finite;
        if !ok {
            self.counters.rejected += 1;
        }
        ok
    }

    /// Tick k: the reference r_k.
    pub fn on_tick(&mut self, tick: &Tick) {
        if self.accept(tick.header.run_token, tick.is_finite()) {
            self.reference = Some((
                tick.header.tick,
                tick.header.sim_time_s,
                tick.reference_body_ftps,
            ));
            self.active_at = Some((tick.header.tick, tick.active_controller_id));
        }
    }

    /// Truth k: the true state (full-state designs) and the input applied at k−1 (bumpless
    /// tracking).
    pub fn on_truth(&mut self, truth: &Truth) {
        let wanted = self.source() == Feedback::TrueState || self.tracking();
        if wanted && self.accept(truth.header.run_token, truth.is_finite()) {
            if self.source() == Feedback::TrueState {
                self.measured = Some((truth.header.tick, DVector::from_row_slice(truth.x())));
            }
            self.applied = Some((truth.header.tick, truth.applied_u_rad));
        }
    }

    /// Whether bumpless tracking is still on (not yet commanded an active tick).
    pub fn tracking(&self) -> bool {
        self.bumpless && !self.was_active
    }

    /// Estimate k (used by estimate-feedback designs).
    pub fn on_estimate(&mut self, e: &Estimate) {
        if self.source() == Feedback::Estimate && self.accept(e.header.run_token, e.is_finite()) {
            self.measured = Some((e.header.tick, DVector::from_row_slice(e.x_hat())));
        }
    }

    /// Measurement k (used by output-feedback designs).
    pub fn on_measurement(&mut self, m: &Measurement) {
        if self.source() == Feedback::Outputs && self.accept(m.header.run_token, m.is_finite()) {
            let y = self.hold.update(m.y_body_ftps, m.dropped_mask);
            self.counters.held_measurements = self.hold.held;
            self.measured = Some((m.header.tick, DVector::from_row_slice(&y)));
        }
    }

    /// Command k once the reference and the measurement of the same tick k are in.
    pub fn try_command(&mut self) -> Option<Command> {
        let (k, t_s, r) = self.reference?;
        let (km, m) = self.measured.as_ref()?;
        if *km != k || self.last_tick.is_some_and(|last| k <= last) {
            return None;
        }
        if 3 + m.len() != self.controller.form().n_e() {
            self.counters.rejected += 1;
            self.measured = None;
            return None;
        }
        let tracking = self.tracking();
        let applied = match self.applied {
            Some((ka, u)) if ka == k => Some(u),
            _ => None,
        };
        if tracking && applied.is_none() {
            // Wait for Truth k (sent with the measurement): it carries the input applied at k−1.
            return None;
        }
        if self.last_tick.is_some_and(|last| k > last + 1) {
            self.counters.gaps += 1;
        }
        let e = DVector::from_iterator(3 + m.len(), r.iter().copied().chain(m.iter().copied()));
        if let (true, Some(u)) = (tracking, applied) {
            self.controller
                .initialize_bumpless(&DVector::from_row_slice(&u), &e);
        }
        let out = self.controller.step(&e);
        self.last_tick = Some(k);
        let mut u = [0.0; N_INPUTS];
        let mut demand = [0.0; N_INPUTS];
        for i in 0..N_INPUTS {
            u[i] = out.u_rad.get(i).copied().unwrap_or(0.0);
            demand[i] = out.unsaturated_rad.get(i).copied().unwrap_or(0.0);
        }
        if self.active_at == Some((k, self.id)) {
            if let (true, Some(u_last)) = (tracking, applied) {
                self.takeover = Some(Takeover {
                    offset_rad: std::array::from_fn(|i| u_last[i] - u[i]),
                    t0_s: t_s,
                });
            }
            self.was_active = true;
        }
        self.apply_takeover(t_s, &mut u, &mut demand);
        self.counters.commands += 1;
        let mut c = Command::new(SampleHeader::new(k, t_s, self.run_token), self.id, u);
        c.demand_rad = demand;
        c.internal_state_norm = self.controller.state_norm();
        Some(c)
    }

    /// Adds the decaying takeover offset at sim time `t_s` (and forgets it once negligible).
    fn apply_takeover(&mut self, t_s: f64, u: &mut [f64; N_INPUTS], demand: &mut [f64; N_INPUTS]) {
        let Some(t) = &self.takeover else {
            return;
        };
        let weight = (-(t_s - t.t0_s).max(0.0) / TAKEOVER_DECAY_S).exp();
        if weight < 1e-9 {
            self.takeover = None;
            return;
        }
        let limit = self.controller.limit_rad();
        for i in 0..N_INPUTS {
            demand[i] += t.offset_rad[i] * weight;
            u[i] = (u[i] + t.offset_rad[i] * weight).clamp(-limit, limit);
        }
    }
}
