//! The library's one error type. Only the binary prints it.

use std::path::PathBuf;

/// Everything that can go wrong, each variant naming the offending file, key or value.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The scene file is not valid TOML, or a value has the wrong type.
    #[error("{file}:{line}:{column}: {key}{message}")]
    Syntax {
        /// The scene file's name.
        file: String,
        /// 1-based line of the offending text.
        line: usize,
        /// 1-based column (in characters).
        column: usize,
        /// The key path with a trailing ": ", or empty when the error is not in a value.
        key: String,
        /// What is wrong.
        message: String,
    },
    /// A value is well-typed but not allowed (negative radius, zero-length direction, …).
    #[error("{file}: {key}: {message}")]
    Invalid {
        /// The scene file's name.
        file: String,
        /// The key path, e.g. `light[2].direction`.
        key: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// An image is larger than the pixel budget (or than anything that can be allocated).
    #[error("{what}: {reason}")]
    TooLarge {
        /// What was being made.
        what: String,
        /// Which limit of [`crate::limits`] it is over, with the numbers.
        reason: String,
    },
    /// Encoding or decoding a PNG failed.
    #[error("{}: {message}", path.display())]
    Image {
        /// The image file.
        path: PathBuf,
        /// The codec's reason.
        message: String,
    },
    /// Options that do not go together.
    #[error("{0}")]
    Usage(String),
    /// A figure id that the registry does not know.
    #[error("no figure, or more than one, is called `{0}` (see `phongfig figures --list`)")]
    UnknownFigure(String),
}

/// The library's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
