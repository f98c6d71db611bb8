//! supervisor crate (being built).
