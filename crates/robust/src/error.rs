//! Why a robustness study failed: a design or setup, a margin computation, a flight, a shard
//! file, a figure. A leaf module.

use controller::Kind;
use std::path::PathBuf;

/// Why a margin computation or a sweep failed.
#[derive(Debug, thiserror::Error)]
pub enum RobustError {
    /// The run's setup or a design.
    #[error(transparent)]
    Setup(#[from] scenario::SetupError),
    /// A design's margins (an unstable nominal loop, a numerical failure).
    #[error("{design} margins: {source}")]
    Margins {
        /// Which design.
        design: Kind,
        /// The numerical error.
        source: lti::LtiError,
    },
    /// A sample's plant or closed loop could not be built or analysed.
    #[error("sample {sample}, {design}: {reason}")]
    Sample {
        /// The sample's index.
        sample: usize,
        /// Which design.
        design: Kind,
        /// Why.
        reason: String,
    },
    /// A rig flight failed.
    #[error("sample {sample}, {design}: {source}")]
    Launch {
        /// The sample's index.
        sample: usize,
        /// Which design.
        design: Kind,
        /// Why.
        source: Box<supervisor::launch::LaunchError>,
    },
    /// A flight's recording could not be read back.
    #[error(transparent)]
    Record(#[from] record::file::RecordFileError),
    /// Nothing is uncertain: the model file gives no range and the scenario no
    /// `[uncertainty]`.
    #[error("{0}")]
    NothingUncertain(String),
    /// A shard file (I/O, JSON, or files that are not one sweep).
    #[error("{path}: {reason}")]
    Shard {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// Shard files that do not make one sweep.
    #[error("{0}")]
    Mismatch(String),
    /// A report file or a figure.
    #[error("{path}: {reason}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// A worker thread died.
    #[error("robust worker thread: {0}")]
    Thread(String),
}

impl RobustError {
    /// A margin error of `design`.
    pub fn margins(design: Kind, source: lti::LtiError) -> Self {
        Self::Margins { design, source }
    }

    /// Whether the user's input (a file, a flag) is at fault.
    pub fn is_user_error(&self) -> bool {
        match self {
            RobustError::Setup(e) => e.is_user_error(),
            RobustError::Launch { source, .. } => source.is_user_error(),
            RobustError::NothingUncertain(_) | RobustError::Mismatch(_) => true,
            RobustError::Shard { .. } => true,
            _ => false,
        }
    }
}
