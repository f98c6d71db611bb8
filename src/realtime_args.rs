//! The real-time flags of `helirig run` and `helirig bench`: `--rt-priority N` and `--no-rt`
//! over the scenario's `[realtime]` section.

use crate::UsageError;
use anyhow::Result;

#[derive(clap::Args)]
pub(crate) struct RealtimeArgs {
    /// SCHED_FIFO priority of the node processes (the supervisor's clock thread runs one
    /// above); overrides the scenario's `[realtime] priority`.
    #[arg(long, value_name = "N")]
    rt_priority: Option<u8>,
    /// Run at normal priority (no SCHED_FIFO, no locked memory, no CPU affinity).
    #[arg(long, conflicts_with = "rt_priority")]
    no_rt: bool,
}

impl RealtimeArgs {
    /// Applies the flags to `config`.
    ///
    /// # Errors
    /// [`UsageError`] for a priority out of range.
    pub(crate) fn apply(&self, config: &mut supervisor::RunConfig) -> Result<()> {
        let rt = &mut config.realtime;
        if self.no_rt {
            rt.enabled = false;
        }
        if let Some(p) = self.rt_priority {
            rt.enabled = true;
            rt.priority = p;
            rt.supervisor_priority = None;
            if let Some((field, message)) = rt.problem() {
                let flag = if field == "priority" {
                    "--rt-priority".to_owned()
                } else {
                    format!("--rt-priority ({field})")
                };
                return Err(UsageError(format!("{flag}: {message}")).into());
            }
        }
        Ok(())
    }
}
