//! Hand-built models for unit tests that must not depend on the file loaders.

use nalgebra::Vector3;

use crate::model::testing::{ModelBuilder, joint, pose};
use crate::model::{JointKind, RobotModel};

/// A 6-joint arm with skewed axes, offset anchors, a nonzero `ref`, a prismatic joint, two joints
/// in one body and a welded tip; and a generic configuration for it.
pub fn skewed_arm() -> (RobotModel, Vec<f64>) {
    use JointKind::{Prismatic, Revolute};
    let v = Vector3::new;
    let model = ModelBuilder::new("skewed")
        .body(
            "l1",
            "world",
            pose(0.0, 0.0, 0.3, 0.0, 0.0, 0.2),
            vec![joint("j1", Revolute, Vector3::z(), Vector3::zeros(), 0.0)],
        )
        .body(
            "l2",
            "l1",
            pose(0.05, 0.0, 0.2, -1.2, 0.1, 0.0),
            vec![
                joint("j2", Revolute, v(0.0, 1.0, 0.2), v(0.0, 0.02, 0.0), 0.3),
                joint("j3", Revolute, v(1.0, 0.0, 0.0), v(0.1, 0.0, 0.0), 0.0),
            ],
        )
        .body(
            "l3",
            "l2",
            pose(0.0, -0.3, 0.0, 0.9, 0.0, 0.4),
            vec![joint(
                "j4",
                Prismatic,
                v(0.0, 0.3, 1.0),
                Vector3::zeros(),
                0.05,
            )],
        )
        .body(
            "l4",
            "l3",
            pose(0.1, 0.0, 0.25, 0.0, 1.1, 0.0),
            vec![joint(
                "j5",
                Revolute,
                v(0.2, 0.1, 1.0),
                v(0.0, 0.0, 0.03),
                -0.4,
            )],
        )
        .body(
            "l5",
            "l4",
            pose(0.0, 0.08, 0.1, 0.3, 0.0, -0.6),
            vec![joint("j6", Revolute, Vector3::x(), Vector3::zeros(), 0.0)],
        )
        .body("tip", "l5", pose(0.0, 0.0, 0.12, 0.0, 0.0, 0.0), vec![])
        .build();
    (model, vec![0.4, -0.7, 1.1, 0.12, 2.0, -0.3])
}
