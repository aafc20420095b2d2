//! `--set KEY=VALUE`: override any value of a problem file by its key path before it is read,
//! so overrides are type-checked and validated exactly like the file itself.
//!
//! Keys are dotted paths with array indices as numbers or in brackets (`obstacles.0.radius`,
//! `obstacles[0].radius`, `scp.lam_vc`); values are TOML (`0.08`, `[0.4, 0.0, 0.3]`, `true`,
//! `"home"`), and a bare word is taken as a string (`robot.ee=fr3v2_link7`).

use toml::{Table, Value};

use super::key_path::{KeyPath, Segment};

/// One parsed `KEY=VALUE`.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// The key path in the form error messages use: `obstacles[0].radius`.
    pub key: String,
    /// `KEY=VALUE` as given.
    pub text: String,
    path: KeyPath,
    value: Value,
}

impl Override {
    /// Parses `KEY=VALUE`; the error says what is malformed.
    pub fn parse(text: &str) -> Result<Override, String> {
        let (key, value) = text.split_once('=').ok_or_else(|| {
            format!("--set {text}: expected KEY=VALUE, e.g. --set scp.lam_vc=200")
        })?;
        let path = KeyPath::parse(key.trim()).ok_or_else(|| {
            format!("--set {text}: `{key}` is not a key path (write e.g. obstacles.0.radius)")
        })?;
        let value = parse_value(value.trim());
        Ok(Override {
            key: path.to_string(),
            text: text.to_string(),
            path,
            value,
        })
    }

    /// Sets the value in `table`, creating missing tables (not array entries) on the way.
    pub fn apply(&self, table: &mut Table) -> Result<(), String> {
        let mut here = Place::Table(table);
        let segments = self.path.segments();
        let (last, path) = segments.split_last().ok_or("empty key")?;
        for (depth, segment) in path.iter().enumerate() {
            let next_is_index = matches!(segments[depth + 1], Segment::Index(_));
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

    /// The key path it sets.
    pub fn path(&self) -> &KeyPath {
        &self.path
    }

    fn prefix(&self, depth: usize) -> String {
        self.path.prefix(depth).to_string()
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
