//! Scenario files end to end: the shipped files parse, bad ones name file, line and field, and the `[realtime]` section's defaults and checks.
//!
//! One test binary for the whole directory: the crates it uses are linked once.

mod realtime_settings;
mod remote_tls;
mod scenario_files;
mod scenario_fuzz;
mod uncertain_plants;
