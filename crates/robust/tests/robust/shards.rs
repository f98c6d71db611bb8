//! Shards merge into the unsharded run, and files that are not one sweep are refused.

use crate::common::sweep;
use robust::RobustReport;
use robust::shard::{SHARD_FORMAT, ShardFile, merge};
use std::path::PathBuf;
use study::compare::Shard;

fn shard_file(
    s: &robust::Sweep,
    p: &robust::sweep::Prepared,
    index: u32,
    count: u32,
) -> (PathBuf, ShardFile) {
    let shard = Shard { index, count };
    let results = robust::run::run(s, p, shard, 2, std::path::Path::new("unused"), &|_, _| {})
        .expect("shard");
    (
        PathBuf::from(format!("shard-{index}.json")),
        ShardFile {
            format: SHARD_FORMAT,
            sweep: s.clone(),
            shard,
            results,
        },
    )
}

#[test]
fn three_shards_merge_into_the_unsharded_run() {
    let s = sweep(7, 3.0);
    let p = s.prepare().expect("prepare");
    let whole = robust::run::run(
        &s,
        &p,
        Shard { index: 0, count: 1 },
        2,
        std::path::Path::new("unused"),
        &|_, _| {},
    )
    .expect("whole");
    assert_eq!(whole.len(), 7 * controller::Kind::ALL.len());
    assert!(whole.iter().any(|r| r.flight.is_some()), "nothing flew");
    // Given out of order, and through JSON as the files are.
    let mut files: Vec<_> = [2, 0, 1]
        .iter()
        .map(|&i| shard_file(&s, &p, i, 3))
        .collect();
    for (_, f) in &mut files {
        let text = serde_json::to_string(f).expect("json");
        *f = serde_json::from_str(&text).expect("back");
    }
    let (merged_sweep, merged) = merge(&files).expect("merge");
    assert_eq!(merged_sweep, s);
    assert_eq!(merged, whole);
    let a = RobustReport::new(&s, &p, &whole).expect("report");
    let b = RobustReport::new(&merged_sweep, &p, &merged).expect("report");
    assert_eq!(a, b);
}

#[test]
fn a_missing_a_repeated_or_a_foreign_shard_is_refused() {
    let s = sweep(4, 1.0);
    let p = s.prepare().expect("prepare");
    let f0 = shard_file(&s, &p, 0, 2);
    let f1 = shard_file(&s, &p, 1, 2);
    let msg = |files: &[(PathBuf, ShardFile)]| merge(files).expect_err("refused").to_string();
    let alone = msg(std::slice::from_ref(&f0));
    assert!(alone.contains("shard 1/2 is missing"), "{alone}");
    assert!(msg(&[f0.clone(), f0.clone()]).contains("given twice"));
    let mut other = f1.clone();
    other.1.sweep.seed += 1;
    assert!(msg(&[f0.clone(), other]).contains("another sweep"));
    let mut short = f1.clone();
    short.1.results.pop();
    short.1.results.retain(|r| r.sample != 3);
    assert!(msg(&[f0.clone(), short]).contains("does not hold the samples"));
    assert!(msg(&[]).contains("no shard files"));
    assert!(merge(&[f0, f1]).is_ok());
}
