//! [`RobotModel`] + end-effector ⇒ [`Chain`]: the serial chain from the root to the end-effector,
//! with its space-frame screw axes and home poses at q = 0.
//!
//! At q = 0 (MuJoCo's qpos = 0, which is the modelled pose turned by −ref), joint i's screw axis
//! is ξᵢ = [−ωᵢ × pᵢ; ωᵢ] (revolute, ωᵢ the world axis, pᵢ a point on it) or [aᵢ; 0]
//! (prismatic), and every link frame is `world_T_link(q) = Π_{i ≤ last joint} exp(ξᵢ qᵢ) · M_link`.

use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3, Vector6};

use super::se3;
use crate::model::{Body, Joint, JointKind, ModelError, RobotModel};

/// A movable joint of the chain.
#[derive(Clone, Debug)]
pub struct ChainJoint {
    pub name: String,
    /// Revolute or prismatic (other kinds are rejected when the chain is built).
    pub kind: JointKind,
    /// Unit axis in the joint's body frame (MJCF) or joint frame (URDF).
    pub axis: Unit<Vector3<f64>>,
    /// `[lower, upper]` in radians / metres; `None` when unlimited.
    pub limits: Option<[f64; 2]>,
    pub effort: Option<f64>,
    pub velocity: Option<f64>,
    /// Index of the body this joint moves, in [`RobotModel::bodies`].
    pub body: usize,
    /// A point on the joint axis at q = 0, in world coordinates (the joint "anchor").
    pub anchor_home: Vector3<f64>,
}

/// A body of the chain, root to end-effector.
#[derive(Clone, Debug)]
pub struct ChainLink {
    pub name: String,
    /// Index in [`RobotModel::bodies`].
    pub body: usize,
    /// Number of chain joints (counted from the root) that move this link.
    pub n_joints: usize,
    /// World pose of the link frame at q = 0. (Its mass properties, with the bodies welded to
    /// it, are [`crate::dynamics::Model`]'s.)
    pub home: Isometry3<f64>,
}

/// A serial kinematic chain in Product-of-Exponentials form. Immutable once built.
#[derive(Clone, Debug)]
pub struct Chain {
    ee_name: String,
    joints: Vec<ChainJoint>,
    links: Vec<ChainLink>,
    screw_axes: Vec<Vector6<f64>>,
    /// End-effector pose in the frame of the last chain link (identity unless it is a site).
    link_from_ee: Isometry3<f64>,
    home: Isometry3<f64>,
}

impl Chain {
    /// Builds the chain from the model's root to the end-effector named `ee` (a body, link or
    /// site). Without `ee`, the end-effector is the model's unique leaf body.
    pub fn from_model(model: &RobotModel, ee: Option<&str>) -> Result<Chain, ModelError> {
        let (ee_body, link_from_ee, ee_name) = find_end_effector(model, ee)?;
        let path = path_from_root(model, ee_body);
        let mut joints = Vec::new();
        let mut links = Vec::new();
        let mut screw_axes = Vec::new();
        let mut world_from_parent = Isometry3::identity();
        for &b in &path {
            let body = &model.bodies[b];
            // Pose of the body frame before its own joints move it.
            let mut world_from_body = world_from_parent * body.parent_from_body;
            for joint in &body.joints {
                check_chain_joint(model, body, joint)?;
                let axis = world_from_body.rotation * joint.axis.into_inner();
                let anchor = (world_from_body * Point3::from(joint.anchor)).coords;
                let xi = match joint.kind {
                    JointKind::Prismatic => se3::join(&axis, &Vector3::zeros()),
                    _ => se3::join(&(-axis.cross(&anchor)), &axis),
                };
                screw_axes.push(xi);
                joints.push(ChainJoint {
                    name: joint.name.clone(),
                    kind: joint.kind,
                    axis: joint.axis,
                    limits: joint.limits,
                    effort: joint.effort,
                    velocity: joint.velocity,
                    body: b,
                    anchor_home: anchor,
                });
                // q = 0 is the modelled pose moved by −ref.
                world_from_body *= joint_motion(joint, -joint.reference);
            }
            links.push(ChainLink {
                name: body.name.clone(),
                body: b,
                n_joints: joints.len(),
                home: world_from_body,
            });
            world_from_parent = world_from_body;
        }
        let home = world_from_parent * link_from_ee;
        Ok(Chain {
            ee_name,
            joints,
            links,
            screw_axes,
            link_from_ee,
            home,
        })
    }

    /// Name of the end-effector body, link or site.
    pub fn ee_name(&self) -> &str {
        &self.ee_name
    }

    /// Number of movable joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Movable joints, root to end-effector.
    pub fn joints(&self) -> &[ChainJoint] {
        &self.joints
    }

    /// Bodies of the chain, root to end-effector (including welded ones).
    pub fn links(&self) -> &[ChainLink] {
        &self.links
    }

    /// Space-frame screw axes ξᵢ = [v; ω] at q = 0, one per joint.
    pub fn screw_axes(&self) -> &[Vector6<f64>] {
        &self.screw_axes
    }

    /// End-effector pose at q = 0 (T_home, "M").
    pub fn home(&self) -> &Isometry3<f64> {
        &self.home
    }

    /// End-effector pose in the frame of the last chain link.
    pub fn link_from_ee(&self) -> &Isometry3<f64> {
        &self.link_from_ee
    }
}

/// The rigid motion of `joint` at displacement `theta` from its modelled pose, in the body frame.
pub(crate) fn joint_motion(joint: &Joint, theta: f64) -> Isometry3<f64> {
    match joint.kind {
        JointKind::Prismatic => Isometry3::from_parts(
            Translation3::from(joint.axis.into_inner() * theta),
            UnitQuaternion::identity(),
        ),
        _ => {
            let rotation = UnitQuaternion::from_axis_angle(&joint.axis, theta);
            // Rotate about the axis through the anchor: the anchor stays where it is.
            let shift = joint.anchor - rotation * joint.anchor;
            Isometry3::from_parts(Translation3::from(shift), rotation)
        }
    }
}

/// Indices of the bodies from the root (exclusive) down to `body` (inclusive).
pub(crate) fn path_from_root(model: &RobotModel, body: usize) -> Vec<usize> {
    let mut path = vec![body];
    let mut b = body;
    while let Some(p) = model.bodies[b].parent {
        path.push(p);
        b = p;
    }
    path.pop(); // the root itself never moves
    path.reverse();
    path
}

fn check_chain_joint(model: &RobotModel, body: &Body, joint: &Joint) -> Result<(), ModelError> {
    let problem = match (joint.kind, &joint.mimic) {
        (JointKind::Ball, _) => Some(format!(
            "{} joint on the chain to the end-effector: only revolute/hinge and prismatic/slide joints are supported",
            joint_kind_word(model, joint.kind)
        )),
        (JointKind::Free, _) => Some(format!(
            "{} joint on the chain to the end-effector: trajopt plans fixed-base arms",
            joint_kind_word(model, joint.kind)
        )),
        (_, Some(master)) => Some(format!(
            "mimic joint (follows '{master}') on the chain: mimic joints are not supported"
        )),
        _ => None,
    };
    match problem {
        None => Ok(()),
        Some(message) => {
            let mut err = ModelError::new(&model.source, message)
                .in_element(format!("joint '{}' of body '{}'", joint.name, body.name))
                .with_hint("replace it by a hinge/slide (or fixed) joint, or choose an end-effector whose chain avoids it with --ee");
            if let Some(line) = joint.line {
                err = err.at(line, 1);
            }
            Err(err)
        }
    }
}

fn joint_kind_word(model: &RobotModel, kind: JointKind) -> &'static str {
    match (model.format, kind) {
        (crate::model::ModelFormat::Urdf, JointKind::Ball) => "planar/spherical",
        (crate::model::ModelFormat::Urdf, JointKind::Free) => "floating",
        (_, JointKind::Ball) => "ball",
        (_, JointKind::Free) => "free",
        _ => "this",
    }
}

/// Finds the end-effector: (body index, body-from-EE pose, EE name).
fn find_end_effector(
    model: &RobotModel,
    ee: Option<&str>,
) -> Result<(usize, Isometry3<f64>, String), ModelError> {
    match ee {
        Some(name) => {
            if let Some(b) = model.body_index(name) {
                return Ok((b, Isometry3::identity(), name.to_string()));
            }
            for (b, body) in model.bodies.iter().enumerate() {
                if let Some(site) = body.sites.iter().find(|s| s.name == name) {
                    return Ok((b, site.frame, name.to_string()));
                }
            }
            let word = match model.format {
                crate::model::ModelFormat::Mjcf => "body or site",
                crate::model::ModelFormat::Urdf => "link",
            };
            Err(ModelError::new(
                &model.source,
                format!("no {word} named '{name}' to use as end-effector"),
            )
            .with_hint(format!("use one of the leaves: {}", leaf_names(model))))
        }
        None => {
            let leaves: Vec<usize> = model.leaves().into_iter().filter(|&b| b != 0).collect();
            match leaves.as_slice() {
                [b] => Ok((*b, Isometry3::identity(), model.bodies[*b].name.clone())),
                [] => Err(ModelError::new(
                    &model.source,
                    "the model has no bodies besides the root",
                )
                .with_hint("add bodies and joints to the model")),
                _ => Err(ModelError::new(
                    &model.source,
                    format!(
                        "the model has {} leaf bodies, so the end-effector is ambiguous",
                        leaves.len()
                    ),
                )
                .with_hint(format!(
                    "name the end-effector with --ee (a body, link or site), e.g. one of: {}",
                    leaf_names(model)
                ))),
            }
        }
    }
}

fn leaf_names(model: &RobotModel) -> String {
    model
        .leaves()
        .into_iter()
        .filter(|&b| b != 0)
        .map(|b| model.bodies[b].name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}
