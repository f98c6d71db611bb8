//! `report.md`: the verdict table, the position error of the world-frame helix, the metrics'
//! definitions and the figures, a page that opens on its own next to its `figures/`.

use super::Report;
use super::table::spread;
use crate::findings::Stage;
use crate::findings::judge::FindingRow;
use std::fmt::Write as _;

/// A table cell: `|` escaped.
fn cell(text: &str) -> String {
    text.replace('|', "\\|")
}

/// The claimed design's numbers of a finding, then those it is compared with:
/// "hinf: u 0.098 [0.035, 0.160] ft/s; w …; vs h2: u …".
fn claimed(f: &FindingRow) -> String {
    std::iter::once(f.design)
        .chain(f.versus.iter().copied())
        .map(|design| {
            let values: Vec<String> = f
                .quantities
                .iter()
                .filter_map(|q| {
                    let d = q.designs.iter().find(|d| d.design == design)?;
                    Some(format!(
                        "{} {} {}",
                        q.label,
                        spread(d.spread.as_ref()),
                        q.unit
                    ))
                })
                .collect();
            format!("{}: {}", design.name(), values.join("; "))
        })
        .collect::<Vec<_>>()
        .join("; vs ")
}

/// The verdict table in Markdown: one row per finding.
pub(crate) fn verdict_table(r: &Report) -> String {
    let mut out = String::from(
        "| # | the paper (where) | test on one seed | measured (mean [95 % interval]) | holds on | verdict | reason found where it disagrees |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for (i, f) in r.findings.iter().enumerate() {
        let holds = match f.fraction {
            Some(x) => format!("{}/{} ({x:.2})", f.seeds_holding, f.seeds_judged),
            None => "-".to_owned(),
        };
        let _ = writeln!(
            out,
            "| {} | {} ({}) | {} | {} | {} | **{}** | {} |",
            i + 1,
            cell(&f.claim),
            f.source,
            cell(&f.test),
            cell(&claimed(f)),
            holds,
            f.verdict.word(),
            cell(f.reason.as_deref().unwrap_or(""))
        );
    }
    out
}

/// The world-frame helix's position error per design, in Markdown.
pub(crate) fn position_table(r: &Report) -> String {
    let mut out = String::from(
        "| design | rms horizontal [ft] | final horizontal [ft] | rms error u / v / w [ft/s] |\n|---|---|---|---|\n",
    );
    for [design, rms_h, final_h, rms] in super::table::position_rows(r) {
        let _ = writeln!(out, "| {design} | {rms_h} | {final_h} | {rms} |");
    }
    out
}

/// The whole page; `figures` are the PNG files' names relative to the page.
pub fn page(r: &Report, figures: &[String], command: &str) -> String {
    let fl = &r.flights;
    let mut out = String::new();
    let _ = writeln!(out, "# helirig compare: the paper's findings, measured\n");
    let _ = writeln!(out, "Paper: {}.\n", r.paper);
    let _ = writeln!(
        out,
        "Made by `{command}`: every design flown on `{}` ({} s) and `{}` ({} s) with \
         body-frame velocity references (the paper's runs), and on the helix once more as a \
         world-frame target with guidance; model `{}`, noise {}, seeds {:?}, engine `{}`. \
         A verdict is *agree* when the test holds on more than half of the seeds.\n",
        fl.steps_scenario,
        fl.steps_duration_s,
        fl.helix_scenario,
        fl.helix_duration_s,
        fl.model,
        if fl.noise { "on" } else { "off" },
        fl.seeds,
        fl.engine
    );
    let _ = writeln!(out, "## Verdicts: {} of {} agree\n", r.agree, r.judged);
    out.push_str(&verdict_table(r));
    let _ = writeln!(out, "\n## The helix as a world-frame target (extra)\n");
    out.push_str(&position_table(r));
    if let Some((levels, rows)) = super::turbulence::rows(r) {
        let _ = writeln!(
            out,
            "\n## The helix in turbulence (beyond the paper)\n\nDryden turbulence (MIL-F-8785C) at \
             {} ft; each cell: rms horizontal position error [ft] / largest |demand| [deg], mean \
             [95 % interval] over the seeds.\n",
            r.flights.turbulence_altitude_ft
        );
        let _ = writeln!(out, "| design | {} |", levels.join(" | "));
        let _ = writeln!(out, "|---|{}", "---|".repeat(levels.len()));
        for (design, cells) in rows {
            let _ = writeln!(out, "| {design} | {} |", cells.join(" | "));
        }
        if let Some((design, rms)) = super::turbulence::best_in(r, Stage::HelixModerate) {
            let _ = writeln!(
                out,
                "\nIn moderate turbulence **{design}** holds the helix best (rms horizontal {rms} ft)."
            );
        }
    }
    if let Some((header, rows)) = super::safety::table(r) {
        let _ = writeln!(
            out,
            "\n## The safety net on these flights (beyond the paper)\n\nEach run's records through \
             the envelope monitor with the default `[safety]` limits; a trip would be a false \
             alarm. Each cell: the worst over the stage's runs / the limit.\n"
        );
        let _ = writeln!(out, "| {} |", header.join(" | "));
        let _ = writeln!(out, "|{}", "---|".repeat(header.len()));
        for row in rows {
            let _ = writeln!(out, "| {} |", row.join(" | "));
        }
    }
    let _ = writeln!(out, "\n## Metrics\n");
    for d in &r.definitions {
        let _ = writeln!(out, "- `{}`: {}", d.name, d.definition);
    }
    let _ = writeln!(
        out,
        "\n## Figures (first seed; the spread over all seeds)\n"
    );
    for f in figures {
        let _ = writeln!(out, "![{f}]({f})\n");
    }
    out
}
