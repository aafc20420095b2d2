//! One shape for every message about a file the user gave: which file, where in it, which key or
//! element, what is wrong, and how to fix it. Model and problem errors wrap it
//! ([`crate::model::ModelError`], [`crate::problem::ProblemError`]).

use std::fmt;
use std::path::{Path, PathBuf};

/// What is wrong where. Displayed as
/// `problems/x.toml:12:3: waypoints[2].tolerance: must be > 0 (got -0.01)`, followed by an
/// indented `note:` line per note and a `hint:` line when there is one.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// The file at fault.
    pub file: PathBuf,
    /// 1-based line and column (in characters) of the offending key, value or element.
    pub position: Option<(u32, u32)>,
    /// The key path (`waypoints[2].tolerance`) or element (`joint 'j4'`) at fault.
    pub context: Option<Box<str>>,
    /// What is wrong.
    pub message: String,
    /// More about where or why, one line each (e.g. the `<include>` that brought the file in).
    /// (`context`, `notes` and `hint` are boxed slices to keep errors small: they travel in `Result`s.)
    pub notes: Box<[String]>,
    /// What would fix it.
    pub hint: Option<Box<str>>,
}

impl Diagnostic {
    /// A message about `file` as a whole.
    pub fn new(file: &Path, message: impl Into<String>) -> Self {
        Diagnostic {
            file: file.to_path_buf(),
            position: None,
            context: None,
            message: message.into(),
            notes: Box::default(),
            hint: None,
        }
    }

    /// Sets the 1-based line and column.
    pub fn at(mut self, line: u32, column: u32) -> Self {
        self.position = Some((line, column));
        self
    }

    /// Names the key or element at fault.
    pub fn in_context(mut self, context: impl Into<String>) -> Self {
        self.context = Some(context.into().into_boxed_str());
        self
    }

    /// Adds a note (shown after the message, before the hint).
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        let mut notes = std::mem::take(&mut self.notes).into_vec();
        notes.push(note.into());
        self.notes = notes.into_boxed_slice();
        self
    }

    /// Says what would fix it.
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into().into_boxed_str());
        self
    }

    /// The first line, `file:line:col: context: message`, without the hint.
    pub fn headline(&self) -> Headline<'_> {
        Headline(self)
    }
}

/// [`Diagnostic::headline`].
pub struct Headline<'a>(&'a Diagnostic);

impl fmt::Display for Headline<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let d = self.0;
        write!(f, "{}", d.file.display())?;
        if let Some((line, column)) = d.position {
            write!(f, ":{line}:{column}")?;
        }
        let parts = [d.context.as_deref(), Some(d.message.as_str())];
        for part in parts.into_iter().flatten().filter(|p| !p.is_empty()) {
            write!(f, ": {part}")?;
        }
        Ok(())
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.headline())?;
        for note in self.notes.iter() {
            write!(f, "\n  note: {note}")?;
        }
        if let Some(hint) = &self.hint {
            write!(f, "\n  hint: {hint}")?;
        }
        Ok(())
    }
}

/// A number as messages print it: as Rust's shortest round-trip form, but in scientific notation
/// (`1e-300`, `2.5e20`) outside 1e-4 ≤ |x| < 1e15, where that form runs to hundreds of digits.
#[derive(Clone, Copy, Debug)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

/// 1-based line and column (in characters) of byte `offset`.
pub fn line_col(text: &str, offset: usize) -> (u32, u32) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let col = before[line_start..].chars().count() + 1;
    (line as u32, col as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_short() {
        assert_eq!(Num(1e-300).to_string(), "1e-300");
        assert_eq!(Num(1.7e308).to_string(), "1.7e308");
        assert_eq!(Num(0.01).to_string(), "0.01");
        assert_eq!(Num(-2.5).to_string(), "-2.5");
        assert_eq!(Num(0.0).to_string(), "0");
        assert_eq!(Num(f64::NAN).to_string(), "NaN");
    }

    #[test]
    fn display_has_file_position_context_message_and_hint() {
        let d = Diagnostic::new(Path::new("problems/x.toml"), "must be > 0 (got -0.01)")
            .at(12, 3)
            .in_context("waypoints[2].tolerance")
            .with_hint("give a positive distance in metres");
        assert_eq!(
            d.to_string(),
            "problems/x.toml:12:3: waypoints[2].tolerance: must be > 0 (got -0.01)\n  hint: give a positive distance in metres"
        );
        assert_eq!(
            d.headline().to_string(),
            "problems/x.toml:12:3: waypoints[2].tolerance: must be > 0 (got -0.01)"
        );
        let bare = Diagnostic::new(Path::new("a.toml"), "cannot read");
        assert_eq!(bare.to_string(), "a.toml: cannot read");
        let no_message = Diagnostic::new(Path::new("a.toml"), "").in_context("robot.ee");
        assert_eq!(no_message.to_string(), "a.toml: robot.ee");
    }
}
