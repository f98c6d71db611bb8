//! The claim "H∞ is the most robust design", judged as `compare` judges the paper's findings:
//! two measured tests and a verdict with its reason.
//!
//! * **Parametric**: H∞'s stable fraction, with every identified parameter ±10, 20 and 30 %, is
//!   at least every other design's at each level.
//! * **Margins**: H∞'s smallest simultaneous disk margin α (the smaller of its input and output
//!   sides) is at least every other design's.
//! * **Distance**: H∞'s critical scaling (the smallest scaling of the sweep's ranges at which
//!   one of its sampled plants goes unstable) is at least every other design's.
//!
//! The claim holds (`agree`) if all three tests do; otherwise the reason names the test and the
//! design that beats H∞, and says whether H∞ leads once LQI (full-state feedback, which no
//! other design has) is set aside.

use crate::margins::DesignMargins;
use crate::summary::DesignSummary;
use controller::Kind;
use serde::{Deserialize, Serialize};

/// The claim's text.
pub const CLAIM: &str = "H∞ is the most robust design";

/// The verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Both tests hold.
    Agree,
    /// At least one fails.
    Disagree,
    /// H∞ is missing from the results.
    NotJudged,
}

impl Verdict {
    /// The word in tables.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Agree => "agree",
            Verdict::Disagree => "disagree",
            Verdict::NotJudged => "n/a",
        }
    }
}

/// One design's row of the judgement.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JudgedRow {
    /// The design.
    pub design: Kind,
    /// Stable fraction at ±10, 20, 30 %.
    pub stable_fraction_at_levels: Vec<f64>,
    /// Simultaneous disk margin α at the plant inputs.
    pub input_alpha: f64,
    /// Simultaneous disk margin α at the outputs u, v, w.
    pub output_alpha: f64,
    /// The sweep's critical scaling (∞: none lost stability).
    #[serde(with = "crate::json_f64")]
    pub critical_scale: f64,
}

impl JudgedRow {
    /// The smaller of the two sides' simultaneous α.
    pub fn alpha(&self) -> f64 {
        self.input_alpha.min(self.output_alpha)
    }
}

/// The judged claim.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Finding {
    /// [`CLAIM`].
    pub claim: String,
    /// The verdict.
    pub verdict: Verdict,
    /// Why, in words, with the numbers.
    pub reason: String,
    /// Per design.
    pub rows: Vec<JudgedRow>,
}

/// Judges [`CLAIM`] on the sweep's `summaries` and the designs' `margins` (same designs).
pub fn judge(summaries: &[DesignSummary], margins: &[DesignMargins]) -> Finding {
    let rows: Vec<JudgedRow> = summaries
        .iter()
        .filter_map(|s| {
            let m = margins.iter().find(|m| m.design == s.design)?;
            Some(JudgedRow {
                design: s.design,
                stable_fraction_at_levels: s
                    .stable_at_levels
                    .iter()
                    .map(|l| l.stable_fraction)
                    .collect(),
                input_alpha: m.input.simultaneous.disk.alpha,
                output_alpha: m.output.simultaneous.disk.alpha,
                critical_scale: s.critical_scale,
            })
        })
        .collect();
    let (verdict, reason) = verdict(&rows);
    Finding {
        claim: CLAIM.to_owned(),
        verdict,
        reason,
        rows,
    }
}

fn pct(levels: &[f64]) -> String {
    let v: Vec<String> = levels
        .iter()
        .map(|f| format!("{:.1} %", 100.0 * f))
        .collect();
    v.join(" / ")
}

fn verdict(rows: &[JudgedRow]) -> (Verdict, String) {
    let Some(h) = rows.iter().find(|r| r.design == Kind::Hinf) else {
        return (Verdict::NotJudged, "no H∞ design in the results".into());
    };
    let others = || rows.iter().filter(|r| r.design != Kind::Hinf);
    let beats_fraction = others().find(|o| {
        o.stable_fraction_at_levels
            .iter()
            .zip(&h.stable_fraction_at_levels)
            .any(|(a, b)| a > b)
    });
    let beats_margin = others().max_by(|a, b| a.alpha().total_cmp(&b.alpha()));
    let beats_margin = beats_margin.filter(|o| o.alpha() > h.alpha());
    let beats_scale = others()
        .max_by(|a, b| a.critical_scale.total_cmp(&b.critical_scale))
        .filter(|o| o.critical_scale > h.critical_scale);
    let mut why = Vec::new();
    if let Some(o) = beats_fraction {
        why.push(format!(
            "{} stays stable more often than H∞ at ±10/20/30 % ({} against {})",
            o.design.name(),
            pct(&o.stable_fraction_at_levels),
            pct(&h.stable_fraction_at_levels)
        ));
    }
    if let Some(o) = beats_margin {
        why.push(format!(
            "{} has the larger simultaneous disk margin (α = {:.3} against H∞'s {:.3})",
            o.design.name(),
            o.alpha(),
            h.alpha()
        ));
    }
    if let Some(o) = beats_scale {
        why.push(format!(
            "{} keeps stability to a wider scaling of the ranges ({:.3}× against H∞'s {:.3}×)",
            o.design.name(),
            o.critical_scale,
            h.critical_scale
        ));
    }
    if why.is_empty() {
        let reason = format!(
            "H∞ is stable at least as often as every design at ±10/20/30 % ({}), has the \
             largest simultaneous disk margin (α = {:.3}) and the widest critical scaling \
             ({:.3}×)",
            pct(&h.stable_fraction_at_levels),
            h.alpha(),
            h.critical_scale
        );
        (Verdict::Agree, reason)
    } else {
        let state_feedback_aside = rows
            .iter()
            .filter(|r| r.design != Kind::Lqi)
            .collect::<Vec<_>>();
        if h_leads(h, &state_feedback_aside) {
            why.push(
                "among the designs that measure only u, v, w (LQI measures the full state), H∞ \
                 leads every test"
                    .into(),
            );
        }
        (Verdict::Disagree, why.join("; "))
    }
}

/// Whether H∞ is at least every one of `rows` on all three tests.
fn h_leads(h: &JudgedRow, rows: &[&JudgedRow]) -> bool {
    rows.iter().all(|o| {
        o.stable_fraction_at_levels
            .iter()
            .zip(&h.stable_fraction_at_levels)
            .all(|(a, b)| a <= b)
            && o.alpha() <= h.alpha()
            && o.critical_scale <= h.critical_scale
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(design: Kind, fractions: [f64; 3], alpha: [f64; 2], scale: f64) -> JudgedRow {
        JudgedRow {
            design,
            stable_fraction_at_levels: fractions.to_vec(),
            input_alpha: alpha[0],
            output_alpha: alpha[1],
            critical_scale: scale,
        }
    }

    #[test]
    fn hinf_leading_every_test_agrees_and_one_loss_disagrees_naming_the_winner() {
        let h = row(Kind::Hinf, [1.0, 0.9, 0.5], [0.7, 0.9], 2.0);
        let h2 = row(Kind::H2, [1.0, 0.8, 0.4], [0.6, 0.7], 1.5);
        assert_eq!(verdict(&[h.clone(), h2.clone()]).0, Verdict::Agree);
        // LQI: a larger smallest α (0.8 > H∞'s 0.7), the rest no better.
        let lqi = row(Kind::Lqi, [1.0, 0.9, 0.5], [1.1, 0.8], 2.0);
        let (v, why) = verdict(&[lqi, h.clone(), h2.clone()]);
        assert_eq!(v, Verdict::Disagree);
        assert!(
            why.contains("lqi has the larger simultaneous disk margin"),
            "{why}"
        );
        assert!(why.contains("H∞ leads every test"), "{why}");
        // H2 stable more often at one level: H∞ does not lead even without LQI.
        let h2_better = row(Kind::H2, [1.0, 0.95, 0.4], [0.6, 0.7], 1.5);
        let (v, why) = verdict(&[h, h2_better]);
        assert_eq!(v, Verdict::Disagree);
        assert!(why.contains("h2 stays stable more often"), "{why}");
        assert!(!why.contains("leads every test"), "{why}");
        assert_eq!(verdict(&[h2]).0, Verdict::NotJudged);
    }
}
