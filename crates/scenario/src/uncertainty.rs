//! A scenario's `[uncertainty]`: relative ranges that widen whole groups of the model's
//! parameters (a model file's sections, every identified parameter, or the control
//! derivatives), and the uncertain parameters they and the model file's own ranges give.
//!
//! ```toml
//! [uncertainty]
//! all = 0.2      # every identified parameter (every section but [trim]) ±20 %
//! rotor = 0.3    # and the [rotor] section's ±30 %
//! ```
//!
//! A parameter's range is the hull of its own (from the model file) and of every group's that
//! holds it: groups widen, they never narrow.

use plant::ModelParams;
use plant::params::{ParamEntry, Section};
use plant::uncertain::{Spread, spread_interval};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A group of parameters a scenario may widen at once.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Group {
    /// Every identified parameter: every section but `[trim]` (the flight condition).
    All,
    /// The control derivatives, whatever their section: Alat, Alon, Blat, Blon, Clon, Dlat,
    /// Zcol, Nped, Ncol.
    Control,
    /// `[trim]`.
    Trim,
    /// `[fuselage]`.
    Fuselage,
    /// `[rotor]`.
    Rotor,
    /// `[stabilizer_bar]`.
    StabilizerBar,
    /// `[heave]`.
    Heave,
    /// `[yaw]`.
    Yaw,
    /// `[hover_coupling]` (hover structure only).
    HoverCoupling,
}

/// The control derivatives' keys (`section.name`).
const CONTROL: [&str; 9] = [
    "rotor.alat",
    "rotor.alon",
    "rotor.blat",
    "rotor.blon",
    "stabilizer_bar.clon",
    "stabilizer_bar.dlat",
    "heave.zcol",
    "yaw.nped",
    "hover_coupling.ncol",
];

impl Group {
    /// The name in the file.
    pub fn name(self) -> &'static str {
        match self {
            Group::All => "all",
            Group::Control => "control",
            Group::Trim => Section::Trim.name(),
            Group::Fuselage => Section::Fuselage.name(),
            Group::Rotor => Section::Rotor.name(),
            Group::StabilizerBar => Section::StabilizerBar.name(),
            Group::Heave => Section::Heave.name(),
            Group::Yaw => Section::Yaw.name(),
            Group::HoverCoupling => Section::HoverCoupling.name(),
        }
    }

    /// Whether the parameter belongs to this group.
    pub fn holds(self, p: &ParamEntry) -> bool {
        let section = match self {
            Group::All => return p.section != Section::Trim,
            Group::Control => return CONTROL.contains(&p.dotted().as_str()),
            Group::Trim => Section::Trim,
            Group::Fuselage => Section::Fuselage,
            Group::Rotor => Section::Rotor,
            Group::StabilizerBar => Section::StabilizerBar,
            Group::Heave => Section::Heave,
            Group::Yaw => Section::Yaw,
            Group::HoverCoupling => Section::HoverCoupling,
        };
        p.section == section
    }
}

/// `[uncertainty]`: each group's relative half-width (0.2 is ±20 % of each |value|).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct UncertaintySettings {
    /// Group → relative half-width, in [0, 1).
    pub groups: BTreeMap<Group, f64>,
}

impl UncertaintySettings {
    /// Every identified parameter ±`fraction` (the [`Group::All`] group alone).
    pub fn all(fraction: f64) -> Self {
        Self {
            groups: BTreeMap::from([(Group::All, fraction)]),
        }
    }

    /// What is wrong, if anything: (the group's key, the message). A fraction must be finite,
    /// ≥ 0 and below 1 (so a time constant stays positive).
    pub fn problem(&self) -> Option<(String, String)> {
        self.groups.iter().find_map(|(g, &f)| {
            (!(f.is_finite() && (0.0..1.0).contains(&f))).then(|| {
                (
                    g.name().to_owned(),
                    format!("{f} must be a relative half-width in [0, 1) (0.2 is ±20 %)"),
                )
            })
        })
    }

    /// The uncertain parameters of `model`: each with a range wider than a point, from the
    /// model file or a group, in the file's order.
    pub fn ranges(&self, model: &ModelParams) -> Vec<UncertainParam> {
        model
            .parameters()
            .iter()
            .filter_map(|e| {
                let [mut lo, mut hi] = e.param.interval();
                for (g, &f) in &self.groups {
                    if g.holds(e) {
                        let [glo, ghi] = spread_interval(e.param.value, Some(Spread::Relative(f)));
                        lo = lo.min(glo);
                        hi = hi.max(ghi);
                    }
                }
                (hi > lo).then(|| UncertainParam::of(e, [lo, hi]))
            })
            .collect()
    }
}

/// One uncertain parameter: its key, nominal value and interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UncertainParam {
    /// `section.name`.
    pub name: String,
    /// The nominal value (what the designs are built on).
    pub nominal: f64,
    /// Its interval, `lo ≤ nominal ≤ hi`, `lo < hi`.
    pub range: [f64; 2],
    /// Whether it must stay positive (a time constant).
    pub positive: bool,
}

impl UncertainParam {
    fn of(e: &ParamEntry, range: [f64; 2]) -> Self {
        Self {
            name: e.dotted(),
            nominal: e.param.value,
            range,
            positive: e.must_be_positive(),
        }
    }
}
