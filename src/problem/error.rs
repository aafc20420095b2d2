//! The one error type of problem files: which file, where in it, which key, what is wrong, and
//! how to fix it.

use std::fmt;
use std::path::{Path, PathBuf};

/// A problem file that cannot be used. Displayed as
/// `problems/x.toml:12:3: waypoints[2].tolerance: must be > 0 (got -0.01)` followed by an indented
/// `hint:` line when there is one.
#[derive(Clone, Debug, PartialEq)]
pub struct ProblemError {
    /// The problem file at fault.
    pub file: PathBuf,
    /// 1-based line and column (in characters) of the offending key or value, when known.
    pub position: Option<(u32, u32)>,
    /// Dotted/indexed key path of the offending value, e.g. `waypoints[2].tolerance`.
    pub key: Option<String>,
    /// What is wrong.
    pub message: String,
    /// What would fix it.
    pub hint: Option<String>,
}

impl ProblemError {
    /// An error about `file` as a whole.
    pub fn new(file: &Path, message: impl Into<String>) -> Self {
        ProblemError {
            file: file.to_path_buf(),
            position: None,
            key: None,
            message: message.into(),
            hint: None,
        }
    }

    /// Sets the 1-based line and column.
    pub fn at(mut self, line: u32, column: u32) -> Self {
        self.position = Some((line, column));
        self
    }

    /// Names the key at fault.
    pub fn with_key(mut self, key: impl Into<String>) -> Self {
        self.key = Some(key.into());
        self
    }

    /// Says what would fix it.
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }
}

impl fmt::Display for ProblemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some((line, column)) = self.position {
            write!(f, ":{line}:{column}")?;
        }
        write!(f, ": ")?;
        if let Some(key) = &self.key {
            write!(f, "{key}: ")?;
        }
        write!(f, "{}", self.message)?;
        if let Some(hint) = &self.hint {
            write!(f, "\n  hint: {hint}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ProblemError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_has_file_position_key_and_hint() {
        let e = ProblemError::new(Path::new("problems/x.toml"), "must be > 0 (got -0.01)")
            .at(12, 3)
            .with_key("waypoints[2].tolerance")
            .with_hint("give a positive distance in metres");
        assert_eq!(
            e.to_string(),
            "problems/x.toml:12:3: waypoints[2].tolerance: must be > 0 (got -0.01)\n  hint: give a positive distance in metres"
        );
        let bare = ProblemError::new(Path::new("a.toml"), "cannot read");
        assert_eq!(bare.to_string(), "a.toml: cannot read");
    }
}
