//! The model parameter file: the R-50 stability derivatives, time constants and trim, read with
//! serde from TOML (`deny_unknown_fields`) and validated with the line of every value kept.

use crate::config_file::ConfigFileError as ModelFileError;
use serde::Deserialize;
use toml::Spanned;

/// Which equations the parameters feed (see docs/model.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StructureName {
    /// Mettler's full hover structure: needs the `[hover_coupling]` table.
    Hover,
    /// The paper's cruise eqs. (1)–(6): no `[hover_coupling]` table.
    Cruise,
}

/// A table's numeric fields with their names, for validation.
type Fields<'a> = Vec<(&'static str, &'a Spanned<f64>)>;

/// Declares a table of numeric parameters that keep their source spans, and lists its fields
/// for validation, so a field is named once.
macro_rules! param_table {
    ($(#[$meta:meta])* $name:ident { $($(#[$fmeta:meta])* $field:ident),* $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct $name { $($(#[$fmeta])* pub $field: Spanned<f64>,)* }
        impl $name {
            fn fields(&self) -> Fields<'_> {
                vec![$((stringify!($field), &self.$field)),*]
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
        let mut tables: Vec<(&str, Fields<'_>)> = vec![
            ("", vec![("gravity_ftps2", &self.gravity_ftps2)]),
            ("trim", self.trim.fields()),
            ("fuselage", self.fuselage.fields()),
            ("rotor", self.rotor.fields()),
            ("stabilizer_bar", self.stabilizer_bar.fields()),
            ("heave", self.heave.fields()),
            ("yaw", self.yaw.fields()),
        ];
        if let Some(h) = &self.hover_coupling {
            tables.push(("hover_coupling", h.fields()));
        }
        for (table, fields) in tables {
            for (name, value) in fields {
                let dotted = if table.is_empty() {
                    name.to_owned()
                } else {
                    format!("{table}.{name}")
                };
                let v = *value.get_ref();
                if !v.is_finite() {
                    return Err(invalid(
                        dotted,
                        value.span(),
                        format!("{v} is not a finite number"),
                    ));
                }
                let must_be_positive = matches!(name, "tau_f_s" | "tau_s_s" | "gravity_ftps2");
                if must_be_positive && v <= 0.0 {
                    return Err(invalid(
                        dotted,
                        value.span(),
                        format!("{v} must be positive"),
                    ));
                }
                if let Some(message) = out_of_bounds(name, v) {
                    return Err(invalid(dotted, value.span(), message));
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
