//! How each node process ended, as the supervisor saw it ([`NodeExit`]: plain data), and its
//! entry in the summary's `nodes` ([`NodeSummary`]: the node's own exit line,
//! [`wire::NodeReport`], with its exit status).

use serde::{Deserialize, Serialize};
use wire::NodeReport;

/// How a node process ended.
#[derive(Debug, Clone)]
pub struct NodeExit {
    /// The node's name.
    pub name: String,
    /// Its exit status (`None` if it could not be reaped).
    pub status: Option<std::process::ExitStatus>,
    /// Whether the supervisor had to kill it.
    pub killed: bool,
    /// The report the node printed on stdout at exit (its last line that parses as one).
    pub report: Option<NodeReport>,
}

/// One node process of a run in the summary: its report (or only its name, if it printed
/// none), its exit status and whether the supervisor had to kill it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct NodeSummary {
    /// What it reported.
    #[serde(flatten)]
    pub report: NodeReport,
    /// Its exit status as text (`exit status: 0`, `signal: 9 (SIGKILL)`), if reaped.
    pub exit: Option<String>,
    /// The supervisor killed it (it did not exit within the grace after the stop order).
    pub killed: bool,
}

/// Each node's report with how it ended, for [`super::RunSummary::nodes`].
pub(crate) fn node_summaries(exits: &[NodeExit]) -> Vec<NodeSummary> {
    exits
        .iter()
        .map(|e| NodeSummary {
            report: e.report.clone().unwrap_or_else(|| NodeReport {
                node: e.name.clone(),
                ..NodeReport::default()
            }),
            exit: e.status.map(|s| s.to_string()),
            killed: e.killed,
        })
        .collect()
}

/// Sums the samples the nodes refused.
pub(crate) fn rejected_total(exits: &[NodeExit]) -> u64 {
    exits
        .iter()
        .filter_map(|e| e.report.as_ref()?.rejected)
        .sum()
}

/// The sum of counter `name` over every node that reported it (e.g. `predicted_only`).
pub(crate) fn counter_total(exits: &[NodeExit], name: &str) -> u64 {
    exits
        .iter()
        .filter_map(|e| e.report.as_ref()?.counters.get(name)?.as_u64())
        .sum()
}

/// The link figures of the last bridged node that reported them (see [`wire::remote::BridgeReport`]).
pub(crate) fn last_bridge(exits: &[NodeExit]) -> Option<wire::remote::BridgeReport> {
    exits.iter().rev().find_map(|e| {
        let value = e
            .report
            .as_ref()?
            .counters
            .get(wire::remote::report::REPORT_KEY)?;
        serde_json::from_value(value.clone()).ok()
    })
}
