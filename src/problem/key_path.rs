//! Key paths into a problem file: `waypoints[2].tolerance`, also written `waypoints.2.tolerance`
//! on the command line. Error messages name keys this way, `--set` takes them, and positions are
//! found by walking them through the file.

use std::fmt;

/// One step of a key path: a table key or an array index.
#[derive(Clone, Debug, PartialEq)]
pub enum Segment {
    Key(String),
    Index(usize),
}

/// A path from the top of the file to one value, e.g. `obstacles[0].center[2]`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct KeyPath(Vec<Segment>);

impl KeyPath {
    /// `a.b[2].c` or `a.b.2.c` ⇒ [a, b, 2, c]; `None` unless it starts with a key and every key
    /// is a bare TOML key (letters, digits, `_`, `-`).
    pub fn parse(text: &str) -> Option<KeyPath> {
        let mut out = Vec::new();
        for part in text.split('.') {
            let (name, rest) = part.split_once('[').map_or((part, ""), |(n, r)| (n, r));
            if !name.is_empty() {
                out.push(match name.parse::<usize>() {
                    Ok(i) => Segment::Index(i),
                    Err(_) if name.chars().all(is_bare_key_char) => Segment::Key(name.to_string()),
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
        matches!(out.first(), Some(Segment::Key(_))).then_some(KeyPath(out))
    }

    pub fn segments(&self) -> &[Segment] {
        &self.0
    }

    /// The path down to segment `depth` (inclusive).
    pub fn prefix(&self, depth: usize) -> KeyPath {
        KeyPath(self.0[..=depth.min(self.0.len().saturating_sub(1))].to_vec())
    }

    /// Whether `prefix` is this path or a table or array on the way to it.
    pub fn starts_with(&self, prefix: &KeyPath) -> bool {
        self.0.starts_with(&prefix.0)
    }

    pub fn push_key(&mut self, key: &str) {
        self.0.push(Segment::Key(key.to_string()));
    }

    pub fn push_index(&mut self, index: usize) {
        self.0.push(Segment::Index(index));
    }
}

fn is_bare_key_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_' || c == '-'
}

/// The form messages use: `obstacles[0].radius`.
impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, segment) in self.0.iter().enumerate() {
            match segment {
                Segment::Key(k) if i == 0 => write!(f, "{k}")?,
                Segment::Key(k) => write!(f, ".{k}")?,
                Segment::Index(n) => write!(f, "[{n}]")?,
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(text: &str) -> Vec<Segment> {
        KeyPath::parse(text).expect("a key path").0
    }

    #[test]
    fn both_spellings_give_the_same_path() {
        use Segment::{Index, Key};
        let expected = [
            Key("waypoints".into()),
            Index(2),
            Key("position".into()),
            Index(1),
        ];
        assert_eq!(path("waypoints[2].position[1]"), expected);
        assert_eq!(path("waypoints.2.position.1"), expected);
        assert_eq!(path("self_collision.exclude[0][1]").len(), 4);
        let shown = KeyPath::parse("obstacles.0.center.2").map(|p| p.to_string());
        assert_eq!(shown.as_deref(), Some("obstacles[0].center[2]"));
    }

    #[test]
    fn malformed_paths_are_refused() {
        for bad in ["", "0.x", "a..b", "a[x]", "a[1", "a b", "[1]"] {
            assert_eq!(KeyPath::parse(bad), None, "{bad:?}");
        }
    }
}
