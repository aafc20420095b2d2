//! URDF ⇒ [`RobotModel`], on urdf-rs, with the checks and tree validation urdf-rs leaves out.
//!
//! Three passes: `xml` (roxmltree) checks the document and records element positions, urdf-rs
//! reads it, `tree` validates the link tree and orders it. The conventions are URDF's
//! (<http://wiki.ros.org/urdf/XML>): a link's frame is its parent joint's frame, placed by the
//! joint `<origin>` with R = Rz(yaw)·Ry(pitch)·Rx(roll) (or URDF 1.1 `quat_xyzw`, which urdf-rs
//! turns into rpy), so joint axes are in the child link's frame and every joint at zero gives the
//! modelled pose.

mod tree;
mod xml;

use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};
use urdf_rs::JointType;

use self::xml::RawJoint;
use super::{
    Body, Geom, GeomMass, GeomShape, Inertial, Joint, JointKind, ModelError, ModelFormat,
    RobotModel, mesh,
};

/// Parses the URDF document `text`, read from `path`.
pub fn parse(path: &Path, text: &str) -> Result<RobotModel, ModelError> {
    let raw = xml::scan(path, text)?;
    let robot = urdf_rs::read_from_string(&raw.kinematic_text).map_err(|e| {
        ModelError::new(path, format!("urdf-rs cannot read the robot: {e}")).with_hint(
            "check the file against the URDF specification, http://wiki.ros.org/urdf/XML",
        )
    })?;
    // Positions are matched to urdf-rs's lists by index; both list top-level elements in order.
    if robot.links.len() != raw.links.len() || robot.joints.len() != raw.joints.len() {
        return Err(ModelError::new(
            path,
            "urdf-rs and roxmltree disagree on the links and joints",
        )
        .with_hint("write <link> and <joint> directly under <robot>, without XML namespaces"));
    }
    let tree = tree::build(path, &robot, &raw)?;
    let mut joints = robot
        .joints
        .iter()
        .zip(&raw.joints)
        .map(|(joint, raw_joint)| convert_joint(path, joint, raw_joint))
        .collect::<Result<Vec<_>, _>>()?;

    let mut body_of_link = vec![0; robot.links.len()];
    for (body, &link) in tree.order.iter().enumerate() {
        body_of_link[link] = body;
    }
    let bodies = tree
        .order
        .iter()
        .map(|&l| {
            let link = &robot.links[l];
            let raw_link = &raw.links[l];
            let (parent, parent_from_body, joint) = match tree.parent_joint[l] {
                None => (None, Isometry3::identity(), None),
                Some(j) => (
                    Some(body_of_link[tree.joint_parent[j]]),
                    isometry(&robot.joints[j].origin),
                    joints[j].take(),
                ),
            };
            Body {
                name: link.name.clone(),
                parent,
                parent_from_body,
                joints: joint.into_iter().collect(),
                inertial: raw_link.has_inertial.then(|| inertial(&link.inertial)),
                geoms: geoms(path, link, raw_link),
                sites: Vec::new(),
                line: Some(raw_link.pos.0),
            }
        })
        .collect();
    Ok(RobotModel {
        name: robot.name,
        format: ModelFormat::Urdf,
        source: path.to_path_buf(),
        bodies,
        keyframes: Vec::new(),
    })
}

/// A joint origin, inertial or geometry `<origin>` as a pose.
fn isometry(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = pose.xyz.0;
    let [roll, pitch, yaw] = pose.rpy.0;
    // nalgebra applies roll, then pitch, then yaw about fixed axes: Rz(yaw)·Ry(pitch)·Rx(roll).
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

fn type_name(joint_type: &JointType) -> &'static str {
    match joint_type {
        JointType::Revolute => "revolute",
        JointType::Continuous => "continuous",
        JointType::Prismatic => "prismatic",
        JointType::Fixed => "fixed",
        JointType::Floating => "floating",
        JointType::Planar => "planar",
        JointType::Spherical => "spherical",
    }
}

/// The moving joint of a URDF `<joint>`; `None` for a fixed one, which welds its child.
fn convert_joint(
    path: &Path,
    joint: &urdf_rs::Joint,
    raw: &RawJoint,
) -> Result<Option<Joint>, ModelError> {
    let kind = match joint.joint_type {
        JointType::Fixed => return Ok(None),
        JointType::Revolute | JointType::Continuous => JointKind::Revolute,
        JointType::Prismatic => JointKind::Prismatic,
        JointType::Floating => JointKind::Free,
        JointType::Planar | JointType::Spherical => JointKind::Ball,
    };
    let error = |message: String| {
        ModelError::new(path, message)
            .at(raw.pos.0, raw.pos.1)
            .in_element(format!("joint '{}'", joint.name))
    };
    let axis = Unit::try_new(Vector3::from(joint.axis.xyz.0), f64::EPSILON).ok_or_else(|| {
        error("the joint axis has zero length".to_owned())
            .with_hint("give <axis xyz=\"...\"> a non-zero direction, e.g. \"0 0 1\"")
    })?;
    Ok(Some(Joint {
        name: joint.name.clone(),
        kind,
        axis,
        anchor: Vector3::zeros(),
        reference: 0.0,
        limits: limits(joint, raw, error)?,
        effort: positive(joint.limit.effort),
        velocity: positive(joint.limit.velocity),
        damping: joint.dynamics.as_ref().map_or(0.0, |d| d.damping),
        armature: 0.0,
        mimic: joint.mimic.as_ref().map(|m| m.joint.clone()),
        line: Some(raw.pos.0),
    }))
}

/// Position limits: required for revolute and prismatic joints (urdf-rs would read a missing
/// `<limit>` as [0, 0], a locked joint), none for the others whatever `<limit>` says.
fn limits(
    joint: &urdf_rs::Joint,
    raw: &RawJoint,
    error: impl Fn(String) -> ModelError,
) -> Result<Option<[f64; 2]>, ModelError> {
    if !matches!(joint.joint_type, JointType::Revolute | JointType::Prismatic) {
        return Ok(None);
    }
    let kind = type_name(&joint.joint_type);
    if !raw.has_limit {
        let hint = match joint.joint_type {
            JointType::Revolute => {
                "add <limit lower=\"...\" upper=\"...\" effort=\"...\" velocity=\"...\"/>, or make \
                 the joint type=\"continuous\" if it turns without limit"
            }
            _ => "add <limit lower=\"...\" upper=\"...\" effort=\"...\" velocity=\"...\"/>",
        };
        return Err(error(format!("a {kind} joint without <limit>")).with_hint(hint));
    }
    let [lower, upper] = [joint.limit.lower, joint.limit.upper];
    match (lower.is_finite(), upper.is_finite()) {
        (true, true) if lower <= upper => Ok(Some([lower, upper])),
        (true, true) => Err(error(format!(
            "the lower limit ({lower}) is above the upper limit ({upper})"
        ))
        .with_hint("swap lower and upper")),
        // URDF 1.2 reads omitted lower and upper as infinite: no limit.
        (false, false) => Ok(None),
        _ => Err(error(format!("a one-sided limit [{lower}, {upper}]"))
            .with_hint("give both lower and upper, or neither (URDF 1.2) for no limit")),
    }
}

/// `Some(value)` for a usable effort or velocity bound; zero and infinity mean none.
fn positive(value: f64) -> Option<f64> {
    (value.is_finite() && value > 0.0).then_some(value)
}

fn inertial(inertial: &urdf_rs::Inertial) -> Inertial {
    let i = &inertial.inertia;
    Inertial {
        mass: inertial.mass.value,
        frame: isometry(&inertial.origin),
        inertia: Matrix3::new(
            i.ixx, i.ixy, i.ixz, //
            i.ixy, i.iyy, i.iyz, //
            i.ixz, i.iyz, i.izz,
        ),
    }
}

/// The visuals, then the collisions of `link`, each in file order; mesh files resolved against
/// the folder of the URDF at `path`.
fn geoms(path: &Path, link: &urdf_rs::Link, raw: &xml::RawLink) -> Vec<Geom> {
    let dir = path.parent().unwrap_or(Path::new(""));
    let shape = |geometry: &urdf_rs::Geometry| shape(dir, geometry);
    let line = |positions: &[xml::Pos], i: usize| positions.get(i).map(|p| p.0);
    let visuals = link.visual.iter().enumerate().map(|(i, v)| Geom {
        name: v.name.clone(),
        shape: shape(&v.geometry),
        frame: isometry(&v.origin),
        collision: false,
        mass: GeomMass::default(),
        line: line(&raw.visuals, i),
    });
    let collisions = link.collision.iter().enumerate().map(|(i, c)| Geom {
        name: c.name.clone(),
        shape: shape(&c.geometry),
        frame: isometry(&c.origin),
        collision: true,
        mass: GeomMass::default(),
        line: line(&raw.collisions, i),
    });
    visuals.chain(collisions).collect()
}

/// URDF gives full sizes (box size, cylinder and capsule length); [`GeomShape`] halves. Mesh
/// files are resolved against `dir` ([`mesh::resolve_path`]).
fn shape(dir: &Path, geometry: &urdf_rs::Geometry) -> GeomShape {
    use urdf_rs::Geometry as G;
    match geometry {
        G::Box { size } => GeomShape::Box {
            half_extents: Vector3::from(size.0) / 2.0,
        },
        G::Cylinder { radius, length } => GeomShape::Cylinder {
            radius: *radius,
            half_length: length / 2.0,
        },
        G::Capsule { radius, length } => GeomShape::Capsule {
            radius: *radius,
            half_length: length / 2.0,
        },
        G::Sphere { radius } => GeomShape::Sphere { radius: *radius },
        G::Mesh { filename, scale } => GeomShape::Mesh {
            file: Some(mesh::resolve_path(dir, filename)),
            scale: scale.map_or(Vector3::repeat(1.0), |s| Vector3::from(s.0)),
        },
    }
}

#[cfg(test)]
mod tests;
