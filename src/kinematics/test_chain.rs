//! Hand-built models for unit tests that must not depend on the file loaders.

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::model::{Body, Joint, JointKind, ModelFormat, RobotModel};

fn body(name: &str, parent: usize, pose: Isometry3<f64>, joints: Vec<Joint>) -> Body {
    Body {
        name: name.into(),
        parent: Some(parent),
        parent_from_body: pose,
        joints,
        inertial: None,
        geoms: vec![],
        sites: vec![],
        line: None,
    }
}

fn joint(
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

fn pose(x: f64, y: f64, z: f64, roll: f64, pitch: f64, yaw: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

/// A 6-joint arm with skewed axes, offset anchors, a nonzero `ref`, a prismatic joint, two joints
/// in one body and a welded tip; and a generic configuration for it.
pub fn skewed_arm() -> (RobotModel, Vec<f64>) {
    let world = Body {
        name: "world".into(),
        parent: None,
        parent_from_body: Isometry3::identity(),
        joints: vec![],
        inertial: None,
        geoms: vec![],
        sites: vec![],
        line: None,
    };
    let bodies = vec![
        world,
        body(
            "l1",
            0,
            pose(0.0, 0.0, 0.3, 0.0, 0.0, 0.2),
            vec![joint(
                "j1",
                JointKind::Revolute,
                Vector3::z(),
                Vector3::zeros(),
                0.0,
            )],
        ),
        body(
            "l2",
            1,
            pose(0.05, 0.0, 0.2, -1.2, 0.1, 0.0),
            vec![
                joint(
                    "j2",
                    JointKind::Revolute,
                    Vector3::new(0.0, 1.0, 0.2),
                    Vector3::new(0.0, 0.02, 0.0),
                    0.3,
                ),
                joint(
                    "j3",
                    JointKind::Revolute,
                    Vector3::new(1.0, 0.0, 0.0),
                    Vector3::new(0.1, 0.0, 0.0),
                    0.0,
                ),
            ],
        ),
        body(
            "l3",
            2,
            pose(0.0, -0.3, 0.0, 0.9, 0.0, 0.4),
            vec![joint(
                "j4",
                JointKind::Prismatic,
                Vector3::new(0.0, 0.3, 1.0),
                Vector3::zeros(),
                0.05,
            )],
        ),
        body(
            "l4",
            3,
            pose(0.1, 0.0, 0.25, 0.0, 1.1, 0.0),
            vec![joint(
                "j5",
                JointKind::Revolute,
                Vector3::new(0.2, 0.1, 1.0),
                Vector3::new(0.0, 0.0, 0.03),
                -0.4,
            )],
        ),
        body(
            "l5",
            4,
            pose(0.0, 0.08, 0.1, 0.3, 0.0, -0.6),
            vec![joint(
                "j6",
                JointKind::Revolute,
                Vector3::x(),
                Vector3::zeros(),
                0.0,
            )],
        ),
        body("tip", 5, pose(0.0, 0.0, 0.12, 0.0, 0.0, 0.0), vec![]),
    ];
    let model = RobotModel {
        name: "skewed".into(),
        format: ModelFormat::Mjcf,
        source: "skewed.xml".into(),
        bodies,
        keyframes: vec![],
    };
    (model, vec![0.4, -0.7, 1.1, 0.12, 2.0, -0.3])
}
