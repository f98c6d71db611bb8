//! What can go wrong in a bridge, naming the link, the frame or the node.

/// A bridge failure.
#[derive(Debug, thiserror::Error)]
pub enum BridgeError {
    /// A received frame is not a valid frame of this run.
    #[error("bridge frame refused: {reason}")]
    Frame {
        /// What is wrong with it.
        reason: String,
    },
    /// The other side speaks another wire version.
    #[error("bridge frame of wire version {found}, this side speaks {expected}")]
    WireVersion {
        /// The sender's version.
        found: u32,
        /// This side's.
        expected: u32,
    },
    /// A launch request or reply could not be read.
    #[error("bridge launch message: {0}")]
    Launch(#[from] serde_json::Error),
    /// A launch request that cannot be acted on (the remote bridge's refusal, naming the field).
    #[error(transparent)]
    Request(#[from] wire::remote::launch::LaunchRequestError),
    /// The remote bridge refused or could not start the node.
    #[error("the remote bridge did not start {node}: {reason}")]
    Refused {
        /// The node.
        node: String,
        /// Its reason.
        reason: String,
    },
    /// No remote bridge answered on the link.
    #[error(
        "no remote bridge answered on {endpoint} within {waited_s} s (is `helirig bridge --remote --listen {endpoint}` running there? One listening on tls/ refuses plain peers)"
    )]
    Unreachable {
        /// The Zenoh endpoint.
        endpoint: String,
        /// How long this side waited.
        waited_s: f64,
    },
    /// The endpoint is malformed, or does not go with the TLS files given (a `tls/` endpoint
    /// without them, a plain one with them).
    #[error("bridge endpoint: {reason}")]
    Endpoint {
        /// What is wrong.
        reason: String,
    },
    /// A TLS file cannot serve (missing, of the wrong kind, unreadable, a key open to others).
    #[error("{flag}: {reason}")]
    TlsFile {
        /// The flag that names the file (`--tls-ca`, `--tls-cert`, `--tls-key`).
        flag: &'static str,
        /// What is wrong, the path included.
        reason: String,
    },
    /// The TLS handshake with the remote bridge failed: it refused this end's certificate, or
    /// this end refused the remote bridge's. Nothing was launched.
    #[error("{node}: {endpoint}: {reason}; nothing was launched there")]
    TlsRefused {
        /// The node the stand-in serves.
        node: String,
        /// The remote bridge's endpoint.
        endpoint: String,
        /// Who refused whom, and the TLS library's reason.
        reason: String,
    },
    /// Zenoh failed (opening the session, declaring, sending).
    #[error("zenoh: {what}: {source}")]
    Zenoh {
        /// What was being done.
        what: String,
        /// Zenoh's error (`zenoh::Error` is this boxed error).
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The run's iceoryx2 side failed.
    #[error(transparent)]
    Wire(#[from] wire::WireError),
    /// Starting or watching the bridged node's process failed.
    #[error("bridged node process {node}: {source}")]
    Process {
        /// The node.
        node: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// The bench's ping-pong got no echo of its first ping (`bridge::floor`).
    #[error("the Zenoh ping-pong on {endpoint}: no echo within {waited_s} s")]
    NoEcho {
        /// The Zenoh endpoint.
        endpoint: String,
        /// How long it waited.
        waited_s: f64,
    },
}
