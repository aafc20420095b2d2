//! `--set KEY=VALUE`: override any value of a problem file by its key path before it is read,
//! so overrides are type-checked and validated exactly like the file itself.
//!
//! Keys are dotted paths with array indices as numbers or in brackets (`obstacles.0.radius`,
//! `obstacles[0].radius`, `scp.lam_vc`); values are TOML (`0.08`, `[0.4, 0.0, 0.3]`, `true`,
//! `"home"`), and a bare word is taken as a string (`robot.ee=fr3v2_link7`).

use toml::{Table, Value};

/// One parsed `KEY=VALUE`.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// The key path in the form error messages use: `obstacles[0].radius`.
    pub key: String,
    /// `KEY=VALUE` as given.
    pub text: String,
    segments: Vec<Segment>,
    value: Value,
}

#[derive(Clone, Debug, PartialEq)]
enum Segment {
    Key(String),
    Index(usize),
}

impl Override {
    /// Parses `KEY=VALUE`; the error says what is malformed.
    pub fn parse(text: &str) -> Result<Override, String> {
        let (key, value) = text.split_once('=').ok_or_else(|| {
            format!("--set {text}: expected KEY=VALUE, e.g. --set scp.lam_vc=200")
        })?;
        let segments = segments(key.trim()).ok_or_else(|| {
            format!("--set {text}: `{key}` is not a key path (write e.g. obstacles.0.radius)")
        })?;
        let value = parse_value(value.trim());
        Ok(Override {
            key: key_text(&segments),
            text: text.to_string(),
            segments,
            value,
        })
    }

    /// Sets the value in `table`, creating missing tables (not array entries) on the way.
    pub fn apply(&self, table: &mut Table) -> Result<(), String> {
        let mut here = Place::Table(table);
        let (last, path) = self.segments.split_last().ok_or("empty key")?;
        for (depth, segment) in path.iter().enumerate() {
            let next_is_index = matches!(self.segments[depth + 1], Segment::Index(_));
            here = match (here, segment) {
                (Place::Table(t), Segment::Key(k)) => {
                    let entry = t
                        .entry(k.clone())
                        .or_insert_with(|| Value::Table(Table::new()));
                    place(entry, next_is_index).ok_or_else(|| self.not_a_container(depth))?
                }
                (Place::Array(a), Segment::Index(i)) => {
                    let len = a.len();
                    let entry = a.get_mut(*i).ok_or_else(|| self.out_of_range(depth, len))?;
                    place(entry, next_is_index).ok_or_else(|| self.not_a_container(depth))?
                }
                _ => return Err(self.not_a_container(depth.saturating_sub(1))),
            };
        }
        match (here, last) {
            (Place::Table(t), Segment::Key(k)) => {
                t.insert(k.clone(), self.value.clone());
            }
            (Place::Array(a), Segment::Index(i)) => {
                let len = a.len();
                *a.get_mut(*i)
                    .ok_or_else(|| self.out_of_range(path.len(), len))? = self.value.clone();
            }
            _ => return Err(self.not_a_container(path.len().saturating_sub(1))),
        }
        Ok(())
    }

    fn prefix(&self, depth: usize) -> String {
        key_text(&self.segments[..=depth])
    }

    fn not_a_container(&self, depth: usize) -> String {
        format!(
            "--set {}: `{}` is not a table or array of the problem file",
            self.text,
            self.prefix(depth)
        )
    }

    fn out_of_range(&self, depth: usize, len: usize) -> String {
        format!(
            "--set {}: `{}` has {len} entries (indices start at 0)",
            self.text,
            self.prefix(depth)
        )
    }
}

enum Place<'a> {
    Table(&'a mut Table),
    Array(&'a mut Vec<Value>),
}

fn place(value: &mut Value, want_array: bool) -> Option<Place<'_>> {
    match value {
        Value::Table(t) if !want_array => Some(Place::Table(t)),
        Value::Array(a) if want_array => Some(Place::Array(a)),
        _ => None,
    }
}

/// The key path as error messages write it: `obstacles[0].radius`.
fn key_text(segments: &[Segment]) -> String {
    let mut text = String::new();
    for s in segments {
        match s {
            Segment::Key(k) if text.is_empty() => text.push_str(k),
            Segment::Key(k) => {
                text.push('.');
                text.push_str(k);
            }
            Segment::Index(i) => text.push_str(&format!("[{i}]")),
        }
    }
    text
}

/// `a.b[2].c` or `a.b.2.c` ⇒ [a, b, 2, c]; `None` if malformed.
fn segments(key: &str) -> Option<Vec<Segment>> {
    let mut out = Vec::new();
    for part in key.split('.') {
        let (name, rest) = part.split_once('[').map_or((part, ""), |(n, r)| (n, r));
        if !name.is_empty() {
            out.push(match name.parse::<usize>() {
                Ok(i) => Segment::Index(i),
                Err(_)
                    if name
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') =>
                {
                    Segment::Key(name.to_string())
                }
                Err(_) => return None,
            });
        } else if rest.is_empty() {
            return None;
        }
        for index in rest.split('[').filter(|_| !rest.is_empty()) {
            let index = index.strip_suffix(']')?;
            out.push(Segment::Index(index.parse().ok()?));
        }
    }
    (!out.is_empty() && matches!(out[0], Segment::Key(_))).then_some(out)
}

/// A TOML value, or the text as a string when it is not one.
fn parse_value(text: &str) -> Value {
    format!("value = {text}")
        .parse::<Table>()
        .ok()
        .and_then(|mut t| t.remove("value"))
        .unwrap_or_else(|| Value::String(text.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> Table {
        text.parse().expect("test TOML")
    }

    #[test]
    fn nested_keys_arrays_and_new_tables() {
        let mut t =
            table("[[obstacles]]\nradius = 0.05\ncenter = [0.1, 0.2, 0.3]\n[scp]\nlam_vc = 1.0\n");
        for s in [
            "obstacles.0.radius=0.08",
            "obstacles[0].center[2]=0.4",
            "scp.lam_vc=200",
            "time.max=3.5",
            "robot.ee=link7",
        ] {
            Override::parse(s).expect(s).apply(&mut t).expect(s);
        }
        assert_eq!(t["obstacles"][0]["radius"].as_float(), Some(0.08));
        assert_eq!(t["obstacles"][0]["center"][2].as_float(), Some(0.4));
        assert_eq!(t["scp"]["lam_vc"].as_integer(), Some(200));
        assert_eq!(t["time"]["max"].as_float(), Some(3.5));
        assert_eq!(t["robot"]["ee"].as_str(), Some("link7"));
        assert_eq!(
            Override::parse("obstacles.0.radius=1").map(|o| o.key),
            Ok("obstacles[0].radius".into())
        );
    }

    #[test]
    fn bad_overrides_say_what_is_wrong() {
        let mut t = table("[[obstacles]]\nradius = 0.05\n");
        assert!(
            Override::parse("scp.lam_vc")
                .unwrap_err()
                .contains("KEY=VALUE")
        );
        assert!(
            Override::parse("0.x=1")
                .unwrap_err()
                .contains("not a key path")
        );
        let e = Override::parse("obstacles.3.radius=1")
            .unwrap()
            .apply(&mut t)
            .unwrap_err();
        assert!(e.contains("has 1 entries"), "{e}");
        let e = Override::parse("obstacles.0.radius.x=1")
            .unwrap()
            .apply(&mut t)
            .unwrap_err();
        assert!(e.contains("not a table"), "{e}");
    }
}
