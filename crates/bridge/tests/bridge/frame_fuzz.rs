//! Bridge frames (`bridge::frame`), fuzzed: any bytes decode without a panic, and what decodes
//! encodes back to the same frame; every frame round-trips; a frame with its magic, wire
//! version, kind, length or body corrupted is refused naming what is wrong; a sample frame's
//! body decodes to its type only at its size and with the run's token (every sample type).

use bridge::BridgeError;
use bridge::frame::{Frame, HEADER_LEN, decode, decode_sample, encode};
use fuzzkit::fuzz;
use proptest::prelude::*;
use wire::{Command, Control, Estimate, Measurement, Tick, Topic, Truth, WIRE_VERSION, WireSample};

/// A frame with its own bytes (a `Frame` borrows its body).
#[derive(Debug, Clone)]
enum Owned {
    Sample(Topic, Vec<u8>, u64),
    Ready,
    Line(String),
    Exit(i32),
}

impl Owned {
    fn frame(&self) -> Frame<'_> {
        match self {
            Owned::Sample(topic, bytes, relay_ns) => Frame::Sample {
                topic: *topic,
                bytes,
                relay_ns: *relay_ns,
            },
            Owned::Ready => Frame::Ready,
            Owned::Line(l) => Frame::Line(l),
            Owned::Exit(c) => Frame::Exit(*c),
        }
    }
}

fn any_frame() -> impl Strategy<Value = Owned> {
    prop_oneof![
        (
            proptest::sample::select(Topic::ALL.to_vec()),
            proptest::collection::vec(any::<u8>(), 0..300),
            any::<u64>()
        )
            .prop_map(|(t, b, r)| Owned::Sample(t, b, r)),
        Just(Owned::Ready),
        "\\PC{0,80}".prop_map(Owned::Line),
        any::<i32>().prop_map(Owned::Exit),
    ]
}

fn encoded(f: &Owned) -> Vec<u8> {
    let mut out = Vec::new();
    encode(&f.frame(), &mut out);
    out
}

#[test]
fn fuzz_frames_from_any_bytes() {
    let strategy = prop_oneof![
        proptest::collection::vec(any::<u8>(), 0..400),
        // A valid frame with one byte changed: past the magic and version checks more often.
        (any_frame(), any::<proptest::sample::Index>(), any::<u8>()).prop_map(|(f, at, b)| {
            let mut bytes = encoded(&f);
            let i = at.index(bytes.len());
            bytes[i] = b;
            bytes
        }),
    ];
    fuzz(
        file!(),
        "bridge frame from any bytes",
        2048,
        strategy,
        |bytes| {
            if let Ok(f) = decode(&bytes) {
                let mut again = Vec::new();
                encode(&f, &mut again);
                prop_assert_eq!(decode(&again).ok(), Some(f));
                if let Frame::Sample { topic, bytes, .. } = f {
                    body_of_any_type(topic, bytes);
                }
            }
            Ok(())
        },
    );
}

/// Decodes `bytes` as the sample of `topic` (any token): must not panic.
fn body_of_any_type(topic: Topic, bytes: &[u8]) {
    match topic {
        Topic::Tick => drop(decode_sample::<Tick>(bytes, 0)),
        Topic::Measurement => drop(decode_sample::<Measurement>(bytes, 0)),
        Topic::Truth => drop(decode_sample::<Truth>(bytes, 0)),
        Topic::Estimate => drop(decode_sample::<Estimate>(bytes, 0)),
        Topic::Command => drop(decode_sample::<Command>(bytes, 0)),
        Topic::Control => drop(decode_sample::<Control>(bytes, 0)),
    }
}

#[test]
fn fuzz_every_frame_round_trips() {
    fuzz(file!(), "bridge frame round trip", 1024, any_frame(), |f| {
        let bytes = encoded(&f);
        prop_assert_eq!(decode(&bytes).ok(), Some(f.frame()));
        Ok(())
    });
}

/// One corruption of an encoded frame.
#[derive(Debug, Clone)]
enum Corruption {
    /// Cut to this many bytes, shorter than the header.
    Short(usize),
    /// A magic byte changed.
    Magic(usize, u8),
    /// Another wire version.
    Version(u32),
    /// A kind that is none.
    Kind(u8),
    /// A line frame's body that is not UTF-8.
    BadLine,
    /// An exit frame whose body is not 4 bytes.
    ExitLength(usize),
}

fn corruption() -> impl Strategy<Value = Corruption> {
    let unknown_kind = any::<u8>().prop_filter("no kind", |k| !matches!(k, 1..=6 | 16..=18));
    prop_oneof![
        (0..HEADER_LEN).prop_map(Corruption::Short),
        (0usize..4, any::<u8>()).prop_map(|(i, b)| Corruption::Magic(i, b)),
        any::<u32>()
            .prop_filter("another version", |v| *v != WIRE_VERSION)
            .prop_map(Corruption::Version),
        unknown_kind.prop_map(Corruption::Kind),
        Just(Corruption::BadLine),
        (0usize..12)
            .prop_filter("not 4", |n| *n != 4)
            .prop_map(Corruption::ExitLength),
    ]
}

#[test]
fn fuzz_a_corrupted_frame_is_refused_saying_what_is_wrong() {
    let strategy = (any_frame(), corruption());
    fuzz(
        file!(),
        "bridge frame corrupted",
        1024,
        strategy,
        |(f, c)| {
            let mut bytes = match &c {
                Corruption::BadLine => encoded(&Owned::Line("ok".into())),
                Corruption::ExitLength(_) => encoded(&Owned::Exit(0)),
                _ => encoded(&f),
            };
            let expect = match &c {
                Corruption::Short(n) => {
                    bytes.truncate(*n);
                    "shorter than the 24-byte frame header"
                }
                Corruption::Magic(i, b) => {
                    prop_assume!(bytes[*i] != *b);
                    bytes[*i] = *b;
                    "magic"
                }
                Corruption::Version(v) => {
                    bytes[4..8].copy_from_slice(&v.to_le_bytes());
                    "wire version"
                }
                Corruption::Kind(k) => {
                    bytes[8] = *k;
                    "kind"
                }
                Corruption::BadLine => {
                    bytes.extend_from_slice(&[0xff, 0xfe]);
                    "line"
                }
                Corruption::ExitLength(n) => {
                    bytes.resize(HEADER_LEN + n, 0);
                    "kind 18"
                }
            };
            let e = match decode(&bytes) {
                Ok(got) => return Err(TestCaseError::fail(format!("{c:?} decoded: {got:?}"))),
                Err(e) => e,
            };
            prop_assert!(e.to_string().contains(expect), "{:?}: {}", c, e);
            if let (Corruption::Version(v), BridgeError::WireVersion { found, expected }) = (&c, &e)
            {
                prop_assert_eq!((*found, *expected), (*v, WIRE_VERSION));
            }
            Ok(())
        },
    );
}

/// A sample body decodes only at its type's size and with the run's token.
fn sample_body<T: WireSample>() {
    let size = size_of::<T>();
    let strategy = (
        proptest::collection::vec(any::<u8>(), size),
        any::<u64>(),
        any::<u64>(),
        0..2 * size,
    );
    let target = format!("bridge {} body", T::TOPIC.as_str());
    fuzz(
        file!(),
        &target,
        256,
        strategy,
        |(raw, token, other, len)| {
            let mut s = T::from_bytes(&raw).expect("its size");
            s.header_mut().run_token = token;
            let topic = T::TOPIC.as_str();
            let ok = decode_sample::<T>(s.as_bytes(), token).map_err(|e| e.to_string());
            prop_assert_eq!(ok.map(|d| d.as_bytes().to_vec()), Ok(s.as_bytes().to_vec()));
            if other != token {
                let e = decode_sample::<T>(s.as_bytes(), other)
                    .err()
                    .map(|e| e.to_string());
                prop_assert!(
                    e.as_ref()
                        .is_some_and(|e| e.contains(topic) && e.contains("token"))
                );
            }
            if len != size {
                let mut cut = s.as_bytes().to_vec();
                cut.resize(len, 0);
                let e = decode_sample::<T>(&cut, token).err().map(|e| e.to_string());
                let named = format!("{topic}: {len} bytes, the type has {size}");
                prop_assert!(e.as_ref().is_some_and(|e| e.contains(&named)), "{:?}", e);
            }
            Ok(())
        },
    );
}

#[test]
fn fuzz_sample_bodies_of_every_type() {
    sample_body::<Tick>();
    sample_body::<Measurement>();
    sample_body::<Truth>();
    sample_body::<Estimate>();
    sample_body::<Command>();
    sample_body::<Control>();
}
