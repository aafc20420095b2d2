//! The one error type of model loading: which file, where in it, what is wrong, how to fix it.

use std::path::Path;

use crate::diagnostic::Diagnostic;

/// A robot file that cannot be used. Its message names the file, the element and line/column
/// where there is one, says what is wrong, and how to fix it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The file (or an included one) cannot be read.
    #[error("{0}")]
    Read(Diagnostic),
    /// The file is not well-formed: empty, truncated, or not XML.
    #[error("{0}")]
    Syntax(Diagnostic),
    /// The file is well-formed but describes something trajopt cannot use.
    #[error("{0}")]
    Invalid(Diagnostic),
}

impl ModelError {
    /// A model `file` that trajopt cannot use.
    pub fn new(file: &Path, message: impl Into<String>) -> Self {
        ModelError::Invalid(Diagnostic::new(file, message))
    }

    /// A `file` that is not well-formed.
    pub fn syntax(file: &Path, message: impl Into<String>) -> Self {
        ModelError::Syntax(Diagnostic::new(file, message))
    }

    /// The file could not be read.
    pub fn io(file: &Path, err: &std::io::Error) -> Self {
        let hint = match err.kind() {
            std::io::ErrorKind::NotFound => {
                "check the path (relative paths start at the current directory, or at the including file for <include>)"
            }
            std::io::ErrorKind::PermissionDenied => "make the file readable",
            _ => "check that the path names a readable text file",
        };
        let message = format!("cannot read the file: {err}");
        ModelError::Read(Diagnostic::new(file, message).with_hint(hint))
    }

    /// What is wrong where.
    pub fn diagnostic(&self) -> &Diagnostic {
        match self {
            ModelError::Read(d) | ModelError::Syntax(d) | ModelError::Invalid(d) => d,
        }
    }

    fn diagnostic_mut(&mut self) -> &mut Diagnostic {
        match self {
            ModelError::Read(d) | ModelError::Syntax(d) | ModelError::Invalid(d) => d,
        }
    }

    /// Sets the 1-based line and column.
    pub fn at(mut self, line: u32, column: u32) -> Self {
        self.diagnostic_mut().position = Some((line, column));
        self
    }

    /// Names the element at fault.
    pub fn in_element(mut self, element: impl Into<String>) -> Self {
        self.diagnostic_mut().context = Some(element.into());
        self
    }

    /// Says what would fix it.
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.diagnostic_mut().hint = Some(hint.into());
        self
    }
}
