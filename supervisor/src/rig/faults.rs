//! Fault injection that rides on the Tick: a measurement drop and a command delay are flags the
//! plant obeys (`TICK_FLAG_DROP_MEASUREMENT`, the delay in ticks in `Tick::flags`); kills and
//! NaN commands are carried out by the supervisor itself (see `flight.rs`).

use crate::plan::{FaultEntry, FaultKind};
use wire::{TICK_DELAY_MASK, TICK_DELAY_SHIFT, TICK_FLAG_DROP_MEASUREMENT};

/// The fault flags of tick `k`.
pub fn tick_flags(faults: &[FaultEntry], k: u64, ts_s: f64) -> u32 {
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
