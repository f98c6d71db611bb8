//! How the simulation host asks the remote bridge to start a node: the program and arguments
//! the supervisor would have run locally, the run's token, and the reply naming the remote
//! host's iceoryx2 domain the node joined (or why it was not started).

use serde::{Deserialize, Serialize};

/// The program of a bridged node.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Program {
    /// The remote host's own `helirig` (the one running `helirig bridge --remote`): a built-in
    /// node, `helirig node controller …`.
    Helirig,
    /// A program path or name on the remote host (an external controller, e.g. Python).
    Path(String),
}

impl Program {
    /// How the CLI spells it: `@helirig` for [`Program::Helirig`], else the path.
    pub fn from_arg(arg: &str) -> Self {
        if arg == HELIRIG_ARG {
            Program::Helirig
        } else {
            Program::Path(arg.to_owned())
        }
    }
}

/// The CLI spelling of [`Program::Helirig`].
pub const HELIRIG_ARG: &str = "@helirig";

/// A request to start a node behind the bridge.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LaunchRequest {
    /// The sender's `wire::WIRE_VERSION` (the remote refuses another).
    pub wire_version: u32,
    /// The run on the simulation host (the Zenoh keys' second component).
    pub run_id: String,
    /// The node's name in the run (`controller-3`).
    pub node: String,
    /// This link's name in the Zenoh keys (`controller-3-<stand-in pid>`): a node restarted
    /// under the same name gets a new link, so frames of its predecessor never reach it.
    pub link: String,
    /// What to run.
    pub program: Program,
    /// Its arguments as the supervisor gave them; `--run <ID>` is rewritten to the remote domain.
    pub args: Vec<String>,
    /// The run token (the node accepts only samples carrying it).
    pub run_token: u64,
    /// Further environment for the node (`HELIRIG_BUMPLESS`).
    pub env: Vec<(String, String)>,
}

/// The environment variables a launch request may set for its node (the stand-in forwards
/// these alone; a request naming another is refused).
pub const FORWARDED_ENV: [&str; 1] = ["HELIRIG_BUMPLESS"];

/// Why a launch request is refused before anything is started, naming the field.
#[derive(Debug, thiserror::Error)]
pub enum LaunchRequestError {
    /// Not JSON, or not a request's JSON (a missing, unknown or mistyped field).
    #[error("launch request: {0}")]
    Json(#[from] serde_json::Error),
    /// Another wire version.
    #[error("launch request of wire version {found}, this side speaks {expected}")]
    WireVersion {
        /// The request's.
        found: u32,
        /// This side's.
        expected: u32,
    },
    /// A field whose value cannot be acted on.
    #[error("launch request: field {field}: {reason}")]
    Field {
        /// The field.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
}

/// True for a name that may go into a Zenoh key, a thread name and a log line as it is:
/// 1–64 characters of `[a-z0-9_-]`.
fn plain_name(name: &str) -> bool {
    let ok = |c: char| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '-';
    !name.is_empty() && name.len() <= 64 && name.chars().all(ok)
}

impl LaunchRequest {
    /// Reads a request off the link and checks every field a remote bridge acts on: the wire
    /// version, the run id, node and link names (they go into Zenoh keys and thread names),
    /// the program, `--run <ID>` among the arguments, and the environment
    /// ([`FORWARDED_ENV`] only).
    ///
    /// # Errors
    /// [`LaunchRequestError`] naming the field.
    pub fn decode(bytes: &[u8]) -> Result<Self, LaunchRequestError> {
        let r: Self = serde_json::from_slice(bytes)?;
        if r.wire_version != crate::WIRE_VERSION {
            return Err(LaunchRequestError::WireVersion {
                found: r.wire_version,
                expected: crate::WIRE_VERSION,
            });
        }
        r.problem().map_or(Ok(r), |(field, reason)| {
            Err(LaunchRequestError::Field { field, reason })
        })
    }

    /// The first field that cannot be acted on, and why.
    fn problem(&self) -> Option<(&'static str, String)> {
        if crate::RunId::new(&self.run_id).is_err() {
            return Some(("run_id", format!("{:?} is not a run id", self.run_id)));
        }
        for (field, name) in [("node", &self.node), ("link", &self.link)] {
            if !plain_name(name) {
                return Some((field, format!("{name:?} is not 1-64 of [a-z0-9_-]")));
            }
        }
        if let Program::Path(p) = &self.program
            && (p.is_empty() || p.contains('\0'))
        {
            return Some(("program", format!("{p:?} is no program")));
        }
        if rewrite_run(&self.args, "x").is_none() || self.args.iter().any(|a| a.contains('\0')) {
            return Some(("args", "need `--run <ID>` and no NUL byte".to_owned()));
        }
        self.env
            .iter()
            .find(|(k, v)| !FORWARDED_ENV.contains(&k.as_str()) || v.contains('\0'))
            .map(|(k, _)| ("env", format!("{k:?} is not forwarded ({FORWARDED_ENV:?})")))
    }
}

/// The remote bridge's answer.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LaunchReply {
    /// Started, in this iceoryx2 domain (run id) of the remote host.
    Started {
        /// The remote domain's run id.
        domain: String,
        /// The node's process id on the remote host.
        pid: u32,
    },
    /// Not started.
    Refused {
        /// Why.
        reason: String,
    },
}

/// The Zenoh link name of `node` served by the stand-in process `pid`.
pub fn link_name(node: &str, pid: u32) -> String {
    format!("{node}-{pid}")
}

/// `args` with the value after `--run` replaced by `domain` (the node joins the remote host's
/// domain, not the simulation host's); `None` if there is no `--run <ID>`.
pub fn rewrite_run(args: &[String], domain: &str) -> Option<Vec<String>> {
    let at = args.iter().position(|a| a == "--run")?;
    args.get(at + 1)?;
    let mut out = args.to_vec();
    out[at + 1] = domain.to_owned();
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| (*s).to_owned()).collect()
    }

    #[test]
    fn the_run_argument_is_rewritten_and_nothing_else() {
        let a = args(&[
            "node",
            "controller",
            "--run",
            "abc",
            "--kind",
            "lqi",
            "--id",
            "2",
        ]);
        assert_eq!(
            rewrite_run(&a, "remote-1"),
            Some(args(&[
                "node",
                "controller",
                "--run",
                "remote-1",
                "--kind",
                "lqi",
                "--id",
                "2"
            ]))
        );
        assert_eq!(rewrite_run(&args(&["node", "--run"]), "x"), None);
        assert_eq!(rewrite_run(&args(&["node"]), "x"), None);
    }

    #[test]
    fn requests_and_replies_round_trip_as_json() {
        let r = LaunchRequest {
            wire_version: crate::WIRE_VERSION,
            run_id: "abc".into(),
            node: "controller-1".into(),
            link: "controller-1-77".into(),
            program: Program::from_arg("@helirig"),
            args: args(&["node", "controller", "--run", "abc"]),
            run_token: 7,
            env: vec![("HELIRIG_BUMPLESS".into(), "1".into())],
        };
        let text = serde_json::to_string(&r).expect("serializes");
        assert_eq!(
            serde_json::from_str::<LaunchRequest>(&text).expect("parses"),
            r
        );
        assert_eq!(
            Program::from_arg("python3"),
            Program::Path("python3".into())
        );
        let reply = LaunchReply::Started {
            domain: "d-1".into(),
            pid: 9,
        };
        let text = serde_json::to_string(&reply).expect("serializes");
        assert_eq!(
            serde_json::from_str::<LaunchReply>(&text).expect("parses"),
            reply
        );
    }
}
