//! The model parameter file: the R-50 stability derivatives, time constants and trim, read with
//! serde from TOML (`deny_unknown_fields`) and validated with the line of every value kept. Any
//! parameter may carry a range ([`crate::uncertain`]); [`ModelParams::parameters`] lists them
//! by section and [`ModelParams::with_values`] sets some to other values (a perturbed plant).

use crate::config_file::ConfigFileError as ModelFileError;
use crate::uncertain::Param;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use toml::Spanned;

/// A section (TOML table) of a model file: the groups its parameters come in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Section {
    /// `[trim]`: the trim velocity.
    Trim,
    /// `[fuselage]`: fuselage force and moment derivatives.
    Fuselage,
    /// `[rotor]`: main-rotor flapping (τf, coupling and control derivatives).
    Rotor,
    /// `[stabilizer_bar]`: the stabilizer bar (τs, Clon, Dlat).
    StabilizerBar,
    /// `[heave]`: Zw, Zcol.
    Heave,
    /// `[yaw]`: yaw and the yaw damper.
    Yaw,
    /// `[hover_coupling]`: the hover structure's extra terms.
    HoverCoupling,
}

impl Section {
    /// Every section, in the file's order.
    pub const ALL: [Section; 7] = [
        Section::Trim,
        Section::Fuselage,
        Section::Rotor,
        Section::StabilizerBar,
        Section::Heave,
        Section::Yaw,
        Section::HoverCoupling,
    ];

    /// The table's name in the file.
    pub fn name(self) -> &'static str {
        match self {
            Section::Trim => "trim",
            Section::Fuselage => "fuselage",
            Section::Rotor => "rotor",
            Section::StabilizerBar => "stabilizer_bar",
            Section::Heave => "heave",
            Section::Yaw => "yaw",
            Section::HoverCoupling => "hover_coupling",
        }
    }
}

/// One parameter of a model file with where it sits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamEntry {
    /// Its section.
    pub section: Section,
    /// Its key in the section (Mettler's symbol, lower case, or a name with its unit).
    pub name: &'static str,
    /// Its value and range.
    pub param: Param,
}

impl ParamEntry {
    /// `section.name`, as errors and reports name it.
    pub fn dotted(&self) -> String {
        format!("{}.{}", self.section.name(), self.name)
    }

    /// Whether the value must stay positive (the time constants τf and τs).
    pub fn must_be_positive(&self) -> bool {
        matches!(self.name, "tau_f_s" | "tau_s_s")
    }
}

/// Which equations the parameters feed (see docs/model.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StructureName {
    /// Mettler's full hover structure: needs the `[hover_coupling]` table.
    Hover,
    /// The paper's cruise eqs. (1)–(6): no `[hover_coupling]` table.
    Cruise,
}

/// A table's parameters with their names, for validation and listing.
type Fields<'a> = Vec<(&'static str, &'a Spanned<Param>)>;

/// Declares a table of parameters that keep their source spans, and lists its fields for
/// validation, listing and setting, so a field is named once.
macro_rules! param_table {
    ($(#[$meta:meta])* $name:ident { $($(#[$fmeta:meta])* $field:ident),* $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name { $($(#[$fmeta])* pub $field: Spanned<Param>,)* }
        impl $name {
            fn fields(&self) -> Fields<'_> {
                vec![$((stringify!($field), &self.$field)),*]
            }
            fn field_mut(&mut self, name: &str) -> Option<&mut Spanned<Param>> {
                match name {
                    $(stringify!($field) => Some(&mut self.$field),)*
                    _ => None,
                }
            }
        }
    };
}

param_table!(
    /// Trim body velocity about which the model is linearized (hover: all zero).
    Trim {
        /// Forward trim velocity, ft/s.
        u0_ftps,
        /// Lateral trim velocity, ft/s.
        v0_ftps,
        /// Vertical trim velocity, ft/s.
        w0_ftps,
    }
);

param_table!(
    /// Fuselage force and moment derivatives (Mettler's symbols).
    Fuselage {
        /// Xu, 1/s.
        xu,
        /// Xa, ft/s² per rad.
        xa,
        /// Yv, 1/s.
        yv,
        /// Yb, ft/s² per rad.
        yb,
        /// Lu, rad/s² per ft/s.
        lu,
        /// Lv, rad/s² per ft/s.
        lv,
        /// Lb, 1/s².
        lb,
        /// Mu, rad/s² per ft/s.
        mu,
        /// Mv, rad/s² per ft/s.
        mv,
        /// Ma, 1/s².
        ma,
    }
);

param_table!(
    /// Main-rotor flapping dynamics (the τf equations for a and b).
    Rotor {
        /// Flapping time constant τf, s (must be positive).
        tau_f_s,
        /// Ab, rad/rad.
        ab,
        /// Ac, rad/rad.
        ac,
        /// Ba, rad/rad.
        ba,
        /// Bd, rad/rad.
        bd,
        /// Alat, rad/rad.
        alat,
        /// Alon, rad/rad.
        alon,
        /// Blat, rad/rad.
        blat,
        /// Blon, rad/rad.
        blon,
    }
);

param_table!(
    /// Stabilizer-bar dynamics (the τs equations for c and d).
    StabilizerBar {
        /// Stabilizer-bar time constant τs, s (must be positive).
        tau_s_s,
        /// Clon, rad/rad.
        clon,
        /// Dlat, rad/rad.
        dlat,
    }
);

param_table!(
    /// Heave derivatives present in both structures.
    Heave {
        /// Zw, 1/s.
        zw,
        /// Zcol, ft/s² per rad.
        zcol,
    }
);

param_table!(
    /// Yaw dynamics with the yaw-damper feedback state r_fb.
    Yaw {
        /// Nr, 1/s.
        nr,
        /// Nrfb, 1/s.
        nrfb,
        /// Nped, rad/s² per rad.
        nped,
        /// Kr, 1/s.
        kr,
        /// Krfb, 1/s.
        krfb,
    }
);

param_table!(
    /// Terms of Mettler's hover structure that the paper's cruise equations omit.
    HoverCoupling {
        /// Za, ft/s² per rad.
        za,
        /// Zb, ft/s² per rad.
        zb,
        /// Zr, ft/s per rad.
        zr,
        /// Nv, rad/s² per ft/s (flagged in the shipped set).
        nv,
        /// Np, 1/s.
        np,
        /// Nw, rad/s² per ft/s (flagged in the shipped set).
        nw,
        /// Ncol, rad/s² per rad.
        ncol,
    }
);

/// A whole model file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelParams {
    /// Short name, shown everywhere the model is.
    pub name: String,
    /// One plain sentence of provenance, printed by every command that shows the model.
    pub source: String,
    /// Which equations to assemble.
    pub structure: Spanned<StructureName>,
    /// Gravitational acceleration, ft/s².
    pub gravity_ftps2: Spanned<f64>,
    /// Trim velocity.
    pub trim: Trim,
    /// Fuselage derivatives.
    pub fuselage: Fuselage,
    /// Main-rotor flapping.
    pub rotor: Rotor,
    /// Stabilizer bar.
    pub stabilizer_bar: StabilizerBar,
    /// Heave.
    pub heave: Heave,
    /// Yaw and yaw damper.
    pub yaw: Yaw,
    /// Hover-only coupling terms; required for `structure = "hover"`, refused for `"cruise"`.
    pub hover_coupling: Option<HoverCoupling>,
}

/// The largest magnitude a parameter may have. The R-50's largest is 166 (Lb, 1/s²); the bound
/// keeps every entry of A and B (a parameter divided by a time constant, at most) finite: a
/// value of 1e308 passed the finiteness check and gave an infinite A (found by fuzzing,
/// `crates/plant/tests/plant/model_fuzz.rs`).
pub const MAX_PARAMETER_MAGNITUDE: f64 = 1e6;

/// The shortest time constant, s (the R-50's are 0.046 and 0.34 s).
pub const MIN_TIME_CONSTANT_S: f64 = 1e-6;

/// Why value `v` of parameter `name` is out of [`MAX_PARAMETER_MAGNITUDE`] or
/// [`MIN_TIME_CONSTANT_S`], if it is.
fn out_of_bounds(name: &str, v: f64) -> Option<String> {
    if v.abs() > MAX_PARAMETER_MAGNITUDE {
        return Some(format!(
            "{v} is beyond ±{MAX_PARAMETER_MAGNITUDE:e} (the model's matrices would overflow)"
        ));
    }
    let time_constant = matches!(name, "tau_f_s" | "tau_s_s");
    (time_constant && v < MIN_TIME_CONSTANT_S).then(|| {
        format!("{v} s is shorter than {MIN_TIME_CONSTANT_S:e} s (its inverse would overflow)")
    })
}

impl ModelParams {
    /// Parses and validates a model file; `path` is only used in error messages.
    ///
    /// # Errors
    /// [`ModelFileError::Parse`] for TOML, unknown, missing or mistyped fields;
    /// [`ModelFileError::Invalid`] for non-finite values, non-positive time constants or gravity,
    /// values beyond [`MAX_PARAMETER_MAGNITUDE`] or time constants below [`MIN_TIME_CONSTANT_S`],
    /// and a `[hover_coupling]` table that does not match `structure`.
    pub fn parse(text: &str, path: &str) -> Result<Self, ModelFileError> {
        let params: Self =
            toml::from_str(text).map_err(|e| ModelFileError::toml(text, path, &e))?;
        params.validate(text, path)?;
        Ok(params)
    }

    fn validate(&self, text: &str, path: &str) -> Result<(), ModelFileError> {
        let invalid = |field: String, span: std::ops::Range<usize>, message: String| {
            ModelFileError::invalid(text, path, field, span.start, message)
        };
        let g = *self.gravity_ftps2.get_ref();
        if !(g.is_finite() && g > 0.0) {
            return Err(invalid(
                "gravity_ftps2".to_owned(),
                self.gravity_ftps2.span(),
                format!("{g} must be a positive finite number"),
            ));
        }
        for (section, fields) in self.sections() {
            for (name, spanned) in fields {
                let entry = ParamEntry {
                    section,
                    name,
                    param: *spanned.get_ref(),
                };
                let fail = |message: String| Err(invalid(entry.dotted(), spanned.span(), message));
                if let Some(message) = entry.param.problem() {
                    return fail(message);
                }
                let [lo, _] = entry.param.interval();
                if entry.must_be_positive() && lo <= 0.0 {
                    let v = entry.param.value;
                    return fail(if lo == v {
                        format!("{v} must be positive")
                    } else {
                        format!("{v} must be positive over its whole range (it reaches {lo})")
                    });
                }
                // The value and both ends of its range: a perturbed plant is built from them.
                let [lo, hi] = entry.param.interval();
                for v in [entry.param.value, lo, hi] {
                    if let Some(message) = out_of_bounds(name, v) {
                        return fail(message);
                    }
                }
            }
        }
        let structure = *self.structure.get_ref();
        match (structure, &self.hover_coupling) {
            (StructureName::Hover, None) => Err(invalid(
                "hover_coupling".to_owned(),
                self.structure.span(),
                "structure = \"hover\" needs a [hover_coupling] table".to_owned(),
            )),
            (StructureName::Cruise, Some(_)) => Err(invalid(
                "hover_coupling".to_owned(),
                self.structure.span(),
                "structure = \"cruise\" (the paper's eqs. 1-6) has no [hover_coupling] terms; remove the table or use structure = \"hover\"".to_owned(),
            )),
            _ => Ok(()),
        }
    }
}

impl ModelParams {
    /// Each section present with its parameters, in the file's order.
    fn sections(&self) -> Vec<(Section, Fields<'_>)> {
        let mut out = vec![
            (Section::Trim, self.trim.fields()),
            (Section::Fuselage, self.fuselage.fields()),
            (Section::Rotor, self.rotor.fields()),
            (Section::StabilizerBar, self.stabilizer_bar.fields()),
            (Section::Heave, self.heave.fields()),
            (Section::Yaw, self.yaw.fields()),
        ];
        if let Some(h) = &self.hover_coupling {
            out.push((Section::HoverCoupling, h.fields()));
        }
        out
    }

    /// Every parameter of the file (gravity, a constant, aside), section by section in the
    /// file's order, with its value and range.
    pub fn parameters(&self) -> Vec<ParamEntry> {
        self.sections()
            .into_iter()
            .flat_map(|(section, fields)| {
                fields.into_iter().map(move |(name, p)| ParamEntry {
                    section,
                    name,
                    param: *p.get_ref(),
                })
            })
            .collect()
    }

    /// These parameters with `values` (keyed `section.name`) in place of their nominal values,
    /// ranges dropped from the ones set: a perturbed plant.
    ///
    /// # Errors
    /// A sentence naming the first key that is no parameter of this file (or of its
    /// structure), or a value that is not finite or makes a time constant non-positive.
    pub fn with_values(&self, values: &BTreeMap<String, f64>) -> Result<Self, String> {
        let mut out = self.clone();
        for (key, &v) in values {
            let slot = key
                .split_once('.')
                .and_then(|(section, name)| match section {
                    "trim" => out.trim.field_mut(name),
                    "fuselage" => out.fuselage.field_mut(name),
                    "rotor" => out.rotor.field_mut(name),
                    "stabilizer_bar" => out.stabilizer_bar.field_mut(name),
                    "heave" => out.heave.field_mut(name),
                    "yaw" => out.yaw.field_mut(name),
                    "hover_coupling" => out.hover_coupling.as_mut()?.field_mut(name),
                    _ => None,
                });
            let Some(slot) = slot else {
                return Err(format!(
                    "{key:?} is not a parameter of model {:?} (parameters are named section.name, e.g. rotor.ab)",
                    self.name
                ));
            };
            let positive = matches!(key.as_str(), "rotor.tau_f_s" | "stabilizer_bar.tau_s_s");
            if !v.is_finite() || (positive && v <= 0.0) {
                return Err(format!("{key} = {v}: not a valid value for it"));
            }
            *slot.get_mut() = Param::exact(v);
        }
        Ok(out)
    }
}
