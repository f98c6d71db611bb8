//! The `--record` file: a versioned header, then one bincode-2 record per tick, written as the
//! run goes so that an interrupted run still leaves a readable file. The format lives here only.

mod background;

pub use background::BackgroundWriter;

use crate::record::TickRecord;
use crate::setup::RunConfig;
use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

/// First bytes of every recording.
pub const MAGIC: [u8; 8] = *b"HELIRIG\0";
/// Version of this file format (independent of the wire version, which is stored too).
pub const FORMAT_VERSION: u32 = 1;

/// The recording's header.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// [`MAGIC`].
    pub magic: [u8; 8],
    /// [`FORMAT_VERSION`].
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

/// A recording that could not be written or read.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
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
}

const CONFIG: bincode::config::Configuration = bincode::config::standard();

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
    /// [`RecordingError`].
    pub fn create(path: &Path, header: &Header) -> Result<Self, RecordingError> {
        let io = |source| RecordingError::Io {
            path: path.to_owned(),
            source,
        };
        let mut out = BufWriter::new(File::create(path).map_err(io)?);
        bincode::serde::encode_into_std_write(header, &mut out, CONFIG).map_err(|e| {
            RecordingError::Encode {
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
    /// [`RecordingError`].
    pub fn push(&mut self, record: &TickRecord) -> Result<(), RecordingError> {
        bincode::serde::encode_into_std_write(record, &mut self.out, CONFIG)
            .map(|_| ())
            .map_err(|e| RecordingError::Encode {
                path: self.path.clone(),
                reason: e.to_string(),
            })
    }

    /// Flushes to disk.
    ///
    /// # Errors
    /// [`RecordingError`].
    pub fn finish(mut self) -> Result<(), RecordingError> {
        self.out.flush().map_err(|source| RecordingError::Io {
            path: self.path.clone(),
            source,
        })
    }
}

/// Reads a whole recording.
///
/// # Errors
/// [`RecordingError`] for I/O, a wrong magic or format version, or a damaged record.
pub fn read(path: &Path) -> Result<(Header, Vec<TickRecord>), RecordingError> {
    let io = |source| RecordingError::Io {
        path: path.to_owned(),
        source,
    };
    let decode = |reason: String| RecordingError::Decode {
        path: path.to_owned(),
        reason,
    };
    let mut input = BufReader::new(File::open(path).map_err(io)?);
    let header: Header = bincode::serde::decode_from_std_read(&mut input, CONFIG)
        .map_err(|e| decode(e.to_string()))?;
    if header.magic != MAGIC {
        return Err(decode("wrong magic bytes".into()));
    }
    if header.format_version != FORMAT_VERSION {
        return Err(decode(format!(
            "format version {}, this helirig reads {FORMAT_VERSION}",
            header.format_version
        )));
    }
    let mut records = Vec::new();
    while !input.fill_buf().map_err(io)?.is_empty() {
        let r: TickRecord = bincode::serde::decode_from_std_read(&mut input, CONFIG)
            .map_err(|e| decode(format!("record {}: {e}", records.len())))?;
        records.push(r);
    }
    Ok((header, records))
}
