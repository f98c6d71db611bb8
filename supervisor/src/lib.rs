//! The supervisor of the helirig loop: scenarios, the clock, noise, references, launching and
//! reaping the node processes, live swap, faults, recording and reports.
#![deny(unsafe_code)]

pub mod bench;
pub mod compare;
pub mod inproc;
pub mod launch;
pub mod node;
pub mod noise;
pub mod plan;
pub mod progress;
pub mod realtime;
pub mod record;
pub mod recording;
pub mod reference;
pub mod registry;
pub mod report;
pub mod rig;
pub mod scenario;
pub mod setup;
pub mod summary;
pub mod viz;

pub use scenario::{Scenario, ScenarioError};
pub use setup::{RunConfig, Setup, SetupError};
