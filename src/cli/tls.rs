//! The TLS files of the bridge's link on the command line (`--tls-ca`, `--tls-cert`,
//! `--tls-key`), shared by `helirig bridge` (either end) and `helirig run` (its stand-ins).

use std::path::PathBuf;

/// The three PEM files of one end of a `tls/` link, given together or not at all.
#[derive(clap::Args, Debug, Clone, Default)]
pub(crate) struct TlsArgs {
    /// The CA certificate (PEM) that signs both ends' certificates of a tls/ endpoint: a peer
    /// whose certificate it did not sign is refused.
    #[arg(long, value_name = "FILE", requires_all = ["tls_cert", "tls_key"])]
    tls_ca: Option<PathBuf>,
    /// This end's certificate (PEM), signed by --tls-ca; a remote bridge's names its host.
    #[arg(long, value_name = "FILE", requires_all = ["tls_ca", "tls_key"])]
    tls_cert: Option<PathBuf>,
    /// This end's private key (PEM), readable by its owner only.
    #[arg(long, value_name = "FILE", requires_all = ["tls_ca", "tls_cert"])]
    tls_key: Option<PathBuf>,
}

impl TlsArgs {
    /// The files, if the flags were given (clap has checked they come together).
    pub(crate) fn files(&self) -> Option<wire::remote::TlsFiles> {
        Some(wire::remote::TlsFiles {
            ca: self.tls_ca.clone()?,
            cert: self.tls_cert.clone()?,
            key: self.tls_key.clone()?,
        })
    }
}
