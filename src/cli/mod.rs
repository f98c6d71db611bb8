//! What several verbs share on the command line: the scenario and its overrides
//! ([`flight`]), the Rerun sink ([`sink`]), the real-time flags ([`scheduling`]), the bridge's
//! TLS files ([`tls`]), the design kinds, and the checks clap cannot do by itself. The verbs are in `cmd/`.

pub(crate) mod flight;
pub(crate) mod scheduling;
pub(crate) mod sink;
pub(crate) mod tls;

pub(crate) use flight::{FlightArgs, Overrides};

use anyhow::Result;

/// A flag value that clap cannot check by itself: exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub(crate) struct UsageError(pub(crate) String);

/// Parses a controller kind, with the list of kinds in the error.
pub(crate) fn parse_kind(s: &str) -> Result<controller::Kind> {
    controller::Kind::parse(s).ok_or_else(|| {
        let kinds: Vec<&str> = controller::Kind::ALL.iter().map(|k| k.name()).collect();
        UsageError(format!(
            "unknown controller kind {s:?}; expected one of {}",
            kinds.join(", ")
        ))
        .into()
    })
}

/// Parses a duration in seconds that must be positive and finite.
pub(crate) fn positive_seconds(s: &str) -> std::result::Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("{v} is not a positive number of seconds")),
        Err(e) => Err(format!("{s:?}: {e}")),
    }
}

/// A built-in controller design on the command line (the names of [`controller::Kind`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum KindArg {
    /// Discrete LQI on the true state.
    Lqi,
    /// LQI gain on the Kalman estimate.
    Lqgi,
    /// H2-optimal output feedback.
    H2,
    /// H∞ output feedback.
    Hinf,
    /// Mixed H2/H∞.
    Mixed,
}

impl From<KindArg> for controller::Kind {
    fn from(k: KindArg) -> Self {
        match k {
            KindArg::Lqi => controller::Kind::Lqi,
            KindArg::Lqgi => controller::Kind::Lqgi,
            KindArg::H2 => controller::Kind::H2,
            KindArg::Hinf => controller::Kind::Hinf,
            KindArg::Mixed => controller::Kind::Mixed,
        }
    }
}
