//! The run's timeline, read from its events and records: which controller flies (a state lane,
//! by name), when the sensors drop out (a lane, and an event where a dropout starts and where
//! it ends), and which events get a marker on the plots.
//!
//! The markers follow the events' [`EventKind`]: a fault, a death (a fault marker) or a restart
//! (a death event `restarted NAME`), a swap's flip (`swap A -> B: controller-N active`), the
//! safety net's trips (`safety: LIMIT V beyond B at tick K: …`). The lane reads the names the
//! supervisor writes (`supervisor::rig`): `swap A -> B started (controller-N)`, `safety:
//! fallback NAME (controller-N) started, warm`, `controller-N died (…)`, `restarted
//! controller-N`.

use super::paths::Mark;
use record::EventKind;
use std::collections::BTreeMap;

/// The marker an event asks for, if any.
pub(crate) fn mark_of(kind: EventKind, text: &str) -> Option<Mark> {
    match kind {
        EventKind::Swap => {
            (text.starts_with("swap ") && text.ends_with(" active")).then_some(Mark::Swap)
        }
        EventKind::Fault => Some(Mark::Fault),
        EventKind::Death if text.starts_with("restarted ") => Some(Mark::Restart),
        EventKind::Death => Some(Mark::Fault),
        // A trip names the limit it went beyond; the fallback's start and the standby's exit
        // are no trips.
        EventKind::Safety => text.contains(" beyond ").then_some(Mark::Trip),
        EventKind::Run | EventKind::Note => None,
    }
}

/// `controller-N` at the start of `s`: N.
fn controller_id(s: &str) -> Option<u32> {
    let digits: String = s
        .strip_prefix("controller-")?
        .chars()
        .take_while(char::is_ascii_digit)
        .collect();
    digits.parse().ok()
}

/// A swap's text: the new controller's id and name (`swap A -> B started (controller-N)` or
/// `swap A -> B: controller-N active`).
fn swap_target(text: &str) -> Option<(u32, &str)> {
    let rest = text.strip_prefix("swap ")?;
    let (_, to) = rest.split_once(" -> ")?;
    if let Some((name, tail)) = to.split_once(" started (") {
        return Some((controller_id(tail)?, name));
    }
    let (name, tail) = to.split_once(": ")?;
    Some((controller_id(tail)?, name))
}

/// The safety net's fallback: its id and name (`safety: fallback NAME (controller-N) started`).
fn fallback_target(text: &str) -> Option<(u32, &str)> {
    let rest = text.strip_prefix("safety: fallback ")?;
    let (name, tail) = rest.split_once(" (")?;
    Some((controller_id(tail)?, name))
}

/// The controller lane: the name of the controller whose commands the plant applies.
#[derive(Debug)]
pub(crate) struct ControllerLane {
    /// Names by wire id, learned from the swaps' texts.
    names: BTreeMap<u32, String>,
    /// The name at the start (the recording's `controller` property).
    initial: String,
    /// The id flying.
    active: Option<u32>,
}

impl ControllerLane {
    pub(crate) fn new(initial: &str) -> Self {
        Self {
            names: BTreeMap::new(),
            initial: initial.to_owned(),
            active: None,
        }
    }

    fn name(&self, id: u32) -> String {
        self.names
            .get(&id)
            .cloned()
            .unwrap_or_else(|| format!("controller-{id}"))
    }

    /// A record applied a command of controller `id`: the lane's new state if it changed.
    pub(crate) fn on_record(&mut self, id: u32) -> Option<String> {
        if self.active == Some(id) {
            return None;
        }
        if self.active.is_none() {
            self.names.entry(id).or_insert_with(|| self.initial.clone());
        }
        self.active = Some(id);
        Some(self.name(id))
    }

    /// An event: the lane's new state if it changes it (the active controller died, or came
    /// back). A swap only names its controller: the records say when it flies.
    pub(crate) fn on_event(&mut self, text: &str) -> Option<String> {
        if let Some((id, name)) = swap_target(text).or_else(|| fallback_target(text)) {
            self.names.insert(id, name.to_owned());
            return None;
        }
        let active = self.active?;
        if let Some(id) = text.strip_prefix("restarted ").and_then(controller_id) {
            return (id == active).then(|| self.name(id));
        }
        let died = controller_id(text).filter(|_| text.contains(" died"));
        (died == Some(active)).then(|| format!("{} down", self.name(active)))
    }
}

/// The sensor channels' names, in mask-bit order.
const CHANNELS: [&str; 3] = ["u", "v", "w"];

/// The channels of a mask, space separated ("ok" for none).
pub(crate) fn channels(mask: u32) -> String {
    let names: Vec<&str> = CHANNELS
        .iter()
        .enumerate()
        .filter(|(i, _)| mask & (1 << i) != 0)
        .map(|(_, c)| *c)
        .collect();
    if names.is_empty() {
        "ok".to_owned()
    } else {
        names.join(" ")
    }
}

/// A change of the dropped channels: the lane's new state and the events' texts.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct DropoutChange {
    /// The lane's state: the dropped channels, or "ok".
    pub state: String,
    /// One text per start and per end at this tick.
    pub texts: Vec<String>,
}

/// Follows the records' dropout masks.
#[derive(Debug, Default)]
pub(crate) struct Dropouts {
    mask: Option<u32>,
    since_s: [f64; 3],
}

impl Dropouts {
    /// The record at `sim_time_s` has `mask` dropped: what changed (the first record always
    /// sets the lane).
    pub(crate) fn on_record(&mut self, sim_time_s: f64, mask: u32) -> Option<DropoutChange> {
        let mask = mask & 0b111;
        let old = match self.mask {
            Some(m) if m == mask => return None,
            Some(m) => m,
            None => 0,
        };
        self.mask = Some(mask);
        let (started, ended) = (mask & !old, old & !mask);
        let mut texts = Vec::new();
        if started != 0 {
            texts.push(format!("sensor dropout: {}", channels(started)));
        }
        // The channels that end together and started together are one event.
        let mut ends: Vec<(f64, u32)> = Vec::new();
        for i in 0..CHANNELS.len() {
            if ended & (1 << i) != 0 {
                match ends.iter_mut().find(|(since, _)| *since == self.since_s[i]) {
                    Some((_, m)) => *m |= 1 << i,
                    None => ends.push((self.since_s[i], 1 << i)),
                }
            }
            if started & (1 << i) != 0 {
                self.since_s[i] = sim_time_s;
            }
        }
        for (since, m) in ends {
            let s = sim_time_s - since;
            texts.push(format!(
                "sensor dropout over: {} (after {s:.2} s)",
                channels(m)
            ));
        }
        Some(DropoutChange {
            state: channels(mask),
            texts,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_supervisors_events_get_their_marks() {
        use EventKind::*;
        let cases = [
            (Run, "start: controller lqi", None),
            (Swap, "swap lqi -> hinf started (controller-2)", None),
            (
                Swap,
                "swap lqi -> hinf: controller-2 active",
                Some(Mark::Swap),
            ),
            (Swap, "swap lqi -> hinf refused: the design failed", None),
            (Fault, "fault: SIGKILL controller-1", Some(Mark::Fault)),
            (
                Death,
                "controller-1 died (signal: 9 (SIGKILL))",
                Some(Mark::Fault),
            ),
            (Death, "estimator died (exit status: 1)", Some(Mark::Fault)),
            (Death, "restarted controller-1", Some(Mark::Restart)),
            (
                Safety,
                "safety: fallback lqi (controller-3) started, warm",
                None,
            ),
            (
                Safety,
                "safety: attitude 0.7000 beyond 0.6 at tick 812: controller-2 (hinf) -> \
                 controller-3 (lqi), the fallback",
                Some(Mark::Trip),
            ),
            (Safety, "safety: the standby controller-3 exited", None),
            (Note, "q pressed: stopping", None),
            (Run, "stop: 100 ticks", None),
        ];
        for (kind, text, want) in cases {
            assert_eq!(mark_of(kind, text), want, "{text}");
        }
    }

    #[test]
    fn the_lane_names_the_controller_flying() {
        let mut lane = ControllerLane::new("lqi");
        assert_eq!(lane.on_record(1).as_deref(), Some("lqi"));
        assert_eq!(lane.on_record(1), None, "no change, no state");
        assert_eq!(
            lane.on_event("swap lqi -> hinf started (controller-2)"),
            None
        );
        assert_eq!(lane.on_record(2).as_deref(), Some("hinf"));
        let died = lane.on_event("controller-2 died (signal: 9 (SIGKILL))");
        assert_eq!(died.as_deref(), Some("hinf down"));
        assert_eq!(
            lane.on_event("controller-1 died (x)"),
            None,
            "not the active one"
        );
        assert_eq!(lane.on_event("estimator died (x)"), None);
        let back = lane.on_event("restarted controller-2");
        assert_eq!(back.as_deref(), Some("hinf"));
        assert_eq!(
            lane.on_record(3).as_deref(),
            Some("controller-3"),
            "unnamed"
        );
        let fallback = "safety: fallback lqi (controller-4) started, warm";
        assert_eq!(lane.on_event(fallback), None);
        assert_eq!(
            lane.on_record(4).as_deref(),
            Some("lqi"),
            "the fallback flies"
        );
    }

    #[test]
    fn a_dropout_is_an_event_where_it_starts_and_where_it_ends() {
        let mut d = Dropouts::default();
        let first = d.on_record(0.0, 0).expect("the first record sets the lane");
        assert_eq!(first.state, "ok");
        assert!(first.texts.is_empty());
        assert_eq!(d.on_record(0.01, 0), None);
        let start = d.on_record(40.0, 0b111).expect("start");
        assert_eq!(start.state, "u v w");
        assert_eq!(start.texts, ["sensor dropout: u v w"]);
        assert_eq!(d.on_record(40.5, 0b111), None, "not one per tick");
        let partial = d.on_record(40.75, 0b101).expect("v back");
        assert_eq!(partial.state, "u w");
        assert_eq!(partial.texts, ["sensor dropout over: v (after 0.75 s)"]);
        let end = d.on_record(41.0, 0).expect("end");
        assert_eq!(end.state, "ok");
        assert_eq!(end.texts, ["sensor dropout over: u w (after 1.00 s)"]);
        d.on_record(50.0, 0b001);
        d.on_record(50.5, 0b011);
        let staggered = d.on_record(51.0, 0).expect("end");
        let want = [
            "sensor dropout over: u (after 1.00 s)",
            "sensor dropout over: v (after 0.50 s)",
        ];
        assert_eq!(staggered.texts, want);
    }
}
