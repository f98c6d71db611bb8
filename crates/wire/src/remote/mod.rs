//! What crosses to a node on another host, besides its samples: the launch request the
//! simulation host's stand-in sends the remote bridge and its reply ([`launch`]), the link's
//! figures the stand-in adds to its exit report ([`report`]), and the link as the user names
//! it, its endpoint and TLS files ([`link`]). The Zenoh link itself is the `bridge` crate's.

pub mod launch;
pub mod link;
pub mod report;

pub use link::{LinkEndpoint, LinkTransport, TlsFile, TlsFiles};
pub use report::BridgeReport;
