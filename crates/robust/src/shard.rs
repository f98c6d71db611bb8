//! Beyond one machine: `robust --shard I/N` judges and flies only the I-th of N slices of the
//! samples and writes their raw results; [`merge`] checks that a set of such files is one
//! whole sweep and returns the results an unsharded run would have produced. Every shard
//! draws the whole Latin hypercube from the seed, so sample k is the same plant in each.

use crate::RobustError;
use crate::run::shard_samples;
use crate::sweep::{SampleResult, Sweep};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use study::compare::Shard;

/// Version of the shard file format.
pub const SHARD_FORMAT: u32 = 1;

/// What a shard writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardFile {
    /// [`SHARD_FORMAT`].
    pub format: u32,
    /// The sweep (identical in every shard of it).
    pub sweep: Sweep,
    /// Which slice.
    pub shard: Shard,
    /// Its samples' results, in sample order.
    pub results: Vec<SampleResult>,
}

fn shard_err(path: &Path, reason: impl std::fmt::Display) -> RobustError {
    RobustError::Shard {
        path: path.to_owned(),
        reason: reason.to_string(),
    }
}

/// Writes `file` to `path` (JSON).
///
/// # Errors
/// [`RobustError::Write`].
pub fn write(path: &Path, file: &ShardFile) -> Result<(), RobustError> {
    let err = |reason: String| RobustError::Write {
        path: path.to_owned(),
        reason,
    };
    let text = serde_json::to_string(file).map_err(|e| err(e.to_string()))?;
    std::fs::write(path, text).map_err(|e| err(e.to_string()))
}

/// Reads a shard file.
///
/// # Errors
/// [`RobustError::Shard`] for I/O, bad JSON or another format version.
pub fn read(path: &Path) -> Result<ShardFile, RobustError> {
    let text = std::fs::read_to_string(path).map_err(|e| shard_err(path, e))?;
    let file: ShardFile = serde_json::from_str(&text)
        .map_err(|e| shard_err(path, format!("not a helirig robust shard file: {e}")))?;
    if file.format != SHARD_FORMAT {
        return Err(shard_err(
            path,
            format!(
                "shard format {}, this helirig reads {SHARD_FORMAT}",
                file.format
            ),
        ));
    }
    Ok(file)
}

/// Combines the shards of one sweep: the same sweep in every file, each slice `0..N` once,
/// each holding exactly its samples. Returns the sweep and every result in sample order.
///
/// # Errors
/// [`RobustError::Mismatch`] naming the file that does not fit.
pub fn merge(files: &[(PathBuf, ShardFile)]) -> Result<(Sweep, Vec<SampleResult>), RobustError> {
    let Some((first_path, first)) = files.first() else {
        return Err(RobustError::Mismatch("no shard files given".into()));
    };
    let count = first.shard.count;
    let mut slots: Vec<Option<&(PathBuf, ShardFile)>> = vec![None; count as usize];
    for entry in files {
        let (path, f) = entry;
        let here = path.display();
        if f.sweep != first.sweep {
            return Err(RobustError::Mismatch(format!(
                "{here}: another sweep than {} (scenario, samples, seed, engine or ranges differ)",
                first_path.display()
            )));
        }
        if f.shard.count != count {
            return Err(RobustError::Mismatch(format!(
                "{here}: shard {}/{}, but {} is one of {count}",
                f.shard.index,
                f.shard.count,
                first_path.display()
            )));
        }
        let slot = &mut slots[f.shard.index as usize];
        if let Some((other, _)) = slot {
            return Err(RobustError::Mismatch(format!(
                "{here}: shard {}/{count} given twice (also {})",
                f.shard.index,
                other.display()
            )));
        }
        let expected: Vec<usize> = shard_samples(f.shard, f.sweep.samples).collect();
        let mut held: Vec<usize> = f.results.iter().map(|r| r.sample).collect();
        held.dedup();
        if held != expected {
            return Err(RobustError::Mismatch(format!(
                "{here}: does not hold the samples of shard {}/{count}",
                f.shard.index
            )));
        }
        *slot = Some(entry);
    }
    let mut results = Vec::new();
    for (i, slot) in slots.iter().enumerate() {
        let (_, f) =
            slot.ok_or_else(|| RobustError::Mismatch(format!("shard {i}/{count} is missing")))?;
        results.extend(f.results.iter().cloned());
    }
    Ok((first.sweep.clone(), results))
}
