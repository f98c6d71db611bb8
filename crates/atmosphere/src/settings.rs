//! The `[atmosphere]` section of a scenario: steady wind, continuous turbulence and discrete
//! gusts. Everything is off by default: an absent section is calm air.
//!
//! ```toml
//! [atmosphere]
//! wind_ned_ftps = [10.0, 0.0, 0.0]   # the air moves north at 10 ft/s
//! altitude_ft = 100.0
//! airspeed_ftps = 49.0               # absent: the flight's trim airspeed
//! min_airspeed_ftps = 25.3           # hover floor of the filters' V
//! rotor_diameter_ft = 10.2           # b of the roll-rate filter
//!
//! [atmosphere.turbulence]
//! model = "dryden"                   # or "von_karman"
//! intensity = "light"                # or sigma_ftps = [...] with scale_length_ft = [...]
//! roll_rate = true
//!
//! [[atmosphere.gust]]
//! start_s = 5.0
//! axis = "w"
//! amplitude_ftps = 6.0
//! length_ft = 120.0
//! shape = "rise_and_hold"            # or "rise_and_return"
//! ```

use serde::{Deserialize, Serialize};

/// ft/s in one knot: 1852 m per hour, 0.3048 m per ft (exact definitions).
pub const FTPS_PER_KNOT: f64 = 1852.0 / 3600.0 / 0.3048;

/// The default floor of the filters' airspeed: 15 kt, the 20-ft wind W20 of MIL-F-8785C's
/// "light" low-altitude turbulence (see [`AtmosphereSettings::min_airspeed_ftps`]).
pub const DEFAULT_MIN_AIRSPEED_FTPS: f64 = 15.0 * FTPS_PER_KNOT;

/// The default rotor diameter b of the roll-rate filter: 10.2 ft, the project's figure for the
/// R-50's main rotor.
pub const DEFAULT_ROTOR_DIAMETER_FT: f64 = 10.2;

/// The whole `[atmosphere]` section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AtmosphereSettings {
    /// Steady wind: the air's velocity over the ground in north-east-down axes, ft/s.
    /// Default `[0, 0, 0]` (calm). The plant turns it into body axes with its own attitude
    /// ([`crate::frames::body_from_world`]).
    #[serde(default)]
    pub wind_ned_ftps: [f64; 3],
    /// Height above ground, ft, for MIL-F-8785C's intensities and scale lengths. No default:
    /// required with `turbulence.intensity`, unused otherwise. Heights below 10 ft are taken as
    /// 10 ft in the formulas (L_w = h would vanish; JSBSim's FGWinds clips the same way).
    #[serde(default)]
    pub altitude_ft: Option<f64>,
    /// The airspeed V that turns the spatial spectra into time (Ω = ω/V), ft/s. Default: the
    /// flight's trim airspeed, given by the caller ([`crate::AirContext`]; 49 ft/s for the
    /// cruise model, 0 for hover).
    #[serde(default)]
    pub airspeed_ftps: Option<f64>,
    /// Floor on V in the filters and in the gusts' distance-to-time, ft/s. Default 15 kt
    /// = 25.3 ft/s ([`DEFAULT_MIN_AIRSPEED_FTPS`]). The Dryden forms degenerate as V → 0 (the
    /// bandwidth V/L goes to zero); a hovering rotor meets turbulence carried past it by the
    /// wind, and MIL-F-8785C ties its low-altitude turbulence to a 20-ft wind of at least 15 kt
    /// (the "light" level), so the field is never convected slower than that. docs/atmosphere.md
    /// gives the argument and the alternatives.
    #[serde(default = "default_min_airspeed")]
    pub min_airspeed_ftps: f64,
    /// Rotor diameter b in the roll-rate filter, ft (MIL-F-8785C's wingspan). Default 10.2 ft
    /// ([`DEFAULT_ROTOR_DIAMETER_FT`]).
    #[serde(default = "default_rotor_diameter")]
    pub rotor_diameter_ft: f64,
    /// Continuous random turbulence. Default: none.
    #[serde(default)]
    pub turbulence: Option<TurbulenceSettings>,
    /// Discrete gusts, `[[atmosphere.gust]]`. Default: none.
    #[serde(default, rename = "gust")]
    pub gusts: Vec<GustSettings>,
}

impl Default for AtmosphereSettings {
    fn default() -> Self {
        Self {
            wind_ned_ftps: [0.0; 3],
            altitude_ft: None,
            airspeed_ftps: None,
            min_airspeed_ftps: DEFAULT_MIN_AIRSPEED_FTPS,
            rotor_diameter_ft: DEFAULT_ROTOR_DIAMETER_FT,
            turbulence: None,
            gusts: Vec::new(),
        }
    }
}

fn default_min_airspeed() -> f64 {
    DEFAULT_MIN_AIRSPEED_FTPS
}

fn default_rotor_diameter() -> f64 {
    DEFAULT_ROTOR_DIAMETER_FT
}

/// `[atmosphere.turbulence]`: which spectra, and either an intensity level (σ and L from
/// MIL-F-8785C at `altitude_ft`) or σ and L given per axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TurbulenceSettings {
    /// The spectra. Default Dryden (MIL-F-8785C §3.7.2.2, rational, exact filters).
    #[serde(default)]
    pub model: SpectrumModel,
    /// MIL-F-8785C intensity level. Default none; exclusive with `sigma_ftps`/`scale_length_ft`.
    #[serde(default)]
    pub intensity: Option<Intensity>,
    /// σ of (u, v, w), ft/s, given explicitly. Default none; needs `scale_length_ft`.
    #[serde(default)]
    pub sigma_ftps: Option<[f64; 3]>,
    /// Scale lengths L of (u, v, w), ft, in MIL-F-8785C's convention (L_v = L_u at low
    /// altitude; MIL-HDBK-1797 writes 2L_v for the same length). Default none.
    #[serde(default)]
    pub scale_length_ft: Option<[f64; 3]>,
    /// Also the roll rate p of the spanwise gradient of w over the rotor disc
    /// (MIL-F-8785C's p-spectrum with b = `rotor_diameter_ft`). Default false.
    #[serde(default)]
    pub roll_rate: bool,
}

/// The turbulence spectra.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpectrumModel {
    /// Dryden: rational spectra, shaped exactly by first/second-order filters.
    #[default]
    Dryden,
    /// von Kármán through the rational fits of MIL-HDBK-1797 (as in MATLAB's Von Kármán Wind
    /// Turbulence Model (Continuous)): second order for u, third order for v and w.
    VonKarman,
}

/// MIL-F-8785C's intensity levels: the 20-ft wind W20 at low altitude (§3.7.2.3: 15, 30,
/// 45 kt) and the probability-of-exceedance curve above 2000 ft (Fig. 7: 10⁻², 10⁻³, 10⁻⁵).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Intensity {
    /// W20 = 15 kt; exceedance 10⁻².
    Light,
    /// W20 = 30 kt; exceedance 10⁻³.
    Moderate,
    /// W20 = 45 kt; exceedance 10⁻⁵.
    Severe,
}

/// One `[[atmosphere.gust]]`: a discrete gust of MIL-F-8785C §3.7.4's 1−cos shape on one body
/// axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GustSettings {
    /// When the gust starts, s of run time. No default.
    pub start_s: f64,
    /// The body axis it blows along. No default.
    pub axis: BodyAxis,
    /// Its full value V_m, ft/s (signed). No default.
    pub amplitude_ftps: f64,
    /// The distance d_m over which it rises, ft; it takes d_m / V seconds at the filters'
    /// airspeed V. No default.
    pub length_ft: f64,
    /// Hold V_m after the rise (MIL-F-8785C §3.7.4, MATLAB's Discrete Wind Gust Model) or fall
    /// back to zero over another d_m (the full 1−cos of CS-25.341(a)). Default rise and hold.
    #[serde(default)]
    pub shape: GustShape,
}

/// A body axis of the velocity disturbances.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyAxis {
    /// Forward, along body x.
    U,
    /// Right, along body y.
    V,
    /// Down, along body z.
    W,
}

impl BodyAxis {
    /// The component index (0, 1, 2).
    pub fn index(self) -> usize {
        match self {
            Self::U => 0,
            Self::V => 1,
            Self::W => 2,
        }
    }
}

/// What a discrete gust does after its rise.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GustShape {
    /// `V_m/2 (1 − cos(π x/d_m))` for 0 ≤ x ≤ d_m, then V_m for ever (MIL-F-8785C §3.7.4).
    #[default]
    RiseAndHold,
    /// The same rise, then back to zero by the same curve: `V_m/2 (1 − cos(π x/d_m))` for
    /// 0 ≤ x ≤ 2 d_m, then 0 (CS-25.341(a), gradient distance H = d_m).
    RiseAndReturn,
}
