//! Running a sweep's samples: `jobs` worker threads take samples in turn; per sample every
//! design is judged on its plant ([`Prepared::judge_sample`]) and the stable ones are flown on
//! the helix, in process (the sample's plant in a copy of the nominal setup) or on the rig (the
//! sample's parameters in the run's configuration, read back from its `--record` file).

use crate::RobustError;
use crate::sweep::{Engine, FlightMetrics, FlightSums, Prepared, SampleResult, Sweep};
use record::TickRecord;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use study::compare::Shard;
use supervisor::launch::{self, RunRequest};

/// The samples of a sweep of `n` that belong to `shard`: the contiguous slice
/// `[I·n/N, (I+1)·n/N)`, as `compare` slices its seeds.
pub fn shard_samples(shard: Shard, n: usize) -> std::ops::Range<usize> {
    let at = |i: u32| (i as usize * n) / shard.count as usize;
    at(shard.index)..at(shard.index + 1)
}

/// Judges and flies every sample of `shard`, `jobs` at a time, with `exe` the helirig binary
/// for the rig's node processes; `progress(done, total)` after each sample. Results in sample
/// order, each sample's designs in [`controller::Kind::ALL`]'s order.
///
/// # Errors
/// The first [`RobustError`]; samples under way finish, no new one starts.
pub fn run(
    sweep: &Sweep,
    prepared: &Prepared,
    shard: Shard,
    jobs: usize,
    exe: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<SampleResult>, RobustError> {
    let samples: Vec<usize> = shard_samples(shard, sweep.samples).collect();
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let out: Mutex<Vec<Option<Vec<SampleResult>>>> = Mutex::new(vec![None; samples.len()]);
    let error: Mutex<Option<RobustError>> = Mutex::new(None);
    let work = || {
        while !failed.load(Ordering::Relaxed) {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(&k) = samples.get(i) else { break };
            match one_sample(sweep, prepared, k, exe) {
                Ok(rs) => {
                    lock(&out)[i] = Some(rs);
                    progress(done.fetch_add(1, Ordering::Relaxed) + 1, samples.len());
                }
                Err(e) => {
                    failed.store(true, Ordering::Relaxed);
                    lock(&error).get_or_insert(e);
                }
            }
        }
    };
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..jobs.max(1)).map(|_| s.spawn(work)).collect();
        for h in handles {
            if h.join().is_err() {
                lock(&error).get_or_insert(RobustError::Thread("a worker panicked".into()));
            }
        }
    });
    if let Some(e) = lock(&error).take() {
        return Err(e);
    }
    let out = out
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    let mut all = Vec::new();
    for rs in out {
        all.extend(rs.ok_or_else(|| RobustError::Thread("a sample has no result".into()))?);
    }
    Ok(all)
}

/// Sample `k` for every design: stability, levels, critical scaling, and the stable ones'
/// flights.
fn one_sample(
    sweep: &Sweep,
    p: &Prepared,
    k: usize,
    exe: &Path,
) -> Result<Vec<SampleResult>, RobustError> {
    let (plant, levels) = p.plants(k)?;
    let values = p.draws.values(k, 1.0);
    let mut flown_setup = None;
    let mut out = Vec::with_capacity(p.designs.len());
    for d in 0..p.designs.len() {
        let mut r = p.judge_sample(d, k, &plant, &levels)?;
        if r.stable {
            let flight = match sweep.engine {
                Engine::Inproc => {
                    if flown_setup.is_none() {
                        flown_setup = Some(p.setup.with_plant_overrides(values.clone())?);
                    }
                    let setup = flown_setup.as_ref().ok_or_else(|| {
                        RobustError::Thread("the sample's setup was not built".into())
                    })?;
                    fly_inproc(p, d, setup)?
                }
                Engine::Rig => FlightMetrics::of(&fly_rig(sweep, p, d, k, &values, exe)?),
            };
            r.flight = Some(flight);
        }
        out.push(r);
    }
    Ok(out)
}

/// Design `d` flown in process on `setup` (the sample's plant), its metrics summed tick by tick.
fn fly_inproc(
    p: &Prepared,
    d: usize,
    setup: &scenario::Setup,
) -> Result<FlightMetrics, RobustError> {
    let controller = p.designs[d].2.clone();
    let mut sums = FlightSums::default();
    supervisor::inproc::fly_each(setup, controller, setup.config.ticks(), |r| sums.add(&r))?;
    Ok(sums.metrics())
}

/// Design `d` flown on the rig in lockstep with sample `k`'s parameters.
fn fly_rig(
    sweep: &Sweep,
    p: &Prepared,
    d: usize,
    k: usize,
    values: &BTreeMap<String, f64>,
    exe: &Path,
) -> Result<Vec<TickRecord>, RobustError> {
    let kind = p.designs[d].0;
    let mut config = sweep.config.clone();
    config.plant_overrides = values.clone();
    config.controller.kind = kind;
    let file = std::env::temp_dir().join(format!(
        "helirig-robust-{}-{k}-{}.bin",
        std::process::id(),
        kind.name()
    ));
    let mut req = RunRequest::unattended(config, exe.to_owned());
    req.record = Some(file.clone());
    let flown = launch::run(&req).map_err(|e| RobustError::Launch {
        sample: k,
        design: kind,
        source: Box::new(e),
    });
    let read = flown.and_then(|_| Ok(record::file::read(&file)?));
    // The file is scratch: the records are all that is kept of it.
    let _ = std::fs::remove_file(&file);
    Ok(read?.1)
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}
