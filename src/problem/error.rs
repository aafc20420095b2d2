//! The one error type of problem files: which file, where in it, which key, what is wrong, and
//! how to fix it — and, for a robot model that cannot be used, the model's own error.

use crate::diagnostic::Diagnostic;
use crate::model::ModelError;

/// A problem file that cannot be used. Displayed as
/// `problems/x.toml:12:3: waypoints[2].tolerance: must be > 0 (got -0.01)` followed by an indented
/// `hint:` line when there is one.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ProblemError {
    /// The problem file cannot be read.
    #[error("{0}")]
    Read(Diagnostic),
    /// Not TOML, or not the format: syntax, unknown or missing keys, wrong types, numbers that
    /// are not finite.
    #[error("{0}")]
    Format(Diagnostic),
    /// A value the format allows but the problem cannot use: out of range, inconsistent with
    /// another, or naming nothing that exists.
    #[error("{0}")]
    Invalid(Diagnostic),
    /// A `--set KEY=VALUE` that is malformed or names no value of the file.
    #[error("{0}")]
    Override(Diagnostic),
    /// The robot model named at `at` (or the chain or capsules taken from it) cannot be used;
    /// `source` says why, in the model file's terms.
    #[error("{}", model_text(at, source))]
    Model {
        at: Diagnostic,
        source: Box<ModelError>,
    },
}

/// `at`'s first line, then the model's, then the hint (`at`'s, or else the model's).
fn model_text(at: &Diagnostic, source: &ModelError) -> String {
    let cause = source.diagnostic();
    let mut text = format!("{}: {}", at.headline(), cause.headline());
    for note in at.notes.iter().chain(cause.notes.iter()) {
        text.push_str(&format!("\n  note: {note}"));
    }
    if let Some(hint) = at.hint.as_ref().or(cause.hint.as_ref()) {
        text.push_str(&format!("\n  hint: {hint}"));
    }
    text
}

impl ProblemError {
    /// The file, place, key, message and hint (for a model error: where the problem file names
    /// the model).
    pub fn diagnostic(&self) -> &Diagnostic {
        match self {
            ProblemError::Read(d)
            | ProblemError::Format(d)
            | ProblemError::Invalid(d)
            | ProblemError::Override(d)
            | ProblemError::Model { at: d, .. } => d,
        }
    }

    pub(super) fn diagnostic_mut(&mut self) -> &mut Diagnostic {
        match self {
            ProblemError::Read(d)
            | ProblemError::Format(d)
            | ProblemError::Invalid(d)
            | ProblemError::Override(d)
            | ProblemError::Model { at: d, .. } => d,
        }
    }

    /// The key path at fault, e.g. `waypoints[2].tolerance`.
    pub fn key(&self) -> Option<&str> {
        self.diagnostic().context.as_deref()
    }

    /// Says what would fix it.
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.diagnostic_mut().hint = Some(hint.into().into_boxed_str());
        self
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    #[test]
    fn a_model_error_reads_after_the_key_that_names_the_model() {
        let at = Diagnostic::new(Path::new("problems/x.toml"), "cannot use the robot model")
            .at(9, 9)
            .in_context("robot.model");
        let source = ModelError::new(Path::new("robots/r.xml"), "the joint axis has zero length")
            .at(8, 26)
            .in_element("joint 'j2'")
            .with_hint("give a non-zero direction");
        let e = ProblemError::Model {
            at,
            source: Box::new(source),
        };
        assert_eq!(
            e.to_string(),
            "problems/x.toml:9:9: robot.model: cannot use the robot model: robots/r.xml:8:26: joint 'j2': the joint axis has zero length\n  hint: give a non-zero direction"
        );
        assert_eq!(e.key(), Some("robot.model"));
        let e = e.with_hint("robot.model is relative to the problem file");
        assert!(
            e.to_string()
                .ends_with("\n  hint: robot.model is relative to the problem file")
        );
    }
}
