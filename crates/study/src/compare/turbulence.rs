//! The comparison beyond the paper: every design on the world-frame helix in calm air and in
//! light, moderate and severe Dryden turbulence (`helirig compare --turbulence …`): the rows of
//! its table and its figure (position error and input use against the turbulence level).

use super::Report;
use super::figures::design_color;
use super::table::spread;
use crate::findings::Stage;
use controller::Kind;
use plots::{Figure, Interval, Panel, Series};

/// The stages of `r` on the world-frame helix, calm first, then by turbulence level; fewer than
/// two: no turbulence was flown.
fn helix_stages(r: &Report) -> Vec<Stage> {
    r.flights
        .stages
        .iter()
        .copied()
        .filter(|s| *s == Stage::HelixWorld || s.turbulence().is_some())
        .collect()
}

/// One design's cells of the turbulence table: its name and a cell per level.
pub(crate) type DesignCells = (String, Vec<String>);

fn level_name(s: Stage) -> String {
    s.turbulence()
        .map_or_else(|| "calm".to_owned(), |t| format!("{t:?}").to_lowercase())
}

/// The turbulence levels flown (calm first) and, per design, one cell per level: the rms
/// horizontal position error and the largest |demand| (spreads). `None` without turbulence
/// stages. The text and markdown tables both print these.
pub(crate) fn rows(r: &Report) -> Option<(Vec<String>, Vec<DesignCells>)> {
    let stages = helix_stages(r);
    if stages.len() < 2 {
        return None;
    }
    let levels = stages.iter().map(|s| level_name(*s)).collect();
    let rows = Kind::ALL
        .iter()
        .map(|&k| {
            let cells = stages
                .iter()
                .map(|&stage| {
                    r.designs
                        .iter()
                        .find(|d| d.stage == stage && d.controller == k)
                        .map_or_else(
                            || "-".to_owned(),
                            |d| {
                                format!(
                                    "{} / {}",
                                    spread(d.position_rms_horizontal_ft.as_ref()),
                                    spread(d.max_abs_demand_deg.as_ref())
                                )
                            },
                        )
                })
                .collect();
            (k.name().to_owned(), cells)
        })
        .collect();
    Some((levels, rows))
}

/// The design with the smallest mean rms horizontal position error on `stage`, and that rms.
pub(crate) fn best_in(r: &Report, stage: Stage) -> Option<(String, String)> {
    r.designs
        .iter()
        .filter(|d| d.stage == stage)
        .filter_map(|d| Some((d, d.position_rms_horizontal_ft.as_ref()?.mean)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(d, _)| {
            (
                d.controller.name().to_owned(),
                spread(d.position_rms_horizontal_ft.as_ref()),
            )
        })
}

/// One panel of the figure: a quantity of each of `designs` against the turbulence level.
fn panel(
    r: &Report,
    stages: &[Stage],
    designs: &[Kind],
    (title, y_label): (&str, &str),
    quantity: fn(&super::report::DesignStage) -> Option<&crate::findings::spread::Spread>,
) -> Panel {
    let mut p = Panel::new(title, "turbulence (Dryden, MIL-F-8785C)", y_label);
    p.categories = stages.iter().map(|s| level_name(*s)).collect();
    for &k in designs {
        // Each design a little to the side of the level, in the paper's order.
        let n = Kind::ALL.iter().position(|x| *x == k).unwrap_or(0);
        let dx = (n as f64 - 2.0) * 0.16;
        let c = design_color(k);
        let mut line = Vec::new();
        for (x, &stage) in stages.iter().enumerate() {
            let spread = r
                .designs
                .iter()
                .find(|d| d.stage == stage && d.controller == k)
                .and_then(quantity);
            if let Some(s) = spread {
                let x = x as f64 + dx;
                line.push((x, s.mean));
                p.intervals.push(Interval {
                    x,
                    mean: s.mean,
                    lo_hi: s.lo.zip(s.hi),
                    color: c,
                });
            }
        }
        p.series.push(Series::line(k.name(), c, line));
    }
    p
}

/// Position error and largest |demand| of every design against the turbulence level (mean and
/// 95 % interval over the seeds); the position error once more without LQGI, whose filter does
/// not know the air and which otherwise sets the scale. `None` without turbulence stages.
pub fn figure(r: &Report) -> Option<Figure> {
    let stages = helix_stages(r);
    if stages.len() < 2 {
        return None;
    }
    let position = "rms horizontal position error [ft]";
    let without_lqgi: Vec<Kind> = Kind::ALL.into_iter().filter(|k| *k != Kind::Lqgi).collect();
    Some(Figure {
        title: format!(
            "every design on the world-frame helix in turbulence at {} ft: mean and 95 % interval \
             over {} seeds",
            r.flights.turbulence_altitude_ft,
            r.flights.seeds.len()
        ),
        columns: 3,
        panels: vec![
            panel(
                r,
                &stages,
                &Kind::ALL,
                ("position error, every design", position),
                |d| d.position_rms_horizontal_ft.as_ref(),
            ),
            panel(
                r,
                &stages,
                &without_lqgi,
                ("position error, without LQGI", position),
                |d| d.position_rms_horizontal_ft.as_ref(),
            ),
            panel(
                r,
                &stages,
                &Kind::ALL,
                ("input use", "largest |demand| [deg]"),
                |d| d.max_abs_demand_deg.as_ref(),
            ),
        ],
        size_px: (2100, 700),
    })
}
