//! The end-to-end tests: the real `helirig` binary, its processes and files, flown and checked from outside (a test that needs the machine to itself takes `common::alone()`, every other one `common::shared()`).
//!
//! One test binary for the whole directory: the crates it uses are linked once.

mod common;
mod model_cli;
mod rerun_rrd;
mod rig_bench;
mod rig_bridge;
mod rig_bridge_tls;
mod rig_chaos;
mod rig_cli;
mod rig_compare;
mod rig_external;
mod rig_faults;
mod rig_guidance;
mod rig_hardening;
mod rig_keys;
mod rig_lockstep;
mod rig_python;
mod rig_python_swap;
mod rig_realtime;
mod rig_safety;
mod rig_scheduling;
mod rig_standby;
mod rig_swap;
mod rig_trust;
mod rig_weather;
mod robust_cli;
