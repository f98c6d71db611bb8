//! Flying a comparison's runs: `jobs` at a time, each a rig in lockstep (its tick records read
//! back from the run's `--record` file) or the loop in one process; the metrics of every run and
//! the figure traces of the first seed's.

use super::series::Trace;
use super::{Campaign, Engine, RunKey, RunResult, Shard};
use crate::findings::{RunMetrics, Stage};
use controller::{DiscreteController, Kind};
use record::TickRecord;
use record::file::{self as record_file, RecordFileError};
use scenario::{Setup, SetupError};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};
use supervisor::launch::{self, LaunchError, RunRequest};

/// Why a comparison failed.
#[derive(Debug, thiserror::Error)]
pub enum CompareError {
    /// A rig run failed.
    #[error("{run}: {source}")]
    Launch {
        /// Which run.
        run: String,
        /// Why.
        source: Box<LaunchError>,
    },
    /// A design or setup failed (in-process engine).
    #[error("{run}: {source}")]
    Setup {
        /// Which run.
        run: String,
        /// Why (shared: one design serves every seed).
        source: Arc<SetupError>,
    },
    /// The run's recording could not be read back.
    #[error(transparent)]
    Record(#[from] RecordFileError),
    /// A worker thread died.
    #[error("compare worker thread: {0}")]
    Thread(String),
}

impl CompareError {
    /// Whether the user's input (a file or flag) is at fault.
    pub fn is_user_error(&self) -> bool {
        match self {
            CompareError::Launch { source, .. } => source.is_user_error(),
            CompareError::Setup { source, .. } => source.is_user_error(),
            _ => false,
        }
    }
}

fn describe(key: &RunKey) -> String {
    format!(
        "{} {} seed {}",
        key.stage.name(),
        key.controller.name(),
        key.seed
    )
}

/// One flown run: its result and, where asked, its records.
#[derive(Debug, Clone)]
pub struct Flown {
    /// Metrics (and trace).
    pub result: RunResult,
    /// Every tick, for runs `keep_records` chose.
    pub records: Option<Vec<TickRecord>>,
}

/// Designs shared by the in-process runs: one per (stage, design), whatever the seed.
type DesignSlot = OnceLock<Result<(Setup, DiscreteController), Arc<SetupError>>>;

struct Pool<'a> {
    campaign: &'a Campaign,
    exe: &'a Path,
    designs: Vec<DesignSlot>,
}

impl Pool<'_> {
    fn slot(&self, stage: Stage, kind: Kind) -> &DesignSlot {
        let s = Stage::ALL.iter().position(|x| *x == stage).unwrap_or(0);
        let k = Kind::ALL.iter().position(|x| *x == kind).unwrap_or(0);
        &self.designs[s * Kind::ALL.len() + k]
    }

    fn records(&self, key: &RunKey) -> Result<Vec<TickRecord>, CompareError> {
        let config = self.campaign.config(key.stage, key.controller, key.seed);
        match self.campaign.engine {
            Engine::Inproc => {
                let designed = self.slot(key.stage, key.controller).get_or_init(|| {
                    let setup = Setup::new(&config).map_err(Arc::new)?;
                    let c = setup.controller(key.controller).map_err(Arc::new)?;
                    Ok((setup, c))
                });
                let (setup, controller) = designed.as_ref().map_err(|e| CompareError::Setup {
                    run: describe(key),
                    source: Arc::clone(e),
                })?;
                let mut setup = setup.clone();
                setup.config.seed = key.seed;
                supervisor::inproc::fly_with(&setup, controller.clone(), config.ticks()).map_err(
                    |e| CompareError::Setup {
                        run: describe(key),
                        source: Arc::new(e),
                    },
                )
            }
            Engine::Rig => self.rig(key, config),
        }
    }

    fn rig(
        &self,
        key: &RunKey,
        config: scenario::RunConfig,
    ) -> Result<Vec<TickRecord>, CompareError> {
        let file = record_path(key);
        let mut req = RunRequest::unattended(config, self.exe.to_owned());
        req.record = Some(file.clone());
        let flown = launch::run(&req).map_err(|e| CompareError::Launch {
            run: describe(key),
            source: Box::new(e),
        });
        let read = flown.and_then(|_| Ok(record_file::read(&file)?));
        // The file is scratch: the records are all that is kept of it.
        let _ = std::fs::remove_file(&file);
        Ok(read?.1)
    }
}

fn record_path(key: &RunKey) -> PathBuf {
    std::env::temp_dir().join(format!(
        "helirig-compare-{}-{}-{}-{}.bin",
        std::process::id(),
        key.stage.name(),
        key.controller.name(),
        key.seed
    ))
}

/// Flies every run of `shard` of `campaign`, `jobs` at a time (at least one), with `exe` the
/// helirig binary for the rig's node processes. The first seed's runs keep a [`Trace`]; those
/// for which `keep_records` is true also keep every record. `progress(done, total)` is called
/// after each run. Results come back in run order ([`Campaign::runs`]).
///
/// # Errors
/// The first [`CompareError`]; the runs under way finish, no new one starts.
pub fn fly(
    campaign: &Campaign,
    shard: Shard,
    jobs: usize,
    exe: &Path,
    keep_records: &(dyn Fn(&RunKey) -> bool + Sync),
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Flown>, CompareError> {
    let runs = campaign.runs(shard);
    let pool = Pool {
        campaign,
        exe,
        designs: (0..Stage::ALL.len() * Kind::ALL.len())
            .map(|_| OnceLock::new())
            .collect(),
    };
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let out: Mutex<Vec<Option<Flown>>> = Mutex::new(vec![None; runs.len()]);
    let error: Mutex<Option<CompareError>> = Mutex::new(None);
    let ts_s = |key: &RunKey| campaign.config(key.stage, key.controller, key.seed).ts_s;
    let world = |key: &RunKey| key.stage.frame() == scenario::trajectory::Frame::World;
    let work = || {
        while !failed.load(Ordering::Relaxed) {
            let i = next.fetch_add(1, Ordering::Relaxed);
            let Some(key) = runs.get(i) else { break };
            match pool.records(key) {
                Ok(records) => {
                    let flown = Flown {
                        result: RunResult {
                            key: *key,
                            metrics: RunMetrics::of(&records, ts_s(key)),
                            trace: (key.seed_index == 0).then(|| Trace::of(&records)),
                            safety: Some(super::safety::check(&records, ts_s(key), world(key))),
                        },
                        records: keep_records(key).then_some(records),
                    };
                    lock(&out)[i] = Some(flown);
                    progress(done.fetch_add(1, Ordering::Relaxed) + 1, runs.len());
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
                lock(&error).get_or_insert(CompareError::Thread("a worker panicked".into()));
            }
        }
    });
    if let Some(e) = lock(&error).take() {
        return Err(e);
    }
    let out = out
        .into_inner()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    out.into_iter()
        .map(|f| f.ok_or_else(|| CompareError::Thread("a run has no result".into())))
        .collect()
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}
