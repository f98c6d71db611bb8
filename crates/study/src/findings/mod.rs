//! The paper's findings (Mahmoud & Koesdwiady 2012, *Improved digital tracking controller
//! design for pilot-scale unmanned helicopter*, §4 and Fig. 12) as measured verdicts: each
//! finding is a claim, a metric defined once (`metrics::DEFINITIONS`), a test of it on one
//! seed's flights, and, where the project's runs disagree, the reason found, in words.

pub mod claims;
pub mod judge;
pub mod metrics;
pub mod segments;
pub mod spread;

use atmosphere::Intensity;
use controller::Kind;
use scenario::trajectory::Frame;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

pub use judge::FindingRow;
pub use judge::judge;
pub use metrics::RunMetrics;

/// The flights a comparison makes of every design, per seed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    /// The paper's stage 1: the velocity steps, body-frame references.
    Steps,
    /// The paper's stage 2: the helix as body-frame velocity references (the paper's runs).
    HelixBody,
    /// The helix as a world-frame target flown with guidance (position error, extra).
    HelixWorld,
    /// The world-frame helix in light Dryden turbulence (MIL-F-8785C; beyond the paper).
    HelixLight,
    /// The world-frame helix in moderate Dryden turbulence.
    HelixModerate,
    /// The world-frame helix in severe Dryden turbulence.
    HelixSevere,
}

impl Stage {
    /// The paper's stages and the world-frame helix: what every comparison flies.
    pub const PAPER: [Stage; 3] = [Stage::Steps, Stage::HelixBody, Stage::HelixWorld];

    /// Every stage, in the order flown and reported.
    pub const ALL: [Stage; 6] = [
        Stage::Steps,
        Stage::HelixBody,
        Stage::HelixWorld,
        Stage::HelixLight,
        Stage::HelixModerate,
        Stage::HelixSevere,
    ];

    /// The name in files and tables.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Steps => "steps",
            Stage::HelixBody => "helix_body",
            Stage::HelixWorld => "helix_world",
            Stage::HelixLight => "helix_light",
            Stage::HelixModerate => "helix_moderate",
            Stage::HelixSevere => "helix_severe",
        }
    }

    /// The frame the stage reads its trajectory in: the paper's body-frame references, or
    /// the helix as a world-frame target flown with guidance.
    pub fn frame(self) -> Frame {
        match self {
            Stage::Steps | Stage::HelixBody => Frame::Body,
            _ => Frame::World,
        }
    }

    /// The turbulence the stage flies in (`None`: calm air).
    pub fn turbulence(self) -> Option<Intensity> {
        match self {
            Stage::HelixLight => Some(Intensity::Light),
            Stage::HelixModerate => Some(Intensity::Moderate),
            Stage::HelixSevere => Some(Intensity::Severe),
            _ => None,
        }
    }

    /// The turbulence stage of `level`.
    pub fn in_turbulence(level: Intensity) -> Stage {
        match level {
            Intensity::Light => Stage::HelixLight,
            Intensity::Moderate => Stage::HelixModerate,
            Intensity::Severe => Stage::HelixSevere,
        }
    }
}

/// One seed's flights: the metrics of every (stage, design) flown.
pub type SeedFlights = HashMap<(Stage, Kind), RunMetrics>;
