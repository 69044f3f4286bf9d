//! The crate's one error type. Every message names what is wrong and where: the file, the
//! row (1-based as a spreadsheet shows it, header = row 1), the column, the parameter and its
//! allowed range.

use std::path::PathBuf;

/// Everything a user can get wrong, and every numerical failure, as one enum.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A bad cell in a data file.
    #[error("{file}: row {row}, column `{column}`: {msg}")]
    Cell { file: PathBuf, row: usize, column: String, msg: String },

    /// A data file that is wrong as a whole (missing column, too short, empty…).
    #[error("{file}: {msg}")]
    Data { file: PathBuf, msg: String },

    /// A hyperparameter or setting outside its allowed range.
    #[error("parameter `{name}` = {value}: expected {expected}")]
    Param { name: String, value: String, expected: String },

    /// A config file (TOML) that cannot be used.
    #[error("{file}: {msg}")]
    Config { file: PathBuf, msg: String },

    /// A model name that is not in the registry.
    #[error("unknown model `{name}`; registered models: {known}")]
    UnknownModel { name: String, known: String },

    /// A numerical failure that has no documented fallback.
    #[error("numerical failure in {context}: {msg}")]
    Numerical { context: String, msg: String },

    /// A trial of an experiment failed; `key` names it (model, params, terrain, scenario, seed).
    #[error("trial {key}: {source}")]
    Trial { key: String, #[source] source: Box<Error> },

    /// An operating-system I/O error, with the path it concerned.
    #[error("{path}: {source}")]
    Io { path: PathBuf, #[source] source: std::io::Error },
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// A parameter outside its range: `Error::param("sr", sr, "a value > 0")`.
    pub fn param(name: &str, value: impl std::fmt::Display, expected: &str) -> Self {
        Error::Param { name: name.to_string(), value: value.to_string(), expected: expected.to_string() }
    }

    /// An I/O error on a path.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io { path: path.into(), source }
    }

    /// A whole-file data error.
    pub fn data(file: impl Into<PathBuf>, msg: impl Into<String>) -> Self {
        Error::Data { file: file.into(), msg: msg.into() }
    }

    /// A numerical failure.
    pub fn numerical(context: &str, msg: impl Into<String>) -> Self {
        Error::Numerical { context: context.to_string(), msg: msg.into() }
    }
}
