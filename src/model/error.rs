//! The one error type of model loading: which file, where in it, what is wrong, how to fix it.

use std::fmt;
use std::path::{Path, PathBuf};

/// A robot file that cannot be used. Its message names the file, the element and line/column
/// where there is one, says what is wrong, and how to fix it.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelError {
    /// The file at fault (an included file when the fault is there).
    pub file: PathBuf,
    /// 1-based line and column of the offending element or attribute, when known.
    pub position: Option<(u32, u32)>,
    /// The element, e.g. `joint 'fr3v2_joint4'` or `<body name="link2">`.
    pub element: Option<String>,
    /// What is wrong.
    pub message: String,
    /// What would fix it.
    pub hint: Option<String>,
}

impl ModelError {
    /// An error about `file` as a whole.
    pub fn new(file: &Path, message: impl Into<String>) -> Self {
        ModelError {
            file: file.to_path_buf(),
            position: None,
            element: None,
            message: message.into(),
            hint: None,
        }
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
        ModelError::new(file, format!("cannot read the file: {err}")).with_hint(hint)
    }

    /// Sets the 1-based line and column.
    pub fn at(mut self, line: u32, column: u32) -> Self {
        self.position = Some((line, column));
        self
    }

    /// Names the element at fault.
    pub fn in_element(mut self, element: impl Into<String>) -> Self {
        self.element = Some(element.into());
        self
    }

    /// Says what would fix it.
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((line, column)) = self.position {
            write!(f, ":{line}:{column}")?;
        }
        write!(f, ": ")?;
        if let Some(element) = &self.element {
            write!(f, "{element}: ")?;
        }
        write!(f, "{}", self.message)?;
        if let Some(hint) = &self.hint {
            write!(f, "\n  hint: {hint}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ModelError {}
