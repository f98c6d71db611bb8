//! The bridge crate's integration tests: its frames fuzzed (decoded from any bytes, encoded and decoded back, refused by what is wrong), for every sample type.
//!
//! One test binary for the whole directory: the crates it uses are linked once.

mod frame_fuzz;
