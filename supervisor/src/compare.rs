//! `helirig compare`: every built-in design flown on one scenario by the rig in lockstep (four
//! real processes each, deterministic for the seed), side by side with what the paper says of
//! the same design.

use crate::launch::{self, LaunchError, RunRequest};
use crate::summary::{Inputs, RunSummary};
use controller::Kind;
use plant::sim::INPUT_LIMIT_RAD;
use serde::Serialize;

/// What Mahmoud & Koesdwiady (2012) report of a design on the helix (§4, Figs. 4–12). The paper
/// gives no numbers, only whether the control effort stays within ±30° and how it tracks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct PaperVerdict {
    /// The control effort stays within the ±30° limits (eq. 23).
    pub within_limits: bool,
    /// The paper's words on the tracking, with its figures.
    pub remark: &'static str,
}

/// The paper's verdict on `kind`.
pub fn paper(kind: Kind) -> PaperVerdict {
    let (within_limits, remark) = match kind {
        Kind::Lqi => (true, "acceptable tracking (Figs. 4, 5)"),
        Kind::Lqgi => (
            false,
            "beyond the limits; tracks worse than LQI (Figs. 7, 8)",
        ),
        Kind::H2 => (true, "acceptable, overshoot in u and v (Figs. 9, 12)"),
        Kind::Hinf => (
            true,
            "larger steady-state error in u and w than H2, v almost perfect (Figs. 10, 12)",
        ),
        Kind::Mixed => (
            true,
            "u deviates about twice as much over 10-20 s and 70-100 s (Figs. 11, 12)",
        ),
    };
    PaperVerdict {
        within_limits,
        remark,
    }
}

/// One design's flight.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CompareRow {
    /// The design.
    pub controller: Kind,
    /// Whether the control law's demand (before the plant's ±30° limit) stayed within it: the
    /// paper's criterion, which it applies to the law's output.
    pub within_limits: bool,
    /// The paper's verdict on the same design.
    pub paper: PaperVerdict,
    /// The run's summary (the `--summary-json` contract).
    pub summary: RunSummary,
}

fn largest(i: &Inputs) -> f64 {
    [i.lat, i.lon, i.ped, i.col]
        .into_iter()
        .fold(0.0, |m, v| m.max(v.abs()))
}

/// Flies `base`'s scenario once per design in [`Kind::ALL`], unattended
/// ([`RunRequest::unattended`]), with `sink` naming each run's Rerun stream.
///
/// # Errors
/// The first [`LaunchError`]: a design that cannot be built or a run that fails.
pub fn compare(
    base: &RunRequest,
    mut sink: impl FnMut(Kind) -> crate::viz::Sink,
) -> Result<Vec<CompareRow>, LaunchError> {
    let mut rows = Vec::with_capacity(Kind::ALL.len());
    for kind in Kind::ALL {
        let mut req = RunRequest::unattended(base.config.clone(), base.exe.clone());
        req.config.controller.kind = kind;
        req.config.controller.command = None;
        req.config.controller.named = None;
        req.config.swaps.clear();
        req.sink = sink(kind);
        let report = launch::run(&req)?;
        let summary = report.summary;
        rows.push(CompareRow {
            controller: kind,
            within_limits: largest(&summary.max_abs_demand_rad) <= INPUT_LIMIT_RAD,
            paper: paper(kind),
            summary,
        });
    }
    Ok(rows)
}

/// The comparison as a table.
pub fn table(rows: &[CompareRow]) -> String {
    let deg = |r: f64| r.to_degrees();
    let mut out = String::from(
        "controller  rms error u / v / w ft/s   position error rms / final ft (horiz., vert.)   \
         max |demand| lat / lon / ped / col deg   saturated   within ±30°: here / paper   \
         the paper on the tracking\n",
    );
    for r in rows {
        let s = &r.summary;
        let d = &s.max_abs_demand_rad;
        let yes = |b: bool| if b { "yes" } else { "no" };
        out.push_str(&format!(
            "{:<10}  {:6.3} {:6.3} {:6.3}        {:7.2} / {:7.2}  {:6.2} / {:6.2}                \
             {:6.2} {:6.2} {:6.2} {:6.2}             {:5.1} %     {:>3} / {:<3}                 {}\n",
            r.controller.name(),
            s.rms_error.u,
            s.rms_error.v,
            s.rms_error.w,
            s.position_error_ft.rms_horizontal,
            s.position_error_ft.final_horizontal,
            s.position_error_ft.rms_vertical,
            s.position_error_ft.final_vertical,
            deg(d.lat),
            deg(d.lon),
            deg(d.ped),
            deg(d.col),
            100.0 * s.saturated_fraction,
            yes(r.within_limits),
            yes(r.paper.within_limits),
            r.paper.remark,
        ));
    }
    let agree = rows
        .iter()
        .filter(|r| r.within_limits == r.paper.within_limits)
        .count();
    out.push_str(&format!(
        "on the limits, {agree} of {} designs agree with the paper",
        rows.len()
    ));
    out
}
