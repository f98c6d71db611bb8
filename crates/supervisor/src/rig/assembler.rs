//! Turning the samples the supervisor subscribes to into one [`TickRecord`] per tick, in tick
//! order. Record k needs Truth k+1, because that is where the plant reports what it applied at
//! tick k (and whether it held); samples off the critical path (an estimate the active
//! controller does not use) may arrive after it, so a record waits until it is complete, or
//! until it is `MAX_LAG` ticks behind the newest truth (then it is emitted as incomplete).

use crate::summary::tally::Hops;
use record::{N_STATES, TickRecord};
use std::collections::BTreeMap;
use wire::{Command, Estimate, Measurement, Tick, Truth};

/// Ticks a record may wait for a missing part before it is emitted incomplete.
pub(crate) const MAX_LAG: u64 = 8;

#[derive(Debug, Clone, Default)]
struct Partial {
    next: Option<Truth>,
    tick: Option<Tick>,
    target_world_ft: [f64; 3],
    jitter_us: f64,
    measured: Option<[f64; 3]>,
    dropped_mask: u32,
    truth: Option<Truth>,
    estimate: Option<[f64; N_STATES]>,
    innovation: ([f64; 3], f64),
    command: Option<Command>,
}

impl Partial {
    fn is_complete(&self) -> bool {
        self.tick.is_some()
            && self.measured.is_some()
            && self.truth.is_some()
            && self.estimate.is_some()
            && self.command.is_some()
            && self.next.is_some()
    }
}

/// Collects samples by tick and emits finished records in tick order.
#[derive(Debug, Default)]
pub(crate) struct Assembler {
    partial: BTreeMap<u64, Partial>,
    newest_truth: u64,
    newest_estimate: Option<u64>,
    /// Records finished with a part missing (a node was down for that tick).
    pub incomplete: u64,
    /// Per applied tick, the loop latency split at its hops, µs: tick sent → the plant's
    /// Truth sent, → the active command sent, → the command applied (see [`Hops`]).
    pub hops: Vec<Hops>,
}

fn copy_state(src: &[f64]) -> [f64; N_STATES] {
    let mut a = [0.0; N_STATES];
    for (d, s) in a.iter_mut().zip(src) {
        *d = *s;
    }
    a
}

impl Assembler {
    /// The tick the supervisor sent, with the target position and send jitter of that tick.
    pub fn on_tick(&mut self, tick: &Tick, target_world_ft: [f64; 3], jitter_us: f64) {
        let p = self.partial.entry(tick.header.tick).or_default();
        p.tick = Some(*tick);
        p.target_world_ft = target_world_ft;
        p.jitter_us = jitter_us;
    }

    /// A measurement.
    pub fn on_measurement(&mut self, m: &Measurement) {
        let p = self.partial.entry(m.header.tick).or_default();
        p.measured = Some(m.y_body_ftps);
        p.dropped_mask = m.dropped_mask;
    }

    /// An estimate.
    pub(crate) fn on_estimate(&mut self, e: &Estimate) {
        let p = self.partial.entry(e.header.tick).or_default();
        p.estimate = Some(copy_state(e.x_hat()));
        p.innovation = (e.innovation_ftps, e.nis);
        self.newest_estimate = Some(
            self.newest_estimate
                .map_or(e.header.tick, |t| t.max(e.header.tick)),
        );
    }

    /// The newest tick with an estimate.
    pub(crate) fn newest_estimate(&self) -> Option<u64> {
        self.newest_estimate
    }

    /// A command: kept only if it is from the controller active at its tick.
    pub fn on_command(&mut self, c: &Command) {
        let p = self.partial.entry(c.header.tick).or_default();
        if p.tick
            .is_some_and(|t| t.active_controller_id == c.controller_id)
        {
            p.command = Some(*c);
        }
    }

    /// A truth sample (Truth k is also what the plant applied at k−1).
    pub fn on_truth(&mut self, truth: &Truth) {
        let k = truth.header.tick;
        self.partial.entry(k).or_default().truth = Some(*truth);
        if let Some(prev) = k.checked_sub(1) {
            self.partial.entry(prev).or_default().next = Some(*truth);
        }
        self.newest_truth = self.newest_truth.max(k);
    }

    /// The records now ready, in tick order.
    pub(crate) fn take_ready(&mut self) -> Vec<TickRecord> {
        let mut out = Vec::new();
        while let Some(entry) = self.partial.first_entry() {
            let k = *entry.key();
            let p = entry.get();
            let lagging = self.newest_truth >= k + MAX_LAG;
            if !(p.is_complete() || (lagging && p.next.is_some())) {
                if lagging {
                    // Never finished (no truth after it): drop it; counted if the tick was sent.
                    let p = entry.remove();
                    self.incomplete += u64::from(p.tick.is_some());
                    continue;
                }
                break;
            }
            let p = entry.remove();
            if let Some(next) = p.next {
                out.push(self.finish(k, p.clone(), &next));
            }
        }
        out
    }

    /// Everything left at the end of a run, in tick order (incomplete ones counted).
    pub fn flush(&mut self) -> Vec<TickRecord> {
        self.newest_truth = u64::MAX - MAX_LAG;
        self.take_ready()
    }

    fn finish(&mut self, k: u64, p: Partial, next: &Truth) -> TickRecord {
        if !p.is_complete() {
            self.incomplete += 1;
        }
        let tick = p
            .tick
            .unwrap_or_else(|| Tick::new(wire::SampleHeader::default(), 0));
        let truth = p
            .truth
            .unwrap_or_else(|| Truth::new(wire::SampleHeader::default(), &[]));
        let command = p.command;
        let applied = next.applied_from_tick == k && next.held == 0;
        let latency_us = if applied
            && next.applied_mono_ns >= tick.header.sent_mono_ns
            && tick.header.sent_mono_ns > 0
        {
            (next.applied_mono_ns - tick.header.sent_mono_ns) as f64 / 1e3
        } else {
            0.0
        };
        if let (true, Some(c)) = (applied, command) {
            let stamps = [
                tick.header.sent_mono_ns,
                truth.header.sent_mono_ns,
                c.header.sent_mono_ns,
                next.applied_mono_ns,
            ];
            if stamps[0] > 0 && stamps.windows(2).all(|w| w[0] <= w[1]) {
                let us = |i: usize| (stamps[i + 1] - stamps[i]) as f64 / 1e3;
                self.hops.push(Hops {
                    tick_to_plant_us: us(0),
                    plant_to_command_us: us(1),
                    command_to_plant_us: us(2),
                });
            }
        }
        TickRecord {
            tick: k,
            sim_time_s: tick.header.sim_time_s,
            reference_ftps: tick.reference_body_ftps,
            measured_ftps: p.measured.unwrap_or_default(),
            true_state: copy_state(truth.x()),
            estimate: p.estimate.unwrap_or([0.0; N_STATES]),
            command_rad: command.map_or([0.0; 4], |c| c.u_rad),
            demand_rad: command.map_or([0.0; 4], |c| c.demand_rad),
            applied_rad: next.applied_u_rad,
            held: next.held != 0,
            saturated_mask: next.saturated_mask,
            controller_id: tick.active_controller_id,
            position_world_ft: truth.position_world_ft,
            attitude_rad: truth.attitude_rad,
            target_world_ft: p.target_world_ft,
            loop_latency_us: latency_us,
            tick_jitter_us: p.jitter_us,
            servo_demand_rad: next.servo_demand_rad,
            rate_limited_mask: next.rate_limited_mask,
            dropped_mask: p.dropped_mask,
            innovation_ftps: p.innovation.0,
            nis: p.innovation.1,
            gust_body_ftps: tick.gust_body_ftps,
            wind_ned_ftps: tick.wind_ned_ftps,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wire::SampleHeader;

    fn header(k: u64, sent_ns: u64) -> SampleHeader {
        let mut h = SampleHeader::new(k, k as f64 * 0.01, 7);
        h.sent_mono_ns = sent_ns;
        h
    }

    #[test]
    fn the_hops_add_up_to_the_loop_latency() {
        let mut a = Assembler::default();
        a.on_tick(&Tick::new(header(0, 1_000_000), 1), [0.0; 3], 0.0);
        a.on_measurement(&Measurement::new(header(0, 1_040_000), [0.0; 3]));
        a.on_truth(&Truth::new(header(0, 1_040_000), &[0.0; N_STATES]));
        a.on_estimate(&Estimate::new(header(0, 1_090_000), &[0.0; N_STATES], &[]));
        a.on_command(&Command::new(header(0, 1_150_000), 1, [0.0; 4]));
        let mut next = Truth::new(header(1, 1_300_000), &[0.0; N_STATES]);
        next.applied_from_tick = 0;
        next.applied_mono_ns = 1_210_000;
        a.on_truth(&next);
        let records = a.take_ready();
        assert_eq!(records.len(), 1);
        assert_eq!(records[0].loop_latency_us, 210.0);
        assert_eq!(
            a.hops,
            [Hops {
                tick_to_plant_us: 40.0,
                plant_to_command_us: 110.0,
                command_to_plant_us: 60.0,
            }]
        );
    }

    #[test]
    fn a_held_tick_has_no_hops_and_no_latency() {
        let mut a = Assembler::default();
        a.on_tick(&Tick::new(header(0, 1_000_000), 1), [0.0; 3], 0.0);
        a.on_truth(&Truth::new(header(0, 1_040_000), &[0.0; N_STATES]));
        let mut next = Truth::new(header(1, 1_300_000), &[0.0; N_STATES]);
        next.applied_from_tick = 0;
        next.held = 1;
        next.applied_mono_ns = 1_290_000;
        a.on_truth(&next);
        let records = a.flush();
        assert_eq!(records.len(), 1);
        assert!(records[0].held);
        assert_eq!(records[0].loop_latency_us, 0.0);
        assert!(a.hops.is_empty());
    }
}
