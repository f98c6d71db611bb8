//! Series that hold their value for long stretches (the input limits, the deadline count, the
//! lockstep jitter, the wind), sent where the value changes: the first and the last tick of
//! each run of equal values, and the last tick of each batch. Rerun draws straight lines
//! between the points it has, so the plot is the line a row per tick would draw; a NaN breaks
//! the line (a gap). Also the rule that draws an input's limit only while the input is near it.

/// The compaction state of one series across batches.
#[derive(Debug, Default)]
pub(crate) struct Held {
    /// The value of the last tick seen (in an earlier batch).
    last: Option<f64>,
}

/// Equal for the compaction: the same bits, or both NaN.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

impl Held {
    /// The indices of `values` (one per tick of a batch, in order) to send.
    pub(crate) fn rows(&mut self, values: &[f64]) -> Vec<usize> {
        let mut rows: Vec<usize> = Vec::new();
        let mut prev = self.last;
        for (i, &v) in values.iter().enumerate() {
            if prev.is_none_or(|p| !same(p, v)) {
                // A new run: close the previous one at its last tick, then open this one.
                if i > 0 && rows.last() != Some(&(i - 1)) {
                    rows.push(i - 1);
                }
                rows.push(i);
            }
            prev = Some(v);
        }
        if let Some(end) = values.len().checked_sub(1)
            && rows.last() != Some(&end)
        {
            rows.push(end);
        }
        self.last = prev;
        rows
    }
}

/// An input's limit is drawn from the tick the input comes within this share of it…
pub(crate) const LIMIT_SHOW_FRACTION: f64 = 0.5;
/// … until this long after it was last that near (so the line does not flicker), s.
pub(crate) const LIMIT_HOLD_S: f64 = 2.0;

/// Whether one side of one input's limit is drawn.
#[derive(Debug, Default)]
pub(crate) struct NearLimit {
    shown_until_s: Option<f64>,
}

impl NearLimit {
    /// The limit line's value at this tick: `limit_deg` (signed: the side watched) while the
    /// input `value_deg` is near that side or was within [`LIMIT_HOLD_S`], NaN otherwise.
    pub(crate) fn value(&mut self, sim_time_s: f64, value_deg: f64, limit_deg: f64) -> f64 {
        if value_deg * limit_deg.signum() >= LIMIT_SHOW_FRACTION * limit_deg.abs() {
            self.shown_until_s = Some(sim_time_s + LIMIT_HOLD_S);
        }
        match self.shown_until_s {
            Some(until) if sim_time_s <= until => limit_deg,
            _ => f64::NAN,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_series_is_its_ends_and_each_batch_end() {
        let mut h = Held::default();
        assert_eq!(h.rows(&[1.0; 5]), vec![0, 4]);
        assert_eq!(
            h.rows(&[1.0; 3]),
            vec![2],
            "the run goes on: only the batch's end"
        );
        assert_eq!(
            h.rows(&[2.0, 2.0, 2.0]),
            vec![0, 2],
            "a change at a batch's first tick"
        );
    }

    #[test]
    fn a_step_keeps_the_tick_before_it_and_a_varying_series_keeps_every_tick() {
        let mut h = Held::default();
        assert_eq!(h.rows(&[0.0, 0.0, 0.0, 5.0, 5.0, 5.0]), vec![0, 2, 3, 5]);
        let mut v = Held::default();
        let ramp: Vec<f64> = (0..6).map(f64::from).collect();
        assert_eq!(v.rows(&ramp), vec![0, 1, 2, 3, 4, 5]);
    }

    #[test]
    fn nan_runs_are_runs() {
        let mut h = Held::default();
        let nan = f64::NAN;
        assert_eq!(
            h.rows(&[nan, nan, nan, 30.0, 30.0, nan]),
            vec![0, 2, 3, 4, 5]
        );
        assert!(h.rows(&[]).is_empty());
    }

    #[test]
    fn the_limit_shows_near_it_and_for_the_hold_after() {
        let mut hi = NearLimit::default();
        assert!(
            hi.value(0.0, 2.0, 30.0).is_nan(),
            "a 2 deg input: no limit line"
        );
        assert!(hi.value(0.01, -20.0, 30.0).is_nan(), "near the other side");
        assert_eq!(hi.value(1.0, 15.0, 30.0), 30.0, "at half the limit");
        assert_eq!(hi.value(1.0 + LIMIT_HOLD_S, 1.0, 30.0), 30.0, "held");
        assert!(
            hi.value(1.01 + LIMIT_HOLD_S, 1.0, 30.0).is_nan(),
            "then gone"
        );
        let mut lo = NearLimit::default();
        assert_eq!(lo.value(0.0, -29.0, -30.0), -30.0);
        assert!(NearLimit::default().value(0.0, 29.0, -30.0).is_nan());
    }
}
