//! Reading a problem file: its text, `--set` overrides on top, TOML syntax and the format's keys
//! and types ([`ParsedProblem`]), and the robot model it names.

use std::path::{Path, PathBuf};

use super::diagnostics::{diagnostic_at, first_non_finite, first_too_large, key_of, toml_error};
use super::error::ProblemError;
use super::file::ProblemFile;
use super::key_path::KeyPath;
use super::overrides::Override;
use crate::diagnostic::Diagnostic;
use crate::model::{ModelError, RobotModel};

/// A problem file that has been read and deserialised, with the text kept for error positions.
#[derive(Clone, Debug)]
pub struct ParsedProblem {
    pub file: ProblemFile,
    /// The problem file's path, as given.
    pub path: PathBuf,
    /// The file's text, for positions in messages.
    text: String,
    /// `--set` overrides applied on top of the file.
    pub overrides: Vec<Override>,
}

impl ParsedProblem {
    /// The problem file's text as read (before any `--set`).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The robot model file: `robot.model`, relative to the problem file's directory.
    pub fn model_path(&self) -> PathBuf {
        let model = Path::new(&self.file.robot.model);
        if model.is_absolute() {
            return model.to_path_buf();
        }
        match self.path.parent() {
            Some(dir) => dir.join(model),
            None => model.to_path_buf(),
        }
    }

    /// An invalid value at `key` (a key path), positioned at its value in the file or, when
    /// the key is absent, at the closest enclosing table that is present.
    pub fn error(&self, key: &str, message: impl Into<String>) -> ProblemError {
        ProblemError::Invalid(self.diagnostic(key, message))
    }

    /// The robot model (or what is taken from it) named at `key` cannot be used.
    pub(super) fn model_error(&self, key: &str, message: &str, source: ModelError) -> ProblemError {
        ProblemError::Model {
            at: self.diagnostic(key, message),
            source: Box::new(source),
        }
    }

    /// What is wrong at `key`: where the file writes it, or which `--set` gave it.
    fn diagnostic(&self, key: &str, message: impl Into<String>) -> Diagnostic {
        match self.override_of(key) {
            // The value at fault came from the command line, not from the file.
            Some(o) => Diagnostic::new(
                &self.path,
                format!("{} (value from --set {})", message.into(), o.text),
            )
            .in_context(key),
            None => diagnostic_at(&self.path, &self.text, key, message),
        }
    }

    /// The last `--set` that wrote `key` or a table or array holding it.
    fn override_of(&self, key: &str) -> Option<&Override> {
        let key = KeyPath::parse(key)?;
        self.overrides
            .iter()
            .rev()
            .find(|o| key.starts_with(o.path()))
    }
}

/// The largest problem file read (bytes): a problem of a thousand waypoints and obstacles is
/// about 100 kB, so a file this large is not a problem file.
pub const MAX_PROBLEM_FILE_BYTES: u64 = 4 << 20;

/// The largest magnitude of any number in a problem file. No quantity of an arm task (metres,
/// seconds, radians per second, newton-metres, solver weights) comes near it; squares and
/// products of such numbers stay far from overflow.
pub const MAX_NUMBER: f64 = 1e9;

/// Reads and parses the problem file at `path`.
pub fn read(path: &Path) -> Result<ParsedProblem, ProblemError> {
    let text = crate::input::read_text(path, MAX_PROBLEM_FILE_BYTES).map_err(|e| {
        let mut d = e.diagnostic(path, "problem file");
        if e.is_not_found() {
            d.hint = Some("check the path of the problem file".into());
        }
        ProblemError::Read(d)
    })?;
    parse(path, &text)
}

/// The fix for a `--set` that cannot be applied.
const SET_HINT: &str = "--set takes KEY=VALUE: KEY a key path of the problem file (e.g. obstacles.0.radius), VALUE a TOML value (0.05, \"name\", [1, 2, 3]); see docs/problem-format.md";

/// Reads the problem file at `path` with `--set KEY=VALUE` overrides applied to its values.
pub fn read_with_overrides(
    path: &Path,
    overrides: &[String],
) -> Result<ParsedProblem, ProblemError> {
    if overrides.is_empty() {
        return read(path);
    }
    let original = read(path)?;
    let mut table: toml::Table = original
        .text
        .parse()
        .map_err(|e: toml::de::Error| toml_error(path, &original.text, &e, None))?;
    let mut parsed_overrides = Vec::with_capacity(overrides.len());
    for text in overrides {
        let o = Override::parse(text)
            .map_err(|m| ProblemError::Override(Diagnostic::new(path, m).with_hint(SET_HINT)))?;
        o.apply(&mut table).map_err(|m| {
            ProblemError::Override(
                Diagnostic::new(path, m)
                    .in_context(&o.key)
                    .with_hint(SET_HINT),
            )
        })?;
        parsed_overrides.push(o);
    }
    let text = toml::to_string(&table).map_err(|e| {
        ProblemError::Override(
            Diagnostic::new(path, format!("cannot apply --set: {e}")).with_hint(SET_HINT),
        )
    })?;
    let mut parsed = parse(path, &text).map_err(|mut e| {
        // Positions in the rewritten text mean nothing to the user: name the key and the override.
        let d = e.diagnostic_mut();
        d.position = None;
        let key = d.context.as_deref().and_then(KeyPath::parse);
        if let Some(o) = key.and_then(|k| {
            parsed_overrides
                .iter()
                .rev()
                .find(|o| k.starts_with(o.path()))
        }) {
            d.message = format!("{} (value from --set {})", d.message, o.text);
        }
        e
    })?;
    parsed.text = original.text;
    parsed.overrides = parsed_overrides;
    Ok(parsed)
}

/// Parses problem-file text read from `path`: TOML syntax, then the format's keys and types,
/// then no NaN or infinity anywhere.
pub fn parse(path: &Path, text: &str) -> Result<ParsedProblem, ProblemError> {
    let de = toml::Deserializer::parse(text).map_err(|e| toml_error(path, text, &e, None))?;
    let file: ProblemFile = serde_path_to_error::deserialize(de)
        .map_err(|e| toml_error(path, text, e.inner(), Some(key_of(e.path()))))?;
    let parsed = ParsedProblem {
        file,
        path: path.to_path_buf(),
        text: text.to_string(),
        overrides: Vec::new(),
    };
    if let Some((key, literal)) = first_non_finite(text) {
        let message = format!("`{literal}` is not allowed: every number must be finite");
        return Err(ProblemError::Format(parsed.diagnostic(&key, message).with_hint(
            "TOML accepts nan and inf, but no limit, position or setting may be one; write a finite number",
        )));
    }
    if let Some((key, literal)) = first_too_large(text, MAX_NUMBER) {
        let message =
            format!("`{literal}` is too large: every number must lie within ±{MAX_NUMBER:e}");
        return Err(ProblemError::Format(parsed.diagnostic(&key, message).with_hint(
            "no length (m), duration (s), rate or weight of an arm task comes near it, and larger values overflow to infinity in the solver's arithmetic; check the units",
        )));
    }
    Ok(parsed)
}

/// Loads the robot model named by `robot.model`; its errors become errors at that key.
pub fn load_model(parsed: &ParsedProblem) -> Result<RobotModel, ProblemError> {
    let model_path = parsed.model_path();
    crate::model::load(&model_path).map_err(|source| {
        let dir = parsed.path.parent().unwrap_or(Path::new(""));
        let relative = format!(
            "robot.model is relative to the problem file's directory ({})",
            if dir.as_os_str().is_empty() {
                ".".into()
            } else {
                dir.display().to_string()
            }
        );
        // The model file itself cannot be read: the loader's hint is about include paths.
        let unreadable = matches!(&source, ModelError::Read(d) if d.file == model_path);
        let hint = source.diagnostic().hint.clone().filter(|_| !unreadable);
        let e = parsed.model_error("robot.model", "cannot use the robot model", source);
        match hint {
            Some(_) => e,
            None => e.with_hint(relative),
        }
    })
}
