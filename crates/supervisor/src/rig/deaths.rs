//! Deaths and restarts, in one place: every tick the supervisor asks each node process whether
//! it has exited (a non-blocking waitpid), cleans a dead node's iceoryx2 resources at once, and
//! acts — a dead plant ends the run, a dead estimator or controller is restarted per the
//! scenario's `[restart]` policy, a dead shadow fails its swap.

use super::flight::{Flight, Out};
use super::process::{self, NodeExit, NodeProcess};
use super::{EXIT_GRACE, RigError, nodes};
use crate::policy::restart::RestartAction;
use crate::policy::swap::{SwapAction, SwapEvent};
use crate::rig::EventKind;
use std::time::Duration;
use wire::Role;

/// How a process ended, with the last line it wrote on stderr.
fn status_text(p: &mut NodeProcess) -> String {
    // Give the stderr forwarder a moment to take in the last line.
    std::thread::sleep(Duration::from_millis(5));
    let status = p
        .exited()
        .map_or_else(|| "running".to_owned(), |s| s.to_string());
    match p.last_error() {
        Some(e) => format!("{status}: {e}"),
        None => status,
    }
}

/// If the process in `slot` has exited: takes and reaps it into `exits`, and says how it ended.
fn reap_if_dead(slot: &mut Option<NodeProcess>, exits: &mut Vec<NodeExit>) -> Option<String> {
    let p = slot.as_mut()?;
    p.exited()?;
    let why = status_text(p);
    exits.extend(slot.take().map(|p| p.reap(EXIT_GRACE)));
    Some(why)
}

impl Flight<'_> {
    /// Notices dead processes and acts (see the module doc).
    pub(crate) fn handle_deaths(&mut self, k: u64, out: Out<'_>) {
        if let Some(why) = reap_if_dead(&mut self.nodes.plant, &mut self.nodes.exits) {
            self.cleanup();
            let msg = format!("plant died at tick {k} ({why}); the run cannot go on");
            self.event(out, k, EventKind::Death, &msg);
            self.fatal = Some(msg);
            return;
        }
        if let Some(why) = reap_if_dead(&mut self.nodes.estimator, &mut self.nodes.exits) {
            self.cleanup();
            self.event(out, k, EventKind::Death, &format!("estimator died ({why})"));
            self.schedule_restart(Role::Estimator, k, out);
        }
        if let Some(why) = reap_if_dead(&mut self.nodes.active.process, &mut self.nodes.exits) {
            self.cleanup();
            let id = self.nodes.active.id;
            self.event(
                out,
                k,
                EventKind::Death,
                &format!("controller-{id} died ({why})"),
            );
            self.schedule_restart(Role::Controller, k, out);
        }
        if let Some(sw) = self.swap.as_mut()
            && let Some(p) = sw.process.as_mut()
            && p.exited().is_some()
        {
            let why = status_text(p);
            if let SwapAction::Fail(reason) = sw.machine.on(SwapEvent::Exited(why)) {
                self.fail_swap(k, &reason, out);
            }
        }
    }

    /// Schedules a restart of `role` per the policy ([`crate::policy::restart`]), or ends the
    /// run when its attempts are used up.
    fn schedule_restart(&mut self, role: Role, k: u64, out: Out<'_>) {
        if let RestartAction::EndRun { attempts } = self.restarts.died(role, k) {
            let msg = format!(
                "{} died at tick {k} and its {attempts} restart attempt(s) are used up",
                role.as_str()
            );
            self.event(out, k, EventKind::Death, &msg);
            self.fatal = Some(msg);
        }
    }

    /// Starts the nodes whose restart is due at tick `k`; in lockstep waits until each is up.
    pub(crate) fn start_restarts(&mut self, k: u64, out: Out<'_>) -> Result<(), RigError> {
        for role in self.restarts.take_due(k) {
            self.ready_seen.remove(&role.ready_event_id());
            let process = match role {
                Role::Estimator => {
                    let args =
                        nodes::node_args("estimator", self.opts, &self.config_json, self.spin);
                    process::spawn(&self.opts.exe, "estimator", &args, self.opts.run_token)
                        .map_err(|source| RigError::Spawn {
                            name: "estimator".into(),
                            source,
                        })?
                }
                _ => nodes::spawn_controller(
                    &self.nodes.active.launch,
                    self.nodes.active.id,
                    self.setup.config.controller.bumpless,
                    nodes::Slot::Active,
                    self.opts,
                    &self.config_json,
                    self.spin,
                )?,
            };
            let name = process.name.clone();
            match role {
                Role::Estimator => self.nodes.estimator = Some(process),
                _ => self.nodes.active.process = Some(process),
            }
            self.restarts.started();
            self.event(out, k, EventKind::Death, &format!("restarted {name}"));
            if self.opts.lockstep {
                self.wait_ready_event(role, out, |f| f.nodes.any_exited())?;
            }
        }
        Ok(())
    }
}
