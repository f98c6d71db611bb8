//! The study crate's tests: the findings' metrics on synthetic records, and the safety net's
//! default limits on today's nominal flights.

mod findings_metrics;
mod safety_nominal;
