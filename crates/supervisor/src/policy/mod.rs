//! The rig's policies as plain state machines: an event goes in, the action to take comes out.
//! Nothing here starts a process, a thread or touches IPC, so every transition has a unit test;
//! the tick loop (`rig/`) feeds the events and carries the actions out.

pub mod restart;
pub mod safety;
pub mod swap;
