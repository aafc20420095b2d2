//! `<default>` classes: per element kind, the attribute values a class gives its elements.
//!
//! As in MuJoCo, each class is stored complete, its parent's values overlaid with its own, so
//! an element reads from exactly one class: its own `class`, else the `childclass` of the
//! nearest enclosing body or frame, else `main`.

use std::collections::HashMap;

use crate::model::ModelError;

use super::props::Props;
use super::reader::{Attr, Element};

/// The name of the top-level default class.
pub(super) const MAIN: &str = "main";

/// Element kinds that take attributes from default classes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(super) enum Kind {
    Joint,
    Geom,
    Site,
    Mesh,
    /// All actuator shortcuts share one default, as in MuJoCo.
    Actuator,
}

/// Actuator element names (in `<actuator>` and in `<default>`).
pub(super) const ACTUATORS: [&str; 9] = [
    "general",
    "motor",
    "position",
    "velocity",
    "intvelocity",
    "cylinder",
    "muscle",
    "damper",
    "adhesion",
];

impl Kind {
    fn of_tag(tag: &str) -> Option<Kind> {
        match tag {
            "joint" => Some(Kind::Joint),
            "geom" => Some(Kind::Geom),
            "site" => Some(Kind::Site),
            "mesh" => Some(Kind::Mesh),
            t if ACTUATORS.contains(&t) => Some(Kind::Actuator),
            _ => None,
        }
    }
}

type AttrMap = HashMap<String, Attr>;

#[derive(Clone, Debug, Default)]
struct Class {
    kinds: HashMap<Kind, AttrMap>,
}

impl Class {
    /// Overlays the attributes of the non-`<default>` children of `section`.
    fn overlay(&mut self, section: &Element) {
        for child in &section.children {
            if let Some(kind) = Kind::of_tag(&child.tag) {
                let map = self.kinds.entry(kind).or_default();
                for (name, attr) in &child.attrs {
                    map.insert(name.clone(), attr.clone());
                }
            }
        }
    }
}

/// All default classes of a model.
#[derive(Debug)]
pub(super) struct Defaults {
    classes: HashMap<String, Class>,
    /// Attribute values stored in `classes` so far.
    entries: usize,
}

/// The most attribute values the default classes may hold, each class counting the values it
/// inherits (MuJoCo Menagerie models hold a few hundred).
const MAX_CLASS_ENTRIES: usize = 1_000_000;

impl Defaults {
    /// Reads the `<default>` sections among the children of `root`.
    pub fn read(root: &Element) -> Result<Defaults, ModelError> {
        let sections: Vec<&Element> = root.children_named("default").collect();
        let is_main = |s: &Element| s.value("class").is_none_or(|c| c == MAIN);
        // Every top-level section without a class adds to `main`, before any class copies it.
        let mut main = Class::default();
        for section in sections.iter().filter(|s| is_main(s)) {
            main.overlay(section);
        }
        let mut defaults = Defaults {
            classes: HashMap::new(),
            entries: 0,
        };
        // Nested classes, each with the class it inherits from, depth first with a stack of
        // their own (not by recursion, so that no nesting depth can overflow the call stack).
        let mut pending: Vec<(&Element, std::rc::Rc<Class>)> = Vec::new();
        let main = std::rc::Rc::new(main);
        for section in sections.iter().rev() {
            if is_main(section) {
                let nested = section.children_named("default").collect::<Vec<_>>();
                pending.extend(nested.into_iter().rev().map(|c| (c, main.clone())));
            } else {
                pending.push((section, main.clone()));
            }
        }
        while let Some((section, parent)) = pending.pop() {
            let class = std::rc::Rc::new(defaults.class(section, &parent)?);
            let nested = section.children_named("default").collect::<Vec<_>>();
            pending.extend(nested.into_iter().rev().map(|c| (c, class.clone())));
        }
        defaults
            .classes
            .insert(MAIN.to_string(), std::rc::Rc::unwrap_or_clone(main));
        Ok(defaults)
    }

    /// Adds the class `section` declares, inheriting from `parent`, and returns it (for its
    /// nested classes to inherit from).
    fn class(&mut self, section: &Element, parent: &Class) -> Result<Class, ModelError> {
        let Some(name) = section.value("class") else {
            return Err(section
                .error("a nested <default> has no 'class' attribute")
                .with_hint("name it: <default class=\"my_class\">"));
        };
        if name == MAIN || self.classes.contains_key(name) {
            return Err(section
                .error(format!("default class '{name}' is defined twice"))
                .with_hint("give each <default class> a unique name"));
        }
        let mut class = parent.clone();
        class.overlay(section);
        // Each class is stored complete: deep nesting with new attributes at every level would
        // need memory quadratic in the depth.
        self.entries += class.kinds.values().map(HashMap::len).sum::<usize>();
        if self.entries > MAX_CLASS_ENTRIES {
            return Err(section
                .error(format!(
                    "the default classes hold more than {MAX_CLASS_ENTRIES} attribute values, their inherited ones counted in"
                ))
                .with_hint("a model has tens of default classes: check that this is the file you meant"));
        }
        self.classes.insert(name.to_string(), class.clone());
        Ok(class)
    }

    /// Checks that `attr` (a `class` or `childclass`) names a class.
    pub fn check<'a>(&self, attr: &'a Attr, element: &Element) -> Result<&'a str, ModelError> {
        let name = attr.value.as_str();
        if self.classes.contains_key(name) {
            return Ok(name);
        }
        let mut known: Vec<&str> = self.classes.keys().map(String::as_str).collect();
        known.sort_unstable();
        Err(attr
            .pos
            .error(format!("unknown default class '{name}'"))
            .in_element(element.to_string())
            .with_hint(format!(
                "define <default class=\"{name}\"> or use one of: {}",
                known.join(", ")
            )))
    }

    /// The effective attributes of `element` of `kind`, inside a body or frame whose
    /// `childclass` is `childclass`.
    pub fn props<'a>(
        &'a self,
        element: &'a Element,
        kind: Kind,
        childclass: Option<&str>,
    ) -> Result<Props<'a>, ModelError> {
        let name = match element.attr("class") {
            Some(attr) => self.check(attr, element)?,
            None => childclass.unwrap_or(MAIN),
        };
        let map = self.classes.get(name).and_then(|c| c.kinds.get(&kind));
        Ok(Props::with_defaults(element, map))
    }
}
