//! The crate's error type. Every input path returns one of these; none panics.

use std::path::PathBuf;

/// Everything that can go wrong in texmap, each variant printable as one line.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be opened, read or written.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// An image could not be decoded or has unusable contents.
    #[error("{}: {reason}", path.display())]
    Image { path: PathBuf, reason: String },
    /// A glTF file could not be imported.
    #[error("{}: {reason}", path.display())]
    Gltf { path: PathBuf, reason: String },
    /// A scene file (`.toml`) could not be read or has a bad field.
    #[error("{}: {reason}", path.display())]
    SceneFile { path: PathBuf, reason: String },
    /// A parameter is out of its valid range.
    #[error("invalid {name}: {reason}")]
    InvalidParam { name: String, reason: String },
    /// No GPU adapter could be found.
    #[error("no GPU adapter: {0}")]
    NoAdapter(String),
    /// The GPU reported a validation error, an out-of-memory or a lost device.
    #[error("GPU error: {0}")]
    Gpu(String),
    /// The adapter lacks a feature that was asked for.
    #[error("unsupported: {0}")]
    Unsupported(String),
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    pub fn param(name: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::InvalidParam {
            name: name.into(),
            reason: reason.into(),
        }
    }

    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    pub fn image(path: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        Error::Image {
            path: path.into(),
            reason: reason.into(),
        }
    }

    pub fn scene_file(path: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        Error::SceneFile {
            path: path.into(),
            reason: reason.into(),
        }
    }

    pub fn gltf(path: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        Error::Gltf {
            path: path.into(),
            reason: reason.into(),
        }
    }
}
