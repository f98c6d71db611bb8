//! A sweep's report: what was swept, every design's margins and summary, the judged claim
//! ([`RobustReport`]); written as JSON, Markdown and figures by [`crate::table::write_dir`].

use crate::RobustError;
use crate::judge::{Finding, judge};
use crate::margins::{DesignMargins, form_margins};
use crate::sampling::Draws;
use crate::summary::DesignSummary;
use crate::sweep::{Prepared, SampleResult, Sweep};
use controller::Kind;
use scenario::uncertainty::UncertainParam;
use serde::{Deserialize, Serialize};

/// Everything `helirig robust` reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobustReport {
    /// The scenario flown.
    pub scenario: String,
    /// The model.
    pub model: String,
    /// N.
    pub samples: usize,
    /// The Latin hypercube's seed.
    pub seed: u64,
    /// How the stable samples flew.
    pub engine: String,
    /// The uncertain parameters and their ranges.
    pub params: Vec<UncertainParam>,
    /// Per design, the nominal loop's margins (skew 0).
    pub margins: Vec<DesignMargins>,
    /// Per design, what the samples showed.
    pub designs: Vec<DesignSummary>,
    /// The judged claim.
    pub finding: Finding,
}

impl RobustReport {
    /// The report of `sweep` from all its `results` (one run's or merged shards'), with the
    /// margins of `prepared`'s designs on its nominal setup.
    ///
    /// # Errors
    /// [`RobustError::Margins`], [`RobustError::Thread`].
    pub fn new(
        sweep: &Sweep,
        prepared: &Prepared,
        results: &[SampleResult],
    ) -> Result<Self, RobustError> {
        // One thread per design: each sweeps its loops' frequency responses (seconds in all),
        // independent of the others.
        let setup = &prepared.setup;
        let margins = std::thread::scope(|s| {
            let handles: Vec<_> = prepared
                .designs
                .iter()
                .map(|(k, form, _)| s.spawn(move || form_margins(setup, *k, form, 0.0)))
                .collect();
            handles
                .into_iter()
                .map(|h| {
                    h.join().unwrap_or_else(|_| {
                        Err(RobustError::Thread("a margins thread panicked".into()))
                    })
                })
                .collect::<Result<Vec<_>, _>>()
        })?;
        let draws = Draws::new(sweep.params.clone(), sweep.samples, sweep.seed);
        let designs: Vec<DesignSummary> = Kind::ALL
            .iter()
            .map(|&k| DesignSummary::of(k, results, &draws))
            .collect();
        let finding = judge(&designs, &margins);
        Ok(Self {
            scenario: sweep.config.scenario.clone(),
            model: sweep.config.model.clone(),
            samples: sweep.samples,
            seed: sweep.seed,
            engine: sweep.engine.name().to_owned(),
            params: sweep.params.clone(),
            margins,
            designs,
            finding,
        })
    }
}
