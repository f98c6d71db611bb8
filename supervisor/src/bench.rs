//! `helirig bench`: the performance budget of docs/design.md measured in one sitting on this
//! machine — design times, the in-process loop, the lockstep rig and its ratio to the
//! in-process loop, and a real-time run's loop latency, tick jitter and deadline misses.
//! Numbers are reported, never judged: a benchmark is not a test.

use crate::inproc;
use crate::launch::{self, LaunchError, RunRequest};
use crate::setup::Setup;
use crate::summary::{HopLatency, Percentiles};
use controller::Kind;
use serde::Serialize;
use std::time::Instant;

/// How long each part runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BenchPlan {
    /// Repetitions of each design (the median is reported).
    pub design_repeats: usize,
    /// Simulated seconds of the in-process and the lockstep loop.
    pub lockstep_s: f64,
    /// Simulated (= wall) seconds of the real-time run.
    pub real_time_s: f64,
}

impl Default for BenchPlan {
    fn default() -> Self {
        Self {
            design_repeats: 5,
            lockstep_s: 60.0,
            real_time_s: 10.0,
        }
    }
}

/// One design's time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignTime {
    /// `model+zoh+kalman` (load, discretize, Kalman filter) or a controller kind.
    pub design: String,
    /// Median wall time of one design, ms.
    pub median_ms: f64,
    /// Fastest, ms.
    pub min_ms: f64,
}

/// What `helirig bench` measured.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchReport {
    /// Logical CPUs of this machine.
    pub cpus: usize,
    /// The controller of the loop runs.
    pub controller: Kind,
    /// The design times.
    pub designs: Vec<DesignTime>,
    /// The same loop stepped in one process, no IPC, ticks/s.
    pub in_process_ticks_per_s: f64,
    /// The four-process rig in lockstep, ticks/s.
    pub lockstep_ticks_per_s: f64,
    /// `lockstep_ticks_per_s / in_process_ticks_per_s`.
    pub lockstep_ratio: f64,
    /// Real time: tick sent → command applied, µs.
    pub loop_latency_us: Percentiles,
    /// Real time: the loop latency split at its hops (the single IPC hops are tick → plant and
    /// command → plant), µs.
    pub hop_latency_us: HopLatency,
    /// Real time: tick send time − deadline, µs.
    pub tick_jitter_us: Percentiles,
    /// Real time: deadline misses.
    pub deadline_misses: u64,
    /// Real time: ticks flown.
    pub real_time_ticks: u64,
}

fn time_ms(f: &mut dyn FnMut() -> Result<(), LaunchError>) -> Result<f64, LaunchError> {
    let t = Instant::now();
    f()?;
    Ok(t.elapsed().as_secs_f64() * 1e3)
}

fn design_time(
    name: &str,
    repeats: usize,
    f: &mut dyn FnMut() -> Result<(), LaunchError>,
) -> Result<DesignTime, LaunchError> {
    let mut ms: Vec<f64> = (0..repeats.max(1))
        .map(|_| time_ms(f))
        .collect::<Result<_, _>>()?;
    ms.sort_by(f64::total_cmp);
    Ok(DesignTime {
        design: name.to_owned(),
        median_ms: ms[ms.len() / 2],
        min_ms: ms[0],
    })
}

/// Runs the benchmark for `base`'s scenario and controller (the loop runs unattended,
/// [`RunRequest::unattended`]).
///
/// # Errors
/// [`LaunchError`] if a design or a run fails.
pub fn bench(base: &RunRequest, plan: BenchPlan) -> Result<BenchReport, LaunchError> {
    let kind = base.config.controller.kind;
    let setup = Setup::new(&base.config)?;
    let mut designs = vec![design_time(
        "model+zoh+kalman",
        plan.design_repeats,
        &mut || {
            Setup::new(&base.config)
                .map(drop)
                .map_err(LaunchError::from)
        },
    )?];
    for k in Kind::ALL {
        designs.push(design_time(k.name(), plan.design_repeats, &mut || {
            setup.design(k).map(drop).map_err(LaunchError::from)
        })?);
    }

    let ticks = (plan.lockstep_s / base.config.ts_s).round() as u64;
    let t = Instant::now();
    let records = inproc::fly(&setup, kind, ticks)?;
    let in_process_ticks_per_s = records.len() as f64 / t.elapsed().as_secs_f64();

    let mut req = RunRequest::unattended(base.config.clone(), base.exe.clone());
    req.config.duration_s = plan.lockstep_s;
    let lockstep = launch::run(&req)?.summary;

    req.config.duration_s = plan.real_time_s;
    req.lockstep = false;
    let real_time = launch::run(&req)?.summary;

    Ok(BenchReport {
        cpus: std::thread::available_parallelism().map_or(1, usize::from),
        controller: kind,
        designs,
        in_process_ticks_per_s,
        lockstep_ticks_per_s: lockstep.ticks_per_s,
        lockstep_ratio: lockstep.ticks_per_s / in_process_ticks_per_s,
        loop_latency_us: real_time.loop_latency_us,
        hop_latency_us: real_time.hop_latency_us,
        tick_jitter_us: real_time.tick_jitter_us,
        deadline_misses: real_time.deadline_misses,
        real_time_ticks: real_time.ticks,
    })
}

/// The report as text.
pub fn text(r: &BenchReport) -> String {
    let mut out = format!(
        "helirig bench: {} CPUs, controller {}\n\ndesign              median ms   min ms\n",
        r.cpus,
        r.controller.name()
    );
    for d in &r.designs {
        out.push_str(&format!(
            "{:<17} {:>10.3} {:>8.3}\n",
            d.design, d.median_ms, d.min_ms
        ));
    }
    out.push_str(&format!(
        "\nin-process loop        {:>10.0} ticks/s\n\
         lockstep, 4 processes  {:>10.0} ticks/s   ({:.4} of in-process)\n\
         real time, {} ticks:   loop latency p50 {:.1}  p99 {:.1}  max {:.1} us\n\
         {:>23}one hop, tick → plant     p50 {:.1}  p99 {:.1} us\n\
         {:>23}one hop, command → plant  p50 {:.1}  p99 {:.1} us\n\
         {:>23}plant → command           p50 {:.1}  p99 {:.1} us (the controller's hop and compute)\n\
         {:>23}tick jitter  p50 {:.1}  p99 {:.1}  max {:.1} us   deadline misses {}",
        r.in_process_ticks_per_s,
        r.lockstep_ticks_per_s,
        r.lockstep_ratio,
        r.real_time_ticks,
        r.loop_latency_us.p50,
        r.loop_latency_us.p99,
        r.loop_latency_us.max,
        "",
        r.hop_latency_us.tick_to_plant.p50,
        r.hop_latency_us.tick_to_plant.p99,
        "",
        r.hop_latency_us.command_to_plant.p50,
        r.hop_latency_us.command_to_plant.p99,
        "",
        r.hop_latency_us.plant_to_command.p50,
        r.hop_latency_us.plant_to_command.p99,
        "",
        r.tick_jitter_us.p50,
        r.tick_jitter_us.p99,
        r.tick_jitter_us.max,
        r.deadline_misses,
    ));
    out
}
