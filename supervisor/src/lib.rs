//! The supervisor of the helirig loop: scenarios, the clock, noise, references, launching and
//! reaping the node processes, live swap, faults, recording and reports.
#![deny(unsafe_code)]

pub mod inproc;
pub mod noise;
pub mod record;
pub mod reference;
pub mod report;
pub mod scenario;
pub mod setup;
pub mod summary;

pub use scenario::{Scenario, ScenarioError};
pub use setup::{RunConfig, Setup, SetupError};
