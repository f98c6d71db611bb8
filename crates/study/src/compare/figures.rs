//! The report's figures, in the manner of the paper: velocity tracking per axis and the control
//! inputs with the ±30° lines for each design, the helix (top view and altitude) with the
//! reference and every design's flown path, the comparison of all designs per velocity (the
//! paper's Fig. 12), and the seed spread of every metric. Drawn from the first seed's traces and
//! the report; written as PNG and SVG by the `plots` crate.

use super::series::Trace;
use super::{Report, RunResult};
use crate::findings::Stage;
use controller::Kind;
use plots::{Corner, Figure, HLine, Interval, Panel, Rgb, Series, Stroke};
use std::path::{Path, PathBuf};

/// The colour of design `k` (the project's one palette, [`Kind::display_rgb`]).
pub(crate) fn design_color(k: Kind) -> Rgb {
    let [r, g, b] = k.display_rgb();
    Rgb(r, g, b)
}
const REFERENCE: Rgb = Rgb(0, 0, 0);
const LIMIT: Rgb = Rgb(214, 39, 40);
const AXES: [&str; 3] = ["u", "v", "w"];
const INPUTS: [&str; 4] = ["lat", "lon", "ped", "col"];
const TIME: &str = "time t [s]";

fn trace(results: &[RunResult], stage: Stage, kind: Kind) -> Option<&Trace> {
    results
        .iter()
        .find(|r| r.key.seed_index == 0 && r.key.stage == stage && r.key.controller == kind)
        .and_then(|r| r.trace.as_ref())
}

fn series(t: &Trace, name: &str, color: Rgb, stroke: Stroke, y: impl Fn(usize) -> f64) -> Series {
    Series {
        name: name.to_owned(),
        color,
        stroke,
        width: 2,
        points: (0..t.t_s.len()).map(|i| (t.t_s[i], y(i))).collect(),
    }
}

fn stage_title(stage: Stage) -> &'static str {
    match stage {
        Stage::Steps => "velocity steps",
        Stage::HelixBody => "helix, body-frame references",
        Stage::HelixWorld => "helix, world-frame target",
        Stage::HelixLight => "helix, light turbulence",
        Stage::HelixModerate => "helix, moderate turbulence",
        Stage::HelixSevere => "helix, severe turbulence",
    }
}

const PAPER_STAGES: [Stage; 2] = [Stage::Steps, Stage::HelixBody];

/// Velocity tracking of one design: u, v, w (rows) on the steps and the helix (columns).
pub fn tracking(results: &[RunResult], kind: Kind, seed: u64) -> Figure {
    let mut panels = Vec::new();
    for (a, axis) in AXES.iter().enumerate() {
        for stage in PAPER_STAGES {
            let mut p = Panel::new(
                &format!("{axis}, {}", stage_title(stage)),
                TIME,
                &format!("{axis} [ft/s]"),
            );
            if let Some(t) = trace(results, stage, kind) {
                p.series
                    .push(series(t, "reference", REFERENCE, Stroke::Dashed, |i| {
                        t.reference_ftps[i][a]
                    }));
                p.series.push(series(
                    t,
                    kind.name(),
                    design_color(kind),
                    Stroke::Solid,
                    |i| t.true_ftps[i][a],
                ));
            }
            p.legend = Corner::LowerRight;
            panels.push(p);
        }
    }
    Figure {
        title: format!(
            "{}: velocity tracking (true velocity), seed {seed}",
            kind.name()
        ),
        columns: 2,
        panels,
        size_px: (1400, 1000),
    }
}

/// The control law's demand of one design, with the ±30° limits: inputs (rows) on the steps and
/// the helix (columns).
pub fn inputs(results: &[RunResult], kind: Kind, seed: u64) -> Figure {
    let mut panels = Vec::new();
    for (i, input) in INPUTS.iter().enumerate() {
        for stage in PAPER_STAGES {
            let mut p = Panel::new(
                &format!("δ{input}, {}", stage_title(stage)),
                TIME,
                &format!("δ{input} demand [deg]"),
            );
            if let Some(t) = trace(results, stage, kind) {
                p.series.push(series(
                    t,
                    kind.name(),
                    design_color(kind),
                    Stroke::Solid,
                    |k| t.demand_deg[k][i],
                ));
            }
            for (y, name) in [(30.0, "±30° limit"), (-30.0, "")] {
                p.hlines.push(HLine {
                    y,
                    name: name.to_owned(),
                    color: LIMIT,
                });
            }
            p.legend = Corner::LowerRight;
            panels.push(p);
        }
    }
    Figure {
        title: format!(
            "{}: control inputs (the law's demand before the ±30° limit), seed {seed}",
            kind.name()
        ),
        columns: 2,
        panels,
        size_px: (1400, 1150),
    }
}

/// The helix flown as a world-frame target: top view (east, north) and altitude, the target and
/// every design's flown path.
pub fn helix(results: &[RunResult], seed: u64) -> Figure {
    let mut top = Panel::new("top view", "east [ft]", "north [ft]");
    let mut alt = Panel::new("altitude", TIME, "altitude −down [ft]");
    top.equal_aspect = true;
    for kind in Kind::ALL {
        if let Some(t) = trace(results, Stage::HelixWorld, kind) {
            let path = (0..t.t_s.len())
                .map(|i| (t.position_world_ft[i][1], t.position_world_ft[i][0]))
                .collect();
            top.series
                .push(Series::line(kind.name(), design_color(kind), path));
            alt.series.push(series(
                t,
                kind.name(),
                design_color(kind),
                Stroke::Solid,
                |i| -t.position_world_ft[i][2],
            ));
        }
    }
    // The target last, on top of the flown paths.
    if let Some(t) = trace(results, Stage::HelixWorld, Kind::Lqi) {
        let target = (0..t.t_s.len())
            .map(|i| (t.target_world_ft[i][1], t.target_world_ft[i][0]))
            .collect();
        top.series.push(Series {
            stroke: Stroke::Dashed,
            ..Series::line("target", REFERENCE, target)
        });
        alt.series
            .push(series(t, "target", REFERENCE, Stroke::Dashed, |i| {
                -t.target_world_ft[i][2]
            }));
    }
    alt.legend = Corner::UpperLeft;
    Figure {
        title: format!("helix as a world-frame target flown with guidance, seed {seed}"),
        columns: 2,
        panels: vec![top, alt],
        size_px: (1400, 700),
    }
}

/// The paper's Fig. 12: every design on one axis per velocity, on `stage`.
pub fn comparison(results: &[RunResult], stage: Stage, seed: u64) -> Figure {
    let panels = AXES
        .iter()
        .enumerate()
        .map(|(a, axis)| {
            let mut p = Panel::new(&format!("{axis} velocity"), TIME, &format!("{axis} [ft/s]"));
            if let Some(t) = trace(results, stage, Kind::Lqi) {
                p.series
                    .push(series(t, "reference", REFERENCE, Stroke::Dashed, |i| {
                        t.reference_ftps[i][a]
                    }));
            }
            for kind in Kind::ALL {
                if let Some(t) = trace(results, stage, kind) {
                    p.series.push(series(
                        t,
                        kind.name(),
                        design_color(kind),
                        Stroke::Solid,
                        |i| t.true_ftps[i][a],
                    ));
                }
            }
            p.legend = Corner::LowerRight;
            p
        })
        .collect();
    Figure {
        title: format!(
            "all designs, {} (as the paper's Fig. 12), true velocity, seed {seed}",
            stage_title(stage)
        ),
        columns: 1,
        panels,
        size_px: (1400, 1200),
    }
}

/// What a metric's axis is called.
fn metric_name(metric: &str) -> &str {
    match metric {
        "max_abs_demand_deg" => "max |demand|",
        "rms_error_ftps" => "rms error",
        "overshoot_pct" => "overshoot",
        "steady_state_error_ftps" => "steady-state error",
        "window_rms_u_ftps" => "rms u error",
        "position_error_ft" => "position error",
        other => other,
    }
}

/// A spread panel: per design each seed's value (dots), the mean (black bar), the interval.
fn spread_panel(title: &str, y_label: &str, designs: &[(Kind, Vec<f64>)]) -> Panel {
    let mut p = Panel::new(title, "design", y_label);
    p.categories = Kind::ALL.iter().map(|k| k.name().to_owned()).collect();
    for (design, values) in designs {
        let x = Kind::ALL.iter().position(|k| k == design).unwrap_or(0) as f64;
        let c = design_color(*design);
        p.series.push(Series {
            name: String::new(),
            color: c,
            stroke: Stroke::Dots,
            width: 4,
            points: values.iter().map(|v| (x, *v)).collect(),
        });
        if let Some(s) = crate::findings::spread::Spread::of(values) {
            p.intervals.push(Interval {
                x,
                mean: s.mean,
                lo_hi: s.lo.zip(s.hi),
                color: c,
            });
        }
    }
    p
}

/// The seed spread of every quantity the findings judge, and of the world-frame helix's
/// position error.
pub fn spread(report: &Report) -> Figure {
    let mut panels: Vec<Panel> = Vec::new();
    let mut seen = Vec::new();
    for f in &report.findings {
        for q in &f.quantities {
            let title = format!("{} {} ({})", metric_name(&f.metric), q.label, f.metric);
            if seen.contains(&title) {
                continue;
            }
            seen.push(title.clone());
            let designs: Vec<(Kind, Vec<f64>)> = q
                .designs
                .iter()
                .map(|d| (d.design, d.values.iter().flatten().copied().collect()))
                .collect();
            let y = format!("{} {} [{}]", metric_name(&f.metric), q.label, q.unit);
            let mut p = spread_panel(&title, &y, &designs);
            if f.metric == "max_abs_demand_deg" {
                p.hlines.push(HLine {
                    y: 30.0,
                    name: "30° limit".to_owned(),
                    color: LIMIT,
                });
                p.legend = Corner::UpperLeft;
            }
            panels.push(p);
        }
    }
    let world: Vec<(Kind, Vec<f64>)> = Kind::ALL
        .iter()
        .map(|&k| {
            let runs = report.runs.iter().filter(|r| r.controller == k);
            let world = runs.filter(|r| r.stage == Stage::HelixWorld);
            (
                k,
                world
                    .map(|r| r.metrics.position_error_ft.rms_horizontal)
                    .collect(),
            )
        })
        .collect();
    panels.push(spread_panel(
        "position error, helix world target (extra)",
        "rms horizontal position error [ft]",
        &world,
    ));
    Figure {
        title: format!(
            "seed spread over {} seeds: each seed (dots), mean (black bar) and 95 % interval",
            report.flights.seeds.len()
        ),
        columns: 4,
        panels,
        size_px: (1800, 1700),
    }
}

/// Every figure of the report with its file stem.
pub fn all(report: &Report, results: &[RunResult]) -> Vec<(String, Figure)> {
    let seed = report.flights.seeds.first().copied().unwrap_or_default();
    let mut v = vec![
        (
            "comparison-steps".to_owned(),
            comparison(results, Stage::Steps, seed),
        ),
        (
            "comparison-helix".to_owned(),
            comparison(results, Stage::HelixBody, seed),
        ),
        ("helix-world".to_owned(), helix(results, seed)),
        ("seed-spread".to_owned(), spread(report)),
    ];
    if let Some(fig) = super::turbulence::figure(report) {
        v.push(("turbulence".to_owned(), fig));
    }
    for kind in Kind::ALL {
        v.push((
            format!("tracking-{}", kind.name()),
            tracking(results, kind, seed),
        ));
        v.push((
            format!("inputs-{}", kind.name()),
            inputs(results, kind, seed),
        ));
    }
    v
}

/// Writes every figure to `dir` as `<stem>.png` and `<stem>.svg`; returns the PNG paths.
///
/// # Errors
/// [`plots::PlotError`].
pub fn write(
    dir: &Path,
    report: &Report,
    results: &[RunResult],
) -> Result<Vec<PathBuf>, plots::PlotError> {
    let mut written = Vec::new();
    for (stem, fig) in all(report, results) {
        let png = dir.join(format!("{stem}.png"));
        plots::write_png(&fig, &png)?;
        plots::write_svg(&fig, &dir.join(format!("{stem}.svg")))?;
        written.push(png);
    }
    Ok(written)
}
