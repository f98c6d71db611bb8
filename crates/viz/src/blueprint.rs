//! Sending a layout with view properties that Rerun 0.36's Rust blueprint builder has no
//! method for: the time axis of a time series or state timeline view (`TimeAxis`: linked to
//! the shared window, and that window's range). The builder's blueprint is sent into a memory
//! sink; the properties are logged into a second one and re-addressed to the blueprint's
//! store; both go to the recording with `RecordingStream::send_blueprint`, activated as the
//! builder would activate them.

use rerun::blueprint::{Blueprint, BlueprintActivation, ContainerLike};
use rerun::datatypes::{TimeInt, TimeRange, TimeRangeBoundary};
use rerun::external::re_sdk_types::blueprint::archetypes::{PlotLegend, TimeAxis};
use rerun::external::re_sdk_types::blueprint::components::LinkAxis;
use rerun::log::LogMsg;
use rerun::{AsComponents as _, RecordingStream, RecordingStreamBuilder, RecordingStreamResult};
use rerun::{SerializedComponentBatch, blueprint::components::TimeRange as TimeRangeComponent};

/// What the time panes show.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Window {
    /// The last `seconds` of simulated time, ending at the time cursor (a live view: it
    /// follows the newest tick, and no half of a plot is empty).
    Last {
        /// The window's length, s.
        seconds: f64,
    },
    /// The whole run, whatever the cursor (a run that has ended: a file, a replay).
    WholeRun,
}

/// A live viewer's window: the last 30 s.
pub const LIVE_WINDOW: Window = Window::Last { seconds: 30.0 };

impl Window {
    /// The time range of the shared time axis, on the `sim_time` (nanosecond) timeline.
    fn range(self) -> TimeRange {
        match self {
            Window::Last { seconds } => TimeRange {
                start: TimeRangeBoundary::CursorRelative(TimeInt((-seconds * 1e9) as i64)),
                end: TimeRangeBoundary::CursorRelative(TimeInt(0)),
            },
            Window::WholeRun => TimeRange {
                start: TimeRangeBoundary::Infinite,
                end: TimeRangeBoundary::Infinite,
            },
        }
    }
}

/// Rerun's shared pseudo-view (`GLOBAL_VIEW_ID` in `re_viewer_context` 0.36): views whose time
/// axis is linked to the global one read its range from this view's `TimeAxis`.
const GLOBAL_VIEW: &str = "view/5c0dca6a-e63f-9cf7-f657-2602590474cc";

/// A blueprint and the properties to add to it, by blueprint entity path.
pub(crate) struct Layout {
    blueprint: Blueprint,
    properties: Vec<(String, Vec<SerializedComponentBatch>)>,
}

impl Layout {
    /// A blueprint without extra properties.
    pub(crate) fn plain(blueprint: Blueprint) -> Self {
        Self {
            blueprint,
            properties: Vec::new(),
        }
    }
}

/// Collects the time views of a layout as it is built.
#[derive(Default)]
pub(crate) struct TimeViews {
    properties: Vec<(String, Vec<SerializedComponentBatch>)>,
}

impl TimeViews {
    /// `view`, with its time axis linked to the shared window.
    pub(crate) fn linked(&mut self, view: impl Into<ContainerLike>) -> ContainerLike {
        let view = view.into();
        if let ContainerLike::View(v) = &view {
            let axis = TimeAxis::new().with_link(LinkAxis::LinkToGlobal);
            let path = format!("{}/TimeAxis", v.blueprint_path());
            self.properties.push((path, axis.as_serialized_batches()));
        }
        view
    }

    /// `view` linked as [`TimeViews::linked`], without a legend: a small pane whose legend
    /// would cover its data names its series in its title instead.
    pub(crate) fn linked_quiet(&mut self, view: impl Into<ContainerLike>) -> ContainerLike {
        let view = self.linked(view);
        if let ContainerLike::View(v) = &view {
            let legend = PlotLegend::new().with_visible(false);
            let path = format!("{}/PlotLegend", v.blueprint_path());
            self.properties.push((path, legend.as_serialized_batches()));
        }
        view
    }

    /// The layout: `blueprint`, its linked views, and the shared window.
    pub(crate) fn finish(mut self, blueprint: Blueprint, window: Window) -> Layout {
        let axis = TimeAxis::new().with_view_range(TimeRangeComponent(window.range()));
        self.properties.push((
            format!("{GLOBAL_VIEW}/TimeAxis"),
            axis.as_serialized_batches(),
        ));
        Layout {
            blueprint,
            properties: self.properties,
        }
    }
}

/// Sends `layout` to `rec` and makes it the active and default blueprint. Nothing is sent to a
/// disabled stream (`RERUN=off`).
pub(crate) fn send(rec: &RecordingStream, layout: &Layout) -> RecordingStreamResult<()> {
    if !rec.is_enabled() {
        // `RERUN=off`: the builder's own memory sink would be off too (and it expects data).
        return Ok(());
    }
    let (mem, storage) = RecordingStreamBuilder::new("helirig").memory()?;
    let activation = BlueprintActivation {
        make_active: true,
        make_default: true,
    };
    layout.blueprint.send(&mem, activation)?;
    let mut msgs = storage.take();
    let Some(command) = msgs.iter().find_map(|m| match m {
        LogMsg::BlueprintActivationCommand(c) => Some(c.clone()),
        _ => None,
    }) else {
        return Ok(());
    };
    let id = command.blueprint_id.clone();
    msgs.retain(|m| m.store_id() == &id && !matches!(m, LogMsg::BlueprintActivationCommand(_)));
    let (props, props_storage) = RecordingStreamBuilder::new("helirig").memory()?;
    props.set_time_sequence("blueprint", 0);
    for (path, batches) in &layout.properties {
        props.log_serialized_batches(path.as_str(), false, batches.iter().cloned())?;
    }
    for mut m in props_storage.take() {
        if matches!(m, LogMsg::ArrowMsg(..)) {
            m.set_store_id(id.clone());
            msgs.push(m);
        }
    }
    rec.send_blueprint(msgs, command);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_live_window_ends_at_the_cursor_and_a_finished_run_is_whole() {
        let live = LIVE_WINDOW.range();
        assert_eq!(
            live.start,
            TimeRangeBoundary::CursorRelative(TimeInt(-30_000_000_000))
        );
        assert_eq!(live.end, TimeRangeBoundary::CursorRelative(TimeInt(0)));
        let whole = Window::WholeRun.range();
        assert_eq!(
            (whole.start, whole.end),
            (TimeRangeBoundary::Infinite, TimeRangeBoundary::Infinite)
        );
    }

    #[test]
    fn linked_views_and_the_window_are_properties_of_the_blueprint() {
        let mut views = TimeViews::default();
        let a = views.linked(rerun::blueprint::TimeSeriesView::new("a"));
        let b = views.linked(rerun::blueprint::StateTimelineView::new("b"));
        let paths: Vec<String> = [&a, &b]
            .iter()
            .filter_map(|c| match c {
                ContainerLike::View(v) => Some(format!("{}/TimeAxis", v.blueprint_path())),
                _ => None,
            })
            .collect();
        let layout = views.finish(
            Blueprint::new(rerun::blueprint::Vertical::new([a, b])),
            LIVE_WINDOW,
        );
        let props: Vec<&str> = layout.properties.iter().map(|(p, _)| p.as_str()).collect();
        assert_eq!(props.len(), 3);
        assert_eq!(
            &props[..2],
            &paths.iter().map(String::as_str).collect::<Vec<_>>()[..]
        );
        assert!(props[2].ends_with("/TimeAxis") && props[2].starts_with(GLOBAL_VIEW));
    }
}
