//! The supervisor's recording side of a run: it subscribes to every sample, hands them to the
//! [`Assembler`], and remembers each controller's newest command (the swap logic checks the
//! shadow controller's commands with it).

use super::RigOutput;
use super::assembler::Assembler;
use crate::summary::tally::{TickStats, TimingStats};
use iceoryx2::port::subscriber::Subscriber;
use record::TickRecord;
use std::collections::HashMap;
use wire::ports::{Transport, receive_next};
use wire::{Command, Estimate, Measurement, Truth, WireError};

/// The recording subscribers and what they collected.
pub(crate) struct Intake {
    pub(crate) measurements: Subscriber<Transport, Measurement, ()>,
    pub(crate) truths: Subscriber<Transport, Truth, ()>,
    pub(crate) estimates: Subscriber<Transport, Estimate, ()>,
    pub(crate) commands: Subscriber<Transport, Command, ()>,
    pub(crate) assembler: Assembler,
    /// The tracking metrics of the records so far (constant memory: records are handed out,
    /// never kept).
    pub(crate) stats: TickStats,
    /// Latency, jitter and hop histograms.
    pub(crate) timing: TimingStats,
    /// (flip tick, largest |Δ applied input| across it, rad) wherever the applying controller
    /// changed from one record to the next: one entry per swap.
    pub(crate) flips: Vec<(u64, f64)>,
    /// The newest Truth taken in (guidance reads the vehicle's pose from it).
    pub(crate) latest_truth: Option<Truth>,
    /// Newest command per controller id (run token checked).
    pub(crate) last_command: HashMap<u32, Command>,
    pub(crate) run_token: u64,
    /// The safety net's envelope monitor, fed with every record (`None`: no safety net).
    pub(crate) safety: Option<crate::policy::safety::SafetyMonitor>,
    /// The breach it reported, until the tick loop carries it out.
    pub(crate) breach: Option<crate::policy::safety::Breach>,
}

impl Intake {
    fn drain_others(&mut self) -> Result<(), WireError> {
        while let Some(m) = receive_next(&self.measurements)? {
            self.assembler.on_measurement(&m);
        }
        while let Some(e) = receive_next(&self.estimates)? {
            self.assembler.on_estimate(&e);
        }
        while let Some(c) = receive_next(&self.commands)? {
            if c.header.run_token == self.run_token {
                let newer = self
                    .last_command
                    .get(&c.controller_id)
                    .is_none_or(|old| old.header.tick <= c.header.tick);
                if newer {
                    self.last_command.insert(c.controller_id, c);
                }
                if let Some(b) = self
                    .safety
                    .as_mut()
                    .and_then(|m| m.check_command(c.controller_id, c.header.tick, &c.u_rad))
                {
                    self.breach.get_or_insert(b);
                }
            }
            self.assembler.on_command(&c);
        }
        Ok(())
    }

    /// Takes in everything queued. Truth k+1 finishes record k, so the other samples are taken
    /// in again after each truth: anything of tick k was sent before it.
    pub(crate) fn drain(&mut self, out: &mut dyn FnMut(RigOutput<'_>)) -> Result<(), WireError> {
        self.drain_others()?;
        while let Some(t) = receive_next(&self.truths)? {
            self.drain_others()?;
            if self
                .latest_truth
                .is_none_or(|old| old.header.tick <= t.header.tick)
            {
                self.latest_truth = Some(t);
            }
            self.assembler.on_truth(&t);
        }
        let ready = self.assembler.take_ready();
        self.emit(ready, out);
        Ok(())
    }

    pub(crate) fn emit(&mut self, ready: Vec<TickRecord>, out: &mut dyn FnMut(RigOutput<'_>)) {
        for h in self.assembler.hops.drain(..) {
            self.timing.push_hops(&h);
        }
        for r in ready {
            out(RigOutput::Record(&r));
            if let Some(prev) = self.stats.last()
                && prev.tick + 1 == r.tick
                && prev.controller_id != r.controller_id
            {
                let pair = [prev.clone(), r.clone()];
                if let Some(jump) = super::swap::jump_at(&pair, r.tick) {
                    self.flips.push((r.tick, jump));
                }
            }
            if let Some(b) = self.safety.as_mut().and_then(|m| m.check(&r)) {
                self.breach.get_or_insert(b);
            }
            self.timing.push(&r);
            self.stats.push(&r);
        }
    }

    /// The tick of the newest Truth taken in.
    pub(crate) fn last_truth_tick(&self) -> Option<u64> {
        self.latest_truth.map(|t| t.header.tick)
    }

    /// Whether controller `id` has sent a command for tick `k`.
    pub(crate) fn has_command(&self, id: u32, k: u64) -> bool {
        self.last_command
            .get(&id)
            .is_some_and(|c| c.header.tick >= k)
    }
}
