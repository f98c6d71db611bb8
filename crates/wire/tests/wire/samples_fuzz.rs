//! Every wire sample from bytes, generically (a sample that gains fields is covered as it is):
//! any bytes decode to a sample exactly when they have its size and give back the same bytes;
//! a sample of finite numbers is accepted, and a NaN or an infinity in any one of its
//! floating-point fields (found through `wire::layout`) is refused.

use fuzzkit::fuzz;
use proptest::prelude::*;
use wire::layout::{SampleLayout, samples};
use wire::{Command, Control, Estimate, Measurement, Tick, Topic, Truth, WireSample};

/// One scalar slot of a sample: the field it belongs to (`header.sim_time_s`, `x[3]`), its
/// byte offset and its type.
#[derive(Debug, Clone)]
struct Slot {
    field: String,
    offset: usize,
    kind: &'static str,
}

/// The element type and count of a field's Rust type (`[f64; 3]` → (`f64`, 3)).
fn element(rust_type: &'static str) -> (&'static str, usize) {
    match rust_type
        .strip_prefix('[')
        .and_then(|r| r.strip_suffix(']'))
        .and_then(|r| r.split_once("; "))
    {
        Some((elem, n)) => (elem, n.parse().unwrap_or(0)),
        None => (rust_type, 1),
    }
}

fn size_of_scalar(kind: &str) -> usize {
    match kind {
        "f64" | "u64" | "i64" => 8,
        "f32" | "u32" | "i32" => 4,
        "u16" | "i16" => 2,
        _ => 1,
    }
}

/// Every scalar slot of sample `name`, nested structs (the header) flattened.
fn slots(name: &str, all: &[SampleLayout]) -> Vec<Slot> {
    let layout = all
        .iter()
        .find(|l| l.name == name)
        .expect("a sample's layout");
    let mut out = Vec::new();
    for f in &layout.fields {
        let nested = f.rust_type.rsplit("::").next().unwrap_or_default();
        if f.rust_type.contains("::") && all.iter().any(|l| l.name == nested) {
            for s in slots(nested, all) {
                out.push(Slot {
                    field: format!("{}.{}", f.name, s.field),
                    offset: f.offset + s.offset,
                    kind: s.kind,
                });
            }
            continue;
        }
        let (kind, n) = element(f.rust_type);
        let step = size_of_scalar(kind);
        for i in 0..n {
            let field = if n == 1 {
                f.name.to_owned()
            } else {
                format!("{}[{i}]", f.name)
            };
            out.push(Slot {
                field,
                offset: f.offset + i * step,
                kind,
            });
        }
    }
    out
}

/// The layout name of `T` (`wire::samples::Tick` → `Tick`).
fn name_of<T>() -> &'static str {
    core::any::type_name::<T>()
        .rsplit("::")
        .next()
        .unwrap_or_default()
}

/// Bytes of `T` with every `f64` slot set from `floats` (cycled), every `u32` slot 1 (a valid
/// count, id or kind) and every other byte from `fill`.
fn sample_bytes<T: WireSample>(slots: &[Slot], floats: &[f64], fill: &[u8]) -> Vec<u8> {
    let mut bytes = fill.to_vec();
    bytes.resize(size_of::<T>(), 0);
    for (i, s) in slots.iter().enumerate() {
        let at = s.offset;
        match s.kind {
            "f64" => {
                let v = floats.get(i % floats.len().max(1)).copied().unwrap_or(0.0);
                bytes[at..at + 8].copy_from_slice(&v.to_ne_bytes());
            }
            "u32" => bytes[at..at + 4].copy_from_slice(&1u32.to_ne_bytes()),
            _ => {}
        }
    }
    bytes
}

fn any_bytes_decode_by_size<T: WireSample>() {
    let size = size_of::<T>();
    let strategy = prop_oneof![
        proptest::collection::vec(any::<u8>(), size),
        proptest::collection::vec(any::<u8>(), 0..2 * size + 2),
    ];
    let target = format!("{} from any bytes", T::TOPIC.as_str());
    fuzz(file!(), &target, 512, strategy, |bytes| {
        match T::from_bytes(&bytes) {
            Some(s) => {
                prop_assert_eq!(bytes.len(), size);
                prop_assert_eq!(s.as_bytes(), &bytes[..]);
                // Judging any bit pattern must not panic.
                let _ = s.is_finite();
                let _ = s.header().run_token;
            }
            None => prop_assert_ne!(bytes.len(), size),
        }
        Ok(())
    });
}

fn one_non_finite_field_is_refused<T: WireSample>() {
    let all = samples();
    let slots = slots(name_of::<T>(), &all);
    let floats: Vec<usize> = (0..slots.len())
        .filter(|i| slots[*i].kind == "f64")
        .collect();
    assert!(!floats.is_empty(), "{}: no f64 field", name_of::<T>());
    let bad = prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)];
    let strategy = (
        proptest::collection::vec(-1e12f64..1e12, 1..64),
        proptest::collection::vec(any::<u8>(), size_of::<T>()),
        proptest::sample::select(floats),
        bad,
    );
    let target = format!("{} with one non-finite field", T::TOPIC.as_str());
    fuzz(
        file!(),
        &target,
        256,
        strategy,
        |(values, fill, at, bad)| {
            let good = sample_bytes::<T>(&slots, &values, &fill);
            let sample = T::from_bytes(&good).expect("the size");
            prop_assert!(sample.is_finite(), "finite numbers refused: {:?}", sample);
            prop_assert_eq!(sample.as_bytes(), &good[..]);
            let mut broken = good.clone();
            let o = slots[at].offset;
            broken[o..o + 8].copy_from_slice(&bad.to_ne_bytes());
            let refused = T::from_bytes(&broken).is_some_and(|s| !s.is_finite());
            prop_assert!(refused, "{} = {} accepted", slots[at].field, bad);
            Ok(())
        },
    );
}

/// Runs `check::<T>()` for every sample type of the wire.
macro_rules! every_sample {
    ($check:ident) => {
        $check::<Tick>();
        $check::<Measurement>();
        $check::<Truth>();
        $check::<Estimate>();
        $check::<Command>();
        $check::<Control>();
    };
}

#[test]
fn every_topic_has_its_sample_in_these_targets() {
    let mut topics = Vec::new();
    macro_rules! topic {
        ($($t:ty),+) => { $( topics.push(<$t as WireSample>::TOPIC); )+ };
    }
    topic!(Tick, Measurement, Truth, Estimate, Command, Control);
    assert_eq!(
        topics,
        Topic::ALL.to_vec(),
        "a sample type missing from every_sample!"
    );
}

#[test]
fn fuzz_every_sample_from_any_bytes() {
    every_sample!(any_bytes_decode_by_size);
}

#[test]
fn fuzz_every_sample_refuses_a_non_finite_field() {
    every_sample!(one_non_finite_field_is_refused);
}
