//! Run isolation: a [`RunId`] gives every run its own iceoryx2 prefix, so two rigs or two tests never meet.

use core::fmt;
use core::str::FromStr;
use std::collections::BTreeSet;

use iceoryx2::config::Config;
use iceoryx2::node::{NodeCleanupFailure, NodeView};
use iceoryx2::prelude::{CallbackProgression, FileName, Node, NodeState, SemanticString, Service};

use crate::error::WireError;
use crate::orphans;
use crate::run_id::RunId;
use crate::transport::Transport;

/// A run's iceoryx2 domain: everything a process needs to join the run (its id, hence its
/// prefix), its node census and its cleanup. Passed to children as one CLI argument
/// (`--run <ID>`, see [`RunDomain::to_arg`] / [`FromStr`]). Not to be confused with the run's
/// configuration (what to fly), which is the supervisor's `RunConfig`.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct RunDomain {
    /// The run's id.
    pub run_id: RunId,
}

impl RunDomain {
    /// A config for `run_id`.
    pub fn new(run_id: RunId) -> Self {
        Self { run_id }
    }

    /// A config for a freshly generated run id.
    pub fn generate() -> Self {
        Self::new(RunId::generate())
    }

    /// The iceoryx2 prefix of this run: `helirig_<id>_`.
    pub fn prefix(&self) -> String {
        format!("helirig_{}_", self.run_id)
    }

    /// The CLI form (the run id); parse it back with `str::parse::<RunDomain>()`.
    pub fn to_arg(&self) -> String {
        self.run_id.to_string()
    }

    /// The iceoryx2 [`Config`] of this run: defaults (no config file is read) with the run's prefix.
    pub fn iceoryx2_config(&self) -> Result<Config, WireError> {
        let mut config = Config::default();
        config.global.prefix =
            FileName::new(self.prefix().as_bytes()).map_err(|e| WireError::Config {
                reason: format!("prefix {:?} is not a valid file name: {e:?}", self.prefix()),
            })?;
        Ok(config)
    }

    /// Counts the nodes of this run that are alive, dead (stale), in creation or inaccessible,
    /// and the orphaned node directories (see `wire/src/orphans`).
    pub fn node_census(&self) -> Result<NodeCensus, WireError> {
        Ok(self.survey(&self.iceoryx2_config()?)?.0)
    }

    /// The census, and the orphaned node directories it counted (their ids): one listing of
    /// iceoryx2's nodes, then the node directories that listing did not show.
    fn survey(&self, config: &Config) -> Result<(NodeCensus, Vec<String>), WireError> {
        let mut census = NodeCensus::default();
        let mut listed = BTreeSet::new();
        Node::<Transport>::list(config, |state| {
            listed.insert(state.node_id().value());
            match state {
                NodeState::Alive(_) => census.alive += 1,
                NodeState::Dead(_) => census.dead += 1,
                NodeState::Inaccessible(_) | NodeState::Undefined(_) => census.other += 1,
            }
            CallbackProgression::Continue
        })
        .map_err(|e| self.listing_failed(e))?;
        let mut orphaned = Vec::new();
        for node in orphans::unlisted(config, &listed) {
            if node.in_creation() {
                census.other += 1;
            } else {
                orphaned.push(node.node_id);
            }
        }
        census.orphaned = orphaned.len();
        Ok((census, orphaned))
    }

    /// The error of a failed node listing of this run.
    fn listing_failed(&self, e: impl core::fmt::Debug) -> WireError {
        WireError::Housekeeping {
            reason: format!("listing nodes of run {} failed: {e:?}", self.run_id),
        }
    }

    /// Removes the node directories of this run whose process died before iceoryx2 created
    /// their monitor (see `wire/src/orphans`); returns how many.
    fn remove_orphans(&self) -> Result<usize, WireError> {
        let config = self.iceoryx2_config()?;
        let (_, orphaned) = self.survey(&config)?;
        for node_id in &orphaned {
            orphans::remove(&config, node_id)?;
        }
        Ok(orphaned.len())
    }

    /// Removes the stale resources of every dead node of this run (iceoryx2 dead-node cleanup).
    /// Returns how many dead nodes were cleaned up.
    pub fn cleanup_dead_nodes(&self) -> Result<usize, WireError> {
        Ok(self.clean_dead()?.0)
    }

    /// Cleans every dead node; returns (cleaned now, found already cleaned by another process).
    /// A node on its way out can clean itself at the moment another process tries: iceoryx2
    /// then says `ResourcesAlreadyCleanedUp`, yet the node may still list as dead — that is
    /// not a failure, and not a node left in the domain.
    fn clean_dead(&self) -> Result<(usize, usize), WireError> {
        let config = self.iceoryx2_config()?;
        let (mut removed, mut already) = (0, 0);
        let mut failures = Vec::new();
        let mut without_details: Vec<String> = Vec::new();
        Node::<Transport>::list(&config, |state| {
            if let NodeState::Dead(view) = state {
                if view.details().is_none() {
                    without_details.push(view.id().value().to_string());
                    return CallbackProgression::Continue;
                }
                match view.try_remove_stale_resources() {
                    Ok(()) => removed += 1,
                    Err(NodeCleanupFailure::ResourcesAlreadyCleanedUp) => already += 1,
                    Err(e) => failures.push(format!("{e:?}")),
                }
            }
            CallbackProgression::Continue
        })
        .map_err(|e| self.listing_failed(e))?;
        for node_id in without_details {
            match orphans::remove_dead_without_details(&config, &node_id) {
                Ok(true) => removed += 1,
                Ok(false) => {}
                Err(e) => failures.push(e.to_string()),
            }
        }
        if failures.is_empty() {
            Ok((removed, already))
        } else {
            Err(WireError::Housekeeping {
                reason: format!(
                    "run {}: {removed} dead node(s) cleaned, {} failed: {}",
                    self.run_id,
                    failures.len(),
                    failures.join(", ")
                ),
            })
        }
    }

    /// Ends the run's iceoryx2 domain: cleans dead nodes, and, when no node of the run is left,
    /// removes the domain's management segment, which iceoryx2 creates per prefix and never
    /// removes by itself. Returns whether the segment was removed (false while a node is alive,
    /// or when there was none); [`RunDomain::close_domain_state`] tells the two apart.
    pub fn close_domain(&self) -> Result<bool, WireError> {
        Ok(self.close_domain_state()? == DomainState::Removed)
    }

    /// [`RunDomain::close_domain`], saying what it found.
    pub fn close_domain_state(&self) -> Result<DomainState, WireError> {
        let (dead_removed, already_cleaned) = self.clean_dead()?;
        let orphans_removed = self.remove_orphans()?;
        let census = self.node_census()?;
        if census.alive + census.other + census.orphaned > 0 || census.dead > already_cleaned {
            return Ok(DomainState::NodesLeft(census));
        }
        let config = self.iceoryx2_config()?;
        let services_removed = orphans::remove_unfinished_services(&config)?;
        // SAFETY: iceoryx2 requires that no process uses this domain. The domain is this run's
        // own prefix; this is called by its supervisor after reaping every node process it
        // started, or by a later helirig process after that supervisor is gone (nobody holds
        // its registry entry's lock, and its children exit when they see their parent gone); and the
        // census just above found no node (alive, dead or in creation) left in it.
        #[allow(unsafe_code)]
        let removed =
            unsafe { iceoryx2::testing::remove_global_mgmt_segment::<Transport>(&config) };
        let removed = removed.map_err(|e| WireError::Housekeeping {
            reason: format!(
                "run {}: removing the domain segment failed: {e:?}",
                self.run_id
            ),
        })?;
        Ok(
            if removed || orphans_removed + dead_removed + services_removed > 0 {
                DomainState::Removed
            } else {
                DomainState::Gone
            },
        )
    }

    /// Names of all services that currently exist in this run (empty after a clean shutdown).
    pub fn list_services(&self) -> Result<Vec<String>, WireError> {
        let config = self.iceoryx2_config()?;
        let mut names = Vec::new();
        Transport::list(&config, |details| {
            names.push(details.static_details.name().as_str().to_string());
            CallbackProgression::Continue
        })
        .map_err(|e| WireError::Housekeeping {
            reason: format!("listing services of run {} failed: {e:?}", self.run_id),
        })?;
        names.sort();
        Ok(names)
    }
}

impl fmt::Display for RunDomain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_arg())
    }
}

impl FromStr for RunDomain {
    type Err = WireError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(Self::new(RunId::new(s)?))
    }
}

/// Where iceoryx2 keeps the node directories of every domain (its default root path; the
/// domains differ by file prefix only).
pub fn node_dir() -> std::path::PathBuf {
    std::path::PathBuf::from(Config::default().global.node_dir().as_str())
}

/// Where iceoryx2 keeps the services' static configs of every domain (as [`node_dir`]).
pub fn service_dir() -> std::path::PathBuf {
    std::path::PathBuf::from(Config::default().global.service_dir().as_str())
}

/// What [`RunDomain::close_domain_state`] found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DomainState {
    /// No node is left, and something was removed now: dead nodes, orphaned node files,
    /// unfinished service configs or the domain segment.
    Removed,
    /// No node was left and there was no domain segment (already closed).
    Gone,
    /// Nodes of the run are still there (alive, or dead and not cleanable, or in creation):
    /// the domain stays.
    NodesLeft(NodeCensus),
}

/// Node counts of one run, from [`RunDomain::node_census`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NodeCensus {
    /// Nodes whose process is alive.
    pub alive: usize,
    /// Nodes whose process died without cleaning up (stale resources).
    pub dead: usize,
    /// Nodes that could not be inspected (permissions), or in creation: details written by a
    /// live process, no monitor yet.
    pub other: usize,
    /// Node directories whose process died before iceoryx2 created their monitor; no
    /// dead-node cleanup sees them (`wire/src/orphans`).
    pub orphaned: usize,
}
