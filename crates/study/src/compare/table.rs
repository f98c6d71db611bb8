//! The comparison as text: each finding with its definition, its numbers per design (mean and
//! 95 % interval over the seeds), its verdict and, where it disagrees, the reason found; then
//! the world-frame position error per design.

use super::Report;
use crate::findings::judge::{FindingRow, QuantityRow};
use crate::findings::spread::Spread;
use crate::findings::{Stage, metrics::definition};
use std::fmt::Write as _;

/// A number with three significant digits or so.
pub fn num(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() {
        format!("{x}")
    } else if a >= 100.0 {
        format!("{x:.0}")
    } else if a >= 10.0 {
        format!("{x:.1}")
    } else if a >= 1.0 {
        format!("{x:.2}")
    } else {
        format!("{x:.3}")
    }
}

/// `mean [lo, hi]`, or `mean` for one seed, or `-`.
pub fn spread(s: Option<&Spread>) -> String {
    match s {
        None => "-".to_owned(),
        Some(Spread {
            mean,
            lo: Some(lo),
            hi: Some(hi),
            ..
        }) => format!("{} [{}, {}]", num(*mean), num(*lo), num(*hi)),
        Some(s) => num(s.mean),
    }
}

/// "holds on 7 of 8 seeds (0.88)".
pub(crate) fn fraction(f: &FindingRow) -> String {
    match f.fraction {
        Some(x) => format!(
            "holds on {} of {} seeds ({x:.2})",
            f.seeds_holding, f.seeds_judged
        ),
        None => "not judged (a flight is missing or too short)".to_owned(),
    }
}

fn quantity_line(q: &QuantityRow) -> String {
    let mut line = format!("    {:<14}", format!("{} {}", q.label, q.unit));
    for d in &q.designs {
        let _ = write!(
            line,
            "  {} {:<22}",
            d.design.name(),
            spread(d.spread.as_ref())
        );
    }
    line.trim_end().to_owned()
}

fn finding(out: &mut String, n: usize, f: &FindingRow) {
    let _ = writeln!(out, "{n:>2}  {}  [{}]", f.claim, f.source);
    let _ = writeln!(out, "    metric    {}: {}", f.metric, f.definition);
    let _ = writeln!(out, "    test      {}", f.test);
    for q in &f.quantities {
        let _ = writeln!(out, "{}", quantity_line(q));
    }
    let _ = writeln!(out, "    verdict   {}: {}", f.verdict.word(), fraction(f));
    if let Some(r) = &f.reason {
        let _ = writeln!(out, "    reason    {r}");
    }
}

/// The whole report as text.
pub fn text(r: &Report) -> String {
    let fl = &r.flights;
    let mut out = String::new();
    let _ = writeln!(out, "paper: {}", r.paper);
    let seeds = match (fl.seeds.first(), fl.seeds.last()) {
        (Some(a), Some(b)) => format!("seeds {a}..={b} ({})", fl.seeds.len()),
        _ => "no seeds".to_owned(),
    };
    let _ = writeln!(
        out,
        "flown: {} ({} s) and {} ({} s) with body-frame references, the helix also as a \
         world-frame target; model {}, noise {}, {seeds}, engine {}; each number is the mean \
         [95 % interval] over the seeds\n",
        fl.steps_scenario,
        fl.steps_duration_s,
        fl.helix_scenario,
        fl.helix_duration_s,
        fl.model,
        if fl.noise { "on" } else { "off" },
        fl.engine
    );
    for (i, f) in r.findings.iter().enumerate() {
        finding(&mut out, i + 1, f);
        out.push('\n');
    }
    let _ = writeln!(
        out,
        "{} of {} findings judged agree with the paper\n",
        r.agree, r.judged
    );
    let _ = writeln!(
        out,
        "helix as a world-frame target with guidance ({}):",
        definition("position_error_ft")
    );
    let _ = writeln!(
        out,
        "controller  rms horizontal ft         final horizontal ft       rms error u / v / w ft/s"
    );
    for [design, rms_h, final_h, rms] in position_rows(r) {
        let _ = writeln!(out, "{design:<10}  {rms_h:<24}  {final_h:<24}  {rms}");
    }
    if let Some((levels, rows)) = super::turbulence::rows(r) {
        let _ = writeln!(
            out,
            "\nthe world-frame helix in Dryden turbulence at {} ft: rms horizontal position \
             error ft / largest |demand| deg",
            num(r.flights.turbulence_altitude_ft)
        );
        let _ = write!(out, "{:<10}", "controller");
        for l in &levels {
            let _ = write!(out, "  {l:<38}");
        }
        out.push('\n');
        for (design, cells) in rows {
            let _ = write!(out, "{design:<10}");
            for c in cells {
                let _ = write!(out, "  {c:<38}");
            }
            out.push('\n');
        }
        if let Some((design, rms)) = super::turbulence::best_in(r, Stage::HelixModerate) {
            let _ = writeln!(
                out,
                "in moderate turbulence {design} holds the helix best (rms horizontal {rms} ft)"
            );
        }
    }
    if let Some((header, rows)) = super::safety::table(r) {
        let _ = writeln!(
            out,
            "\nthe safety net's default limits on these flights (worst over the runs / limit; \
             a trip is a false alarm)"
        );
        for row in std::iter::once(header).chain(rows) {
            let line: Vec<String> = row.iter().map(|c| format!("{c:<20}")).collect();
            let _ = writeln!(out, "{}", line.join(" ").trim_end());
        }
    }
    out
}

/// The world-frame helix per design, as text cells: design, rms and final horizontal position
/// error (spreads), rms velocity error u / v / w (means). The text and markdown tables both
/// print these.
pub(crate) fn position_rows(r: &Report) -> impl Iterator<Item = [String; 4]> + '_ {
    r.designs
        .iter()
        .filter(|d| d.stage == Stage::HelixWorld)
        .map(|d| {
            let rms: Vec<String> = d
                .rms_error_ftps
                .iter()
                .map(|s| s.as_ref().map_or("-".into(), |s| num(s.mean)))
                .collect();
            [
                d.controller.name().to_owned(),
                spread(d.position_rms_horizontal_ft.as_ref()),
                spread(d.position_final_horizontal_ft.as_ref()),
                rms.join(" / "),
            ]
        })
}
