//! The library's one error type. Every message names the file, the field and the offending value.

use std::path::PathBuf;

/// Everything that can go wrong when loading input or setting up an analysis.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("{file}: cannot read: {source}")]
    Read {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("{file}: cannot write: {source}")]
    Write {
        file: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A TOML file is malformed, or has a missing, unknown or mistyped field
    /// (the parser's message names the field and its line).
    #[error("{file}: {message}")]
    Parse { file: PathBuf, message: String },
    /// A field parsed but its value is physically impossible or out of range.
    #[error("{file}: field `{field}` = {value}: {reason}")]
    Invalid {
        file: PathBuf,
        field: String,
        value: String,
        reason: String,
    },
    /// A posture that cannot be put on the surface as asked.
    #[error("{file}: posture: {reason}")]
    Posture { file: PathBuf, reason: String },
    /// A command-line argument is out of range.
    #[error("argument `{argument}` = {value}: {reason}")]
    Argument {
        argument: String,
        value: String,
        reason: String,
    },
    /// A figure could not be drawn or written.
    #[error("{file}: cannot draw: {reason}")]
    Figure { file: PathBuf, reason: String },
    /// A log file could not be written or finished.
    #[error("{file}: log: {reason}")]
    Log { file: PathBuf, reason: String },
    /// The engine could not set up or run what was asked.
    #[error("engine: {0}")]
    Engine(String),
}

impl Error {
    /// Shorthand for [`Error::Invalid`].
    pub fn invalid(
        file: impl Into<PathBuf>,
        field: impl Into<String>,
        value: impl ToString,
        reason: impl Into<String>,
    ) -> Self {
        Error::Invalid {
            file: file.into(),
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

/// The library's result type.
pub type Result<T> = std::result::Result<T, Error>;

/// Reads a whole text input file, or the built-in text of a missing default path
/// ([`crate::input::read_text`]); failure is [`Error::Read`].
pub fn read_text(file: &std::path::Path) -> Result<String> {
    crate::input::read_text(file)
}

/// `Ok` if `value` is finite and > 0, else [`Error::Invalid`] naming the file and the field.
pub fn require_positive(file: &std::path::Path, field: &str, value: f64) -> Result<()> {
    if !value.is_finite() || value <= 0.0 {
        return Err(Error::invalid(
            file,
            field,
            value,
            "must be a finite number > 0",
        ));
    }
    Ok(())
}

/// `Ok` if `value` is finite and ≥ 0, else [`Error::Invalid`] naming the file and the field.
pub fn require_non_negative(file: &std::path::Path, field: &str, value: f64) -> Result<()> {
    if !value.is_finite() || value < 0.0 {
        return Err(Error::invalid(
            file,
            field,
            value,
            "must be a finite number >= 0",
        ));
    }
    Ok(())
}
