//! Why a command could not run (exit code 2): a model or problem file that cannot be used, a file
//! or value on the command line, or a file or process the command needed.

use std::path::Path;

use trajopt::diagnostic::Diagnostic;
use trajopt::model::ModelError;
use trajopt::problem::ProblemError;
use trajopt::tasks::TaskError;

#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A robot model (`ROBOT` of `check` and `fk`).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A problem file, or a `--set` on it.
    #[error(transparent)]
    Problem(#[from] ProblemError),
    /// A benchmark task that cannot be made from its base problem (`bench --tasks`).
    #[error("{context}: {source}")]
    Task {
        context: String,
        #[source]
        source: Box<TaskError>,
    },
    /// Another file named on the command line (e.g. `--q-file`), or a line of it.
    #[error("{0}")]
    Input(Diagnostic),
    /// A command-line value that cannot be used.
    #[error("{message}{}", hint.as_ref().map_or(String::new(), |h| format!("\n  hint: {h}")))]
    Argument {
        message: String,
        hint: Option<String>,
    },
    /// Reading or writing a file, or running a process, failed.
    #[error("{what}: {source}")]
    Io {
        what: String,
        #[source]
        source: std::io::Error,
    },
    /// Stdout cannot be written, e.g. because its reader has gone (`main` ends quietly then).
    #[error("cannot write to stdout: {0}")]
    Stdout(#[source] std::io::Error),
    /// A child `trajopt` refused its input (its own message is on stderr above).
    #[error("`{command}` exited with code {code}")]
    Child { command: String, code: i32 },
}

impl CliError {
    /// A bad command-line value, with what would fix it.
    pub fn argument(message: impl Into<String>, hint: impl Into<String>) -> Self {
        CliError::Argument {
            message: message.into(),
            hint: Some(hint.into()),
        }
    }

    /// `what` (e.g. "cannot write the results to out/x") failed with `source`.
    pub fn io(what: impl Into<String>, source: std::io::Error) -> Self {
        CliError::Io {
            what: what.into(),
            source,
        }
    }

    /// A file named on the command line that cannot be read.
    pub fn unreadable(file: &Path, source: &std::io::Error, hint: &str) -> Self {
        let message = format!("cannot read the file: {source}");
        CliError::Input(Diagnostic::new(file, message).with_hint(hint))
    }
}
