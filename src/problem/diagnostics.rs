//! Where in a problem file an error is, and what it says: key paths located in a spanned parse
//! of the text, 1-based line and column, and TOML or serde errors rewritten for people (unknown
//! keys with "did you mean", missing keys, Rust type names as the file's words).

use std::ops::Range;
use std::path::Path;

use toml::de::{DeTable, DeValue};

use super::error::ProblemError;
use super::key_path::{KeyPath, Segment};
use super::settings::FORMER_NAMES;
use super::toml_hints;
use crate::diagnostic::{Diagnostic, line_col};

/// What is wrong at `key` of the file at `path` whose text is `text`, positioned at the key's
/// value or, when the key is absent, at the closest enclosing table that is present.
pub fn diagnostic_at(path: &Path, text: &str, key: &str, message: impl Into<String>) -> Diagnostic {
    let mut d = Diagnostic::new(path, message).in_context(key);
    if let Some(span) = locate(text, key) {
        let (line, col) = line_col(text, span.start);
        d = d.at(line, col);
    }
    d
}

/// Byte span of the value at `key`, or of the deepest enclosing value present.
pub fn locate(text: &str, key: &str) -> Option<Range<usize>> {
    walk(text, key).map(|(_, value)| value)
}

/// Byte span of the key `key` itself (its last segment as written), when the file holds it.
pub fn locate_key(text: &str, key: &str) -> Option<Range<usize>> {
    walk(text, key).and_then(|(key_span, _)| key_span)
}

/// The spans of a key as written (when it is) and of its value.
type Spans = (Option<Range<usize>>, Range<usize>);

/// Walks `key` through the spanned parse of `text` as far as it goes: the spans of the deepest
/// value found, with its key's when that is the last step of `key`.
fn walk(text: &str, key: &str) -> Option<Spans> {
    let path = KeyPath::parse(key)?;
    let root = DeTable::parse(text).ok()?;
    let mut best: Option<Spans> = None;
    let mut table: Option<&DeTable> = Some(root.get_ref());
    let mut value: Option<&DeValue> = None;
    let segments = path.segments();
    for (depth, segment) in segments.iter().enumerate() {
        let next = match (segment, table, value) {
            (Segment::Key(k), Some(t), _) => t
                .get_key_value(k.as_str())
                .map(|(k, v)| (Some(k.span()), v)),
            (Segment::Index(i), _, Some(DeValue::Array(a))) => a.get(*i).map(|v| (None, v)),
            _ => None,
        };
        let Some((key_span, next)) = next else { break };
        let last = depth + 1 == segments.len();
        best = Some((key_span.filter(|_| last), next.span()));
        value = Some(next.get_ref());
        table = match next.get_ref() {
            DeValue::Table(t) => Some(t),
            _ => None,
        };
    }
    best
}

/// The value of a TOML float literal, `None` for NaN or an infinity.
fn finite_value(raw: &str) -> Option<f64> {
    let lower = raw.to_ascii_lowercase();
    if lower.contains("nan") || lower.contains("inf") {
        return None;
    }
    raw.replace('_', "")
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
}

/// The first (in file order) float that is NaN or infinite: its key path and literal.
pub fn first_non_finite(text: &str) -> Option<(String, String)> {
    first_float(text, |raw| finite_value(raw).is_none())
}

/// The first (in file order) finite float whose magnitude exceeds `max`: its key path and
/// literal.
pub fn first_too_large(text: &str, max: f64) -> Option<(String, String)> {
    first_float(text, |raw| finite_value(raw).is_some_and(|v| v.abs() > max))
}

/// The first (in file order) float literal that `bad` picks out: its key path and literal.
fn first_float(text: &str, bad: impl Fn(&str) -> bool) -> Option<(String, String)> {
    struct Walk<F> {
        bad: F,
        found: Vec<(usize, String, String)>,
    }
    impl<F: Fn(&str) -> bool> Walk<F> {
        fn walk(&mut self, v: &DeValue, span: Range<usize>, path: &str) {
            match v {
                DeValue::Float(f) if (self.bad)(f.as_str()) => {
                    self.found
                        .push((span.start, path.to_string(), f.as_str().to_string()));
                }
                DeValue::Array(a) => {
                    for (i, item) in a.iter().enumerate() {
                        self.walk(item.get_ref(), item.span(), &format!("{path}[{i}]"));
                    }
                }
                DeValue::Table(t) => {
                    for (k, item) in t.iter() {
                        let p = if path.is_empty() {
                            k.get_ref().to_string()
                        } else {
                            format!("{path}.{}", k.get_ref())
                        };
                        self.walk(item.get_ref(), item.span(), &p);
                    }
                }
                _ => {}
            }
        }
    }
    let root = DeTable::parse(text).ok()?;
    let mut walk = Walk {
        bad,
        found: Vec::new(),
    };
    for (k, item) in root.get_ref().iter() {
        walk.walk(item.get_ref(), item.span(), k.get_ref());
    }
    walk.found
        .into_iter()
        .min_by_key(|(start, _, _)| *start)
        .map(|(_, path, raw)| (path, raw))
}

/// serde_path_to_error's path as a key path (`a.b[2].c`); steps it cannot name are left out.
pub fn key_of(path: &serde_path_to_error::Path) -> KeyPath {
    let mut out = KeyPath::default();
    for seg in path.iter() {
        match seg {
            serde_path_to_error::Segment::Seq { index } => out.push_index(*index),
            serde_path_to_error::Segment::Map { key } => out.push_key(key),
            serde_path_to_error::Segment::Enum { variant } => out.push_key(variant),
            serde_path_to_error::Segment::Unknown => {}
        }
    }
    out
}

/// A TOML syntax or deserialisation error as a [`ProblemError`].
pub fn toml_error(
    path: &Path,
    text: &str,
    e: &toml::de::Error,
    key: Option<KeyPath>,
) -> ProblemError {
    let raw = e.message().trim().to_string();
    let mut key = key.map(|k| k.to_string()).filter(|k| !k.is_empty());
    let hint;
    let mut unknown_key = false;
    let message = if let Some(rest) = raw.strip_prefix("unknown field `") {
        // serde: "unknown field `x`, expected one of `a`, `b`" / "expected `a`" / "there are no fields"
        let (field, tail) = rest.split_once('`').unwrap_or((rest, ""));
        // Former names are still read, but the hint names the current ones only.
        let valid: Vec<&str> = tail
            .split('`')
            .skip(1)
            .step_by(2)
            .filter(|k| !FORMER_NAMES.contains(k))
            .collect();
        unknown_key = true;
        let named = |k: &str| k == field || k.ends_with(&format!(".{field}"));
        if key.as_deref().is_none_or(|k| !named(k)) {
            key = Some(match key {
                Some(k) => format!("{k}.{field}"),
                None => field.to_string(),
            });
        }
        let near = valid
            .iter()
            .filter(|v| edit_distance(v, field) <= 2)
            .min_by_key(|v| edit_distance(v, field));
        hint = Some(match near {
            Some(n) => format!("did you mean `{n}`? valid keys here: {}", valid.join(", ")),
            None if valid.is_empty() => "this table takes no keys".into(),
            None => format!("valid keys here: {}", valid.join(", ")),
        });
        format!("unknown key `{field}`")
    } else if let Some(rest) = raw.strip_prefix("unknown variant `") {
        // serde: "unknown variant `x`, expected one of `a`, `b`" / "expected `a` or `b`"
        let (value, tail) = rest.split_once('`').unwrap_or((rest, ""));
        let valid: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
        hint = Some(format!("one of: {}", valid.join(", ")));
        format!("unknown value `{value}`")
    } else if let Some(rest) = raw.strip_prefix("missing field `") {
        let field = rest.split('`').next().unwrap_or(rest);
        key = Some(match key {
            Some(k) => format!("{k}.{field}"),
            None => field.to_string(),
        });
        hint = Some(format!(
            "add `{field} = …` here (docs/problem-format.md lists every key)"
        ));
        "missing required key".to_string()
    } else if let Some(k) = key.as_deref() {
        // serde names Rust types; say what the file should contain.
        let (message, fix) = toml_hints::type_error(&raw, k);
        hint = Some(fix);
        message
    } else {
        // A syntax error: toml's message may span lines; keep it compact.
        let one_line = raw.lines().map(str::trim).collect::<Vec<_>>().join("; ");
        let syntax = toml_hints::syntax(&one_line, text, e.span());
        hint = Some(syntax.hint);
        syntax
            .message
            .unwrap_or_else(|| format!("invalid TOML: {one_line}"))
    };
    let mut d = Diagnostic::new(path, message);
    d.context = key.as_deref().map(Box::from);
    d.hint = hint.map(String::into_boxed_str);
    // An unknown key is shown where it is written (serde may report it at the end of its table).
    let at_key = key
        .as_deref()
        .filter(|_| unknown_key)
        .and_then(|k| locate_key(text, k));
    let span = at_key
        .or_else(|| e.span())
        .or_else(|| key.as_deref().and_then(|k| locate(text, k)));
    if let Some(span) = span {
        let (line, col) = line_col(text, span.start);
        d = d.at(line, col);
    }
    ProblemError::Format(d)
}

/// Levenshtein distance, for "did you mean" hints.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "[grid]\nnodes = 3\n\n[[waypoints]]\nname = \"a\"\ntolerance = 0.01\n";

    /// The error toml and serde give for `text` read as `T`, through [`toml_error`].
    fn error_of<T: serde::de::DeserializeOwned + std::fmt::Debug>(text: &str) -> Diagnostic {
        let de = toml::Deserializer::parse(text);
        let e = match de {
            Err(e) => {
                return toml_error(Path::new("x.toml"), text, &e, None)
                    .diagnostic()
                    .clone();
            }
            Ok(de) => serde_path_to_error::deserialize::<_, T>(de).expect_err("a bad file"),
        };
        let e = toml_error(Path::new("x.toml"), text, e.inner(), Some(key_of(e.path())));
        e.diagnostic().clone()
    }

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Grid {
        nodes: usize,
        nodes_per_segment: Option<usize>,
    }

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct File {
        grid: Grid,
    }

    #[test]
    fn keys_and_values_are_located_by_their_path() {
        let at = |key| locate(TEXT, key).map(|span| line_col(TEXT, span.start));
        assert_eq!(at("grid.nodes"), Some((2, 9)));
        assert_eq!(at("waypoints[0].tolerance"), Some((6, 13)));
        // An absent key: the closest enclosing table that is present.
        assert_eq!(at("waypoints[0].position"), Some((4, 1)));
        assert_eq!(at("time.max"), None);
        let key = locate_key(TEXT, "waypoints[0].tolerance").map(|s| line_col(TEXT, s.start));
        assert_eq!(key, Some((6, 1)));
        assert_eq!(locate_key(TEXT, "waypoints[0].position"), None);
        assert_eq!(line_col("a = 1\nbé = 2\n", 10), (2, 4));
    }

    #[test]
    fn serde_errors_become_messages_with_keys_and_hints() {
        let e = error_of::<File>("[grid]\nnodse = 3\n");
        assert_eq!(e.context.as_deref(), Some("grid.nodse"));
        assert_eq!(e.message, "unknown key `nodse`");
        assert_eq!(
            e.hint.as_deref(),
            Some("did you mean `nodes`? valid keys here: nodes, nodes_per_segment")
        );
        assert_eq!(e.position, Some((2, 1)));
        let e = error_of::<File>("[grid]\nnodes_per_segment = 2\n");
        assert_eq!(
            (e.context.as_deref(), e.message.as_str()),
            (Some("grid.nodes"), "missing required key")
        );
        let e = error_of::<File>("[grid]\nnodes = 1.5\n");
        assert_eq!(e.context.as_deref(), Some("grid.nodes"));
        assert_eq!(
            e.message,
            "expected a whole number from 0 to 10000, got floating point `1.5`"
        );
        assert!(e.hint.is_some(), "{e}");
        let e = error_of::<File>("[grid\n");
        assert!(
            e.context.is_none() && e.message.starts_with("invalid TOML"),
            "{e}"
        );
        assert_eq!(e.position.map(|p| p.0), Some(1));
        assert!(e.hint.is_some(), "{e}");
    }

    #[test]
    fn non_finite_numbers_are_found_in_file_order() {
        let text = "a = 1.0\n[b]\nc = [0.0, -inf]\nd = nan\n";
        assert_eq!(
            first_non_finite(text),
            Some(("b.c[1]".into(), "-inf".into()))
        );
        assert_eq!(first_non_finite("a = 1e308\nb = [1, 2.5]\n"), None);
        assert_eq!(
            first_too_large("a = 1e9\nb = [1, -2e9]\n", 1e9),
            Some(("b[1]".into(), "-2e9".into()))
        );
    }

    #[test]
    fn near_misses_are_one_or_two_edits_away() {
        assert_eq!(edit_distance("toleranse", "tolerance"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("flor", "floor"), 1);
    }
}
