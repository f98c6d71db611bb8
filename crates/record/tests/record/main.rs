//! The record crate's integration tests: the `--record` file's reader fuzzed (any bytes, valid files, files cut or corrupted anywhere).
//!
//! One test binary for the whole directory: the crates it uses are linked once.

mod file_fuzz;
