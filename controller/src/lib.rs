//! controller crate (being built).
