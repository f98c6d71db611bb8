//! The supervisor's integration tests without processes: the in-process loop, the node logic it drives, and the guidance defaults flown on the shipped helix.
//!
//! One test binary for the whole directory: the crates it uses are linked once.

mod calm_air_pinned;
mod guidance_defaults;
mod inproc_loop;
mod node_logic;
