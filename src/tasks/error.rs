//! Why a benchmark task could not be made: the base problem cannot be used, a file cannot be
//! read, or the generator found nothing to draw.

use std::path::PathBuf;

use crate::model::ModelError;
use crate::problem::ProblemError;

#[derive(Debug, thiserror::Error)]
pub enum TaskError {
    /// The base problem, or a task made from it, does not resolve.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// The base problem's robot model cannot be read.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A file or folder the generator needs cannot be read or named.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// The base problem is not UTF-8 text or not TOML (the resolver said so first, in practice).
    #[error("{}: {message}", path.display())]
    Base { path: PathBuf, message: String },
    /// The generator found no valid draw (every configuration it tried was in collision, say).
    #[error("{0}")]
    Draw(String),
    /// The certificate could not be written as JSON.
    #[error("cannot write the certificate: {0}")]
    Json(#[from] serde_json::Error),
}
