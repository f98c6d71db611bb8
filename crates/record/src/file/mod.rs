//! The `--record` file: a versioned header, then one bincode-2 record per tick, written as the
//! run goes so that an interrupted run still leaves a readable file. The format lives here
//! only: [`Writer`] (and [`BackgroundWriter`], the same off the clock thread) writes it,
//! [`Reader`] reads it back one record at a time.
//!
//! ```
//! use record::file::{Header, Reader, Writer};
//! # let dir = std::env::temp_dir().join(format!("record-doc-{}", std::process::id()));
//! # std::fs::create_dir_all(&dir)?;
//! # let path = dir.join("run.bin");
//! # let (scenario, _) = scenario::Scenario::load("helix")?;
//! # let config = scenario::RunConfig::from_scenario(&scenario);
//! # let mut w = Writer::create(&path, &Header::new("doc", "model", &config))?;
//! # for k in 0..3 { w.push(&record::TickRecord { tick: k, ..record::TickRecord::default() })?; }
//! # w.finish()?;
//! // `helirig run --record run.bin` wrote the file; read it back record by record:
//! let (header, reader) = Reader::open(&path)?;
//! println!("run {} ({})", header.run_id, header.config()?.scenario);
//! for record in reader {
//!     let r = record?; // a file cut short (a killed run) ends in an error naming the cut
//!     println!("tick {}: north {:.1} ft", r.tick, r.position_world_ft[0]);
//! }
//! # std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod background;

pub use background::BackgroundWriter;

use crate::TickRecord;
use scenario::RunConfig;
use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

/// First bytes of every recording.
pub const MAGIC: [u8; 8] = *b"HELIRIG\0";
/// Version of this file format (independent of the wire version, which is stored too).
pub const FORMAT_VERSION: u32 = 2;
// Version 2: the servos' demand and rate limit, the sensors' dropouts, the innovation and
// its NIS, the air (turbulence, gusts, wind) in every record.

/// The recording's header.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// `MAGIC`.
    pub magic: [u8; 8],
    /// `FORMAT_VERSION`.
    pub format_version: u32,
    /// The wire version of the run's samples.
    pub wire_version: u32,
    /// The run id.
    pub run_id: String,
    /// The model's provenance sentence.
    pub model_source: String,
    /// The effective configuration as JSON (it has internally tagged enums, which bincode
    /// cannot decode).
    pub config_json: String,
}

impl Header {
    /// A header for a run.
    pub fn new(run_id: &str, model_source: &str, config: &RunConfig) -> Self {
        Self {
            magic: MAGIC,
            format_version: FORMAT_VERSION,
            wire_version: wire::WIRE_VERSION,
            run_id: run_id.to_owned(),
            model_source: model_source.to_owned(),
            config_json: serde_json::to_string(config).unwrap_or_default(),
        }
    }

    /// The run's configuration.
    ///
    /// # Errors
    /// If the stored JSON does not parse.
    pub fn config(&self) -> Result<RunConfig, serde_json::Error> {
        serde_json::from_str(&self.config_json)
    }
}

/// A `--record` file that could not be written or read (the Rerun `.rrd` is the `viz`
/// crate's).
#[derive(Debug, thiserror::Error)]
pub enum RecordFileError {
    /// File I/O.
    #[error("{path}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Encoding.
    #[error("{path}: cannot encode: {reason}")]
    Encode {
        /// The file.
        path: PathBuf,
        /// The encoder's message.
        reason: String,
    },
    /// Not a recording, or a damaged one.
    #[error("{path}: not a helirig recording or damaged: {reason}")]
    Decode {
        /// The file.
        path: PathBuf,
        /// What was wrong.
        reason: String,
    },
    /// The file ends inside a record, or a record cannot be decoded (a run killed while
    /// writing): the records before the cut were read.
    #[error("{path}: {cut}")]
    Cut {
        /// The file.
        path: PathBuf,
        /// Where and why.
        cut: Cut,
    },
}

const CONFIG: bincode::config::Configuration = bincode::config::standard();

/// The most bytes one header or record may claim when read. A length read from a damaged file
/// can claim up to 2^64 bytes, which bincode without a limit allocates at once: a capacity
/// overflow panic or an aborted process instead of an error (found by fuzzing the reader,
/// `crates/record/tests/record/file_fuzz.rs`). A header is a few kB, a record 1 kB.
pub const MAX_DECODE_BYTES: usize = 64 << 20;

/// [`CONFIG`] with [`MAX_DECODE_BYTES`]: the same encoding, read within the limit.
const READ_CONFIG: bincode::config::Configuration<
    bincode::config::LittleEndian,
    bincode::config::Varint,
    bincode::config::Limit<MAX_DECODE_BYTES>,
> = CONFIG.with_limit::<MAX_DECODE_BYTES>();

/// Writes a recording as the run goes.
#[derive(Debug)]
pub struct Writer {
    path: PathBuf,
    out: BufWriter<File>,
}

impl Writer {
    /// Creates `path` and writes the header.
    ///
    /// # Errors
    /// [`RecordFileError`].
    pub fn create(path: &Path, header: &Header) -> Result<Self, RecordFileError> {
        let io = |source| RecordFileError::Io {
            path: path.to_owned(),
            source,
        };
        let mut out = BufWriter::new(File::create(path).map_err(io)?);
        bincode::serde::encode_into_std_write(header, &mut out, CONFIG).map_err(|e| {
            RecordFileError::Encode {
                path: path.to_owned(),
                reason: e.to_string(),
            }
        })?;
        Ok(Self {
            path: path.to_owned(),
            out,
        })
    }

    /// Appends one record.
    ///
    /// # Errors
    /// [`RecordFileError`].
    pub fn push(&mut self, record: &TickRecord) -> Result<(), RecordFileError> {
        bincode::serde::encode_into_std_write(record, &mut self.out, CONFIG)
            .map(|_| ())
            .map_err(|e| RecordFileError::Encode {
                path: self.path.clone(),
                reason: e.to_string(),
            })
    }

    /// Flushes to disk.
    ///
    /// # Errors
    /// [`RecordFileError`].
    pub fn finish(mut self) -> Result<(), RecordFileError> {
        self.out.flush().map_err(|source| RecordFileError::Io {
            path: self.path.clone(),
            source,
        })
    }
}

/// A recording opened for reading, one record at a time (constant memory for any length).
///
/// As an [`Iterator`] it yields each [`TickRecord`] in tick order, then stops; a file cut
/// short yields one [`RecordFileError::Cut`] after its last whole record (a cut that falls
/// between two records leaves a file nothing tells from a complete one: it just ends). The example is in
/// the [module documentation](self).
#[derive(Debug)]
pub struct Reader {
    path: PathBuf,
    input: BufReader<File>,
    read: u64,
    last_tick: Option<u64>,
    /// A cut or a read error was returned: the iterator yields nothing more.
    ended: bool,
}

/// Where a recording ends short: the records before were read, the rest is not there.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Cut {
    /// Records read before the cut.
    pub records: u64,
    /// The tick of the last whole record, if any.
    pub last_tick: Option<u64>,
    /// What the decoder said at the cut.
    pub reason: String,
}

impl std::fmt::Display for Cut {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.last_tick {
            Some(k) => write!(
                f,
                "cut after record {} (tick {k}): {}",
                self.records, self.reason
            ),
            None => write!(f, "cut before the first record: {}", self.reason),
        }
    }
}

impl Reader {
    /// Opens `path` and reads its header.
    ///
    /// # Errors
    /// [`RecordFileError`] for I/O, a wrong magic or format version, or a damaged header.
    pub fn open(path: &Path) -> Result<(Header, Self), RecordFileError> {
        let io = |source| RecordFileError::Io {
            path: path.to_owned(),
            source,
        };
        let decode = |reason: String| RecordFileError::Decode {
            path: path.to_owned(),
            reason,
        };
        let mut input = BufReader::new(File::open(path).map_err(io)?);
        let header: Header = bincode::serde::decode_from_std_read(&mut input, READ_CONFIG)
            .map_err(|e| {
                decode(format!(
                    "its header: {}",
                    cut_reason(&e).replace("next record", "header")
                ))
            })?;
        if header.magic != MAGIC {
            return Err(decode("wrong magic bytes".into()));
        }
        if header.format_version != FORMAT_VERSION {
            return Err(decode(format!(
                "format version {}, this helirig reads {FORMAT_VERSION}",
                header.format_version
            )));
        }
        let reader = Self {
            path: path.to_owned(),
            input,
            read: 0,
            last_tick: None,
            ended: false,
        };
        Ok((header, reader))
    }

    /// The next record, `Ok(None)` at the end of the file, or `Err(cut)` where the file ends
    /// inside a record or a record cannot be decoded (a run killed while writing).
    ///
    /// # Errors
    /// [`RecordFileError::Io`] if the file cannot be read at all.
    pub fn next_record(&mut self) -> Result<Result<Option<TickRecord>, Cut>, RecordFileError> {
        let at_end = self
            .input
            .fill_buf()
            .map_err(|source| RecordFileError::Io {
                path: self.path.clone(),
                source,
            })?
            .is_empty();
        if at_end {
            return Ok(Ok(None));
        }
        match bincode::serde::decode_from_std_read::<TickRecord, _, _>(&mut self.input, READ_CONFIG)
        {
            Ok(r) => {
                self.read += 1;
                self.last_tick = Some(r.tick);
                Ok(Ok(Some(r)))
            }
            Err(e) => Ok(Err(Cut {
                records: self.read,
                last_tick: self.last_tick,
                reason: cut_reason(&e),
            })),
        }
    }
}

impl Iterator for Reader {
    type Item = Result<TickRecord, RecordFileError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.ended {
            return None;
        }
        match self.next_record() {
            Ok(Ok(r)) => r.map(Ok),
            Ok(Err(cut)) => {
                // Nothing can follow a cut: the rest of the file is not aligned to a record.
                self.ended = true;
                Some(Err(RecordFileError::Cut {
                    path: self.path.clone(),
                    cut,
                }))
            }
            Err(e) => {
                self.ended = true;
                Some(Err(e))
            }
        }
    }
}

/// The decoder's error in words: a file that ends inside a record says so.
fn cut_reason(e: &bincode::error::DecodeError) -> String {
    match e {
        bincode::error::DecodeError::Io { inner, .. }
            if inner.kind() == std::io::ErrorKind::UnexpectedEof =>
        {
            "the file ends inside the next record".to_owned()
        }
        bincode::error::DecodeError::UnexpectedEnd { .. } => {
            "the file ends inside the next record".to_owned()
        }
        other => format!("the next record cannot be decoded: {other}"),
    }
}

/// Reads a whole recording into memory (tests, short runs; `helirig replay` streams with
/// `Reader`).
///
/// # Errors
/// [`RecordFileError`] for I/O, a wrong magic or format version, or a damaged record.
pub fn read(path: &Path) -> Result<(Header, Vec<TickRecord>), RecordFileError> {
    let (header, mut reader) = Reader::open(path)?;
    let mut records = Vec::new();
    loop {
        match reader.next_record()? {
            Ok(Some(r)) => records.push(r),
            Ok(None) => return Ok((header, records)),
            Err(cut) => {
                return Err(RecordFileError::Cut {
                    path: path.to_owned(),
                    cut,
                });
            }
        }
    }
}
