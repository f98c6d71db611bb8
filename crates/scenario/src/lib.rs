//! What a helirig run flies, and everything a scenario file decides: the file and its checks
//! ([`file`](mod@file)), the world-frame trajectory ([`trajectory`]) and the guidance that turns it into
//! body-frame velocity references ([`guidance`]), the run's seeded noise ([`noise`]), the
//! schedule of swaps, faults and restarts ([`schedule`]), the named controller programs
//! ([`controllers`]), the safety net's envelope ([`safety`]), and the effective configuration with what is built from it — the
//! discrete model, the designs, the node logic ([`setup`]). The supervisor, every node process
//! and the in-process loop build from the same [`RunConfig`], so they compute identical
//! matrices.

pub mod controllers;
pub mod disturbance;
pub mod file;
pub mod guidance;
pub mod noise;
pub mod safety;
pub mod schedule;
pub mod setup;
pub mod trajectory;

pub use file::{DEFAULT_SCENARIO, Scenario, ScenarioError, endpoint_problem};
pub use setup::{RunConfig, Setup, SetupError};
