//! Fault injection. A measurement drop and a command delay ride on the Tick as flags the plant
//! obeys (`TICK_FLAG_DROP_MEASUREMENT`, the delay in ticks in `Tick::flags`); kills, NaN
//! commands and the supervisor's own abort are carried out by the supervisor.

use super::RigError;
use super::flight::{Flight, Out};
use crate::rig::EventKind;
use scenario::schedule::{FaultEntry, FaultKind, FaultNode};
use wire::ports::{notify, send};
use wire::{
    Command, SampleHeader, TICK_DELAY_MASK, TICK_DELAY_SHIFT, TICK_FLAG_DROP_MEASUREMENT, Topic,
};

/// The fault flags of tick `k`.
pub(crate) fn tick_flags(faults: &[FaultEntry], k: u64, ts_s: f64) -> u32 {
    let mut flags = 0;
    for f in faults.iter().filter(|f| f.covers(k, ts_s)) {
        match f.kind {
            FaultKind::Drop => flags |= TICK_FLAG_DROP_MEASUREMENT,
            FaultKind::Delay => {
                flags |= (f.ticks.min(TICK_DELAY_MASK) & TICK_DELAY_MASK) << TICK_DELAY_SHIFT;
            }
            FaultKind::Kill | FaultKind::Nan | FaultKind::Abort => {}
        }
    }
    flags
}

impl Flight<'_> {
    /// The faults of `kind` that start at tick `k`.
    fn starting(&self, kind: FaultKind, k: u64) -> impl Iterator<Item = &FaultEntry> {
        let ts = self.ts();
        self.setup
            .config
            .faults
            .iter()
            .filter(move |f| f.kind == kind && f.start_tick(ts) == k)
    }

    /// Aborts for an `abort` fault, and SIGKILLs the nodes a `kill` fault names for tick `k`;
    /// the death is then handled at once.
    pub(crate) fn kill_faults(&mut self, k: u64, out: Out<'_>) {
        if self.starting(FaultKind::Abort, k).next().is_some() {
            // The fault asked for: die as an abort does, with nothing cleaned up.
            eprintln!("fault: the supervisor aborts at tick {k}");
            std::process::abort();
        }
        let kills: Vec<FaultNode> = self
            .starting(FaultKind::Kill, k)
            .filter_map(FaultEntry::kill_target)
            .collect();
        for target in &kills {
            let p = match target {
                FaultNode::Plant => self.nodes.plant.as_mut(),
                FaultNode::Estimator => self.nodes.estimator.as_mut(),
                FaultNode::Controller => self.nodes.active.process.as_mut(),
            };
            if let Some(p) = p {
                let name = p.name.clone();
                p.kill();
                self.event(out, k, EventKind::Fault, &format!("fault: SIGKILL {name}"));
            }
        }
        if !kills.is_empty() {
            self.handle_deaths(k, out);
        }
    }

    /// A `nan` fault at tick `k`: a NaN command with the active id and the run token.
    pub(crate) fn inject_nan(&mut self, k: u64) -> Result<(), RigError> {
        if self.starting(FaultKind::Nan, k).next().is_some() {
            let header = SampleHeader::new(k, k as f64 * self.ts(), self.opts.run_token);
            let c = Command::new(header, self.nodes.active.id, [f64::NAN; wire::N_INPUTS]);
            send(&self.injector, c)?;
            notify(&self.wakes.plant, Topic::Command)?;
        }
        Ok(())
    }
}
