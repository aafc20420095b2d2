//! The roxmltree pass over a URDF document, run before urdf-rs.
//!
//! urdf-rs reports no positions, silently drops malformed entries of a number list
//! (`xyz="1 x 2 3"` reads as `1 2 3`), accepts NaN and fills a missing `<limit>` with zeros. This
//! pass checks what urdf-rs needs (and a little more) so that each fault is reported at its line
//! and column, and keeps the positions of the elements for the messages of later stages.
//!
//! It also cuts what the model does not use (materials, transmissions, `<gazebo>`, …) from the
//! text given to urdf-rs, so that their quirks cannot fail the parse: urdf-rs rejects, e.g., the
//! `<texture/>` without a filename found in real files.

use std::ops::Range;
use std::path::Path;

use roxmltree::Node;

use crate::model::{MAX_NUMBER, ModelError};

/// A finite number within ±[`MAX_NUMBER`].
fn representable(x: f64) -> bool {
    x.is_finite() && x.abs() <= MAX_NUMBER
}
use crate::model::syntax::Positions;

/// 1-based line and column.
pub(super) type Pos = (u32, u32);

/// A top-level `<link>`: its position and what urdf-rs does not tell.
pub(super) struct RawLink {
    pub pos: Pos,
    /// Whether the link has an `<inertial>` (urdf-rs gives a zero-mass default when not).
    pub has_inertial: bool,
    /// Positions of the `<visual>` elements, in file order.
    pub visuals: Vec<Pos>,
    /// Positions of the `<collision>` elements, in file order.
    pub collisions: Vec<Pos>,
}

/// A top-level `<joint>`: its position and what urdf-rs does not tell.
pub(super) struct RawJoint {
    pub pos: Pos,
    pub parent_pos: Pos,
    pub child_pos: Pos,
    /// Whether the joint has a `<limit>` (urdf-rs gives a zero default when not).
    pub has_limit: bool,
}

/// The top-level links and joints of a document, in file order, as urdf-rs lists them.
pub(super) struct RawRobot {
    pub links: Vec<RawLink>,
    pub joints: Vec<RawJoint>,
    /// The document without the elements the model does not use, for urdf-rs.
    pub kinematic_text: String,
}

const JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// What an attribute holds.
#[derive(Clone, Copy)]
enum Value {
    Text,
    /// Exactly this many finite numbers.
    Numbers(usize),
    /// One number, possibly ±infinity (URDF 1.2 writes "no limit" as infinity).
    Limit,
}

/// When an attribute must be present.
#[derive(Clone, Copy, PartialEq)]
enum Need {
    Optional,
    Required,
    /// Required before URDF 1.2, which made it optional.
    RequiredBefore1_2,
}

use Need::{Optional, Required, RequiredBefore1_2};
use Value::{Limit, Numbers, Text};

/// The attributes urdf-rs reads, by element: `(element, attribute, value, need)`.
const ATTRIBUTES: &[(&str, &str, Value, Need)] = &[
    ("link", "name", Text, Required),
    ("joint", "name", Text, Required),
    ("joint", "type", Text, Required),
    ("parent", "link", Text, Required),
    ("child", "link", Text, Required),
    ("origin", "xyz", Numbers(3), Optional),
    ("origin", "rpy", Numbers(3), Optional),
    ("origin", "quat_xyzw", Numbers(4), Optional),
    ("axis", "xyz", Numbers(3), Required),
    ("limit", "lower", Limit, Optional),
    ("limit", "upper", Limit, Optional),
    ("limit", "effort", Limit, Optional),
    ("limit", "velocity", Limit, RequiredBefore1_2),
    ("limit", "acceleration", Limit, Optional),
    ("limit", "deceleration", Limit, Optional),
    ("limit", "jerk", Limit, Optional),
    ("dynamics", "damping", Numbers(1), Optional),
    ("dynamics", "friction", Numbers(1), Optional),
    ("mimic", "joint", Text, Required),
    ("mimic", "multiplier", Numbers(1), Optional),
    ("mimic", "offset", Numbers(1), Optional),
    ("calibration", "rising", Numbers(1), Optional),
    ("calibration", "falling", Numbers(1), Optional),
    ("safety_controller", "soft_lower_limit", Limit, Optional),
    ("safety_controller", "soft_upper_limit", Limit, Optional),
    ("safety_controller", "k_position", Numbers(1), Optional),
    ("safety_controller", "k_velocity", Numbers(1), Required),
    ("mass", "value", Numbers(1), Required),
    ("inertia", "ixx", Numbers(1), Required),
    ("inertia", "ixy", Numbers(1), Required),
    ("inertia", "ixz", Numbers(1), Required),
    ("inertia", "iyy", Numbers(1), Required),
    ("inertia", "iyz", Numbers(1), Required),
    ("inertia", "izz", Numbers(1), Required),
    ("box", "size", Numbers(3), Required),
    ("cylinder", "radius", Numbers(1), Required),
    ("cylinder", "length", Numbers(1), Required),
    ("capsule", "radius", Numbers(1), Required),
    ("capsule", "length", Numbers(1), Required),
    ("sphere", "radius", Numbers(1), Required),
    ("mesh", "filename", Text, Required),
    ("mesh", "scale", Numbers(3), Optional),
];

/// Child elements urdf-rs requires: `(element, child)`.
const CHILDREN: &[(&str, &str)] = &[
    ("joint", "parent"),
    ("joint", "child"),
    ("inertial", "mass"),
    ("inertial", "inertia"),
    ("visual", "geometry"),
    ("collision", "geometry"),
];

const SHAPES: [&str; 5] = ["box", "cylinder", "capsule", "sphere", "mesh"];

/// The children of a `<link>` that urdf-rs reads.
const LINK_PARTS: [&str; 3] = ["inertial", "visual", "collision"];

/// Parses `text` with roxmltree and checks it as described in the module doc.
pub(super) fn scan(path: &Path, text: &str) -> Result<RawRobot, ModelError> {
    if text.trim().is_empty() {
        return Err(ModelError::syntax(path, "the file is empty").with_hint(
            "a URDF file holds one <robot name=\"...\"> element with links and joints",
        ));
    }
    let doc = crate::model::syntax::parse_xml(path, text, "robot")?;
    let robot = doc.root_element();
    let scanner = Scanner {
        path,
        at: Positions::new(text),
        since_1_2: is_version_1_2(robot),
    };
    if robot.tag_name().name() != "robot" {
        return Err(scanner
            .error(
                robot,
                format!(
                    "the root element is <{}>, not <robot>",
                    robot.tag_name().name()
                ),
            )
            .with_hint("a URDF file holds one <robot> element (MJCF files start with <mujoco>)"));
    }
    let mut links = Vec::new();
    let mut joints = Vec::new();
    let mut cuts = Vec::new();
    // Only children of <robot> count: <joint> inside <transmission> or <ros2_control> names a
    // joint, it does not declare one.
    for node in robot.children().filter(Node::is_element) {
        match node.tag_name().name() {
            "link" => {
                links.push(scanner.link(node)?);
                cuts.extend(unused_link_parts(node));
            }
            "joint" => joints.push(scanner.joint(node)?),
            _ => cuts.push(node.range()),
        }
    }
    Ok(RawRobot {
        links,
        joints,
        kinematic_text: cut(text, cuts),
    })
}

/// Byte ranges of the parts of `link` the model does not use: materials and unknown children.
fn unused_link_parts(link: Node) -> impl Iterator<Item = Range<usize>> {
    link.children().filter(Node::is_element).flat_map(|part| {
        let materials = children_named(part, "material").map(|m| m.range());
        let unused = (!LINK_PARTS.contains(&part.tag_name().name())).then(|| part.range());
        materials.chain(unused).collect::<Vec<_>>()
    })
}

/// `text` without the byte ranges `cuts` (element ranges: disjoint, on char boundaries).
fn cut(text: &str, mut cuts: Vec<Range<usize>>) -> String {
    cuts.sort_by_key(|r| r.start);
    let mut kept = String::with_capacity(text.len());
    let mut from = 0;
    for range in cuts {
        kept.push_str(text.get(from..range.start).unwrap_or_default());
        from = range.end.max(from);
    }
    kept.push_str(text.get(from..).unwrap_or_default());
    kept
}

/// Whether `<robot version>` is 1.2 or later; like urdf-rs, a missing or malformed version is 1.0.
fn is_version_1_2(robot: Node) -> bool {
    let version = robot.attribute("version").and_then(|v| {
        let (major, minor) = v.trim().split_once('.')?;
        Some((major.parse::<u32>().ok()?, minor.parse::<u32>().ok()?))
    });
    version.is_some_and(|v| v >= (1, 2))
}

/// A roxmltree parse error as a [`ModelError`].
/// `link 'name'`, `joint 'name'`, or `<tag>` for an element without a name.
fn element_label(node: Node) -> String {
    let tag = node.tag_name().name();
    match node.attribute("name") {
        Some(name) => format!("{tag} '{name}'"),
        None => format!("<{tag}>"),
    }
}

/// The children of `node` called `tag`.
fn children_named<'a, 'input>(
    node: Node<'a, 'input>,
    tag: &'static str,
) -> impl Iterator<Item = Node<'a, 'input>> {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == tag)
}

struct Scanner<'a> {
    path: &'a Path,
    at: Positions<'a>,
    since_1_2: bool,
}

impl Scanner<'_> {
    fn pos(&self, node: Node) -> Pos {
        self.at.at(node.range().start)
    }

    /// An error at `node`; [`Scanner::check_tree`] names the element it belongs to.
    fn error(&self, node: Node, message: impl Into<String>) -> ModelError {
        let (line, col) = self.pos(node);
        ModelError::new(self.path, message).at(line, col)
    }

    fn link(&self, node: Node) -> Result<RawLink, ModelError> {
        let label = element_label(node);
        self.check_attributes(node)
            .map_err(|e| e.in_element(&label))?;
        for part in node
            .children()
            .filter(|c| LINK_PARTS.contains(&c.tag_name().name()))
        {
            self.check_tree(part, &label)?;
        }
        let positions = |tag| children_named(node, tag).map(|c| self.pos(c)).collect();
        Ok(RawLink {
            pos: self.pos(node),
            has_inertial: children_named(node, "inertial").next().is_some(),
            visuals: positions("visual"),
            collisions: positions("collision"),
        })
    }

    fn joint(&self, node: Node) -> Result<RawJoint, ModelError> {
        self.check_tree(node, &element_label(node))?;
        let child_pos = |tag| {
            children_named(node, tag)
                .next()
                .map_or(self.pos(node), |c| self.pos(c))
        };
        Ok(RawJoint {
            pos: self.pos(node),
            parent_pos: child_pos("parent"),
            child_pos: child_pos("child"),
            has_limit: children_named(node, "limit").next().is_some(),
        })
    }

    /// Checks `top` and every element below it; `label` names `top` in messages.
    fn check_tree(&self, top: Node, label: &str) -> Result<(), ModelError> {
        for node in top.descendants().filter(Node::is_element) {
            self.check_attributes(node)
                .and_then(|()| self.check_children(node))
                .map_err(|e| e.in_element(label))?;
        }
        Ok(())
    }

    fn check_attributes(&self, node: Node) -> Result<(), ModelError> {
        let tag = node.tag_name().name();
        let wanted = ATTRIBUTES.iter().filter(|(element, ..)| *element == tag);
        for &(_, name, value, need) in wanted {
            match node.attribute_node(name) {
                Some(attr) => self.check_value(node, attr, value)?,
                None if need == Required || (need == RequiredBefore1_2 && !self.since_1_2) => {
                    return Err(self
                        .error(node, format!("<{tag}> has no `{name}` attribute"))
                        .with_hint(format!("add {name}=\"...\" to this <{tag}>")));
                }
                None => {}
            }
        }
        if tag == "joint" {
            self.check_joint_type(node)?;
        }
        Ok(())
    }

    fn check_value(
        &self,
        node: Node,
        attr: roxmltree::Attribute,
        value: Value,
    ) -> Result<(), ModelError> {
        let (count, allow_infinite) = match value {
            Text => return Ok(()),
            Numbers(n) => (n, false),
            Limit => (1, true),
        };
        let numbers: Vec<Option<f64>> = attr
            .value()
            .split_whitespace()
            .map(|s| s.parse::<f64>().ok())
            .collect();
        let valid = numbers.len() == count
            && numbers.iter().all(|n| {
                n.is_some_and(|x| representable(x) || (allow_infinite && x.is_infinite()))
            });
        if valid {
            return Ok(());
        }
        let expected = match value {
            Limit => format!("a number within ±{:e} (or inf for no limit)", MAX_NUMBER),
            _ if count == 1 => format!("a finite number within ±{:e}", MAX_NUMBER),
            _ => format!(
                "{count} finite numbers within ±{:e} separated by spaces",
                MAX_NUMBER
            ),
        };
        let (line, column) = self.at.at(attr.range().start);
        Err(ModelError::new(
            self.path,
            format!(
                "attribute `{}` of <{}> is \"{}\", not {expected}",
                attr.name(),
                node.tag_name().name(),
                attr.value()
            ),
        )
        .at(line, column)
        .with_hint(format!("write {expected}, e.g. {}", example(count))))
    }

    fn check_joint_type(&self, node: Node) -> Result<(), ModelError> {
        match node.attribute("type") {
            Some(t) if !JOINT_TYPES.contains(&t) => Err(self
                .error(node, format!("unknown joint type \"{t}\""))
                .with_hint(format!("use one of: {}", JOINT_TYPES.join(", ")))),
            _ => Ok(()),
        }
    }

    fn check_children(&self, node: Node) -> Result<(), ModelError> {
        let tag = node.tag_name().name();
        for &(_, child) in CHILDREN.iter().filter(|(element, _)| *element == tag) {
            if children_named(node, child).next().is_none() {
                return Err(self
                    .error(node, format!("<{tag}> has no <{child}> element"))
                    .with_hint(format!("add a <{child}> to this <{tag}>")));
            }
        }
        if tag == "geometry"
            && !node
                .children()
                .any(|c| SHAPES.contains(&c.tag_name().name()))
        {
            return Err(self
                .error(node, "<geometry> holds no shape")
                .with_hint(format!(
                    "add one of: {}",
                    SHAPES.map(|s| format!("<{s}>")).join(", ")
                )));
        }
        Ok(())
    }
}

/// A valid value with `count` numbers, for hints.
fn example(count: usize) -> String {
    match count {
        1 => "\"0.5\"".to_owned(),
        3 => "\"0 0 0.1\"".to_owned(),
        _ => "\"0 0 0 1\"".to_owned(),
    }
}
