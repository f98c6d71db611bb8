//! The text tables of `helirig margins` and `helirig robust`, and the report directory
//! ([`write_dir`]: report.json, report.md and the figures).

use crate::RobustError;
use crate::figures::{FigureInputs, Written};
use crate::margins::{DesignMargins, LoopMargins, SideReport, Simultaneous};
use crate::report::RobustReport;
use crate::summary::{DesignSummary, Distribution};
use std::fmt::Write as _;
use std::path::Path;

/// The report directory's folder of figures.
pub const FIGURES_DIR: &str = "figures";

fn num(v: f64, decimals: usize) -> String {
    if v.is_finite() {
        format!("{v:.decimals$}")
    } else if v.is_nan() {
        "-".into()
    } else {
        "inf".into()
    }
}

fn freq(v: Option<f64>) -> String {
    v.map_or_else(|| "-".into(), |w| num(w, 3))
}

fn loop_row(out: &mut String, side: &str, l: &LoopMargins) {
    let d = &l.disk;
    let _ = writeln!(
        out,
        "  {side:<3} {:<4} {:>8} {:>9} {:>8} {:>9} {:>7} {:>15} {:>7} {:>8} {:>8} {:>7}",
        l.name,
        num(l.gain_margin, 3),
        freq(l.phase_crossover_rad_s),
        num(l.phase_margin_deg, 1),
        freq(l.gain_crossover_rad_s),
        num(d.alpha, 4),
        format!("[{}, {}]", num(d.gain_min, 3), num(d.gain_max, 3)),
        num(d.phase_margin_deg, 1),
        num(d.frequency_rad_s, 3),
        num(l.delay_margin_s, 4),
        num(l.delay_margin_samples, 2),
    );
}

fn simultaneous_row(out: &mut String, side: &str, s: &Simultaneous) {
    let d = &s.disk;
    let _ = writeln!(
        out,
        "  {side:<6} simultaneous: α {} gains [{}, {}] phase ±{}° at {} rad/s (μ peak {}, \
         full-block α {})",
        num(d.alpha, 4),
        num(d.gain_min, 3),
        num(d.gain_max, 3),
        num(d.phase_margin_deg, 1),
        num(d.frequency_rad_s, 3),
        num(s.mu_peak, 3),
        num(s.unstructured_alpha, 4),
    );
}

/// The margins of every design: per loop, then the simultaneous margins per side.
pub fn margins_text(margins: &[DesignMargins]) -> String {
    let mut out = String::new();
    for m in margins {
        let _ = writeln!(
            out,
            "{} (closed loop {} states, largest |pole| {:.4}; disk skew {})",
            m.design.name(),
            m.closed_loop_states,
            m.spectral_radius,
            m.skew
        );
        let _ = writeln!(
            out,
            "  at  loop       GM  ω_pc r/s   PM deg  ω_gc r/s  disk α   gain interval DPM deg \
             ω_d r/s  delay s  samples"
        );
        let sides: [(&str, &SideReport); 2] = [("in", &m.input), ("out", &m.output)];
        for (word, side) in sides {
            for l in &side.loops {
                loop_row(&mut out, word, l);
            }
        }
        simultaneous_row(&mut out, "input", &m.input.simultaneous);
        simultaneous_row(&mut out, "output", &m.output.simultaneous);
        out.push('\n');
    }
    out
}

fn dist(d: Option<&Distribution>) -> String {
    d.map_or_else(
        || "-".into(),
        |d| format!("{:.2} [{:.2}, {:.2}]", d.median, d.p5, d.p95),
    )
}

fn design_row(out: &mut String, s: &DesignSummary) {
    let levels: Vec<String> = s
        .stable_at_levels
        .iter()
        .map(|l| format!("{:5.1}", 100.0 * l.stable_fraction))
        .collect();
    let _ = writeln!(
        out,
        "{:<6} {:>7.1} {:>20} {:>9} {:>22} {:>22} {:>9}",
        s.design.name(),
        100.0 * s.stable_fraction,
        levels.join(" "),
        s.diverged_flights,
        dist(s.position_rms_ft.as_ref()),
        dist(s.input_rms_deg.as_ref()),
        num(s.critical_scale, 3),
    );
}

/// The parameters of `values` farthest from their nominal values (relative), at most five:
/// the report's JSON has them all.
fn farthest(r: &RobustReport, values: &std::collections::BTreeMap<String, f64>) -> Vec<String> {
    let mut off: Vec<(f64, String)> = r
        .params
        .iter()
        .filter_map(|p| {
            let v = *values.get(&p.name)?;
            let rel = (v - p.nominal) / p.nominal.abs().max(f64::MIN_POSITIVE);
            Some((rel, format!("{} {:+.0} %", p.name, 100.0 * rel)))
        })
        .collect();
    off.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
    off.into_iter().take(5).map(|(_, s)| s).collect()
}

/// The sweep's table per design, each design's worst sample, and the verdict.
pub fn robust_text(r: &RobustReport) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{} plants of {} ({} uncertain parameters), Latin hypercube seed {}, flown {} on {}",
        r.samples,
        r.model,
        r.params.len(),
        r.seed,
        r.engine,
        r.scenario
    );
    let _ = writeln!(
        out,
        "design stable%  stable% ±10/20/30 % diverged   pos. RMS ft med [5,95] input RMS deg med [5,95] crit.scale"
    );
    for s in &r.designs {
        design_row(&mut out, s);
    }
    out.push('\n');
    for s in &r.designs {
        if let Some(w) = &s.worst {
            let values = farthest(r, &w.values);
            let _ = writeln!(
                out,
                "{} worst: sample {} ({}), |pole| {:.4}; farthest off: {}",
                s.design.name(),
                w.sample,
                w.why,
                w.spectral_radius,
                values.join(", ")
            );
        }
    }
    let f = &r.finding;
    let _ = writeln!(out, "\n{}: {} — {}", f.claim, f.verdict.word(), f.reason);
    out
}

/// Writes `report.json`, the figures (`figures/*.png|svg`, [`crate::figures`]) and `report.md`
/// (the tables with the figures, and `command` that made them) to `dir`; returns the figures.
///
/// # Errors
/// [`RobustError::Write`], and [`RobustError::Margins`] from a loop's curve.
pub fn write_dir(
    dir: &Path,
    report: &RobustReport,
    inputs: &FigureInputs,
    command: &str,
) -> Result<Vec<Written>, RobustError> {
    let err = |path: &Path, reason: String| RobustError::Write {
        path: path.to_owned(),
        reason,
    };
    std::fs::create_dir_all(dir).map_err(|e| err(dir, e.to_string()))?;
    let json = serde_json::to_string_pretty(report).map_err(|e| err(dir, e.to_string()))?;
    let path = dir.join("report.json");
    std::fs::write(&path, json).map_err(|e| err(&path, e.to_string()))?;
    let figures = crate::figures::write(&dir.join(FIGURES_DIR), report, inputs)?;
    let link = |stem: &str| {
        figures.iter().find(|f| f.stem == stem).map_or_else(String::new, |f| {
            format!(
                "![{caption}]({FIGURES_DIR}/{stem}.png)\n\n*{caption}* ([SVG]({FIGURES_DIR}/{stem}.svg))\n\n",
                caption = f.caption,
                stem = f.stem
            )
        })
    };
    let md = format!(
        "# helirig robust: {} on model {}\n\nMade by `{command}`.\n\n## Margins of the nominal \
         loops\n\n```text\n{}```\n\n{}{}## Uncertain plants\n\n```text\n{}```\n\n{}",
        report.scenario,
        report.model,
        margins_text(&report.margins),
        link("margins"),
        link("nyquist-worst-loops"),
        robust_text(report),
        link("sweep-spread"),
    );
    let path = dir.join("report.md");
    std::fs::write(&path, md).map_err(|e| err(&path, e.to_string()))?;
    Ok(figures)
}
