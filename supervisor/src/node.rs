//! `helirig node`: the entry point of each node process — build the node's logic from the
//! run configuration, take the real-time scheduling it was asked for, run its loop, and print
//! its counters (with what scheduling it got) as one JSON line.

use crate::setup::{RunConfig, Setup, SetupError};
use controller::Kind;
use std::time::Duration;
use wire::ExitReason;

/// Which node a `helirig node` process is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NodeRole {
    /// The plant.
    Plant,
    /// The Kalman estimator.
    Estimator,
    /// A controller of `kind` with wire id `id`.
    Controller {
        /// Design.
        kind: Kind,
        /// Wire id.
        id: u32,
        /// Bumpless tracking (a controller that takes over a running loop).
        bumpless: bool,
    },
}

impl NodeRole {
    /// The process name: `plant`, `estimator`, `controller-N`.
    pub fn name(&self) -> String {
        match self {
            NodeRole::Plant => "plant".into(),
            NodeRole::Estimator => "estimator".into(),
            NodeRole::Controller { id, .. } => format!("controller-{id}"),
        }
    }
}

/// Why a node process failed.
#[derive(Debug, thiserror::Error)]
pub enum NodeError {
    /// The configuration argument.
    #[error("node configuration: {0}")]
    Config(#[from] serde_json::Error),
    /// The designs.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// IPC.
    #[error(transparent)]
    Wire(#[from] wire::WireError),
}

/// Runs one node process; returns how it ended and its counters as a JSON line.
///
/// # Errors
/// [`NodeError`].
pub fn run_node(
    role: NodeRole,
    run: &wire::RunConfig,
    token: u64,
    config_json: &str,
    spin: Duration,
    realtime: &crate::realtime::Request,
) -> Result<(ExitReason, String), NodeError> {
    let config: RunConfig = serde_json::from_str(config_json)?;
    let setup = Setup::new(&config)?;
    // Raised after the designs (which allocate and take milliseconds), before the loop.
    let granted = crate::realtime::enter(&role.name(), realtime);
    let (reason, mut counters) = match role {
        NodeRole::Plant => {
            let (r, c) = plant::run::run(
                plant::node::PlantNode::new(setup.plant_sim(), token),
                run,
                spin,
            )?;
            let counters = serde_json::json!({
                "node": "plant", "rejected": c.rejected, "foreign": c.foreign,
                "wrong_tick": c.wrong_tick, "held": c.held, "stale": c.stale, "gaps": c.gaps,
            });
            (r, counters)
        }
        NodeRole::Estimator => {
            let (r, c) = estimator::run::run(
                estimator::EstimatorNode::new(setup.filter(), token),
                run,
                spin,
            )?;
            let counters = serde_json::json!({
                "node": "estimator", "rejected": c.rejected, "ignored_commands": c.ignored_commands,
                "stale": c.stale, "gaps": c.gaps, "missing_command": c.missing_command,
            });
            (r, counters)
        }
        NodeRole::Controller { kind, id, bumpless } => {
            let logic = controller::node::ControllerNode::new(setup.controller(kind)?, id, token)
                .with_bumpless(bumpless);
            let (r, c) = controller::run::run(logic, &format!("controller-{id}"), run, spin)?;
            let counters = serde_json::json!({
                "node": format!("controller-{id}"), "kind": kind.name(), "rejected": c.rejected,
                "gaps": c.gaps, "commands": c.commands,
            });
            (r, counters)
        }
    };
    counters["realtime"] = serde_json::to_value(&granted)?;
    Ok((reason, counters.to_string()))
}
