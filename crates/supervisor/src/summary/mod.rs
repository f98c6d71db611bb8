//! The run summary of the `--summary-json` contract, and the tracking metrics computed from the
//! tick records.

pub mod nodes;
pub mod progress;
pub mod table;
pub mod tally;

use record::TickRecord;
use serde::{Deserialize, Serialize};

/// Per-axis values on u, v, w.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Uvw {
    /// Forward.
    pub u: f64,
    /// Lateral.
    pub v: f64,
    /// Vertical.
    pub w: f64,
}

/// Per-input values.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Lateral cyclic.
    pub lat: f64,
    /// Longitudinal cyclic.
    pub lon: f64,
    /// Pedal.
    pub ped: f64,
    /// Collective.
    pub col: f64,
}

/// Tracking and effort metrics of a list of ticks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// RMS of r − (true u, v, w), ft/s.
    pub rms_error: Uvw,
    /// Largest |applied input|, rad.
    pub max_abs_input_rad: Inputs,
    /// Largest |demand| of the control law before its ±30° limit, rad.
    pub max_abs_demand_rad: Inputs,
    /// Fraction of ticks on which any input was clipped.
    pub saturated_fraction: f64,
    /// Ticks on which the plant held a command.
    pub held_ticks: u64,
    /// Position at the last tick, ft.
    pub final_position_ft: [f64; 3],
    /// Vehicle position − target position, ft.
    pub position_error_ft: PositionError,
}

/// Time after which the largest position error is taken, s: the first seconds are the start-up
/// transient of the estimator and the loops, not tracking.
pub(crate) const POSITION_MAX_AFTER_S: f64 = 10.0;

/// How far the vehicle is from the target: horizontal (north-east) and vertical (down) parts of
/// `position_world_ft − target_world_ft`, ft.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct PositionError {
    /// RMS of the horizontal distance over the whole run.
    pub rms_horizontal: f64,
    /// Largest horizontal distance after the first `POSITION_MAX_AFTER_S` s (over the whole
    /// run if it is shorter).
    pub max_horizontal: f64,
    /// Horizontal distance at the last tick.
    pub final_horizontal: f64,
    /// RMS of the vertical distance over the whole run.
    pub rms_vertical: f64,
    /// Vertical distance at the last tick (signed: positive = below the target).
    pub final_vertical: f64,
}

impl PositionError {
    /// The position error of `records`.
    pub fn of(records: &[TickRecord]) -> Self {
        Metrics::of(records).position_error_ft
    }
}

impl Metrics {
    /// The metrics of `records` (the rig takes them in one at a time: [`crate::summary::tally::TickStats`]).
    pub fn of(records: &[TickRecord]) -> Self {
        let mut stats = crate::summary::tally::TickStats::default();
        for r in records {
            stats.push(r);
        }
        stats.metrics()
    }
}

/// p50, p99 and max of a sample of values.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Percentiles {
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest.
    pub max: f64,
}

impl Percentiles {
    /// Percentiles (nearest rank) of `values`; all zero for an empty sample.
    pub fn of(values: &[f64]) -> Self {
        if values.is_empty() {
            return Self::default();
        }
        let mut v = values.to_vec();
        v.sort_by(f64::total_cmp);
        let rank = |p: f64| v[((p * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
        Self {
            p50: rank(0.50),
            p99: rank(0.99),
            max: v[v.len() - 1],
        }
    }
}

/// One swap of the active controller (or a refused attempt).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SwapSummary {
    /// Tick from which the new controller was active (or the request tick, if refused).
    pub tick: u64,
    /// Kind before.
    pub from: String,
    /// Kind requested.
    pub to: String,
    /// Whether it happened.
    pub ok: bool,
    /// Why not, or "ok".
    pub reason: String,
    /// Who asked: `scheduled` (scenario or `--swap-at`), `swap_command` (`helirig swap`), `key`.
    #[serde(default)]
    pub origin: String,
    /// Largest change of the applied input across the flip tick, rad (`None` if refused).
    pub jump_rad: Option<f64>,
}

/// The safety net of a run: every trip, and how close the flight came to each limit.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SafetySummary {
    /// The trips, in order.
    pub trips: Vec<TripSummary>,
    /// The largest reading of each limit over the run (the margins to set limits by).
    #[serde(default)]
    pub peaks: crate::policy::safety::Peaks,
}

/// One trip of the safety net.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TripSummary {
    /// The tick of the record that breached the envelope.
    pub tick: u64,
    /// Which limit (`attitude`, `velocity_error`, `position_error`, `saturation`,
    /// `innovation`, `held_ticks`, `bad_command`).
    pub limit: String,
    /// The value that breached it (deg, ft/s, ft, s, NIS, ticks, rad).
    pub value: f64,
    /// The limit's bound.
    pub bound: f64,
    /// The controller that was flying (kind, declared name, or `external`).
    pub from: String,
    /// The fallback that took over (`none`: the run stopped).
    pub to: String,
}

/// The air a run flew: the σ realized per axis.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct AtmosphereSummary {
    /// σ of the continuous turbulence in u, v, w over the run, ft/s (the discrete gusts and
    /// the steady wind are deterministic: not in it).
    pub sigma_ftps: Uvw,
    /// σ of the roll-rate turbulence, rad/s (0 unless modelled).
    pub sigma_roll_radps: f64,
}

/// What the servos did: the time each spent at its rate limit.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct ServoSummary {
    /// Time at the rate limit, s, per input.
    pub rate_limited_s: Inputs,
}

/// What the sensors did: the ticks each delivered nothing, and what the loop did about it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SensorSummary {
    /// Ticks without a delivered value (dropout, or latency filling), per channel.
    pub dropouts: DropoutCounts,
    /// Estimates the Kalman filter predicted without a measurement update.
    pub predicted_estimates: u64,
    /// Measurements an output-feedback controller held (at least one channel held).
    pub held_measurements: u64,
}

/// Ticks without a delivered value, per channel.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct DropoutCounts {
    /// u.
    pub u: u64,
    /// v.
    pub v: u64,
    /// w.
    pub w: u64,
}

/// Percentiles of each part of the loop latency (see `rig::assembler::Hops`), µs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct HopLatency {
    /// Tick sent → the plant's Truth sent (one hop and the plant's step).
    pub tick_to_plant: Percentiles,
    /// Truth sent → the active command sent (the controller's hop, LQGI: and the estimator's).
    pub plant_to_command: Percentiles,
    /// Command sent → applied by the plant (one hop).
    pub command_to_plant: Percentiles,
}

/// The `--summary-json` contract (README, "CLI"), plus a few descriptive keys.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Ticks recorded.
    pub ticks: u64,
    /// Ticks at which the plant applied a held command.
    pub held_ticks: u64,
    /// Commands that did not reach the plant before the next tick was due.
    pub deadline_misses: u64,
    /// Samples refused, each once, by the node that would have used them: wrong run token,
    /// non-finite, out of range, a controller id the supervisor did not start, or a command for
    /// the wrong tick (commands are judged by the plant, measurements by the estimator and the
    /// controllers, estimates by the controllers). The break-down is in `nodes`.
    pub rejected_samples: u64,
    /// Swaps.
    pub swaps: Vec<SwapSummary>,
    /// Node restarts.
    pub restarts: u64,
    /// Controller kind active at the end.
    pub controller: String,
    /// Noise seed.
    pub seed: u64,
    /// RMS tracking error, ft/s.
    pub rms_error: Uvw,
    /// Largest applied input, rad.
    pub max_abs_input_rad: Inputs,
    /// Largest control-law demand before the ±30° limit, rad.
    pub max_abs_demand_rad: Inputs,
    /// Fraction of ticks with an input at its limit.
    pub saturated_fraction: f64,
    /// Tick sent → command applied, µs.
    pub loop_latency_us: Percentiles,
    /// Tick send time − deadline, µs (zero in lockstep).
    pub tick_jitter_us: Percentiles,
    /// The loop latency split at its process hops, µs.
    #[serde(default)]
    pub hop_latency_us: HopLatency,
    /// A controller behind `helirig bridge`: the link's part of plant → command, as the last
    /// bridged controller's stand-in measured it (`None`: every controller ran on this host).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bridge: Option<wire::remote::BridgeReport>,
    /// Wall-clock time of the flight, s.
    pub wall_time_s: f64,
    /// Ticks per wall-clock second.
    pub ticks_per_s: f64,
    /// Vehicle position at the end, ft.
    pub final_position_ft: [f64; 3],
    /// Vehicle position − target position, ft (horizontal and vertical parts).
    #[serde(default)]
    pub position_error_ft: PositionError,
    /// The frame the trajectory was read in: `world` (guidance) or `body` (the paper's).
    #[serde(default)]
    pub frame: String,
    /// `lockstep` or `real_time`.
    pub mode: String,
    /// The run id.
    pub run_id: String,
    /// Scenario name.
    pub scenario: String,
    /// Records with a part missing.
    pub incomplete_records: u64,
    /// Ended early by Ctrl-C / SIGTERM.
    pub interrupted: bool,
    /// Ended early because a node died.
    pub fatal: Option<String>,
    /// Every node process of the run, restarted and swapped-out ones included: the counters it
    /// printed at exit, its exit status and whether the supervisor had to kill it.
    #[serde(default)]
    pub nodes: Vec<nodes::NodeSummary>,
    /// The air flown (`None` in calm air).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub atmosphere: Option<AtmosphereSummary>,
    /// The safety net's trips (absent: the run had none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub safety: Option<SafetySummary>,
    /// The servos.
    #[serde(default)]
    pub servos: ServoSummary,
    /// The sensors.
    #[serde(default)]
    pub sensors: SensorSummary,
    /// Real-time scheduling: the kernel, and what each process actually got (called
    /// `realtime` before 2026-12-19).
    #[serde(default, alias = "realtime")]
    pub scheduling: scheduling::SchedulingSummary,
}

/// What a flight produced: the plain data the summary is computed from.
#[derive(Debug, Clone)]
pub struct RigOutcome {
    /// The tracking metrics of every finished tick (the records themselves went to the
    /// output callback as they came).
    pub stats: tally::TickStats,
    /// Latency, jitter and the latency's hop split, as histograms.
    pub timing: tally::TimingStats,
    /// Ctrl-C (or SIGTERM) ended the run early.
    pub interrupted: bool,
    /// A node died and the run ended early: which and how.
    pub fatal: Option<String>,
    /// How each node process ended.
    pub node_exits: Vec<nodes::NodeExit>,
    /// Records with a part missing.
    pub incomplete: u64,
    /// Lockstep ticks whose command was not applied within `LOCKSTEP_TICK_TIMEOUT`.
    pub lockstep_timeouts: u64,
    /// Wall-clock time from tick 0 to the stop order, s.
    pub wall_time_s: f64,
    /// iceoryx2 dead nodes cleaned after the run.
    pub cleaned_nodes: usize,
    /// Every swap attempted (the applied-input jump filled in for those that happened).
    pub swaps: Vec<SwapSummary>,
    /// Node restarts.
    pub restarts: u64,
    /// The controller active at the end (kind, or `external`).
    pub final_controller: String,
    /// What the supervisor's clock thread got and what happened to it during the tick loop.
    pub clock: scheduling::ClockReport,
    /// The σ of the air flown per axis (u, v, w ft/s, p rad/s); `None` in calm air.
    pub air_sigma: Option<[f64; 4]>,
    /// The safety net's trips (`None`: the run had no safety net).
    pub safety: Option<SafetySummary>,
}

/// The summary of a flown run.
pub(crate) fn summarize(
    config: &scenario::setup::RunConfig,
    lockstep: bool,
    run_id: &str,
    o: &RigOutcome,
) -> RunSummary {
    let m = o.stats.metrics();
    let ticks = o.stats.ticks();
    RunSummary {
        ticks,
        held_ticks: m.held_ticks,
        deadline_misses: m.held_ticks,
        rejected_samples: nodes::rejected_total(&o.node_exits),
        swaps: o.swaps.clone(),
        restarts: o.restarts,
        controller: o.final_controller.clone(),
        seed: config.seed,
        rms_error: m.rms_error,
        max_abs_input_rad: m.max_abs_input_rad,
        max_abs_demand_rad: m.max_abs_demand_rad,
        saturated_fraction: m.saturated_fraction,
        loop_latency_us: tally::percentiles(&o.timing.loop_latency_us),
        tick_jitter_us: if lockstep {
            Percentiles::default()
        } else {
            tally::percentiles(&o.timing.tick_jitter_us)
        },
        hop_latency_us: o.timing.hop_latency(),
        bridge: nodes::last_bridge(&o.node_exits),
        wall_time_s: o.wall_time_s,
        ticks_per_s: if o.wall_time_s > 0.0 {
            ticks as f64 / o.wall_time_s
        } else {
            0.0
        },
        final_position_ft: m.final_position_ft,
        position_error_ft: m.position_error_ft,
        frame: config.reference.frame().name().to_owned(),
        mode: if lockstep { "lockstep" } else { "real_time" }.to_owned(),
        run_id: run_id.to_owned(),
        scenario: config.scenario.clone(),
        incomplete_records: o.incomplete,
        interrupted: o.interrupted,
        fatal: o.fatal.clone(),
        nodes: nodes::node_summaries(&o.node_exits),
        atmosphere: o.air_sigma.map(|s| AtmosphereSummary {
            sigma_ftps: Uvw {
                u: s[0],
                v: s[1],
                w: s[2],
            },
            sigma_roll_radps: s[3],
        }),
        safety: o.safety.clone(),
        servos: servo_summary(&o.stats.instruments(), config.ts_s),
        sensors: SensorSummary {
            dropouts: {
                let d = o.stats.instruments().dropped;
                DropoutCounts {
                    u: d[0],
                    v: d[1],
                    w: d[2],
                }
            },
            predicted_estimates: nodes::counter_total(&o.node_exits, "predicted_only"),
            held_measurements: nodes::counter_total(&o.node_exits, "held_measurements"),
        },
        scheduling: scheduling::SchedulingSummary::of(
            &o.clock,
            o.node_exits
                .iter()
                .map(|e| e.report.as_ref().and_then(|r| r.scheduling.as_ref())),
        ),
    }
}

/// The servos' rate-limit time from the ticks counted.
fn servo_summary(t: &tally::InstrumentTicks, ts_s: f64) -> ServoSummary {
    let s = |i: usize| t.rate_limited[i] as f64 * ts_s;
    ServoSummary {
        rate_limited_s: Inputs {
            lat: s(0),
            lon: s(1),
            ped: s(2),
            col: s(3),
        },
    }
}
