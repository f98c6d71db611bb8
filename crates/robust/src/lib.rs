//! Robustness of helirig's designs (issue 23): the stability margins of each design's
//! discrete loop ([`margins`], on the loop of [`loops`]), and flights of every design, with
//! its nominal controller and Kalman filter, on plants drawn from the model's uncertain
//! parameters ([`sampling`], [`sweep`], [`run`], [`shard`]), summed up per design
//! ([`summary`]) and judged against the claim that H∞ is the most robust design ([`judge`]),
//! with tables ([`table`]), figures ([`figures`]) and a report ([`report`]).

pub mod error;
pub mod figures;
pub mod json_f64;
pub mod judge;
pub mod loops;
pub mod margins;
pub mod report;
pub mod run;
pub mod sampling;
pub mod shard;
pub mod summary;
pub mod sweep;
pub mod table;

pub use error::RobustError;
pub use report::RobustReport;
pub use sweep::{Engine, Sweep};
