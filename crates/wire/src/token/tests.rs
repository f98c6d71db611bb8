//! The run token owes nothing to the run id: 1,000 tokens beside their ids show no trace of the
//! old pid-and-clock formula, their bits are balanced, and two drawn in one microsecond differ.
#![allow(clippy::panic)] // a test fails by panicking

use super::generate;
use crate::RunId;
use std::time::{SystemTime, UNIX_EPOCH};

/// How many (id, token) pairs the statistical tests draw.
const DRAWS: u32 = 1_000;

/// Each bit is set in `DRAWS / 2` draws on average, binomial with σ = √(n/4) ≈ 15.8 for
/// n = 1,000; a tolerance of 5σ (79 draws, 7.9 %) fails a fair source with probability
/// 5.7·10⁻⁷ per bit, 3.7·10⁻⁵ for all 64.
const BIT_TOLERANCE: u32 = 79;

/// The formula a guessable token would follow: the id's clock reading `t` and pid mixed with a
/// constant, which anyone who sees the id (every user sees it in `/dev/shm`) recomputes.
const OLD_MIX: u64 = 0x9e37_79b9_7f4a_7c15;

/// One second, ns.
const SECOND_NS: u64 = 1_000_000_000;

/// The pid and the wall-clock time (ns since the epoch) a generated run id is made of
/// (`<pid base 36>-<ns base 36>`, see [`RunId::generate`]).
fn pid_and_time(id: &RunId) -> (u64, u64) {
    let (pid, t) = id.as_str().split_once('-').expect("pid-time");
    let parse = |s: &str| u64::from_str_radix(s, 36).expect("base 36");
    (parse(pid), parse(t))
}

fn draw() -> (RunId, u64) {
    let id = RunId::generate();
    (id, generate().expect("the OS has a random source"))
}

#[test]
fn a_tokens_ids_pid_and_time_do_not_give_it_away() {
    let now_ns = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .expect("after 1970")
        .as_nanos() as u64;
    for _ in 0..DRAWS {
        let (id, token) = draw();
        let (pid, t_ns) = pid_and_time(&id);
        // The id is what the test thinks it is: this process's pid and this moment.
        assert_eq!(pid, u64::from(std::process::id()), "{id}");
        assert!(t_ns.abs_diff(now_ns) < 60 * SECOND_NS, "{id}");
        // Undoing the old formula must not give back the id's time (ns, or µs if `t` were
        // counted in microseconds) within a second.
        let t_guess = token ^ (pid << 32) ^ OLD_MIX;
        assert!(
            t_guess.abs_diff(t_ns) > SECOND_NS,
            "token {token:#x} of {id} is the old formula of its time"
        );
        assert!(
            t_guess.abs_diff(t_ns / 1_000) > 1_000_000,
            "token {token:#x} of {id} is the old formula of its time in µs"
        );
    }
}

#[test]
fn each_bit_of_a_token_is_set_half_the_time() {
    let mut set = [0u32; 64];
    let mut seen = std::collections::HashSet::new();
    for _ in 0..DRAWS {
        let (_, token) = draw();
        assert!(seen.insert(token), "token {token:#x} drawn twice");
        for (bit, count) in set.iter_mut().enumerate() {
            *count += u32::from((token >> bit) & 1 == 1);
        }
    }
    let half = DRAWS / 2;
    for (bit, count) in set.iter().enumerate() {
        assert!(
            count.abs_diff(half) <= BIT_TOLERANCE,
            "bit {bit} set in {count} of {DRAWS} tokens (expected {half} ± {BIT_TOLERANCE})"
        );
    }
}

#[test]
fn two_tokens_drawn_in_the_same_microsecond_differ() {
    let micros = || {
        SystemTime::now()
            .duration_since(UNIX_EPOCH)
            .map(|d| d.as_micros())
            .unwrap_or_default()
    };
    let mut same_microsecond = 0;
    for _ in 0..1_000_000 {
        let before = micros();
        let (a, b) = (generate().expect("token"), generate().expect("token"));
        if micros() == before {
            same_microsecond += 1;
            assert_ne!(a, b, "two runs started at {before} µs share a token");
        }
        if same_microsecond == 100 {
            return;
        }
    }
    panic!("only {same_microsecond} of 1,000,000 pairs were drawn within one microsecond");
}
