//! estimator crate (being built).
