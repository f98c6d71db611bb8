//! The `--record` file read back by `record::file::Reader`, fuzzed: any bytes are refused or
//! read without a panic and the reading ends; a valid file gives back its header and records
//! exactly; a file cut at any byte gives the whole records before the cut, then one error
//! naming the file and the cut (none when the cut falls between two records: the format has no
//! end mark); a corrupted header is refused naming the file and what is wrong.

use fuzzkit::fuzz;
use proptest::prelude::*;
use record::TickRecord;
use record::file::{Header, Reader, RecordFileError, Writer};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// A fresh file path in this test process's scratch directory.
fn scratch_file() -> PathBuf {
    static N: AtomicU64 = AtomicU64::new(0);
    let dir = std::env::temp_dir().join(format!("record-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch dir");
    dir.join(format!("{}.bin", N.fetch_add(1, Ordering::Relaxed)))
}

fn config() -> scenario::RunConfig {
    let (s, _) = scenario::Scenario::load("helix").expect("the shipped helix");
    scenario::RunConfig::from_scenario(&s)
}

/// Records with arbitrary values in the fields every recording has (the others default).
fn records() -> impl Strategy<Value = Vec<TickRecord>> {
    let one = (
        any::<u64>(),
        any::<f64>(),
        any::<[f64; 3]>(),
        any::<[f64; 4]>(),
        any::<bool>(),
        any::<u32>(),
    )
        .prop_map(|(tick, t, r, u, held, mask)| TickRecord {
            tick,
            sim_time_s: t,
            reference_ftps: r,
            command_rad: u,
            applied_rad: u,
            held,
            saturated_mask: mask,
            controller_id: mask.rotate_left(7),
            ..TickRecord::default()
        });
    proptest::collection::vec(one, 0..12)
}

/// Writes a recording of `records` under `header`; returns its bytes.
fn write(path: &Path, header: &Header, records: &[TickRecord]) -> Vec<u8> {
    let mut w = Writer::create(path, header).expect("creates");
    for r in records {
        w.push(r).expect("writes");
    }
    w.finish().expect("flushes");
    std::fs::read(path).expect("reads back")
}

/// Everything the reader gives for `path`: the header, then each item until it stops
/// (bounded: a reader that never stops fails the test).
fn read_all(path: &Path) -> Result<(Header, Vec<Result<TickRecord, String>>), String> {
    let (header, reader) = Reader::open(path).map_err(|e| e.to_string())?;
    let items: Vec<_> = reader
        .take(10_000)
        .map(|r| r.map_err(|e| e.to_string()))
        .collect();
    assert!(items.len() < 10_000, "the reader does not stop");
    Ok((header, items))
}

/// NaN-safe equality of records (a NaN written is the same NaN read).
fn same(a: &TickRecord, b: &TickRecord) -> bool {
    format!("{a:?}") == format!("{b:?}")
}

/// The committed seeds (`corpus/`): inputs that once crashed the reader.
fn corpus() -> Vec<(String, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/record/corpus");
    let mut seeds: Vec<_> = std::fs::read_dir(&dir)
        .expect("the corpus directory")
        .flatten()
        .filter(|e| e.path().extension().is_some_and(|x| x == "bin"))
        .map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            (name, std::fs::read(e.path()).expect("a seed"))
        })
        .collect();
    seeds.sort();
    seeds
}

#[test]
fn the_crash_inputs_are_refused_by_name() {
    let seeds = corpus();
    assert!(seeds.len() >= 3, "{seeds:?}");
    for (name, bytes) in seeds {
        let path = scratch_file();
        std::fs::write(&path, &bytes).expect("write");
        let e = Reader::open(&path).map(|_| ()).expect_err(&name);
        let text = e.to_string();
        assert!(
            matches!(e, RecordFileError::Decode { .. }),
            "{name}: {text}"
        );
        assert!(
            text.contains(&path.display().to_string()) && text.contains("its header"),
            "{name}: {text}"
        );
    }
}

#[test]
fn fuzz_record_file_from_any_bytes() {
    let header = Header::new("fuzz", "model", &config());
    let seeds: Vec<Vec<u8>> = corpus().into_iter().map(|(_, b)| b).collect();
    let mutated = (
        proptest::sample::select(seeds),
        any::<proptest::sample::Index>(),
        any::<u8>(),
    )
        .prop_map(|(mut b, at, v)| {
            let i = at.index(b.len());
            b[i] = v;
            b
        });
    let strategy = prop_oneof![
        proptest::collection::vec(any::<u8>(), 0..600),
        mutated,
        // A valid file with a few bytes changed.
        (
            records(),
            proptest::collection::vec((any::<proptest::sample::Index>(), any::<u8>()), 1..4)
        )
            .prop_map(move |(rs, edits)| {
                let mut bytes = write(&scratch_file(), &header, &rs);
                for (at, b) in edits {
                    let i = at.index(bytes.len());
                    bytes[i] = b;
                }
                bytes
            }),
    ];
    fuzz(
        file!(),
        "record file from any bytes",
        512,
        strategy,
        |bytes| {
            let path = scratch_file();
            std::fs::write(&path, &bytes).expect("write");
            if let Err(e) = read_all(&path) {
                prop_assert!(e.contains(&path.display().to_string()), "{}", e);
            }
            let _ = std::fs::remove_file(&path);
            Ok(())
        },
    );
}

#[test]
fn fuzz_a_valid_record_file_reads_back_exactly() {
    let config = config();
    let strategy = ("[a-z0-9_-]{1,32}", "\\PC{0,60}", records());
    fuzz(
        file!(),
        "record file round trip",
        256,
        strategy,
        |(id, source, rs)| {
            let path = scratch_file();
            let header = Header::new(&id, &source, &config);
            write(&path, &header, &rs);
            let (back, items) = read_all(&path).map_err(TestCaseError::fail)?;
            prop_assert_eq!(&back, &header);
            prop_assert_eq!(back.config().ok(), Some(config.clone()));
            prop_assert_eq!(items.len(), rs.len());
            for (got, want) in items.iter().zip(&rs) {
                prop_assert!(got.as_ref().is_ok_and(|g| same(g, want)), "{:?}", got);
            }
            let _ = std::fs::remove_file(&path);
            Ok(())
        },
    );
}

#[test]
fn fuzz_a_record_file_cut_anywhere_keeps_what_is_whole() {
    let header = Header::new("fuzz-cut", "model", &config());
    let strategy = (records(), any::<proptest::sample::Index>());
    fuzz(file!(), "record file cut", 256, strategy, |(rs, at)| {
        let path = scratch_file();
        // Where each record ends: a cut there leaves a shorter file that is whole (the format
        // has no count or end mark, so nothing tells it from a complete one).
        let ends: Vec<usize> = (0..=rs.len())
            .map(|k| write(&path, &header, &rs[..k]).len())
            .collect();
        let whole = write(&path, &header, &rs);
        let header_len = ends[0];
        let cut = at.index(whole.len() + 1);
        let whole_before = ends.iter().filter(|e| **e <= cut).count().saturating_sub(1);
        std::fs::write(&path, &whole[..cut]).expect("cut");
        let shown = path.display().to_string();
        match read_all(&path) {
            Err(e) => {
                prop_assert!(cut < header_len, "cut at {} refused: {}", cut, e);
                prop_assert!(e.contains(&shown) && e.contains("header"), "{}", e);
            }
            Ok((_, items)) => {
                prop_assert!(cut >= header_len);
                let ok = items.iter().take_while(|r| r.is_ok()).count();
                prop_assert_eq!(ok, whole_before, "the whole records before the cut");
                for (got, want) in items.iter().zip(&rs).take(ok) {
                    prop_assert!(got.as_ref().is_ok_and(|g| same(g, want)));
                }
                let rest = &items[ok..];
                if ends.contains(&cut) {
                    prop_assert!(rest.is_empty(), "a cut between records: {:?}", rest);
                } else {
                    prop_assert_eq!(rest.len(), 1, "one error after the cut");
                    let e = rest[0].as_ref().err().cloned().unwrap_or_default();
                    prop_assert!(e.contains(&shown) && e.contains("cut"), "{}", e);
                }
            }
        }
        let _ = std::fs::remove_file(&path);
        Ok(())
    });
}

#[test]
fn a_corrupted_magic_or_format_version_is_refused_by_name() {
    let path = scratch_file();
    let good = write(&path, &Header::new("magic", "model", &config()), &[]);
    let mut bad = good.clone();
    bad[0] = b'X';
    std::fs::write(&path, &bad).expect("write");
    let e = Reader::open(&path).map(|_| ()).expect_err("refused");
    assert!(matches!(e, RecordFileError::Decode { .. }), "{e}");
    assert!(e.to_string().contains("wrong magic bytes"), "{e}");
    // The format version follows the magic (bincode's varint: one byte below 251).
    let mut bad = good;
    bad[8] = 99;
    std::fs::write(&path, &bad).expect("write");
    let e = Reader::open(&path).map(|_| ()).expect_err("refused");
    assert!(e.to_string().contains("format version 99"), "{e}");
    let _ = std::fs::remove_file(&path);
}
