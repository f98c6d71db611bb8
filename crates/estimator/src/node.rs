//! The estimator node's logic without IPC: on Measurement k, predict with the active
//! controller's Command k−1 and correct with y\[k\] (or, for a dropped measurement, only
//! predict); publish Estimate k.

use crate::kalman::KalmanFilter;
use nalgebra::DVector;
use std::collections::VecDeque;
use wire::{Command, Estimate, Measurement, N_INPUTS, SampleHeader, Tick};

/// Ticks of (active controller, command) history kept to pair Measurement k with Command k−1.
const HISTORY: usize = 16;

/// What the estimator counted.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct EstimatorCounters {
    /// Ticks and measurements refused: wrong run token or non-finite.
    pub rejected: u64,
    /// Bad commands skipped for pairing. Not in `rejected`: commands are the plant's to judge,
    /// and it counts each one, so a run's `rejected_samples` counts a bad command once.
    pub ignored_commands: u64,
    /// Measurements for a tick already estimated.
    pub stale: u64,
    /// Measurements that skipped ticks.
    pub gaps: u64,
    /// Estimates made without the active controller's command of the previous tick (the last
    /// known command was used instead).
    pub missing_command: u64,
    /// Estimates predicted without a measurement update (a sensor dropout).
    pub predicted_only: u64,
}

/// The estimator node.
#[derive(Debug, Clone)]
pub struct EstimatorNode {
    filter: KalmanFilter,
    run_token: u64,
    active: VecDeque<(u64, u32)>,
    commands: VecDeque<Command>,
    last_u_rad: [f64; N_INPUTS],
    next_tick: u64,
    counters: EstimatorCounters,
}

impl EstimatorNode {
    /// An estimator for the run with `run_token`.
    pub fn new(filter: KalmanFilter, run_token: u64) -> Self {
        Self {
            filter,
            run_token,
            active: VecDeque::with_capacity(HISTORY),
            commands: VecDeque::with_capacity(HISTORY),
            last_u_rad: [0.0; N_INPUTS],
            next_tick: 0,
            counters: EstimatorCounters::default(),
        }
    }

    /// Counters so far.
    pub fn counters(&self) -> EstimatorCounters {
        self.counters
    }

    /// The run token this node accepts.
    pub fn run_token(&self) -> u64 {
        self.run_token
    }

    fn accept(&mut self, token: u64, finite: bool) -> bool {
        let ok = token == self.run_token && finite;
        if !ok {
            self.counters.rejected += 1;
        }
        ok
    }

    /// Tick k: remembers which controller is active at k.
    pub fn on_tick(&mut self, tick: &Tick) {
        if self.accept(tick.header.run_token, tick.is_finite()) {
            push_bounded(
                &mut self.active,
                (tick.header.tick, tick.active_controller_id),
            );
        }
    }

    /// A command (from any controller): kept for pairing.
    pub fn on_command(&mut self, command: &Command) {
        if command.header.run_token == self.run_token && command.is_finite() {
            push_bounded(&mut self.commands, *command);
        } else {
            self.counters.ignored_commands += 1;
        }
    }

    /// Measurement k: the filter update, with the active controller's command of tick k−1.
    pub fn on_measurement(&mut self, m: &Measurement) -> Option<Estimate> {
        if !self.accept(m.header.run_token, m.is_finite()) {
            return None;
        }
        let k = m.header.tick;
        if k < self.next_tick {
            self.counters.stale += 1;
            return None;
        }
        if k > self.next_tick {
            self.counters.gaps += 1;
        }
        if k > 0 {
            match self.command_for(k - 1) {
                Some(u) => self.last_u_rad = u,
                None => self.counters.missing_command += 1,
            }
        }
        let u_prev = DVector::from_row_slice(&self.last_u_rad);
        // A dropout on any channel: the steady-state filter corrects with all three outputs or
        // none, so the whole update is skipped (docs/atmosphere.md, "Sensors").
        let predicted = m.any_dropped();
        let out = if predicted {
            self.counters.predicted_only += 1;
            self.filter.predict(&u_prev)
        } else {
            self.filter
                .step(&DVector::from_row_slice(&m.y_body_ftps), &u_prev)
        };
        self.next_tick = k + 1;
        let header = SampleHeader::new(k, m.header.sim_time_s, self.run_token);
        let mut e = Estimate::new(header, out.x_hat.as_slice(), out.p_diag.as_slice());
        for (dst, src) in e.innovation_ftps.iter_mut().zip(out.innovation.iter()) {
            *dst = *src;
        }
        e.nis = out.nis;
        if predicted {
            e.flags |= wire::ESTIMATE_FLAG_PREDICTED;
        }
        Some(e)
    }

    /// The command the active controller sent for `tick`, if seen.
    fn command_for(&self, tick: u64) -> Option<[f64; N_INPUTS]> {
        let (_, active) = self.active.iter().find(|(t, _)| *t == tick)?;
        self.commands
            .iter()
            .rev()
            .find(|c| c.header.tick == tick && c.controller_id == *active)
            .map(|c| c.u_rad)
    }
}

fn push_bounded<T>(q: &mut VecDeque<T>, v: T) {
    if q.len() == HISTORY {
        q.pop_front();
    }
    q.push_back(v);
}
