//! `helirig bench`: the performance budget of docs/design.md measured in one sitting on this
//! machine — design times, the in-process loop, the lockstep rig and its ratio to the
//! in-process loop, and real-time runs' loop latency, tick jitter and deadline misses, with and
//! without real-time scheduling, optionally beside N busy processes (`--load N`).
//! Numbers are reported, never judged: a benchmark is not a test.
//!
//! Each rig figure stands beside its floor, measured in the same sitting, with the ratio: the
//! real-time loop latency beside the one-wake floor (`scheduling::floor`, cyclictest's method,
//! at the clock thread's policy and priority, right before each run), the lockstep rate beside
//! a ring of four processes passing a token through the same iceoryx2 path ([`ring`]). A
//! virtual machine's floor moves with its host; the ratios are what characterise the rig.

mod loopback;
pub mod ring;
mod text;

pub use text::text;

use controller::Kind;
use scenario::Setup;
use scheduling::{Granted, KernelInfo, SchedulingSummary, load::Load};
use serde::Serialize;
use std::time::{Duration, Instant};
use supervisor::inproc;
use supervisor::launch::{self, LaunchError, RunRequest};
use supervisor::summary::{HopLatency, Percentiles};

/// Why the bench stopped.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// A design or a run failed.
    #[error(transparent)]
    Launch(#[from] LaunchError),
    /// The bridge's floor (the raw Zenoh ping-pong) failed.
    #[error("the Zenoh floor: {0}")]
    LinkFloor(String),
    /// The lockstep floor's ring failed.
    #[error("the lockstep floor: {0}")]
    Ring(#[from] ring::RingError),
    /// The one-wake floor's thread failed.
    #[error("the one-wake floor: {0}")]
    Floor(std::io::Error),
}

/// Which real-time runs the bench flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Scheduling {
    /// One with real-time scheduling, then one without, in the same sitting.
    Both,
    /// Only with real-time scheduling (a soak).
    Rt,
    /// Only at normal priority.
    Other,
}

/// How long each part runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BenchPlan {
    /// Repetitions of each design (the median is reported).
    pub design_repeats: usize,
    /// Simulated seconds of the in-process and the lockstep loop.
    pub lockstep_s: f64,
    /// Simulated (= wall) seconds of each real-time run.
    pub real_time_s: f64,
    /// Busy processes beside the real-time runs.
    pub load: usize,
    /// Which real-time runs.
    pub scheduling: Scheduling,
    /// Also fly each real-time run with the controller behind `helirig bridge` over a
    /// loopback Zenoh link (the binary needs the `zenoh` feature).
    pub remote: bool,
    /// Also fly each real-time run with the safety net (its warm fallback and the monitor,
    /// `[safety]` defaults), right after the same run without it.
    pub safety: bool,
}

impl Default for BenchPlan {
    fn default() -> Self {
        Self {
            design_repeats: 5,
            lockstep_s: 60.0,
            real_time_s: 10.0,
            load: 0,
            scheduling: Scheduling::Both,
            remote: false,
            safety: false,
        }
    }
}

/// One real-time run of the bench.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RealTimePart {
    /// Whether real-time scheduling was asked (`false`: as with `--no-rt`).
    pub rt_requested: bool,
    /// Whether every loop process got SCHED_FIFO.
    pub rt_granted: bool,
    /// Ticks flown.
    pub ticks: u64,
    /// Tick sent → command applied, µs.
    pub loop_latency_us: Percentiles,
    /// The loop latency split at its hops (the single IPC hops are tick → plant and
    /// command → plant), µs.
    pub hop_latency_us: HopLatency,
    /// Tick send time − deadline, µs.
    pub tick_jitter_us: Percentiles,
    /// Deadline misses.
    pub deadline_misses: u64,
    /// What each process got, the clock thread's faults and switches, the steal time.
    pub scheduling: SchedulingSummary,
    /// The controller ran behind the bridge: its link's figures.
    pub bridge: Option<wire::remote::BridgeReport>,
    /// The run flew with the safety net (a warm fallback controller and the monitor).
    pub safety_net: bool,
    /// The one-wake floor measured right before this run, at its clock thread's policy and
    /// priority, over as many wakes as the run has ticks, µs.
    pub one_wake_floor_us: Percentiles,
    /// What the floor's thread was granted (its policy shows it matched the clock thread's).
    pub one_wake_floor_granted: Granted,
    /// Loop latency over the one-wake floor, per percentile.
    pub loop_latency_to_floor: Ratios,
    /// Behind the bridge: its link round trip over the raw Zenoh ping-pong's.
    pub link_round_trip_to_floor: Option<Ratios>,
}

/// The bridge's floor: a raw Zenoh ping-pong over the link's configuration and the same
/// endpoint, one ping per loop period (`helirig link-floor`, hidden; `bridge::floor`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, serde::Deserialize)]
pub struct LinkFloor {
    /// Round trip of one command-sized frame, µs.
    pub round_trip_us: Percentiles,
    /// Pings sent.
    pub pings: usize,
    /// Pings never echoed.
    pub lost: usize,
}

/// A figure over its floor, per percentile.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Ratios {
    /// p50 over p50.
    pub p50: f64,
    /// p99 over p99.
    pub p99: f64,
    /// max over max.
    pub max: f64,
}

impl Ratios {
    /// `figure / floor`, percentile by percentile.
    pub fn of(figure: &Percentiles, floor: &Percentiles) -> Self {
        Self {
            p50: figure.p50 / floor.p50,
            p99: figure.p99 / floor.p99,
            max: figure.max / floor.max,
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
    /// The lockstep floor: laps/s of a ring of four processes passing a token through the
    /// loop's iceoryx2 path (a lap is four hops, as a lockstep tick is).
    pub ring_laps_per_s: f64,
    /// `lockstep_ticks_per_s / ring_laps_per_s`.
    pub lockstep_to_ring: f64,
    /// The kernel (PREEMPT_RT or not, real-time throttling).
    pub kernel: KernelInfo,
    /// Busy processes that ran beside the real-time runs.
    pub load: usize,
    /// The real-time runs, in the order flown (with real-time scheduling first).
    pub real_time: Vec<RealTimePart>,
    /// With `--remote`: the raw Zenoh ping-pong on the bridge's endpoint, measured just before
    /// the bridge started listening there.
    pub link_floor: Option<LinkFloor>,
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
/// [`BenchError`] if a design, a run or a floor fails.
pub fn bench(base: &RunRequest, plan: BenchPlan) -> Result<BenchReport, BenchError> {
    let kind = base.config.controller.kind;
    let setup = Setup::new(&base.config).map_err(LaunchError::from)?;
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
    let records = inproc::fly(&setup, kind, ticks).map_err(LaunchError::from)?;
    let in_process_ticks_per_s = records.len() as f64 / t.elapsed().as_secs_f64();

    let mut req = RunRequest::unattended(base.config.clone(), base.exe.clone());
    req.config.duration_s = plan.lockstep_s;
    let lockstep = launch::run(&req)?.summary;
    let ring = ring::measure(&req.exe, ticks.max(1), supervisor::rig::LOCKSTEP_SPIN)?;

    req.config.duration_s = plan.real_time_s;
    req.lockstep = false;
    let (real_time, link_floor) = real_time_parts(&req, plan)?;

    Ok(BenchReport {
        cpus: std::thread::available_parallelism().map_or(1, usize::from),
        controller: kind,
        designs,
        in_process_ticks_per_s,
        lockstep_ticks_per_s: lockstep.ticks_per_s,
        lockstep_ratio: lockstep.ticks_per_s / in_process_ticks_per_s,
        ring_laps_per_s: ring.laps_per_s,
        lockstep_to_ring: lockstep.ticks_per_s / ring.laps_per_s,
        kernel: KernelInfo::read(),
        load: plan.load,
        real_time,
        link_floor,
    })
}

/// The real-time runs of `plan`, beside `plan.load` busy processes (started before the first
/// and stopped after the last, so every run sees the same load); with `plan.remote`, each run
/// is followed by the same run with the controller behind a loopback bridge.
fn real_time_parts(
    req: &RunRequest,
    plan: BenchPlan,
) -> Result<(Vec<RealTimePart>, Option<LinkFloor>), BenchError> {
    let rt = match plan.scheduling {
        Scheduling::Both => vec![true, false],
        Scheduling::Rt => vec![true],
        Scheduling::Other => vec![false],
    };
    let spawn_err = |name: &str| {
        let name = name.to_owned();
        move |source| LaunchError::Rig(supervisor::rig::RigError::Spawn { name, source })
    };
    let _load = Load::start(&req.exe, plan.load).map_err(spawn_err("busy load"))?;
    let (remote, link_floor) = if plan.remote {
        let endpoint = loopback::endpoint();
        let ticks = req.config.ticks().max(1) as usize;
        let floor = loopback::link_floor(&req.exe, &endpoint, ticks, req.config.ts_s)?;
        let bridge = loopback::LoopbackBridge::start(&req.exe, endpoint)
            .map_err(spawn_err("remote bridge"))?;
        (Some(bridge), Some(floor))
    } else {
        (None, None)
    };
    let mut parts = Vec::with_capacity(rt.len() * 3);
    let floored = |r: &RunRequest| -> Result<RealTimePart, BenchError> {
        let floor = wake_floor(r).map_err(BenchError::Floor)?;
        let mut p = part(launch::run(r)?.summary, floor);
        if let (Some(b), Some(f)) = (&p.bridge, &link_floor) {
            let link = &b.link_round_trip_us;
            p.link_round_trip_to_floor = Some(Ratios::of(
                &Percentiles {
                    p50: link.p50,
                    p99: link.p99,
                    max: link.max,
                },
                &f.round_trip_us,
            ));
        }
        Ok(p)
    };
    for on in rt {
        let mut r = req.clone();
        r.config.realtime.enabled = on && req.config.realtime.enabled;
        parts.push(floored(&r)?);
        if plan.safety {
            let mut net = r.clone();
            net.config.safety = Some(scenario::safety::SafetySettings::default());
            parts.push(floored(&net)?);
        }
        if let Some(bridge) = &remote {
            r.config.controller.remote = Some(bridge.endpoint.clone());
            parts.push(floored(&r)?);
        }
    }
    Ok((parts, link_floor))
}

/// Most wakes of one floor measurement: a minute at 100 Hz, so that a 10-minute soak's floor
/// does not double the sitting (a minute's p99 rests on 60 samples above it).
const MAX_FLOOR_WAKES: usize = 6000;

/// The one-wake floor for run `r`: its clock thread's request, one wake per tick of the run
/// (at most [`MAX_FLOOR_WAKES`]).
fn wake_floor(r: &RunRequest) -> std::io::Result<scheduling::floor::WakeFloor> {
    let ticks = r.config.ticks().max(1) as usize;
    let wakes = ticks.min(MAX_FLOOR_WAKES);
    scheduling::floor::one_wake(
        &r.config.realtime.supervisor_request(false),
        Duration::from_secs_f64(r.config.ts_s),
        wakes,
    )
}

fn part(s: supervisor::summary::RunSummary, floor: scheduling::floor::WakeFloor) -> RealTimePart {
    let one_wake_floor_us = Percentiles::of(&floor.latency_us);
    let rt_granted = !s.scheduling.processes.is_empty()
        && s.scheduling
            .processes
            .iter()
            .all(scheduling::Granted::is_fifo);
    RealTimePart {
        rt_requested: s.scheduling.requested,
        rt_granted,
        ticks: s.ticks,
        loop_latency_us: s.loop_latency_us,
        hop_latency_us: s.hop_latency_us,
        tick_jitter_us: s.tick_jitter_us,
        deadline_misses: s.deadline_misses,
        safety_net: s.safety.is_some(),
        loop_latency_to_floor: Ratios::of(&s.loop_latency_us, &one_wake_floor_us),
        link_round_trip_to_floor: None,
        one_wake_floor_us,
        one_wake_floor_granted: floor.granted,
        scheduling: s.scheduling,
        bridge: s.bridge,
    }
}
