//! The supervisor of the helirig loop: scenarios, the clock, noise, trajectories and guidance, launching and
//! reaping the node processes, live swap, faults, recording and reports.
#![deny(unsafe_code)]

pub mod bench;
pub mod compare;
pub mod findings;
pub mod guidance;
pub mod inproc;
pub mod launch;
pub mod named;
pub mod node;
pub mod noise;
pub mod plan;
pub mod progress;
pub mod realtime;
pub mod record;
pub mod recording;
pub mod registry;
pub mod report;
pub mod rig;
pub mod scenario;
pub mod setup;
pub mod stats;
pub mod summary;
pub mod sweep;
pub mod trajectory;
pub mod viz;

pub use scenario::{Scenario, ScenarioError};
pub use setup::{RunConfig, Setup, SetupError};
