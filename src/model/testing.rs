//! A builder for hand-built models, for unit tests that must not depend on the file loaders:
//! `ModelBuilder::new("planar").body("upper", "world", translation(0.0, 0.0, 0.3), vec![j1])…
//! .build()`, with [`joint`], [`pose`] and [`translation`] for the parts.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use super::{Body, Joint, JointKind, ModelFormat, RobotModel};

/// A [`RobotModel`] under construction: the root body `world`, then bodies in the order added.
pub struct ModelBuilder {
    model: RobotModel,
}

impl ModelBuilder {
    /// A model `name` (read, it would say, from `<name>.xml`) with only its root body `world`.
    pub fn new(name: &str) -> Self {
        ModelBuilder {
            model: RobotModel {
                name: name.into(),
                format: ModelFormat::Mjcf,
                source: format!("{name}.xml").into(),
                bodies: vec![bare_body("world", None, Isometry3::identity(), vec![])],
                keyframes: vec![],
            },
        }
    }

    /// Adds the body `name` below the body `parent` (added before), placed by `pose` in the
    /// parent's frame and moved by `joints`; no geoms, sites or inertia.
    pub fn body(
        mut self,
        name: &str,
        parent: &str,
        pose: Isometry3<f64>,
        joints: Vec<Joint>,
    ) -> Self {
        let parent = self
            .model
            .body_index(parent)
            .unwrap_or_else(|| panic!("no body '{parent}' before '{name}'"));
        self.model
            .bodies
            .push(bare_body(name, Some(parent), pose, joints));
        self
    }

    pub fn build(self) -> RobotModel {
        self.model
    }
}

fn bare_body(name: &str, parent: Option<usize>, pose: Isometry3<f64>, joints: Vec<Joint>) -> Body {
    Body {
        name: name.into(),
        parent,
        parent_from_body: pose,
        joints,
        inertial: None,
        geoms: vec![],
        sites: vec![],
        line: None,
    }
}

/// A joint of `kind` about `axis` (normalised) through `anchor` (body frame), at `reference` in
/// the modelled pose; no limits, effort, damping or armature.
pub fn joint(
    name: &str,
    kind: JointKind,
    axis: Vector3<f64>,
    anchor: Vector3<f64>,
    reference: f64,
) -> Joint {
    Joint {
        name: name.into(),
        kind,
        axis: Unit::new_normalize(axis),
        anchor,
        reference,
        limits: None,
        effort: None,
        velocity: None,
        damping: 0.0,
        armature: 0.0,
        mimic: None,
        line: None,
    }
}

/// A pose from a translation and roll, pitch, yaw (nalgebra's `from_euler_angles`).
pub fn pose(x: f64, y: f64, z: f64, roll: f64, pitch: f64, yaw: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

/// A pure translation.
pub fn translation(x: f64, y: f64, z: f64) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::identity())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bodies_hang_below_their_parents_in_order() {
        let z = Vector3::z();
        let model = ModelBuilder::new("m")
            .body("a", "world", translation(0.0, 0.0, 1.0), vec![])
            .body(
                "b",
                "a",
                pose(0.0, 0.0, 0.0, 0.0, 0.0, 0.5),
                vec![joint("j", JointKind::Prismatic, z * 2.0, z, 0.1)],
            )
            .build();
        let names: Vec<&str> = model.bodies.iter().map(|b| b.name.as_str()).collect();
        assert_eq!(names, ["world", "a", "b"]);
        assert_eq!(model.bodies[2].parent, Some(1));
        assert_eq!(model.bodies[2].joints[0].axis.into_inner(), z);
        assert_eq!(model.source, std::path::Path::new("m.xml"));
    }
}
