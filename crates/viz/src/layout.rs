//! The run's layout: the 3-D helix beside the velocity tracking per axis; the lanes of the
//! controller flying and of the sensor dropouts; the inputs with their servo demands; position
//! error, heading, estimation error, the air and timing; the events under the 3-D view. Every
//! time pane shares one time window ([`Window`]): the last 30 s ending at the cursor in a live
//! viewer, the whole run in a file or a replay. On `sim_time`, following the newest data, with
//! the side panels collapsed (one click opens them).

use super::blueprint::{Layout, TimeViews, Window};
use super::paths;
use rerun::blueprint::components::{PanelState, PlayState};
use rerun::blueprint::{
    Blueprint, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel, Spatial3DView,
    StateTimelineView, TextLogView, TimePanel, TimeSeriesView, Vertical,
};

fn plot(name: &str, origin: &str) -> TimeSeriesView {
    TimeSeriesView::new(name).with_origin(origin)
}

/// A tracking plot: the axis' velocities and markers, and the sensor's measurement (under
/// `sensors/`, so drawn first: behind the others).
fn tracking(views: &mut TimeViews, axis: &str) -> ContainerLike {
    let origin = format!("/velocity/{axis}");
    let view = TimeSeriesView::new(format!("{axis} tracking (ft/s)"))
        .with_origin(origin.as_str())
        .with_contents([
            format!("/{}", paths::sensor(axis, "measured")),
            format!("{origin}/**"),
        ]);
    views.linked(view)
}

/// An input plot: the applied input, its markers and limits, and the servo's demand (thin and
/// faded, so the applied input reads through it). No legend: at a quarter of the width it
/// would cover a third of the plot, and the title names what is drawn.
fn input(views: &mut TimeViews, input: &str) -> ContainerLike {
    let origin = format!("/{}", paths::control(input));
    let view = TimeSeriesView::new(format!("{input} applied (deg), servo demand faded"))
        .with_origin(origin.as_str())
        .with_contents([
            format!("/{}", paths::servo_demand(input)),
            format!("{origin}/**"),
        ]);
    views.linked_quiet(view)
}

/// The air: the steady wind drawn first (faded, behind), the gusts on top.
fn air() -> TimeSeriesView {
    TimeSeriesView::new("Gust u,v,w; wind N,E,D (ft/s)")
        .with_origin(paths::AIR)
        .with_contents([
            format!("/{}/wind/**", paths::AIR),
            format!("/{}/gust/**", paths::AIR),
        ])
}

/// The row of small plots under the inputs, without legends: a three-axis plot colours its
/// axes red, green, blue in the order its title names them.
fn small_plots(views: &mut TimeViews) -> Horizontal {
    let timing_us = TimeSeriesView::new("Latency, jitter (µs)")
        .with_origin("timing")
        .with_contents(["/timing/loop_latency_us", "/timing/tick_jitter_us"]);
    let misses = TimeSeriesView::new("Deadline misses (count)")
        .with_origin("timing")
        .with_contents(["/timing/deadline_misses"]);
    let plots = [
        plot("Position error N,E,D (ft)", "position/error"),
        plot("Heading psi (deg)", paths::HEADING),
        plot("Estimate - true u,v,w (ft/s)", "estimator/error"),
        air(),
        timing_us,
        misses,
    ];
    Horizontal::new(plots.map(|p| views.linked_quiet(p)))
}

/// The pilot's view: what flies, how well, with what inputs.
fn pilot(views: &mut TimeViews) -> ContainerLike {
    let world = Spatial3DView::new("Path: target (white) and flown (blue), ft, NED")
        .with_origin(paths::WORLD);
    // Under the 3-D view, where it is wide enough to read a line of text.
    let events = TextLogView::new("Events").with_origin(paths::EVENTS);
    let left = Vertical::new([world.into(), events.into()]).with_row_shares([2.6, 1.0]);
    let right = Vertical::new(paths::AXES.iter().map(|a| tracking(views, a)));
    let top = Horizontal::new([left.into(), right.into()]).with_column_shares([1.2, 1.0]);
    let lanes = StateTimelineView::new("Controller flying, sensor dropouts").with_contents([
        format!("/{}", paths::CONTROLLER_ACTIVE),
        format!("/{}", paths::SENSORS_DROPOUT),
    ]);
    let lanes = views.linked(lanes);
    let inputs: Vec<ContainerLike> = paths::INPUTS.iter().map(|i| input(views, i)).collect();
    // The lane row is as tall as its two lanes: 24 px of title, 20 of ruler, 40 a lane, at
    // 1600x1000.
    let rows = [
        top.into(),
        lanes,
        Horizontal::new(inputs).into(),
        small_plots(views).into(),
    ];
    Vertical::new(rows)
        .with_row_shares([3.1, 0.76, 0.9, 0.9])
        .into()
}

/// The layout of a run's recording, its time panes showing `window`.
pub(super) fn run_layout(window: Window) -> Layout {
    let mut views = TimeViews::default();
    let root = pilot(&mut views);
    let blueprint = Blueprint::new(root)
        .with_auto_views(false)
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
        .with_time_panel(
            TimePanel::new()
                .with_timeline(paths::SIM_TIME)
                .with_play_state(PlayState::Following)
                .with_state(PanelState::Collapsed),
        );
    views.finish(blueprint, window)
}
