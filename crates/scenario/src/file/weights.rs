//! Checking `[weights]`: every design weight a finite number (`controller::DesignWeights::
//! problem`), the problem named `weights.<table>.<field>` at the line of its table.

use super::Scenario;
use super::validate::{Problem, problem, table_span};

impl Scenario {
    /// `[weights.lqi]`, `[weights.h2]`, `[weights.hinf]`, `[weights.mixed]`.
    pub(super) fn check_weights(&self, text: &str) -> Result<(), Problem> {
        let Some((field, message)) = self.weights.problem() else {
            return Ok(());
        };
        let table = field.split('.').next().unwrap_or_default();
        let mut span = table_span(text, &format!("weights.{table}"));
        if span == (0..0) {
            span = table_span(text, "weights");
        }
        Err(problem(&format!("weights.{field}"), span, message))
    }
}
