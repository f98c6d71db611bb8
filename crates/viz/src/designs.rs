//! The comparison's Rerun recording (`helirig compare --spawn|--save|--connect`): every design's
//! first-seed flight of every stage in one recording, one subtree per design
//! (`designs/<kind>/<stage>/…`), and a blueprint that overlays the designs per axis: a tab per
//! stage with the velocities u, v, w and the four demands, every design on each plot.

use super::blueprint::Layout;
use super::sink::{self, Sink};
use super::{RerunProperties, VizError, VizReport, paths};
use controller::Kind;
use plant::model::ix;
use record::TickRecord;
use rerun::TimeColumn;
use rerun::blueprint::components::PanelState;
use rerun::blueprint::{
    Blueprint, BlueprintPanel, Horizontal, SelectionPanel, Spatial3DView, Tabs, TimePanel,
    TimeSeriesView, Vertical,
};
use rerun::{Color, LineStrips3D, RecordingStream, RecordingStreamError, Scalars, SeriesLines};
use scenario::trajectory::Frame;
use std::time::Duration;

/// A stage of the comparison as the viewer shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stage<'a> {
    /// Its name: the tab's title and the entity path component (`designs/<kind>/<name>/…`).
    pub name: &'a str,
    /// The frame its trajectory was read in: a world-frame stage also gets a 3-D view of the
    /// flown paths and the target.
    pub frame: Frame,
}

/// One design's flight of one stage.
#[derive(Debug, Clone, Copy)]
pub struct DesignFlight<'a> {
    /// The stage.
    pub stage: Stage<'a>,
    /// The design.
    pub kind: Kind,
    /// Every tick.
    pub records: &'a [TickRecord],
}

const AXES: [(&str, usize); 3] = [("u", ix::U), ("v", ix::V), ("w", ix::W)];

fn color(k: Kind) -> Color {
    let [r, g, b] = k.display_rgb();
    Color::from_rgb(r, g, b)
}

fn view(title: &str, stage: Stage<'_>, rest: &str, reference: Option<&str>) -> TimeSeriesView {
    let mut contents: Vec<String> = Kind::ALL
        .iter()
        .map(|k| format!("/{}", paths::design(k.name(), stage.name, rest)))
        .collect();
    if let Some(r) = reference {
        contents.push(format!("/{}", paths::stage_reference(stage.name, r)));
    }
    TimeSeriesView::new(title).with_contents(contents)
}

/// The layout: a tab per stage, the velocities beside the demands, the designs overlaid.
fn blueprint(stages: &[Stage<'_>]) -> Blueprint {
    let tabs = stages.iter().map(|&stage| {
        let velocity = Vertical::new(AXES.iter().map(|(a, _)| {
            let rest = format!("velocity/{a}");
            view(
                &format!("{a} (ft/s), {}", stage.name),
                stage,
                &rest,
                Some(&rest),
            )
            .into()
        }));
        let inputs = Vertical::new(paths::INPUTS.iter().map(|i| {
            let title = format!("{i} demand (deg, limits ±30), {}", stage.name);
            view(&title, stage, &format!("control/{i}"), None).into()
        }));
        let mut columns = vec![velocity.into(), inputs.into()];
        if stage.frame == Frame::World {
            let world = Spatial3DView::new("flown paths and target (ft, NED)")
                .with_origin("/")
                .with_contents([
                    format!("/{}/**/path", paths::DESIGNS),
                    format!("/{}", paths::stage_reference(stage.name, "path")),
                ]);
            columns.insert(0, world.into());
        }
        Horizontal::new(columns).with_name(stage.name).into()
    });
    Blueprint::new(Tabs::new(tabs))
        .with_auto_views(false)
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
        .with_time_panel(TimePanel::new().with_timeline(paths::SIM_TIME))
}

fn styles(rec: &RecordingStream, stages: &[Stage<'_>]) -> Result<(), RecordingStreamError> {
    rec.set_log_time_enabled(false);
    rec.set_log_tick_enabled(false);
    for &stage in stages {
        for kind in Kind::ALL {
            let style = SeriesLines::new()
                .with_names([kind.name()])
                .with_colors([color(kind)])
                .with_widths([2.0]);
            for (a, _) in AXES {
                rec.log_static(
                    paths::design(kind.name(), stage.name, &format!("velocity/{a}")),
                    &style,
                )?;
            }
            for i in paths::INPUTS {
                rec.log_static(
                    paths::design(kind.name(), stage.name, &format!("control/{i}")),
                    &style,
                )?;
            }
        }
        let reference = SeriesLines::new()
            .with_names(["reference"])
            .with_colors([Color::from_rgb(230, 230, 230)])
            .with_widths([1.5]);
        for (a, _) in AXES {
            rec.log_static(
                paths::stage_reference(stage.name, &format!("velocity/{a}")),
                &reference,
            )?;
        }
    }
    Ok(())
}

fn column(
    rec: &RecordingStream,
    path: String,
    index: &[TimeColumn; 2],
    values: Vec<f64>,
) -> Result<(), RecordingStreamError> {
    rec.send_columns(
        path,
        index.clone(),
        Scalars::new(values).columns_of_unit_batches()?,
    )
}

fn send(rec: &RecordingStream, f: &DesignFlight<'_>) -> Result<(), RecordingStreamError> {
    let r = f.records;
    let index = [
        TimeColumn::new_duration_secs(paths::SIM_TIME, r.iter().map(|x| x.sim_time_s)),
        TimeColumn::new_sequence(paths::TICK, r.iter().map(|x| x.tick as i64)),
    ];
    let (kind, stage) = (f.kind.name(), f.stage.name);
    for (a, (axis, state)) in AXES.iter().enumerate() {
        let rest = format!("velocity/{axis}");
        let flown = r.iter().map(|x| x.true_state[*state]).collect();
        column(rec, paths::design(kind, stage, &rest), &index, flown)?;
        if f.kind == Kind::ALL[0] {
            let reference = r.iter().map(|x| x.reference_ftps[a]).collect();
            column(rec, paths::stage_reference(stage, &rest), &index, reference)?;
        }
    }
    for (i, input) in paths::INPUTS.iter().enumerate() {
        let demand = r.iter().map(|x| x.demand_rad[i].to_degrees()).collect();
        column(
            rec,
            paths::design(kind, stage, &format!("control/{input}")),
            &index,
            demand,
        )?;
    }
    if f.stage.frame == Frame::World {
        let strip = |g: fn(&TickRecord) -> [f64; 3]| -> Vec<[f32; 3]> {
            r.iter().map(|x| g(x).map(|v| v as f32)).collect()
        };
        rec.log_static(
            paths::design(kind, stage, "path"),
            &LineStrips3D::new([strip(|x| x.position_world_ft)]).with_colors([color(f.kind)]),
        )?;
        if f.kind == Kind::ALL[0] {
            rec.log_static(
                paths::stage_reference(stage, "path"),
                &LineStrips3D::new([strip(|x| x.target_world_ft)])
                    .with_colors([Color::from_rgb(230, 230, 230)]),
            )?;
        }
    }
    Ok(())
}

/// Streams `flights` to `sink` as one recording named after `info`.
///
/// # Errors
/// [`VizError`] if the sink cannot be opened, written or flushed.
pub fn stream(
    sink: &Sink,
    info: &RerunProperties,
    flights: &[DesignFlight<'_>],
) -> Result<VizReport, VizError> {
    let mut stages: Vec<Stage<'_>> = flights.iter().map(|f| f.stage).collect();
    stages.dedup();
    let opened = sink::open_with(sink, info, &|_| Layout::plain(blueprint(&stages)))?;
    let sent = styles(&opened.rec, &stages)
        .and_then(|()| flights.iter().try_for_each(|f| send(&opened.rec, f)));
    sent.map_err(|e| opened.error(e))?;
    let flushed = opened.rec.flush_with_timeout(Duration::from_secs(10));
    let ticks = flights.iter().map(|f| f.records.len() as u64).sum();
    let warning = match flushed {
        Ok(()) => None,
        Err(e) if opened.saved_to.is_some() => {
            return Err(VizError::Flush {
                target: opened.target.clone(),
                reason: e.to_string(),
            });
        }
        Err(e) => Some(format!(
            "{}: not all data reached the viewer: {e}",
            opened.target
        )),
    };
    let report = VizReport {
        dropped: 0,
        ticks,
        saved_to: opened.saved_to.clone(),
        target: opened.target.clone(),
        warning,
    };
    // Dropping the stream closes the sink (a file gets its footer).
    drop(opened);
    Ok(report)
}
