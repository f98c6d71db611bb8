//! The sweep's spread figure: every stable flight's RMS position error per design, and the
//! stable fractions at the sweep's ranges and at ±10, 20, 30 %.

use super::{BAR, design_color};
use crate::report::RobustReport;
use crate::sweep::SampleResult;
use plots::{Bars, Figure, Interval, Panel, Series, Stroke};

/// A point of the strip at design `x`: spread over ±0.3 by the golden ratio's sequence.
fn jitter(x: f64, i: usize) -> f64 {
    let golden = 0.618_033_988_749_895_f64;
    x + 0.6 * ((i as f64 * golden).fract() - 0.5)
}

/// Every stable sample's RMS position error per design, with the median and the 5–95 %
/// interval of the report; the stable fractions at the sweep's ranges and at ±10, 20, 30 %.
pub fn spread(r: &RobustReport, results: &[SampleResult]) -> Figure {
    let mut errors = Panel::new(
        "RMS position error of every stable sample's flight (dots); black bar: median, whiskers: 5 and 95 %",
        "design",
        "RMS position error [ft]",
    );
    errors.categories = r
        .designs
        .iter()
        .map(|s| {
            let flown = s.position_rms_ft.map_or(0, |d| d.count);
            format!("{} ({flown} flown)", s.design.name())
        })
        .collect();
    for (x, s) in r.designs.iter().enumerate() {
        let c = design_color(s.design);
        let values = results
            .iter()
            .filter(|res| res.design == s.design)
            .filter_map(|res| res.flight.map(|f| f.position_rms_ft));
        errors.series.push(Series {
            name: String::new(),
            color: c,
            stroke: Stroke::Dots,
            width: 3,
            points: values
                .enumerate()
                .map(|(i, v)| (jitter(x as f64, i), v))
                .collect(),
        });
        if let Some(d) = &s.position_rms_ft {
            errors.intervals.push(Interval {
                x: x as f64,
                mean: d.median,
                lo_hi: Some((d.p5, d.p95)),
                color: c,
            });
        }
    }
    let mut levels = Panel::new(
        "stable fraction of the samples: at the sweep's ranges, and every parameter ±10, 20, 30 %",
        "ranges of the identified parameters",
        "stable samples [%]",
    );
    levels.categories = std::iter::once("the sweep's ranges".to_owned())
        .chain(
            r.designs
                .first()
                .into_iter()
                .flat_map(|s| s.stable_at_levels.iter())
                .map(|l| format!("±{:.0} %", 100.0 * l.level)),
        )
        .collect();
    let n = r.designs.len() as f64;
    for (d, s) in r.designs.iter().enumerate() {
        let x0 = (d as f64 - (n - 1.0) / 2.0) * BAR;
        let fractions = std::iter::once(s.stable_fraction)
            .chain(s.stable_at_levels.iter().map(|l| l.stable_fraction));
        levels.bars.push(Bars {
            name: s.design.name().to_owned(),
            color: design_color(s.design),
            width: 0.9 * BAR,
            bars: fractions
                .enumerate()
                .map(|(g, f)| (g as f64 + x0, 100.0 * f))
                .collect(),
        });
    }
    // Headroom above 100 % for the legend.
    levels.y_range = Some((0.0, 130.0));
    Figure {
        title: format!(
            "The sweep: {} plants of model {} (Latin hypercube, seed {}), the stable ones flown \
             on scenario {} ({})",
            r.samples,
            r.model,
            r.seed,
            r.scenario,
            if r.engine == "rig" {
                "on the rig in lockstep"
            } else {
                "in process"
            }
        ),
        columns: 2,
        panels: vec![errors, levels],
        size_px: (1700, 700),
    }
}
