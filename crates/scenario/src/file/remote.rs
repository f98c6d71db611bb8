//! Checking `[controller] remote` with `[controller.tls]`: a `tls/` endpoint needs the three
//! files, a plain one refuses them, and each file must be there, of its kind, and a key closed
//! to others. Relative paths are taken from the scenario file's directory.

use super::Scenario;
use super::validate::{Problem, problem, table_span};
use wire::remote::LinkEndpoint;
use wire::remote::link::pairing_problem;

impl Scenario {
    /// `[controller] remote` and `[controller.tls]` (its paths resolved against `base_dir`).
    pub(super) fn check_remote(
        &mut self,
        text: &str,
        base_dir: &std::path::Path,
    ) -> Result<(), Problem> {
        let span = |table: &str| {
            let s = table_span(text, table);
            if s == (0..0) {
                table_span(text, "controller")
            } else {
                s
            }
        };
        if let Some(tls) = &mut self.controller.tls {
            *tls = tls.resolved(base_dir);
        }
        let c = &self.controller;
        let endpoint = c.remote.as_deref().map(LinkEndpoint::parse);
        match (endpoint, &c.tls) {
            // A malformed endpoint is `check_controllers`'s to name.
            (Some(Err(_)), _) => Ok(()),
            (None, Some(_)) => Err(problem(
                "controller.tls",
                span("controller.tls"),
                "given without controller.remote: the certificates are for a tls/ endpoint"
                    .to_owned(),
            )),
            (None, None) => Ok(()),
            (Some(Ok(e)), tls) => {
                if let Some(m) = pairing_problem(&e, tls.as_ref()) {
                    let field = if tls.is_some() {
                        "controller.tls"
                    } else {
                        "controller.remote"
                    };
                    return Err(problem(field, span(field), m));
                }
                match tls.as_ref().and_then(wire::remote::TlsFiles::problem) {
                    Some((which, m)) => Err(problem(
                        &format!("controller.tls.{}", which.field()),
                        span("controller.tls"),
                        m,
                    )),
                    None => Ok(()),
                }
            }
        }
    }
}
