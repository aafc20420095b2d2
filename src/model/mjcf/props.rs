//! The effective attributes of one element (its own over its default class) and their typed
//! reading, with errors that name the attribute, the element, the place and the fix.

use std::collections::HashMap;

use crate::model::ModelError;

use super::reader::{Attr, Element};

/// The attributes that each give an element's orientation (MuJoCo's orientation forms); at most
/// one may be used, and one written on an element replaces its class's as a whole.
pub(super) const ORIENTATION_ATTRS: [&str; 5] = ["quat", "axisangle", "euler", "xyaxes", "zaxis"];

/// Attributes of `element` as MuJoCo sees them: written ones over those of its default class.
pub(super) struct Props<'a> {
    element: &'a Element,
    map: HashMap<&'a str, &'a Attr>,
}

impl<'a> Props<'a> {
    /// Only the attributes written on `element` (for elements without defaults).
    pub fn of(element: &'a Element) -> Self {
        Props::with_defaults(element, None)
    }

    /// The attributes written on `element` over `defaults`. An orientation written on the
    /// element replaces the class's orientation as a whole, so that a class `euler` and an
    /// element `quat` do not clash.
    pub fn with_defaults(
        element: &'a Element,
        defaults: Option<&'a HashMap<String, Attr>>,
    ) -> Self {
        let mut map: HashMap<&str, &Attr> = HashMap::new();
        if let Some(defaults) = defaults {
            let own_orientation = ORIENTATION_ATTRS.iter().any(|f| element.attr(f).is_some());
            for (name, attr) in defaults {
                if !(own_orientation && ORIENTATION_ATTRS.contains(&name.as_str())) {
                    map.insert(name, attr);
                }
            }
        }
        for (name, attr) in &element.attrs {
            map.insert(name, attr);
        }
        Props { element, map }
    }

    pub fn element(&self) -> &'a Element {
        self.element
    }

    pub fn get(&self, name: &str) -> Option<&'a Attr> {
        self.map.get(name).copied()
    }

    pub fn has(&self, name: &str) -> bool {
        self.map.contains_key(name)
    }

    pub fn str(&self, name: &str) -> Option<&'a str> {
        self.get(name).map(|a| a.value.as_str())
    }

    /// An error about attribute `name` (which must be present), located at it.
    pub fn error(&self, name: &str, message: impl Into<String>) -> ModelError {
        let message = message.into();
        match self.get(name) {
            Some(attr) => {
                let inherited = if self.element.attr(name).is_none() {
                    " (set in a <default> class)"
                } else {
                    ""
                };
                attr.pos
                    .error(format!("{message}{inherited}"))
                    .in_element(self.element.to_string())
            }
            None => self.element.error(message),
        }
    }

    /// All numbers of attribute `name`.
    pub fn floats(&self, name: &str) -> Result<Option<Vec<f64>>, ModelError> {
        let Some(attr) = self.get(name) else {
            return Ok(None);
        };
        let mut values = Vec::new();
        for word in attr.value.split_whitespace() {
            match word.parse::<f64>() {
                Ok(v) if v.is_finite() && v.abs() <= crate::model::MAX_NUMBER => values.push(v),
                Ok(v) if v.is_finite() => {
                    return Err(self
                        .error(
                            name,
                            format!(
                                "attribute '{name}': {} is too large: numbers in a model must lie within ±{:e}",
                                crate::diagnostic::Num(v),
                                crate::model::MAX_NUMBER
                            ),
                        )
                        .with_hint("no robot has lengths, masses or limits near it: check the units"));
                }
                _ => {
                    return Err(self
                        .error(
                            name,
                            format!(
                                "attribute '{name}' = \"{}\": '{word}' is not a finite number",
                                attr.value
                            ),
                        )
                        .with_hint(format!(
                            "write '{name}' as decimal numbers separated by spaces"
                        )));
                }
            }
        }
        Ok(Some(values))
    }

    /// Attribute `name` as exactly `N` numbers.
    pub fn array<const N: usize>(&self, name: &str) -> Result<Option<[f64; N]>, ModelError> {
        let Some(values) = self.floats(name)? else {
            return Ok(None);
        };
        values
            .try_into()
            .map(Some)
            .map_err(|v: Vec<f64>| self.count_error(name, N, v.len(), "exactly"))
    }

    /// Attribute `name` as at least `n` numbers (MuJoCo reads the first ones of e.g. `size`).
    pub fn at_least(&self, name: &str, n: usize) -> Result<Option<Vec<f64>>, ModelError> {
        match self.floats(name)? {
            Some(v) if v.len() < n => Err(self.count_error(name, n, v.len(), "at least")),
            other => Ok(other),
        }
    }

    /// Attribute `name` as one number.
    pub fn float(&self, name: &str) -> Result<Option<f64>, ModelError> {
        Ok(self.array::<1>(name)?.map(|[v]| v))
    }

    /// Attribute `name` as an integer.
    pub fn int(&self, name: &str) -> Result<Option<i64>, ModelError> {
        let Some(attr) = self.get(name) else {
            return Ok(None);
        };
        attr.value.trim().parse().map(Some).map_err(|_| {
            self.error(
                name,
                format!("attribute '{name}' = \"{}\" is not an integer", attr.value),
            )
            .with_hint(format!(
                "write '{name}' as a whole number, e.g. {name}=\"1\""
            ))
        })
    }

    /// Attribute `name`, which must be one of `options`.
    pub fn choice(
        &self,
        name: &str,
        options: &[&'static str],
    ) -> Result<Option<&'static str>, ModelError> {
        let Some(value) = self.str(name) else {
            return Ok(None);
        };
        match options.iter().find(|o| **o == value.trim()) {
            Some(o) => Ok(Some(*o)),
            None => Err(self
                .error(
                    name,
                    format!("attribute '{name}' = \"{value}\" is not a valid value"),
                )
                .with_hint(format!("use one of: {}", options.join(", ")))),
        }
    }

    fn count_error(&self, name: &str, expected: usize, found: usize, how: &str) -> ModelError {
        let value = self.str(name).unwrap_or_default();
        self.error(
            name,
            format!("attribute '{name}' = \"{value}\" has {found} numbers, needs {how} {expected}"),
        )
        .with_hint(format!(
            "write {expected} numbers separated by spaces, e.g. {name}=\"{}\"",
            example(expected)
        ))
    }
}

/// A plausible value with `n` numbers, for hints.
fn example(n: usize) -> String {
    match n {
        2 => "-1 1".to_string(),
        3 => "0 0 1".to_string(),
        4 => "1 0 0 0".to_string(),
        6 => "1 0 0 0 1 0".to_string(),
        _ => vec!["0.1"; n].join(" "),
    }
}
