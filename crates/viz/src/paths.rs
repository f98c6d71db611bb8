//! The Rerun entity paths and timelines of a helirig recording (docs/viewer.md, "Entity
//! paths"). Everything that names a path goes through this module; the contract lists at the
//! end ([`all`], [`per_tick_series`], [`held_series`], [`marks`]) say which rows each has.

/// Timeline of simulated time, seconds (a duration timeline).
pub const SIM_TIME: &str = "sim_time";
/// Timeline of the tick index k.
pub const TICK: &str = "tick";

/// The 3-D world (north, east, down, ft).
pub(crate) const WORLD: &str = "world";
/// The target path: the trajectory's positions so far.
pub const REFERENCE_PATH: &str = "world/reference/path";
/// The current target point of the trajectory.
pub(crate) const TARGET: &str = "world/target";
/// The flown path.
pub const VEHICLE_PATH: &str = "world/vehicle/path";
/// The vehicle's current position.
pub const VEHICLE: &str = "world/vehicle";
/// Run events: start, swap, fault, restart, sensor dropouts, stop (a text log).
pub const EVENTS: &str = "events";
/// The controller flying, by name, as a state timeline (a state change at every change).
pub const CONTROLLER_ACTIVE: &str = "controller/active";
/// Which sensor channels are dropped ("ok" when none), as a state timeline.
pub const SENSORS_DROPOUT: &str = "sensors/dropout";
/// The safety net's events (under [`EVENTS`], so the events pane shows them too): its warm
/// fallback started, a trip with its limit, value and tick. Only in runs with a safety net.
pub const SAFETY_EVENTS: &str = "events/safety";

/// Velocity axes, in [`record::TickRecord`] order; also the sensor channels.
pub(crate) const AXES: [&str; 3] = ["u", "v", "w"];
/// What is plotted per velocity axis under `velocity/<axis>/` (the measurement is the sensor's,
/// [`sensor`]).
pub(crate) const VELOCITY_SERIES: [&str; 3] = ["reference", "true", "estimate"];
/// Inputs, in the order of the plant's input vector.
pub(crate) const INPUTS: [&str; 4] = ["lat", "lon", "ped", "col"];
/// Position-error axes (vehicle − target, ft), world frame.
pub(crate) const POSITION_AXES: [&str; 3] = ["north", "east", "down"];
/// The heading ψ, degrees.
pub(crate) const HEADING: &str = "attitude/psi_deg";
/// Timing series sent every tick.
pub(crate) const TIMING_PER_TICK: [&str; 1] = ["loop_latency_us"];
/// Timing series that hold their value for long runs (sent where they change).
pub(crate) const TIMING_HELD: [&str; 2] = ["tick_jitter_us", "deadline_misses"];

/// The input limit, degrees (the plant's ±30°).
pub(crate) const INPUT_LIMIT_DEG: f64 = 30.0;

/// The root of the comparison recording's per-design subtrees (`helirig compare --save`).
pub(crate) const DESIGNS: &str = "designs";

/// `designs/{kind}/{stage}/{rest}`: one design's flight of one stage in the comparison
/// recording (`rest` e.g. `velocity/u`, `control/lon`, `path`).
pub fn design(kind: &str, stage: &str, rest: &str) -> String {
    format!("{DESIGNS}/{kind}/{stage}/{rest}")
}

/// `reference/{stage}/{rest}`: the stage's reference in the comparison recording (the same for
/// every design).
pub fn stage_reference(stage: &str, rest: &str) -> String {
    format!("reference/{stage}/{rest}")
}

/// `velocity/{axis}/{series}`: reference, true or estimate, ft/s.
pub fn velocity(axis: &str, series: &str) -> String {
    format!("velocity/{axis}/{series}")
}

/// `control/{input}`: the applied input, degrees.
pub fn control(input: &str) -> String {
    format!("control/{input}")
}

/// `control/{input}/limit_hi` or `…/limit_lo`: the ±30° limit, drawn only while the input is
/// near it (NaN elsewhere).
pub(crate) fn control_limit(input: &str, hi: bool) -> String {
    format!("control/{input}/limit_{}", if hi { "hi" } else { "lo" })
}

/// `estimator/error/{axis}`: estimate − true, ft/s.
pub(crate) fn estimator_error(axis: &str) -> String {
    format!("estimator/error/{axis}")
}

/// `position/error/{axis}`: vehicle − target position, ft.
pub(crate) fn position_error(axis: &str) -> String {
    format!("position/error/{axis}")
}

/// `timing/{series}`.
pub fn timing(series: &str) -> String {
    format!("timing/{series}")
}

/// `sensors/{channel}/measured`: what the sensor delivered (its last value during a dropout),
/// ft/s.
pub fn sensor(channel: &str, series: &str) -> String {
    format!("sensors/{channel}/{series}")
}

/// What is plotted per sensor channel.
pub(crate) const SENSOR_SERIES: [&str; 1] = ["measured"];

/// `servos/{input}/demand`: what the servo was asked for, deg, where it differs from what it
/// applied (NaN where they agree: the line would be hidden under the applied one anyway).
pub fn servo_demand(input: &str) -> String {
    format!("servos/{input}/demand")
}

/// The atmosphere's plots: `air/gust/{u,v,w}` (turbulence and discrete gusts, body axes) and
/// `air/wind/{north,east,down}` (the steady wind), ft/s.
pub(crate) const AIR: &str = "air";

/// `air/gust/{axis}`: turbulence and discrete gusts along a body axis, ft/s.
pub fn gust(axis: &str) -> String {
    format!("{AIR}/gust/{axis}")
}

/// `air/wind/{axis}`: the steady wind along a world axis (north, east, down), ft/s; NaN (no
/// line) where it is zero.
pub fn wind(axis: &str) -> String {
    format!("{AIR}/wind/{axis}")
}

/// What a marker on the tracking and input plots marks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Mark {
    /// A live swap flipped to the new controller.
    Swap,
    /// An injected fault, or a node that died.
    Fault,
    /// A node restarted.
    Restart,
    /// A sensor dropout started or ended.
    Dropout,
    /// The safety net tripped (a safety event naming the limit it went beyond).
    Trip,
}

impl Mark {
    /// Every kind, in legend order.
    pub const ALL: [Mark; 5] = [
        Mark::Swap,
        Mark::Fault,
        Mark::Restart,
        Mark::Dropout,
        Mark::Trip,
    ];

    /// The last path component and the legend's name.
    pub fn name(self) -> &'static str {
        match self {
            Mark::Swap => "swap",
            Mark::Fault => "fault",
            Mark::Restart => "restart",
            Mark::Dropout => "dropout",
            Mark::Trip => "trip",
        }
    }
}

/// The plots that carry markers: the tracking plots `velocity/<axis>` and the input plots
/// `control/<input>`.
pub fn marked_plots() -> Vec<String> {
    let mut v: Vec<String> = AXES.iter().map(|a| format!("velocity/{a}")).collect();
    v.extend(INPUTS.iter().map(|i| control(i)));
    v
}

/// `{plot}/marks/{kind}`: markers of one kind on one plot, placed on the plot's reference (a
/// tracking plot) or its input (an input plot) at the event's tick.
pub fn mark(plot: &str, kind: Mark) -> String {
    format!("{plot}/marks/{}", kind.name())
}

/// Every time-series path sent with one row per tick.
pub fn per_tick_series() -> Vec<String> {
    let mut v = Vec::new();
    for a in AXES {
        v.extend(VELOCITY_SERIES.iter().map(|s| velocity(a, s)));
        v.extend(SENSOR_SERIES.iter().map(|s| sensor(a, s)));
    }
    for i in INPUTS {
        v.push(control(i));
    }
    v.extend(AXES.iter().map(|a| estimator_error(a)));
    v.extend(POSITION_AXES.iter().map(|a| position_error(a)));
    v.push(HEADING.to_owned());
    v.extend(TIMING_PER_TICK.iter().map(|t| timing(t)));
    v
}

/// Every time-series path sent where its value changes: the first and last tick of each run
/// of equal values, and the last tick of each batch (the plot is the same line as with a row
/// per tick, at a fraction of the rows while the value holds).
pub fn held_series() -> Vec<String> {
    let mut v: Vec<String> = TIMING_HELD.iter().map(|t| timing(t)).collect();
    for i in INPUTS {
        v.push(control_limit(i, true));
        v.push(control_limit(i, false));
        v.push(servo_demand(i));
    }
    v.extend(AXES.iter().map(|a| gust(a)));
    v.extend(POSITION_AXES.iter().map(|a| wind(a)));
    v
}

/// Every marker path (rows only where the run had such an event).
pub fn marks() -> Vec<String> {
    let plots = marked_plots();
    plots
        .iter()
        .flat_map(|p| Mark::ALL.iter().map(move |k| mark(p, *k)))
        .collect()
}

/// Every path every run has temporal data on (markers are in [`marks`]).
pub fn all() -> Vec<String> {
    let mut v: Vec<String> = [
        REFERENCE_PATH,
        TARGET,
        VEHICLE_PATH,
        VEHICLE,
        EVENTS,
        CONTROLLER_ACTIVE,
        SENSORS_DROPOUT,
    ]
    .iter()
    .map(|s| (*s).to_owned())
    .collect();
    v.extend(per_tick_series());
    v.extend(held_series());
    v
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_contract_has_every_path_once() {
        let all = super::all();
        let per_tick = 9 + 3 + 4 + 3 + 3 + 1 + 1;
        let held = 2 + 8 + 4 + 3 + 3;
        assert_eq!(all.len(), 7 + per_tick + held);
        let mut every = all.clone();
        every.extend(super::marks());
        let set: std::collections::BTreeSet<_> = every.iter().collect();
        assert_eq!(set.len(), every.len());
        for p in [
            "control/lat/limit_hi",
            "velocity/w/estimate",
            "sensors/v/measured",
            "position/error/down",
            "attitude/psi_deg",
            "world/target",
            "controller/active",
            "servos/col/demand",
            "air/gust/w",
            "air/wind/north",
        ] {
            assert!(all.contains(&p.to_owned()), "{p}");
        }
        assert!(super::marks().contains(&"control/ped/marks/restart".to_owned()));
        assert_eq!(super::marks().len(), 7 * 5);
    }
}
