//! What to write instead: for each kind of TOML syntax error the parser reports, and for each
//! kind of type error serde reports, the fix in the file's own terms — so that every message
//! about a problem file that is not TOML, or not the format, ends with a `hint:`.

use std::ops::Range;

use super::resolve::sizes;
use crate::diagnostic::line_col;

/// The hint every syntax error kind not known here gets.
const SYNTAX_FALLBACK: &str = "this line is not valid TOML; docs/problem-format.md shows how each key is written (TOML itself: https://toml.io)";

/// A TOML syntax error, said for people: the message (when it can name more than the
/// parser's) and the fix.
pub struct Syntax {
    pub message: Option<String>,
    pub hint: String,
}

/// The fix for the syntax error toml reports as `raw` (its message: a description, then
/// ", expected …") at byte range `span` of `text`.
pub fn syntax(raw: &str, text: &str, span: Option<Range<usize>>) -> Syntax {
    let kind = raw.split(", expected").next().unwrap_or(raw).trim();
    if kind == "duplicate key" {
        return duplicate_key(text, span);
    }
    let hint = layout_hint(kind)
        .or_else(|| value_hint(kind))
        .unwrap_or(SYNTAX_FALLBACK);
    Syntax {
        message: None,
        hint: hint.to_string(),
    }
}

/// The fix for a syntax error in how keys, tables, arrays and lines are laid out.
fn layout_hint(kind: &str) -> Option<&'static str> {
    Some(match kind {
        "key with no value" | "missing value for key" | "missing value" => {
            "every key needs a value: write key = value"
        }
        "missing assignment between key-value pairs" | "invalid key-value pair" => {
            "each line is key = value, a [table] header, or a comment starting with #"
        }
        "extra assignment between key-value pairs" | "extra `=`" => {
            "write one `=` between a key and its value: key = value"
        }
        "invalid unquoted key" | "invalid key" => {
            "a bare key holds only letters, digits, `-` and `_`; put other keys in quotes (\"a key\" = 1) and start comments with #"
        }
        "unquoted keys cannot be empty" => {
            "a key is missing: write key = value (or start a comment with #)"
        }
        "keys cannot be multi-line basic strings" | "keys cannot be multi-line literal strings" => {
            "a quoted key is written on one line: \"a key\" = value"
        }
        "unclosed array" | "missing array opening" => {
            "an array is written in brackets with commas between values: position = [0.4, 0.0, 0.3]"
        }
        "missing comma between array elements" | "extra comma in array" => {
            "separate the values of an array with single commas: [0.4, 0.0, 0.3]"
        }
        "unexpected `=` in array" => {
            "an array holds values only: [0.4, 0.0, 0.3]; a key = value goes on its own line or in { … }"
        }
        "unclosed array table" => {
            "an array of tables is named on its own line in double brackets: [[waypoints]]"
        }
        "unclosed table" | "missing table open" | "invalid table" => {
            "a table is named on its own line in brackets: [grid]"
        }
        "unclosed inline table"
        | "missing inline table opening"
        | "missing key for inline table element"
        | "invalid inline table element"
        | "missing comma between key-value pairs"
        | "extra comma in inline table" => {
            "an inline table is written on one line: { key = value, other = value }"
        }
        "unexpected key or value"
        | "unexpected content"
        | "unexpected content between comment and newline"
        | "missing comment start" => {
            "write one key = value per line; anything after it must be a comment starting with #"
        }
        "invalid comment character" => {
            "a comment may hold printable characters and tabs only: delete the control character"
        }
        "carriage return must be followed by newline" => {
            "end lines with \\n or \\r\\n: delete the lone carriage return"
        }
        "cannot recurse further; max recursion depth met" => {
            "nest arrays and inline tables less deeply"
        }
        _ if kind.starts_with("cannot extend value of type") => {
            "a key that holds a value cannot also be a table: give the dotted key another name"
        }
        _ => return None,
    })
}

/// The fix for a syntax error inside a value: a string, a number, a boolean.
fn value_hint(kind: &str) -> Option<&'static str> {
    Some(match kind {
        "string values must be quoted" | "missing opening quote" => {
            "a string must be in quotes: name = \"…\"; numbers are written without them, and true/false in lowercase"
        }
        "invalid basic string" | "invalid string" | "invalid multi-line basic string" => {
            "close the string with \" on the same line; inside it write \\\" for a quote and \\\\ for a backslash"
        }
        "invalid literal string" | "invalid multi-line literal string" => {
            "close the string with ' on the same line; a '…' string cannot hold a '"
        }
        "missing escaped value" | "too few unicode value digits" => {
            "after a backslash in a \"…\" string write one of \\n \\t \\\" \\\\ \\uXXXX, or use a '…' string, which takes no escapes"
        }

        "invalid float"
        | "invalid fraction"
        | "invalid mantissa"
        | "invalid exponent"
        | "invalid integer number"
        | "invalid value"
        | "`_` may only go between digits"
        | "redundant numeric sign"
        | "unexpected sign" => {
            "write a number as 3, -0.25 or 1.5e-3: digits on both sides of a decimal point, one sign at most"
        }
        "unexpected leading zero" | "redundant integer number prefix" => {
            "write numbers without leading zeros: 7 or 0.7, not 07"
        }
        "radix must be lowercase"
        | "integers with a radix cannot be signed"
        | "invalid hexadecimal number"
        | "invalid octal number"
        | "invalid binary number" => {
            "write plain decimal numbers (e.g. 12); 0x, 0o and 0b prefixes are lowercase and unsigned"
        }
        "invalid boolean" => "a boolean is written true or false, in lowercase",
        "invalid date-time" => {
            "no key of a problem file takes a date; put the value in quotes if it is a name"
        }
        _ => return None,
    })
}

/// "duplicate key", with the key named and the place it was first set, found by scanning the
/// text back to the start of the table that holds the duplicate (one pass, no re-parse).
fn duplicate_key(text: &str, span: Option<Range<usize>>) -> Syntax {
    let key = span
        .as_ref()
        .and_then(|s| text.get(s.clone()))
        .map(str::trim)
        .filter(|k| !k.is_empty() && k.len() <= 200);
    let Some((key, span)) = key.zip(span) else {
        return Syntax {
            message: None,
            hint: "each key may appear once per table (and each [table] once per file): delete or rename the second one".into(),
        };
    };
    let (line, _) = line_col(text, span.start);
    let hint = match first_definition(text, span.start, key) {
        Some(offset) => {
            let (l, c) = line_col(text, offset);
            format!(
                "each key may appear once per table; '{key}' is first set at {l}:{c}: delete or rename one of them"
            )
        }
        None => format!(
            "each key may appear once per table (and each [table] once per file); delete or rename '{key}' at line {line}"
        ),
    };
    Syntax {
        message: Some(format!("invalid TOML: duplicate key '{key}'")),
        hint,
    }
}

/// Byte offset of the earlier place `key` is set, for the duplicate at `at`: the same
/// `[table]` header earlier in the file, or the same key earlier in the table that holds `at`
/// (or earlier on its line, in an inline table).
fn first_definition(text: &str, at: usize, key: &str) -> Option<usize> {
    let line_start = text.get(..at)?.rfind('\n').map_or(0, |i| i + 1);
    let line = &text[line_start..];
    let line = &line[..line.find('\n').unwrap_or(line.len())];
    let lines = line_offsets(&text[..line_start]);
    if let Some(header) = header_name(line) {
        // A table named twice: the first `[header]` with the same name.
        return lines
            .into_iter()
            .find(|&(_, l)| header_name(l) == Some(header) && !l.trim_start().starts_with("[["))
            .map(|(o, l)| o + indent(l));
    }
    // Earlier on the same line (an inline table).
    if let Some(i) = find_key_at(&text[line_start..at], key) {
        return Some(line_start + i);
    }
    // Earlier lines of the table in effect, back to its header.
    for (offset, l) in lines.into_iter().rev() {
        if header_name(l).is_some() {
            break;
        }
        if assigned_key(l) == Some(key) {
            return Some(offset + indent(l));
        }
    }
    None
}

/// `(byte offset, line)` of each line of `text`.
fn line_offsets(text: &str) -> Vec<(usize, &str)> {
    let mut offset = 0;
    text.split_inclusive('\n')
        .map(|l| {
            let start = offset;
            offset += l.len();
            (start, l.trim_end_matches(['\n', '\r']))
        })
        .collect()
}

fn indent(line: &str) -> usize {
    line.len() - line.trim_start().len()
}

/// The name in a `[table]` or `[[array]]` header line, trimmed.
fn header_name(line: &str) -> Option<&str> {
    let l = line.trim_start();
    if !l.starts_with('[') {
        return None;
    }
    let inner = l.trim_start_matches('[');
    let end = inner.find(']')?;
    Some(inner[..end].trim())
}

/// The key a `key = value` line sets, as written (trimmed).
fn assigned_key(line: &str) -> Option<&str> {
    let (key, _) = line.split_once('=')?;
    let key = key.trim();
    (!key.is_empty() && !key.starts_with('#')).then_some(key)
}

/// Offset of `key` followed by `=` in `s` (a line up to the duplicate), at a word boundary.
fn find_key_at(s: &str, key: &str) -> Option<usize> {
    let bare = |c: char| c.is_alphanumeric() || c == '_' || c == '-';
    s.match_indices(key).map(|(i, _)| i).find(|&i| {
        let before = s[..i].chars().next_back();
        let after = s[i + key.len()..].trim_start();
        before.is_none_or(|c| !bare(c)) && after.starts_with('=')
    })
}

/// The message in the file's words and the fix, for a serde type or value error at `key` whose
/// message is `raw` (e.g. "invalid type: floating point `1.5`, expected usize").
pub fn type_error(raw: &str, key: &str) -> (String, String) {
    let leaf = key.rsplit('.').next().unwrap_or(key);
    let leaf = leaf.split('[').next().unwrap_or(leaf);
    let expected = raw.rsplit_once(", expected ").map_or("", |(_, e)| e);
    if matches!(expected, "usize" | "u32" | "u64") {
        let got = raw.split_once(", expected").map_or(raw, |(g, _)| g);
        let got = got
            .trim_start_matches("invalid type: ")
            .trim_start_matches("invalid value: ");
        let (range, at_most) = match whole_number_limit(leaf) {
            Some(max) => (format!(" from 0 to {max}"), format!(" (at most {max})")),
            None => (String::new(), String::new()),
        };
        return (
            format!("expected a whole number{range}, got {got}"),
            format!("write a count without a decimal point or sign, e.g. {leaf} = 4{at_most}"),
        );
    }
    let message = raw
        .replace("expected f64", "expected a number")
        .replace("expected a boolean", "expected true or false");
    (message, type_hint(expected, key, leaf))
}

/// What to write for a value serde expected as `expected` at `key` (last segment `leaf`).
fn type_hint(expected: &str, key: &str, leaf: &str) -> String {
    if expected == "f64" {
        format!("write a number without quotes, e.g. {leaf} = 0.5")
    } else if expected.starts_with("a waypoint index") {
        format!(
            "name a waypoint by its name in quotes ({leaf} = \"pick\") or by its index counting from 0 ({leaf} = 1)"
        )
    } else if let Some(n) = expected.strip_prefix("an array of length ") {
        format!("write {n} numbers in brackets, e.g. {leaf} = {}", zeros(n))
    } else if expected.starts_with("a sequence") || expected.starts_with("an array") {
        format!("write the values in brackets, e.g. {leaf} = [0.0, 0.0, 0.0]")
    } else if expected.starts_with("a string") || expected.starts_with("a borrowed string") {
        format!("put the value in quotes: {leaf} = \"…\"")
    } else if expected == "a boolean" {
        format!("write {leaf} = true or {leaf} = false")
    } else if expected.starts_with("\"model\"") {
        format!(
            "write {leaf} = \"model\" (the robot model's values), one number for every joint, or an array of one number per joint"
        )
    } else if expected.starts_with("a number or an array") {
        format!("write one number for every joint ({leaf} = 2.0) or an array of one per joint")
    } else if expected.starts_with("a keyframe name") {
        format!(
            "name a keyframe of the model in quotes ({leaf} = \"home\") or give one value per joint"
        )
    } else if expected.contains("struct") || expected.contains("table") || expected.contains("map")
    {
        format!(
            "{key} is a table: write [{key}] with its keys on the lines below, or {{ key = value }}"
        )
    } else {
        format!("docs/problem-format.md gives the type and range of {key}")
    }
}

/// `[0.0, 0.0, 0.0]` for `n` = "3": zeros of that length (1 to 8).
fn zeros(n: &str) -> String {
    let n = n.parse::<usize>().unwrap_or(3).clamp(1, 8);
    format!("[{}]", vec!["0.0"; n].join(", "))
}

/// The documented upper bound of an integer key, by its name (`sizes`).
fn whole_number_limit(leaf: &str) -> Option<usize> {
    Some(match leaf {
        "nodes_per_segment" => sizes::MAX_NODES_PER_SEGMENT,
        "nodes" => sizes::MAX_NODES,
        "max_iterations" => sizes::MAX_ITERATIONS,
        "scan_points" | "interior_samples" => sizes::MAX_SCAN_POINTS,
        "quadrature_points" => sizes::MAX_QUADRATURE_POINTS,
        "step_doublings" => sizes::MAX_STEP_DOUBLINGS,
        "conic_max_iterations" | "clarabel_max_iterations" => sizes::MAX_CONIC_ITERATIONS as usize,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_duplicate_key_names_the_first_place_in_its_table() {
        let text =
            "[a]\nx = 1\n[[w]]\nname = \"p\"\ntol = 1\n[[w]]\nname = \"q\"\n  name = \"r\"\n";
        let at = text.rfind("name").unwrap();
        let s = syntax("duplicate key", text, Some(at..at + 4));
        assert_eq!(
            s.message.as_deref(),
            Some("invalid TOML: duplicate key 'name'")
        );
        assert!(s.hint.contains("'name' is first set at 7:1"), "{}", s.hint);
        // A table named twice.
        let text = "[a]\nx = 1\n[b]\n[a]\n";
        let at = text.rfind("a]").unwrap();
        let s = syntax("duplicate key", text, Some(at..at + 1));
        assert!(s.hint.contains("first set at 1:1"), "{}", s.hint);
        // In an inline table.
        let text = "p = { x = 1, y = 2, x = 3 }\n";
        let at = text.rfind('x').unwrap();
        let s = syntax("duplicate key", text, Some(at..at + 1));
        assert!(s.hint.contains("first set at 1:7"), "{}", s.hint);
    }

    #[test]
    fn every_syntax_kind_has_a_hint_and_unknown_ones_the_fallback() {
        let s = syntax("key with no value, expected `=`", "", None);
        assert_eq!(s.hint, "every key needs a value: write key = value");
        assert_eq!(syntax("something new", "", None).hint, SYNTAX_FALLBACK);
    }

    #[test]
    fn type_errors_say_the_type_and_range() {
        let (m, h) = type_error(
            "invalid type: floating point `1.5`, expected usize",
            "grid.nodes_per_segment",
        );
        assert_eq!(
            m,
            "expected a whole number from 0 to 1000, got floating point `1.5`"
        );
        assert!(h.contains("nodes_per_segment = 4 (at most 1000)"), "{h}");
        let (_, h) = type_error(
            "invalid type: integer `1`, expected an array of length 3",
            "obstacles[0].center",
        );
        assert!(h.ends_with("center = [0.0, 0.0, 0.0]"), "{h}");
    }
}
