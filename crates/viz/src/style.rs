//! What is sent once: the recording properties, the series' names, colours and widths (static
//! data), the state lanes' colours, the world's axes; and the markers' styles, sent with the
//! first marker of each path. The layout is in [`crate::layout`].

use super::paths::{self, Mark};
use super::{GIT_REVISION, RERUN_VERSION, RerunProperties};
use controller::Kind;
use rerun::components::MarkerShape;
use rerun::{
    AnyValues, Color, RecordingStream, RecordingStreamResult, SeriesLines, SeriesPoints,
    StateConfiguration,
};

/// The reference, drawn in every tracking plot.
const REFERENCE_RGB: [u8; 3] = [230, 230, 230];
/// The true value.
const TRUE_RGB: [u8; 3] = [66, 135, 245];
/// The estimate.
const ESTIMATE_RGB: [u8; 3] = [80, 200, 120];
/// The measurement: drawn behind, thin and faded (alpha), so the noise does not hide the
/// true value and the estimate.
const MEASURED_RGBA: [u8; 4] = [245, 166, 35, 80];
/// Width of the measurement's line, UI points (the others are 2).
const MEASURED_WIDTH: f32 = 1.0;
/// Colors of the inputs lat, lon, ped, col.
const INPUT_COLORS: [[u8; 3]; 4] = [
    [66, 135, 245],
    [80, 200, 120],
    [245, 166, 35],
    [190, 110, 230],
];
/// Colors of the axes u, v, w (and north, east, down).
const AXIS_COLORS: [[u8; 3]; 3] = [[235, 80, 80], [80, 200, 120], [66, 135, 245]];
/// The servo demand is its input's colour at this alpha, 1 point wide.
const SERVO_DEMAND_ALPHA: u8 = 110;
const LIMIT_COLOR: [u8; 3] = [200, 60, 60];
/// The lanes' colour for "nothing wrong" (sensors ok).
const CALM_RGB: [u8; 3] = [70, 70, 70];
/// The lanes' colour for a dropout and for a controller that is down.
const ALERT_RGB: [u8; 3] = [220, 50, 50];

fn color([r, g, b]: [u8; 3]) -> Color {
    Color::from_rgb(r, g, b)
}

/// A line series' name, colour and width.
pub(crate) fn series(
    rec: &RecordingStream,
    path: &str,
    name: &str,
    c: Color,
    width: f32,
) -> RecordingStreamResult<()> {
    rec.log_static(
        path,
        &SeriesLines::new()
            .with_names([name])
            .with_colors([c])
            .with_widths([width]),
    )
}

/// Every marker's name: the legend groups them in one row (one click hides them all); a
/// marker's tooltip names its kind (its path ends in it).
const MARKS_LEGEND: &str = "events";

/// A marker kind's colour, shape and size.
fn mark_look(kind: Mark) -> ([u8; 3], MarkerShape, f32) {
    match kind {
        Mark::Swap => ([0, 210, 255], MarkerShape::Diamond, 7.0),
        Mark::Fault => ([255, 60, 60], MarkerShape::Cross, 11.0),
        Mark::Restart => ([255, 220, 0], MarkerShape::Up, 6.0),
        Mark::Dropout => ([255, 0, 200], MarkerShape::Square, 5.0),
        Mark::Trip => ([255, 140, 0], MarkerShape::Asterisk, 8.0),
    }
}

/// The style of a marker path (sent before its first marker).
pub(crate) fn mark(rec: &RecordingStream, path: &str, kind: Mark) -> RecordingStreamResult<()> {
    let (c, shape, size) = mark_look(kind);
    rec.log_static(
        path,
        &SeriesPoints::new()
            .with_names([MARKS_LEGEND])
            .with_colors([color(c)])
            .with_markers([shape])
            .with_marker_sizes([size]),
    )
}

/// Sends the properties and the static styling; sets the stream to the run's timelines only.
pub(super) fn setup(rec: &RecordingStream, info: &RerunProperties) -> RecordingStreamResult<()> {
    // Only `sim_time` and `tick`: no wall-clock `log_time` / `log_tick` timelines.
    rec.set_log_time_enabled(false);
    rec.set_log_tick_enabled(false);
    properties(rec, info)?;
    world(rec)?;
    tracking(rec)?;
    inputs(rec)?;
    lanes(rec)?;
    for (axis, c) in paths::AXES.iter().zip(AXIS_COLORS) {
        let name = format!("{axis} estimate - true (ft/s)");
        series(rec, &paths::estimator_error(axis), &name, color(c), 1.5)?;
    }
    for (axis, c) in paths::POSITION_AXES.iter().zip(AXIS_COLORS) {
        let name = format!("{axis} vehicle - target (ft)");
        series(rec, &paths::position_error(axis), &name, color(c), 1.5)?;
    }
    for (axis, c) in paths::AXES.iter().zip(AXIS_COLORS) {
        series(
            rec,
            &paths::gust(axis),
            &format!("gust {axis} (body)"),
            color(c),
            1.5,
        )?;
    }
    // The steady wind thin and faded: the background the gusts come on top of.
    for (axis, [r, g, b]) in paths::POSITION_AXES.iter().zip(AXIS_COLORS) {
        let faded = Color::from_unmultiplied_rgba(r, g, b, 140);
        series(rec, &paths::wind(axis), &format!("wind {axis}"), faded, 1.0)?;
    }
    series(
        rec,
        paths::HEADING,
        "heading psi (deg)",
        color([190, 110, 230]),
        1.5,
    )?;
    let timing = [
        ("loop_latency_us", [66, 135, 245]),
        ("tick_jitter_us", [245, 166, 35]),
        ("deadline_misses", [235, 80, 80]),
    ];
    for (t, c) in timing {
        series(rec, &paths::timing(t), t, color(c), 1.5)?;
    }
    Ok(())
}

fn properties(rec: &RecordingStream, info: &RerunProperties) -> RecordingStreamResult<()> {
    let text = |v: &str| [v.to_owned()];
    let props = AnyValues::default()
        .with_component::<rerun::components::Text>("model", text(&info.model))
        .with_component::<rerun::components::Text>("model_source", text(&info.model_source))
        .with_component::<rerun::components::Text>("scenario", text(&info.scenario))
        .with_component::<rerun::components::Text>("controller", text(&info.controller))
        .with_component::<rerun::components::Text>("seed", text(&info.seed.to_string()))
        .with_component::<rerun::components::Text>("run_id", text(&info.run_id))
        .with_component::<rerun::components::Text>("git_revision", text(GIT_REVISION))
        .with_component::<rerun::components::Text>("rerun_version", text(RERUN_VERSION))
        .with_component::<rerun::components::Text>(
            "units",
            text("velocity ft/s body axes; control deg (applied, servo demand, limits ±30); world and position error ft north-east-down; heading deg; air ft/s (gust body axes, wind north-east-down)"),
        );
    rec.send_property("helirig", &props)
}

fn world(rec: &RecordingStream) -> RecordingStreamResult<()> {
    rec.log_static(paths::WORLD, &rerun::ViewCoordinates::FRD())?;
    let strip = |c, r| {
        rerun::LineStrips3D::update_fields()
            .with_colors([color(c)])
            .with_radii([rerun::Radius::new_ui_points(r)])
    };
    rec.log_static(paths::REFERENCE_PATH, &strip(REFERENCE_RGB, 1.0))?;
    rec.log_static(paths::VEHICLE_PATH, &strip(TRUE_RGB, 2.0))?;
    let point = |c, r| {
        rerun::Points3D::update_fields()
            .with_colors([color(c)])
            .with_radii([rerun::Radius::new_ui_points(r)])
    };
    rec.log_static(paths::TARGET, &point(REFERENCE_RGB, 6.0))?;
    rec.log_static(paths::VEHICLE, &point([245, 166, 35], 8.0))
}

/// The tracking plots: reference, true and estimate on top, the measurement behind.
fn tracking(rec: &RecordingStream) -> RecordingStreamResult<()> {
    let [r, g, b, a] = MEASURED_RGBA;
    for axis in paths::AXES {
        series(
            rec,
            &paths::velocity(axis, "reference"),
            "reference",
            color(REFERENCE_RGB),
            1.5,
        )?;
        // The estimate is drawn before the true value, and wider: a green edge around the
        // blue line where they agree, and a green line of its own where they part.
        series(
            rec,
            &paths::velocity(axis, "true"),
            "true",
            color(TRUE_RGB),
            1.5,
        )?;
        series(
            rec,
            &paths::velocity(axis, "estimate"),
            "estimate",
            color(ESTIMATE_RGB),
            3.5,
        )?;
        let measured = Color::from_unmultiplied_rgba(r, g, b, a);
        let path = paths::sensor(axis, "measured");
        series(rec, &path, "measured", measured, MEASURED_WIDTH)?;
    }
    Ok(())
}

/// The applied inputs, and their limits (drawn only near them).
fn inputs(rec: &RecordingStream) -> RecordingStreamResult<()> {
    let limit = paths::INPUT_LIMIT_DEG;
    for (input, c) in paths::INPUTS.iter().zip(INPUT_COLORS) {
        series(
            rec,
            &paths::control(input),
            &format!("{input} applied (deg)"),
            color(c),
            2.0,
        )?;
        // Thin and faded like the measurement: what the servo applied reads through its demand.
        let [r, g, b] = c;
        let demand = Color::from_unmultiplied_rgba(r, g, b, SERVO_DEMAND_ALPHA);
        let name = format!("{input} servo demand (deg)");
        series(rec, &paths::servo_demand(input), &name, demand, 1.0)?;
        // One name for both: the legend groups them in one row.
        let name = format!("±{limit} deg limit");
        for hi in [true, false] {
            series(
                rec,
                &paths::control_limit(input, hi),
                &name,
                color(LIMIT_COLOR),
                1.0,
            )?;
        }
    }
    Ok(())
}

/// Every combination of the sensor channels' names, as the dropout lane writes them.
fn channel_sets() -> Vec<String> {
    (1..8u32).map(super::timeline::channels).collect()
}

/// The state lanes' colours: each design in its colour (as in `helirig compare`), a
/// controller that is down and a dropout in red, sensors that are fine in grey.
fn lanes(rec: &RecordingStream) -> RecordingStreamResult<()> {
    let mut values: Vec<String> = Vec::new();
    let mut colors: Vec<Color> = Vec::new();
    for k in Kind::ALL {
        values.push(k.name().to_owned());
        colors.push(color(k.display_rgb()));
        values.push(format!("{} down", k.name()));
        colors.push(color(ALERT_RGB));
    }
    rec.log_static(
        paths::CONTROLLER_ACTIVE,
        &StateConfiguration::new()
            .with_values(values)
            .with_colors(colors),
    )?;
    let mut values = vec!["ok".to_owned()];
    values.extend(channel_sets());
    let mut colors = vec![color(CALM_RGB)];
    colors.extend(std::iter::repeat_n(color(ALERT_RGB), values.len() - 1));
    rec.log_static(
        paths::SENSORS_DROPOUT,
        &StateConfiguration::new()
            .with_values(values)
            .with_colors(colors),
    )
}
