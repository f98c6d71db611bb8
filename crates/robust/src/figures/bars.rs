//! The margin figure: the disk margins of every design as grouped bars, one group per loop
//! (each input and output loop alone, then all of a side at once), one colour per design.

use super::{BAR, design_color, loop_label};
use crate::margins::{DesignMargins, Disk};
use crate::report::RobustReport;
use plots::{Bars, Corner, Figure, Panel};

/// The bar groups of one design: each input loop alone, all inputs at once, then the same
/// at the outputs.
fn groups(m: &DesignMargins) -> Vec<(String, Disk)> {
    let mut out = Vec::new();
    for side in [&m.input, &m.output] {
        for l in &side.loops {
            out.push((loop_label(side.side, l), l.disk));
        }
        let all = format!("all {} {}s at once", side.loops.len(), side.side.word());
        out.push((all, side.simultaneous.disk));
    }
    out
}

/// Grouped bars of one disk quantity, one group per loop and one colour per design (in the
/// legend if `legend`).
fn bar_panel(
    margins: &[DesignMargins],
    (title, y): (&str, &str),
    legend: bool,
    value: fn(&Disk) -> f64,
) -> Panel {
    let mut p = Panel::new(
        title,
        "loop broken at (each alone, the others closed; then all of a side at once)",
        y,
    );
    p.categories = margins
        .first()
        .map(|m| groups(m).into_iter().map(|(name, _)| name).collect())
        .unwrap_or_default();
    let mut top = 0.0_f64;
    let offset = |d: usize| (d as f64 - (margins.len() as f64 - 1.0) / 2.0) * BAR;
    for (d, m) in margins.iter().enumerate() {
        let bars: Vec<(f64, f64)> = groups(m)
            .iter()
            .enumerate()
            .map(|(g, (_, disk))| (g as f64 + offset(d), value(disk)))
            .collect();
        top = bars
            .iter()
            .map(|b| b.1)
            .filter(|v| v.is_finite())
            .fold(top, f64::max);
        p.bars.push(Bars {
            name: if legend {
                m.design.name().to_owned()
            } else {
                String::new()
            },
            color: design_color(m.design),
            width: 0.9 * BAR,
            bars,
        });
    }
    // Headroom for the legend above the tallest bar.
    p.y_range = Some((0.0, if top > 0.0 { 1.3 * top } else { 1.0 }));
    p.legend = Corner::UpperRight;
    p
}

/// The disk margins (skew σ of the report) of every design's loops, loop-at-a-time and
/// simultaneous per side: α, the disk gain margin and the disk phase margin.
pub fn margin_bars(r: &RobustReport) -> Figure {
    let skew = r.margins.first().map_or(0.0, |m| m.skew);
    let panels = vec![
        bar_panel(
            &r.margins,
            (
                "disk margin α: the loop stays stable for every gain and phase change in a disk \
                 of size α",
                "disk margin α [-]",
            ),
            true,
            |d| d.alpha,
        ),
        bar_panel(
            &r.margins,
            (
                "disk gain margin: min(1/g_min, g_max) of the disk's gain interval [g_min, g_max]",
                "disk gain margin [dB]",
            ),
            false,
            |d| d.gain_margin_db,
        ),
        bar_panel(
            &r.margins,
            (
                "disk phase margin: the phase change tolerated at once in the loop, gain 1",
                "disk phase margin [deg]",
            ),
            false,
            |d| d.phase_margin_deg,
        ),
    ];
    Figure {
        title: format!(
            "Disk margins of the nominal loops (skew σ = {skew}), model {}: per loop and design",
            r.model
        ),
        columns: 1,
        panels,
        size_px: (1500, 1350),
    }
}
