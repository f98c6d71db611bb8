//! The tick loop of a flight: per tick, wait for the deadline (real time) or for the previous
//! tick to complete (lockstep), notice deaths, inject faults, restart nodes, drive a swap, draw
//! the noise and send the tick; then wait out the last tick's deadline.

use super::flight::{Flight, Out};
use super::{RigError, clock, faults};
use crate::guidance::VehiclePose;
use iceoryx2::node::Node;
use iceoryx2::port::publisher::Publisher;
use std::time::{Duration, Instant};
use wire::ports::{self, Transport, notify, send};
use wire::{SampleHeader, TICK_FLAG_LOCKSTEP, Tick, Topic};

/// How the tick loop ended.
pub(crate) struct Flown {
    /// Ctrl-C, SIGTERM or the `q` key.
    pub(crate) interrupted: bool,
    /// Wall time from tick 0 to the end of the loop, s.
    pub(crate) wall_time_s: f64,
    /// One past the last tick sent (the stop order's tick).
    pub(crate) end_tick: u64,
}

impl Flight<'_> {
    /// Flies every tick of the run (or until an interrupt or a fatal death).
    pub(crate) fn fly_ticks(
        &mut self,
        node: &Node<Transport>,
        ticks: &Publisher<Transport, Tick, ()>,
        out: Out<'_>,
    ) -> Result<Flown, RigError> {
        let (cfg, opts) = (&self.setup.config, self.opts);
        let mut noise = self.setup.noise_source();
        let guidance = cfg.guidance_law();
        let n_ticks = cfg.ticks();
        let clock = clock::Clock::start(cfg.ts_s, Duration::from_millis(20));
        let flags = if opts.lockstep { TICK_FLAG_LOCKSTEP } else { 0 };
        let mut interrupted = false;
        let mut progress = crate::progress::Progress::new(opts.progress, n_ticks);
        let t_start = Instant::now();
        let mut last_sent: Option<u64> = None;
        for k in 0..n_ticks {
            if ports::termination_requested(node) || self.stop_key {
                interrupted = true;
                break;
            }
            let t = k as f64 * cfg.ts_s;
            let tn = noise.draw();
            let jitter_us = if opts.lockstep {
                0.0
            } else {
                let late = clock.wait_for(k);
                self.recorder.drain(out)?;
                if let Some(prev) = k.checked_sub(1) {
                    self.judge_shadow(prev);
                }
                late
            };
            // A node that died is noticed here, within one tick (waitpid without blocking).
            self.handle_deaths(k, out);
            if self.fatal.is_none() {
                self.kill_faults(k, out);
            }
            if self.fatal.is_some() {
                break;
            }
            self.start_restarts(k, out)?;
            self.swap_step(k, out)?;
            self.crew.reap_retired();
            // Guidance after the wait: in real time Truth k−1 has been taken in by now, in
            // lockstep the previous tick's wait took it in.
            let target = cfg.reference.target_at(t);
            let pose = self
                .recorder
                .latest_truth
                .as_ref()
                .map(VehiclePose::from_truth);
            let reference = guidance.body_reference(k, &target, pose.as_ref());
            let mut tick = Tick::new(SampleHeader::new(k, t, opts.run_token), self.crew.active.id);
            tick.shadow_controller_id = self.shadow_id();
            tick.reference_body_ftps = reference;
            tick.measurement_noise_ftps = tn.v_ftps;
            let n_w = tn.w.len().min(wire::MAX_STATES);
            tick.process_noise[..n_w].copy_from_slice(&tn.w[..n_w]);
            tick.process_noise_len = n_w as u32;
            tick.flags = flags | faults::tick_flags(&cfg.faults, k, cfg.ts_s);
            tick.header.stamp();
            send(ticks, tick)?;
            // Only the plant acts on a tick; the estimator and the controllers are woken by the
            // plant's notification after it (the tick is in their queues by then). Two syscalls
            // fewer per tick: 60 s lockstep LQGI went from 12–15k to 19–22k ticks/s here.
            notify(&self.wakes.plant, Topic::Tick)?;
            self.inject_nan(k)?;
            last_sent = Some(k);
            self.recorder
                .assembler
                .on_tick(&tick, target.position_world_ft, jitter_us);
            if opts.lockstep {
                self.wait_lockstep(k, tick.drops_measurement(), out)?;
                self.judge_shadow(k);
            } else {
                // Take in what arrived; the clock sleeps (precisely) until the next deadline. An
                // event wait is not used here: its timeout has the kernel's tick granularity.
                self.recorder.drain(out)?;
            }
            progress.update(k, self.recorder.stats.last(), self.recorder.stats.held());
        }
        let wall_time_s = t_start.elapsed().as_secs_f64();
        progress.finish();
        let end_tick = last_sent.map_or(0, |t| t + 1);
        if !opts.lockstep && !interrupted && last_sent.is_some() {
            // The last tick's command has until the next deadline, like every other tick's: a stop
            // order sent earlier would make the plant hold it (a false deadline miss).
            clock.wait_for(end_tick);
            self.recorder.drain(out)?;
        }
        Ok(Flown {
            interrupted,
            wall_time_s,
            end_tick,
        })
    }
}
