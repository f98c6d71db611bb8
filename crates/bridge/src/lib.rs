//! helirig's bridge to a node on another host: the node's iceoryx2 samples relayed over
//! [Zenoh](https://zenoh.io) as their `#[repr(C)]` bytes, wire version and run token checked on
//! both sides.
//!
//! Two ends. On the simulation host the supervisor starts a *stand-in* (`stand_in`) in place
//! of the node: to the run it is the node (it joins as the controller, announces readiness,
//! publishes Command, prints the node's report), and it relays the node's inputs to the link
//! and the node's frames back. On the remote host `helirig bridge --remote` (`server`) starts
//! the node itself, unchanged, in an iceoryx2 domain of that host, and relays the other way.
//! The link's loss ends the stand-in, which the supervisor sees as the node's death. On a
//! `tls/` endpoint the link is TLS 1.3 and each end must present a certificate of the CA the
//! other trusts (`link`, `tls`).
//!
//! Without the `zenoh` feature only the parts that need no network are built: the frames
//! ([`frame`]) and the key names ([`keys`]). The launch messages and the stand-in's report,
//! which the supervisor reads too, are `wire::remote`'s.

pub mod error;
#[cfg(feature = "zenoh")]
pub mod floor;
pub mod frame;
pub mod keys;
#[cfg(feature = "zenoh")]
pub mod link;
#[cfg(feature = "zenoh")]
mod refusals;
#[cfg(feature = "zenoh")]
pub mod server;
#[cfg(feature = "zenoh")]
mod session;
#[cfg(feature = "zenoh")]
pub mod stand_in;
#[cfg(feature = "zenoh")]
pub mod tls;

pub use error::BridgeError;
