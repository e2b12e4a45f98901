//! Errors of the reference crate. Every variant names what was wrong and where (file, line,
//! field) so that the command-line program can print it as is.

use std::path::PathBuf;

/// Anything that can go wrong while loading a scene, reading or writing an image.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("cannot read {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },

    /// Malformed TOML or a field of the wrong type. The message of the `toml` crate names the
    /// line and column.
    #[error("{path}: {message}")]
    SceneSyntax { path: PathBuf, message: String },

    /// A well-formed scene file with a value that makes no sense.
    #[error("{path}: field `{field}`: {message}")]
    SceneField {
        path: PathBuf,
        field: String,
        message: String,
    },

    /// A problem in an OBJ or MTL file; `line` is 1-based when known.
    #[error("{path}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Mesh {
        path: PathBuf,
        line: Option<usize>,
        message: String,
    },

    #[error("{path}: {message}")]
    Image { path: PathBuf, message: String },

    /// A setting given to an algorithm (not read from a file) is out of range.
    #[error("{name}: {message}")]
    Setting { name: String, message: String },

    /// A setting name no technique of its table knows; `known` lists the names it has.
    #[error("{name}: unknown setting (known: {})", known.join(", "))]
    UnknownSetting { name: String, known: Vec<String> },
}

pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    pub(crate) fn setting(name: &str, message: impl Into<String>) -> Self {
        Error::Setting {
            name: name.to_string(),
            message: message.into(),
        }
    }
}
