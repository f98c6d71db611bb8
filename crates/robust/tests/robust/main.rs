//! The robust crate's integration tests: the Latin hypercube, each design's margins against
//! invariants (and frozen python-control references), stability by eigenvalues against an
//! independent spectral radius and against flight, shards merging into the unsharded run, and
//! the report's figures.
//!
//! One test binary for the whole directory: the crates it uses are linked once.

mod common;
mod design_margins;
mod design_refs;
mod figures;
mod sampling;
mod shards;
mod stability;
