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

    /// The file could not be read (see [`crate::input`]).
    pub fn read(file: &Path, err: &crate::input::ReadError) -> Self {
        let mut d = err.diagnostic(file, "file");
        if err.is_not_found() {
            d.hint = Some(
                "check the path (relative paths start at the current directory, or at the including file for <include>)"
                    .into(),
            );
        }
        ModelError::Read(d)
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
        self.diagnostic_mut().context = Some(element.into().into_boxed_str());
        self
    }

    /// Adds a note (shown after the message, before the hint).
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        let d = self.diagnostic_mut();
        *d = std::mem::replace(d, Diagnostic::new(Path::new(""), "")).with_note(note);
        self
    }

    /// Says what would fix it.
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.diagnostic_mut().hint = Some(hint.into().into_boxed_str());
        self
    }
}
