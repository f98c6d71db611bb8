//! The wire crate's integration tests: its decoders fuzzed (every sample from bytes, the launch request's JSON, the bridge endpoint, the fixed-size text fields).
//!
//! One test binary for the whole directory: the crates it uses are linked once.

mod launch_fuzz;
mod samples_fuzz;
