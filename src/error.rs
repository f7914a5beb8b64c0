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
    /// A motion-capture trial that cannot be analysed: what is missing or wrong in it.
    #[error("{file}: {what}: {reason}")]
    Trial {
        file: PathBuf,
        what: String,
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
    /// An impact that cannot be resolved as given: what is wrong with it.
    #[error("impact: {what}: {reason}")]
    Impact { what: String, reason: String },
    /// The engine could not set up or run what was asked.
    #[error("engine: {0}")]
    Engine(String),
    /// A walk did not complete: the walker fell (its records up to the fall are written).
    #[error(
        "the walk did not complete: the walker fell at {time_s:.3} s ({cause}); \
         its records up to the fall are in {}",
        out.display()
    )]
    Fell {
        out: PathBuf,
        time_s: f64,
        cause: String,
    },
    /// Some runs of a batch failed (each was reported; the others are in the summary).
    #[error("{failed} of {runs} runs failed (listed above; status `failed` in {})", summary.display())]
    RunsFailed {
        failed: usize,
        runs: usize,
        summary: PathBuf,
    },
}

/// Exit code of a command that completed.
pub const EXIT_OK: u8 = 0;
/// Exit code of an error in the input or the run.
pub const EXIT_ERROR: u8 = 1;
/// Exit code of a usage error on the command line (clap's).
pub const EXIT_USAGE: u8 = 2;
/// Exit code of a walk that did not complete because the walker fell (`simulate`).
pub const EXIT_FELL: u8 = 3;
/// Exit code of a batch (`sweep`, the main job) in which some runs failed.
pub const EXIT_RUNS_FAILED: u8 = 4;

impl Error {
    /// The process exit code for this error: [`EXIT_FELL`], [`EXIT_RUNS_FAILED`], or
    /// [`EXIT_ERROR`] for everything else.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Fell { .. } => EXIT_FELL,
            Error::RunsFailed { .. } => EXIT_RUNS_FAILED,
            _ => EXIT_ERROR,
        }
    }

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
/// ([`crate::builtin::read_text`]); failure is [`Error::Read`].
pub fn read_text(file: &std::path::Path) -> Result<String> {
    crate::builtin::read_text(file)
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
