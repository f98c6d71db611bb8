//! The Rerun entity paths and timelines of a helirig recording (README, "Viewing a run in
//! Rerun"). Everything that names a path goes through this module.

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
/// Run events: start, swap, fault, restart, stop.
pub const EVENTS: &str = "events";
/// The safety net's events (under [`EVENTS`], so the events pane shows them too): its warm
/// fallback started, a trip with its limit, value and tick. Only in runs with a safety net.
pub const SAFETY_EVENTS: &str = "events/safety";

/// Velocity axes, in [`record::TickRecord`] order.
pub(crate) const AXES: [&str; 3] = ["u", "v", "w"];
/// What is plotted per velocity axis.
pub(crate) const VELOCITY_SERIES: [&str; 4] = ["reference", "true", "measured", "estimate"];
/// Inputs, in the order of the plant's input vector.
pub(crate) const INPUTS: [&str; 4] = ["lat", "lon", "ped", "col"];
/// Position-error axes (vehicle − target, ft), world frame.
pub(crate) const POSITION_AXES: [&str; 3] = ["north", "east", "down"];
/// The heading ψ, degrees.
pub(crate) const HEADING: &str = "attitude/psi_deg";
/// Timing series.
pub(crate) const TIMING: [&str; 3] = ["loop_latency_us", "tick_jitter_us", "deadline_misses"];

/// The input limit drawn beside each input, degrees.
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

/// `velocity/{axis}/{series}`.
pub fn velocity(axis: &str, series: &str) -> String {
    format!("velocity/{axis}/{series}")
}

/// `control/{input}`: the applied input, degrees.
pub fn control(input: &str) -> String {
    format!("control/{input}")
}

/// `control/{input}/limit_hi` or `…/limit_lo`: the ±30° limit as a constant series.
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

/// Every time-series path, with one row per tick.
pub fn per_tick_series() -> Vec<String> {
    let mut v = Vec::new();
    for a in AXES {
        for s in VELOCITY_SERIES {
            v.push(velocity(a, s));
        }
    }
    for i in INPUTS {
        v.push(control(i));
        v.push(control_limit(i, true));
        v.push(control_limit(i, false));
    }
    v.extend(AXES.iter().map(|a| estimator_error(a)));
    v.extend(POSITION_AXES.iter().map(|a| position_error(a)));
    v.push(HEADING.to_owned());
    v.extend(TIMING.iter().map(|t| timing(t)));
    v
}

/// Every path of the contract.
pub fn all() -> Vec<String> {
    let mut v: Vec<String> = [REFERENCE_PATH, TARGET, VEHICLE_PATH, VEHICLE, EVENTS]
        .iter()
        .map(|s| (*s).to_owned())
        .collect();
    v.extend(per_tick_series());
    v
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_contract_has_every_path_once() {
        let all = super::all();
        assert_eq!(all.len(), 5 + 12 + 12 + 3 + 3 + 1 + 3);
        let set: std::collections::BTreeSet<_> = all.iter().collect();
        assert_eq!(set.len(), all.len());
        assert!(all.contains(&"control/lat/limit_hi".to_owned()));
        assert!(all.contains(&"velocity/w/estimate".to_owned()));
        assert!(all.contains(&"position/error/down".to_owned()));
        assert!(all.contains(&"attitude/psi_deg".to_owned()));
        assert!(all.contains(&"world/target".to_owned()));
    }
}
