//! `helirig bench`: the performance budget of docs/design.md measured in one sitting on this
//! machine — design times, the in-process loop, the lockstep rig and its ratio to the
//! in-process loop, and real-time runs' loop latency, tick jitter and deadline misses, with and
//! without real-time scheduling, optionally beside N busy processes (`--load N`).
//! Numbers are reported, never judged: a benchmark is not a test.

use controller::Kind;
use scenario::Setup;
use scheduling::{KernelInfo, SchedulingSummary, load::Load};
use serde::Serialize;
use std::time::Instant;
use supervisor::inproc;
use supervisor::launch::{self, LaunchError, RunRequest};
use supervisor::summary::{HopLatency, Percentiles};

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
    /// The kernel (PREEMPT_RT or not, real-time throttling).
    pub kernel: KernelInfo,
    /// Busy processes that ran beside the real-time runs.
    pub load: usize,
    /// The real-time runs, in the order flown (with real-time scheduling first).
    pub real_time: Vec<RealTimePart>,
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
    let real_time = real_time_parts(&req, plan)?;

    Ok(BenchReport {
        cpus: std::thread::available_parallelism().map_or(1, usize::from),
        controller: kind,
        designs,
        in_process_ticks_per_s,
        lockstep_ticks_per_s: lockstep.ticks_per_s,
        lockstep_ratio: lockstep.ticks_per_s / in_process_ticks_per_s,
        kernel: KernelInfo::read(),
        load: plan.load,
        real_time,
    })
}

/// The real-time runs of `plan`, beside `plan.load` busy processes (started before the first
/// and stopped after the last, so every run sees the same load); with `plan.remote`, each run
/// is followed by the same run with the controller behind a loopback bridge.
fn real_time_parts(req: &RunRequest, plan: BenchPlan) -> Result<Vec<RealTimePart>, LaunchError> {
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
    let remote = if plan.remote {
        Some(LoopbackBridge::start(&req.exe).map_err(spawn_err("remote bridge"))?)
    } else {
        None
    };
    let mut parts = Vec::with_capacity(rt.len() * 2);
    for on in rt {
        let mut r = req.clone();
        r.config.realtime.enabled = on && req.config.realtime.enabled;
        parts.push(part(launch::run(&r)?.summary));
        if plan.safety {
            let mut net = r.clone();
            net.config.safety = Some(scenario::safety::SafetySettings::default());
            parts.push(part(launch::run(&net)?.summary));
        }
        if let Some(bridge) = &remote {
            r.config.controller.remote = Some(bridge.endpoint.clone());
            parts.push(part(launch::run(&r)?.summary));
        }
    }
    Ok(parts)
}

fn part(s: supervisor::summary::RunSummary) -> RealTimePart {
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
        scheduling: s.scheduling,
        bridge: s.bridge,
    }
}

/// `helirig bridge --remote` on a loopback port, for the bench's bridged runs; stopped
/// (SIGTERM, then waited for) when dropped.
struct LoopbackBridge {
    child: std::process::Child,
    endpoint: String,
}

impl LoopbackBridge {
    fn start(exe: &std::path::Path) -> std::io::Result<Self> {
        // A port of this process's own, so that two benches on one machine never meet.
        let endpoint = format!("tcp/127.0.0.1:{}", 40_000 + std::process::id() % 20_000);
        let child = std::process::Command::new(exe)
            .args(["bridge", "--remote", "--listen", &endpoint])
            .stdin(std::process::Stdio::null())
            .stdout(std::process::Stdio::null())
            .spawn()?;
        Ok(Self { child, endpoint })
    }
}

impl Drop for LoopbackBridge {
    fn drop(&mut self) {
        if let Some(pid) = rustix::process::Pid::from_raw(self.child.id() as i32) {
            let _ = rustix::process::kill_process(pid, rustix::process::Signal::TERM);
        }
        let _ = self.child.wait();
    }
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
         lockstep, 4 processes  {:>10.0} ticks/s   ({:.4} of in-process)\n\n\
         real time beside {} busy process(es); {}\n",
        r.in_process_ticks_per_s,
        r.lockstep_ticks_per_s,
        r.lockstep_ratio,
        r.load,
        r.kernel.describe(),
    ));
    for (i, p) in r.real_time.iter().enumerate() {
        out.push_str(&part_text(p));
        // The safety net's run follows the same run without it: the cost, side by side.
        if p.safety_net
            && let Some(plain) = i.checked_sub(1).and_then(|j| r.real_time.get(j))
        {
            out.push_str(&format!(
                "    the safety net's cost: loop latency p50 {:.3}×, p99 {:.3}× the run without it\n",
                p.loop_latency_us.p50 / plain.loop_latency_us.p50,
                p.loop_latency_us.p99 / plain.loop_latency_us.p99,
            ));
        }
    }
    out
}

fn part_text(p: &RealTimePart) -> String {
    let (l, h, j, c) = (
        &p.loop_latency_us,
        &p.hop_latency_us,
        &p.tick_jitter_us,
        &p.scheduling.clock_thread,
    );
    let net = if p.safety_net {
        ", with the safety net (warm fallback)"
    } else {
        ""
    };
    let asked = match (p.rt_requested, &p.bridge) {
        (true, None) => "real-time scheduling".to_owned(),
        (false, None) => "normal priority (--no-rt)".to_owned(),
        (true, Some(b)) => format!(
            "real-time scheduling, controller behind the bridge ({})",
            b.endpoint
        ),
        (false, Some(b)) => format!(
            "normal priority (--no-rt), controller behind the bridge ({})",
            b.endpoint
        ),
    };
    let bridge = p.bridge.as_ref().map_or(String::new(), |b| {
        format!(
            "    bridge: link round trip p50 {:.1}  p99 {:.1} us, remote controller p50 {:.1}  p99 {:.1} us\n",
            b.link_round_trip_us.p50,
            b.link_round_trip_us.p99,
            b.remote_node_us.p50,
            b.remote_node_us.p99
        )
    });
    let text = format!(
        "  {asked}{net}, {} ticks: {}\n\
         \x20   loop latency p50 {:.1}  p99 {:.1}  max {:.1} us\n\
         \x20   one hop, tick → plant     p50 {:.1}  p99 {:.1} us\n\
         \x20   one hop, command → plant  p50 {:.1}  p99 {:.1} us\n\
         \x20   plant → command           p50 {:.1}  p99 {:.1} us (the controller's hop and compute)\n\
         \x20   tick jitter  p50 {:.1}  p99 {:.1}  max {:.1} us   deadline misses {}\n\
         \x20   clock thread: {} page faults, {} preemptions; steal {} ms\n",
        p.ticks,
        p.scheduling.line(),
        l.p50,
        l.p99,
        l.max,
        h.tick_to_plant.p50,
        h.tick_to_plant.p99,
        h.command_to_plant.p50,
        h.command_to_plant.p99,
        h.plant_to_command.p50,
        h.plant_to_command.p99,
        j.p50,
        j.p99,
        j.max,
        p.deadline_misses,
        c.minor_faults + c.major_faults,
        c.involuntary_switches,
        p.scheduling
            .steal_ms
            .map_or("?".to_owned(), |s| format!("{s:.0}")),
    );
    text + &bridge
}
