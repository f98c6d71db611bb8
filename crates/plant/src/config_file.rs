//! The one error of a configuration file (model or scenario) that could not be used, naming
//! the file, and the line and field where it applies. A leaf module.

/// A configuration file (model or scenario) that could not be used. Every variant names the
/// file; parse and validation errors also name the line and the field.
#[derive(Debug, thiserror::Error)]
pub enum ConfigFileError {
    /// The file could not be read.
    #[error("{path}: cannot read {kind} file")]
    Io {
        /// What the file is (`"model"`, `"scenario"`).
        kind: &'static str,
        /// The path as given.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// TOML syntax, an unknown field, a missing field or a wrong type.
    #[error("{path}:{line}:{column}: {message}")]
    Parse {
        /// The file.
        path: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the parser said.
        message: String,
    },
    /// A value that parses but is not allowed (non-finite, τ ≤ 0, inconsistent structure, …).
    #[error("{path}:{line}: field `{field}`: {message}")]
    Invalid {
        /// The file.
        path: String,
        /// 1-based line of the offending value.
        line: usize,
        /// Dotted field name, e.g. `rotor.tau_f_s`.
        field: String,
        /// What is wrong.
        message: String,
    },
}

impl ConfigFileError {
    /// The TOML parser's error in `text` (read from `path`), located and with its field named.
    pub fn toml(text: &str, path: &str, err: &toml::de::Error) -> Self {
        let (line, column, key) = toml_error_location(text, err);
        Self::Parse {
            path: path.to_owned(),
            line,
            column,
            message: toml_error_message(err, key.as_deref()),
        }
    }

    /// A refused value of `field`, whose text starts at byte `offset` of `text`.
    pub fn invalid(
        text: &str,
        path: &str,
        field: impl Into<String>,
        offset: usize,
        message: String,
    ) -> Self {
        Self::Invalid {
            path: path.to_owned(),
            line: line_column(text, offset).0,
            field: field.into(),
            message,
        }
    }

    /// Reads `path`, a `kind` file.
    ///
    /// # Errors
    /// [`ConfigFileError::Io`].
    pub fn read(kind: &'static str, path: &str) -> Result<String, Self> {
        std::fs::read_to_string(path).map_err(|source| Self::Io {
            kind,
            path: path.to_owned(),
            source,
        })
    }
}

/// Where a TOML error points: 1-based line and column, and the key written on that line, or the
/// table whose `[header]` it is (so a type error names its field, or at least its table, even
/// where the parser's message does not: a bad value inside an internally tagged table such as
/// `[reference]` is reported at the table's header, found by fuzzing).
pub fn toml_error_location(text: &str, err: &toml::de::Error) -> (usize, usize, Option<String>) {
    let (line, column) = err.span().map_or((1, 1), |s| line_column(text, s.start));
    let written = text.lines().nth(line - 1).unwrap_or_default().trim();
    let header = written
        .strip_prefix('[')
        .map(|h| h.trim_start_matches('['))
        .and_then(|h| h.split(']').next())
        .map(|h| h.trim().to_owned());
    let key = written
        .split_once('=')
        .map(|(k, _)| k.trim().to_owned())
        .filter(|k| {
            let bare = |c: char| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '"');
            !k.is_empty() && k.chars().all(bare)
        });
    (line, column, key.or(header.filter(|h| !h.is_empty())))
}

/// The parser's message, with the field named when the message does not name it.
pub fn toml_error_message(err: &toml::de::Error, key: Option<&str>) -> String {
    let message = err.message().trim();
    match key {
        Some(k) if !message.contains(&format!("`{k}`")) => format!("field `{k}`: {message}"),
        _ => message.to_owned(),
    }
}

/// 1-based (line, column) of a byte offset in `text`.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = text.get(..offset.min(text.len())).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}
