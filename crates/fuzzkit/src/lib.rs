//! What helirig's fuzz targets share, on stable Rust: the runner ([`fuzz`]: proptest's, with
//! the number of inputs from `PROPTEST_CASES` and the count printed) and the mutators of text
//! inputs ([`toml_edits`]: a TOML file's lines edited, values replaced by hostile ones). Every
//! crate's integration tests use it as a dev-dependency; nothing of the rig depends on it.

pub mod toml_edits;

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use std::sync::atomic::{AtomicU64, Ordering};

/// The inputs of a target: `PROPTEST_CASES` if set (`.ci/run` sets it per target), else
/// `default`.
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Runs `test` on [`cases`]`(default_cases)` inputs of `strategy` and prints how many ran.
/// `source` is the caller's `file!()`: a failing input is saved (as its seed) in
/// `proptest-regressions/` beside the caller's directory and replayed first on every later run.
///
/// # Panics
/// On a failing input, with the smallest one proptest shrank it to: the test fails.
#[allow(clippy::panic)] // a failing target fails its test
pub fn fuzz<S>(
    source: &'static str,
    target: &str,
    default_cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<(), TestCaseError>,
) where
    S: Strategy,
    S::Value: core::fmt::Debug,
{
    let config = Config {
        cases: cases(default_cases),
        source_file: Some(source),
        ..Config::default()
    };
    let ran = AtomicU64::new(0);
    let mut runner = TestRunner::new(config);
    let outcome = runner.run(&strategy, |v| {
        ran.fetch_add(1, Ordering::Relaxed);
        test(v)
    });
    let ran = ran.load(Ordering::Relaxed);
    match outcome {
        Ok(()) => println!("fuzz {target}: {ran} inputs, no failure"),
        Err(e) => panic!("fuzz {target}: failed after {ran} inputs: {e}"),
    }
}
