//! The tick loop of a flight and its stop order: per tick, wait for the deadline (real time) or
//! for the previous tick to complete (lockstep), notice deaths, inject faults, restart nodes,
//! drive a swap, draw the noise and send the tick; then wait out the last tick's deadline, send
//! the stop order and take in the Truth that finishes the last record.

use super::flight::{Flight, Out, WaitLimits};
use super::{EXIT_GRACE, RigError, clock, faults};
use iceoryx2::node::Node;
use iceoryx2::port::publisher::Publisher;
use scenario::guidance::VehiclePose;
use std::time::{Duration, Instant};
use wire::ports::{self, Transport, notify, send};
use wire::{SampleHeader, TICK_FLAG_LOCKSTEP, TICK_FLAG_STOP, Tick, Topic};

/// How the tick loop ended.
pub(crate) struct Flown {
    /// Ctrl-C, SIGTERM or the `q` key.
    pub(crate) interrupted: bool,
    /// Wall time from tick 0 to the end of the loop, s.
    pub(crate) wall_time_s: f64,
    /// One past the last tick sent (the stop order's tick).
    pub(crate) end_tick: u64,
    /// The σ of the air flown, per axis (u, v, w, p); `None` in calm air.
    pub(crate) air_sigma: Option<[f64; 4]>,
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
        let mut disturbances = self.setup.disturbances()?;
        let guidance = cfg.guidance_law();
        let n_ticks = cfg.ticks();
        let clock = clock::Clock::start(cfg.ts_s, Duration::from_millis(20));
        let flags = if opts.lockstep { TICK_FLAG_LOCKSTEP } else { 0 };
        let mut interrupted = false;
        let mut progress = crate::summary::progress::Progress::new(opts.progress, n_ticks);
        let t_start = Instant::now();
        let mut last_sent: Option<u64> = None;
        for k in 0..n_ticks {
            if ports::termination_requested(node) || self.stop_key {
                interrupted = true;
                break;
            }
            let t = k as f64 * cfg.ts_s;
            let td = disturbances.draw();
            let jitter_us = self.await_deadline(&clock, k, out)?;
            if !self.between_ticks(k, out)? {
                break;
            }
            // Guidance after the wait: in real time Truth k−1 has been taken in by now, in
            // lockstep the previous tick's wait took it in.
            let target = cfg.reference.target_at(t);
            let pose = self
                .intake
                .latest_truth
                .as_ref()
                .map(VehiclePose::from_truth);
            let reference = guidance.body_reference(k, &target, pose.as_ref());
            let tick = self.tick(k, reference, &td, flags);
            send(ticks, tick)?;
            // Only the plant acts on a tick; the estimator and the controllers are woken by the
            // plant's notification after it (the tick is in their queues by then). Two syscalls
            // fewer per tick: 60 s lockstep LQGI went from 12–15k to 19–22k ticks/s here.
            notify(&self.wakes.plant, Topic::Tick)?;
            self.inject_nan(k)?;
            last_sent = Some(k);
            self.intake
                .assembler
                .on_tick(&tick, target.position_world_ft, jitter_us);
            if opts.lockstep {
                self.wait_lockstep(k, tick.drops_measurement(), out)?;
                self.judge_shadow(k);
            } else {
                // Take in what arrived; the clock sleeps (precisely) until the next deadline. An
                // event wait is not used here: its timeout has the kernel's tick granularity.
                self.intake.drain(out)?;
            }
            progress.update(k, self.intake.stats.last(), self.intake.stats.held());
        }
        let wall_time_s = t_start.elapsed().as_secs_f64();
        progress.finish();
        let end_tick = last_sent.map_or(0, |t| t + 1);
        if !opts.lockstep && !interrupted && last_sent.is_some() {
            // The last tick's command has until the next deadline, like every other tick's: a stop
            // order sent earlier would make the plant hold it (a false deadline miss).
            clock.wait_for(end_tick);
            self.intake.drain(out)?;
        }
        Ok(Flown {
            interrupted,
            wall_time_s,
            end_tick,
            air_sigma: disturbances.realized_sigma(),
        })
    }

    /// Real time: sleeps until tick `k`'s deadline, takes in what arrived and judges the
    /// shadow's command of the previous tick; returns how late the wake-up was, µs. Lockstep:
    /// nothing to wait for (the previous tick's wait took everything in), 0.
    fn await_deadline(
        &mut self,
        clock: &clock::Clock,
        k: u64,
        out: Out<'_>,
    ) -> Result<f64, RigError> {
        if self.opts.lockstep {
            return Ok(0.0);
        }
        let late = clock.wait_for(k);
        self.intake.drain(out)?;
        if let Some(prev) = k.checked_sub(1) {
            self.judge_shadow(prev);
        }
        Ok(late)
    }

    /// What happens between two ticks: deaths noticed (within one tick: waitpid without
    /// blocking), faults, restarts, the swap's next step, retired controllers reaped. False
    /// when a death ended the run.
    fn between_ticks(&mut self, k: u64, out: Out<'_>) -> Result<bool, RigError> {
        self.handle_deaths(k, out);
        if self.fatal.is_none() {
            self.kill_faults(k, out);
        }
        if self.fatal.is_some() {
            return Ok(false);
        }
        self.start_restarts(k, out)?;
        self.swap_step(k, out)?;
        self.safety_step(k, out)?;
        self.nodes.reap_retired();
        Ok(true)
    }

    /// Tick `k` with its body-frame reference, this tick's disturbances (noise, air, sensor
    /// draws) and fault flags, stamped now.
    fn tick(
        &self,
        k: u64,
        reference: [f64; 3],
        td: &scenario::disturbance::TickDisturbance,
        flags: u32,
    ) -> Tick {
        let cfg = &self.setup.config;
        let header = SampleHeader::new(k, k as f64 * cfg.ts_s, self.opts.run_token);
        let mut tick = Tick::new(header, self.nodes.active.id);
        tick.shadow_controller_id = self.shadow_id();
        tick.fallback_controller_id = self.fallback_id();
        tick.reference_body_ftps = reference;
        tick.measurement_noise_ftps = td.noise.v_ftps;
        let n_w = td.noise.w.len().min(wire::MAX_STATES);
        tick.process_noise[..n_w].copy_from_slice(&td.noise.w[..n_w]);
        tick.gust_body_ftps = td.air.gust_body_ftps;
        tick.wind_ned_ftps = td.air.wind_ned_ftps;
        tick.gust_roll_radps = td.gust_roll_radps;
        tick.sensor_drift_draws = td.sensors.drift_draws;
        tick.sensor_dropout_mask = td.sensors.dropout_mask;
        tick.process_noise_len = n_w as u32;
        tick.flags = flags | faults::tick_flags(&cfg.faults, k, cfg.ts_s);
        tick.header.stamp();
        tick
    }

    /// Sends the stop order for `end_tick` and waits (up to [`EXIT_GRACE`]) for the plant's
    /// answer, the Truth that finishes the last record.
    pub(crate) fn stop_nodes(
        &mut self,
        ticks: &Publisher<Transport, Tick, ()>,
        end_tick: u64,
        out: Out<'_>,
    ) -> Result<(), RigError> {
        let lockstep = self.opts.lockstep;
        let mut stop = Tick::new(SampleHeader::new(end_tick, 0.0, self.opts.run_token), 1);
        stop.flags = TICK_FLAG_STOP | if lockstep { TICK_FLAG_LOCKSTEP } else { 0 };
        send(ticks, stop)?;
        self.wakes.all(Topic::Tick)?;
        if self.nodes.plant.is_none() {
            return Ok(());
        }
        let limits = WaitLimits {
            timeout: EXIT_GRACE,
            end_on_signal: false,
        };
        let last_truth_in = |intake: &super::intake::Intake, _: &_, _: &_| {
            intake.last_truth_tick().is_some_and(|t| t >= end_tick)
        };
        self.wait_for(limits, out, last_truth_in, |f| f.nodes.plant.is_none())?;
        Ok(())
    }
}
