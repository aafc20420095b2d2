//! The link tree of a URDF: validation (urdf-rs does none) and depth-first order.

use std::collections::HashMap;
use std::path::Path;

use super::xml::{Pos, RawRobot};
use crate::model::ModelError;

const TREE_HINT: &str = "a URDF is a tree: one root link, and every other link the child of \
                         exactly one joint (closed chains cannot be written in URDF)";

/// The validated tree.
pub(super) struct Tree {
    /// Link indices (into `urdf_rs::Robot::links`) depth-first from the root, children in joint
    /// file order; the root comes first.
    pub order: Vec<usize>,
    /// For each link, the joint whose child it is; `None` only for the root.
    pub parent_joint: Vec<Option<usize>>,
    /// For each joint, its parent link.
    pub joint_parent: Vec<usize>,
}

/// Checks that the links and joints of `robot` form one tree, and orders it.
pub(super) fn build(
    path: &Path,
    robot: &urdf_rs::Robot,
    raw: &RawRobot,
) -> Result<Tree, ModelError> {
    let mut graph = Graph {
        path,
        link_names: robot.links.iter().map(|l| l.name.as_str()).collect(),
        link_pos: raw.links.iter().map(|l| l.pos).collect(),
        joint_names: robot.joints.iter().map(|j| j.name.as_str()).collect(),
        joint_pos: raw.joints.iter().map(|j| j.pos).collect(),
        parent_joint: vec![None; robot.links.len()],
        joint_parent: Vec::with_capacity(robot.joints.len()),
        children: vec![Vec::new(); robot.links.len()],
    };
    let link_index = graph.index_unique("link")?;
    graph.index_unique("joint")?;
    for (joint, raw_joint) in robot.joints.iter().zip(&raw.joints) {
        let label = format!("joint '{}'", joint.name);
        let parent = graph.find_link(
            &link_index,
            &label,
            ("parent", &joint.parent.link),
            raw_joint.parent_pos,
        )?;
        let child = graph.find_link(
            &link_index,
            &label,
            ("child", &joint.child.link),
            raw_joint.child_pos,
        )?;
        graph.connect(joint, raw_joint.pos, parent, child)?;
    }
    let root = graph.root()?;
    let order = graph.depth_first(root)?;
    Ok(Tree {
        order,
        parent_joint: graph.parent_joint,
        joint_parent: graph.joint_parent,
    })
}

/// Links and joints with positions, and the connections made so far.
struct Graph<'a> {
    path: &'a Path,
    link_names: Vec<&'a str>,
    link_pos: Vec<Pos>,
    joint_names: Vec<&'a str>,
    joint_pos: Vec<Pos>,
    parent_joint: Vec<Option<usize>>,
    joint_parent: Vec<usize>,
    /// Child links of each link, in joint file order.
    children: Vec<Vec<usize>>,
}

impl<'a> Graph<'a> {
    fn error(&self, pos: Pos, element: String, message: String) -> ModelError {
        ModelError::new(self.path, message)
            .at(pos.0, pos.1)
            .in_element(element)
    }

    /// Maps each link (`kind == "link"`) or joint name to its index; repeated names are errors.
    fn index_unique(&self, kind: &str) -> Result<HashMap<&'a str, usize>, ModelError> {
        let (names, pos) = match kind {
            "link" => (&self.link_names, &self.link_pos),
            _ => (&self.joint_names, &self.joint_pos),
        };
        let mut index = HashMap::with_capacity(names.len());
        for (i, &name) in names.iter().enumerate() {
            if let Some(&first) = index.get(name) {
                let first_line = pos.get(first).map_or(0, |p: &Pos| p.0);
                let message =
                    format!("a second {kind} named '{name}' (the first is at line {first_line})");
                return Err(self
                    .error(pos[i], format!("{kind} '{name}'"), message)
                    .with_hint(format!("rename one of them: {kind} names must be unique")));
            }
            index.insert(name, i);
        }
        Ok(index)
    }

    /// The link `name` that the joint `label` names as its `role` ("parent"/"child") at `pos`.
    fn find_link(
        &self,
        index: &HashMap<&str, usize>,
        label: &str,
        (role, name): (&str, &str),
        pos: Pos,
    ) -> Result<usize, ModelError> {
        index.get(name).copied().ok_or_else(|| {
            self.error(
                pos,
                label.to_owned(),
                format!("{role} link '{name}' does not exist"),
            )
            .with_hint(format!(
                "declare <link name=\"{name}\"/>, or name an existing link"
            ))
        })
    }

    /// Records `joint` from `parent` to `child`; a second parent for a link is an error.
    fn connect(
        &mut self,
        joint: &urdf_rs::Joint,
        pos: Pos,
        parent: usize,
        child: usize,
    ) -> Result<(), ModelError> {
        let label = format!("joint '{}'", joint.name);
        if parent == child {
            let message = format!("joint connects link '{}' to itself", joint.child.link);
            return Err(self
                .error(pos, label, message)
                .with_hint("give the joint different parent and child links"));
        }
        if let Some(other) = self.parent_joint[child] {
            let message = format!(
                "link '{}' has two parent joints: '{}' (line {}) and this one",
                joint.child.link, self.joint_names[other], self.joint_pos[other].0
            );
            return Err(self.error(pos, label, message).with_hint(TREE_HINT));
        }
        self.parent_joint[child] = Some(self.joint_parent.len());
        self.joint_parent.push(parent);
        self.children[parent].push(child);
        Ok(())
    }

    /// The unique link that is no joint's child.
    fn root(&self) -> Result<usize, ModelError> {
        let roots: Vec<usize> = (0..self.link_names.len())
            .filter(|&l| self.parent_joint[l].is_none())
            .collect();
        match roots[..] {
            [root] => Ok(root),
            [] if self.link_names.is_empty() => {
                Err(ModelError::new(self.path, "the robot has no links")
                    .with_hint("add <link name=\"...\"> elements and the joints between them"))
            }
            // Each link has one parent joint here, so following parents from any link loops.
            [] => Err(self.cycle_error(0)),
            [_, second, ..] => {
                let list: Vec<String> = roots
                    .iter()
                    .map(|&l| format!("'{}' (line {})", self.link_names[l], self.link_pos[l].0))
                    .collect();
                let message = format!("several root links (no joint's child): {}", list.join(", "));
                Err(self
                    .error(self.link_pos[second], format!("link '{}'", self.link_names[second]), message)
                    .with_hint("connect each stray link to the tree with a joint (a fixed joint welds it), or remove it"))
            }
        }
    }

    /// Links in pre-order from `root`, children in joint file order. With one root and one parent
    /// per link, a link the root does not reach hangs on a cycle.
    fn depth_first(&self, root: usize) -> Result<Vec<usize>, ModelError> {
        let mut order = Vec::with_capacity(self.link_names.len());
        let mut reached = vec![false; self.link_names.len()];
        let mut stack = vec![root];
        while let Some(link) = stack.pop() {
            order.push(link);
            reached[link] = true;
            // Reversed so that the first child is visited first.
            stack.extend(self.children[link].iter().rev());
        }
        match reached.iter().position(|&r| !r) {
            Some(stray) => Err(self.cycle_error(stray)),
            None => Ok(order),
        }
    }

    /// The cycle above `start`, found by following parent joints until a link repeats.
    fn cycle_error(&self, start: usize) -> ModelError {
        let mut seen = vec![start];
        let mut joints = Vec::new();
        let mut link = start;
        while let Some(j) = self.parent_joint[link] {
            joints.push(j);
            link = self.joint_parent[j];
            if let Some(at) = seen.iter().position(|&l| l == link) {
                // Keep only the joints on the loop, not those leading into it.
                joints.drain(..at);
                break;
            }
            seen.push(link);
        }
        joints.reverse();
        let names: Vec<String> = joints
            .iter()
            .map(|&j| format!("'{}'", self.joint_names[j]))
            .collect();
        let message = format!("joints {} form a cycle", names.join(" → "));
        let hint = format!("{TREE_HINT}; remove one of these joints");
        match joints.first() {
            Some(&j) => self
                .error(
                    self.joint_pos[j],
                    format!("joint '{}'", self.joint_names[j]),
                    message,
                )
                .with_hint(hint),
            None => ModelError::new(self.path, message).with_hint(hint),
        }
    }
}
