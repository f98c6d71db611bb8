//! The remote bridge's word on the peers its TLS listener refused. Zenoh's TLS link reports a
//! failed handshake (a peer without a certificate, one signed by another CA, one speaking
//! plain TCP) only through `tracing`, at warning level, from its accept loop; this is the
//! process's `tracing` subscriber, which takes those events of Zenoh's TLS link alone and
//! prints each as one line on stderr, at most one a second (the others are counted into the
//! next line), so a peer retrying in a loop cannot flood the log. Every other event is
//! disabled at its call site.

use std::sync::Mutex;
use std::time::{Duration, Instant};

use tracing::field::{Field, Visit};
use tracing::subscriber::Interest;
use tracing::{Event, Level, Metadata, span};

/// The target prefix of Zenoh's TLS link's events.
const TLS_TARGET: &str = "zenoh_link_tls";
/// What Zenoh appends to every failed accept, which says nothing of a refused handshake.
const ACCEPT_HINT: &str = ". Hint: increase the system open file limit.";
/// At most one line in this long.
const LINE_EVERY: Duration = Duration::from_secs(1);

/// Installs the subscriber for this process; `endpoint` names the listener in its lines.
/// Another subscriber already installed is left in place (and this one not used).
pub fn install(endpoint: &str) {
    let log = RefusalLog {
        endpoint: endpoint.to_owned(),
        state: Mutex::new(Throttle::default()),
    };
    let _ = tracing::subscriber::set_global_default(log);
}

/// When the last line went out, and how many were held back since.
#[derive(Debug, Default)]
struct Throttle {
    last: Option<Instant>,
    held: u64,
}

struct RefusalLog {
    endpoint: String,
    state: Mutex<Throttle>,
}

fn wanted(meta: &Metadata<'_>) -> bool {
    meta.is_event() && *meta.level() <= Level::WARN && meta.target().starts_with(TLS_TARGET)
}

/// The event's `message` field as text.
#[derive(Default)]
struct Message(String);

impl Visit for Message {
    fn record_debug(&mut self, field: &Field, value: &dyn core::fmt::Debug) {
        if field.name() == "message" {
            self.0 = format!("{value:?}");
        }
    }
}

impl RefusalLog {
    /// The line for `message`: a refused peer, or another word of the TLS link.
    fn line(&self, message: &str) -> String {
        match message.strip_suffix(ACCEPT_HINT) {
            Some(reason) => format!(
                "helirig bridge: refused a peer on {}: {reason}",
                self.endpoint
            ),
            None => format!("helirig bridge: TLS link on {}: {message}", self.endpoint),
        }
    }

    /// Prints `line` unless one went out less than [`LINE_EVERY`] ago.
    fn emit(&self, line: String) {
        let Ok(mut t) = self.state.lock() else {
            return;
        };
        let now = Instant::now();
        if t.last
            .is_some_and(|last| now.duration_since(last) < LINE_EVERY)
        {
            t.held += 1;
            return;
        }
        let held = core::mem::take(&mut t.held);
        t.last = Some(now);
        if held > 0 {
            eprintln!("{line} ({held} more since the last line)");
        } else {
            eprintln!("{line}");
        }
    }
}

impl tracing::Subscriber for RefusalLog {
    fn register_callsite(&self, meta: &'static Metadata<'static>) -> Interest {
        if wanted(meta) {
            Interest::always()
        } else {
            Interest::never()
        }
    }

    fn enabled(&self, meta: &Metadata<'_>) -> bool {
        wanted(meta)
    }

    fn max_level_hint(&self) -> Option<tracing::level_filters::LevelFilter> {
        Some(tracing::level_filters::LevelFilter::WARN)
    }

    fn new_span(&self, _: &span::Attributes<'_>) -> span::Id {
        // Never called: no span is enabled.
        span::Id::from_u64(1)
    }

    fn record(&self, _: &span::Id, _: &span::Record<'_>) {}

    fn record_follows_from(&self, _: &span::Id, _: &span::Id) {}

    fn event(&self, event: &Event<'_>) {
        let mut message = Message::default();
        event.record(&mut message);
        self.emit(self.line(&message.0));
    }

    fn enter(&self, _: &span::Id) {}

    fn exit(&self, _: &span::Id) {}
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_accept_reads_as_a_refused_peer() {
        let log = RefusalLog {
            endpoint: "tls/127.0.0.1:7447".into(),
            state: Mutex::new(Throttle::default()),
        };
        assert_eq!(
            log.line(&format!("peer sent no certificates{ACCEPT_HINT}")),
            "helirig bridge: refused a peer on tls/127.0.0.1:7447: peer sent no certificates"
        );
        assert!(log.line("Unable to set NODELAY").contains("TLS link on"));
    }
}
