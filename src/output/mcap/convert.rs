//! nalgebra → Foxglove message types: vectors, quaternions, poses, colours, primitives and the
//! entities and transforms of the scenes, all in frame [`WORLD_FRAME`] unless said otherwise.

use foxglove::messages::{
    Color, CylinderPrimitive, FrameTransform, Pose, Quaternion, SceneEntity, SpherePrimitive,
    Timestamp, Vector3,
};
use nalgebra::{Isometry3, UnitQuaternion};

use super::WORLD_FRAME;

pub(super) fn timestamp(ns: u64) -> Timestamp {
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

pub(super) fn vector(v: &nalgebra::Vector3<f64>) -> Vector3 {
    Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

pub(super) fn quaternion(q: &UnitQuaternion<f64>) -> Quaternion {
    Quaternion {
        x: q.i,
        y: q.j,
        z: q.k,
        w: q.w,
    }
}

pub(super) fn pose(p: &nalgebra::Vector3<f64>, q: &UnitQuaternion<f64>) -> Pose {
    Pose {
        position: Some(vector(p)),
        orientation: Some(quaternion(q)),
    }
}

pub(super) fn at(p: &nalgebra::Vector3<f64>) -> Pose {
    pose(p, &UnitQuaternion::identity())
}

pub(super) fn color(r: f64, g: f64, b: f64, a: f64) -> Color {
    Color { r, g, b, a }
}

pub(super) fn sphere(center: &nalgebra::Vector3<f64>, diameter: f64, c: Color) -> SpherePrimitive {
    SpherePrimitive {
        pose: Some(at(center)),
        size: Some(Vector3 {
            x: diameter,
            y: diameter,
            z: diameter,
        }),
        color: Some(c),
    }
}

/// The rotation taking local z onto `d` (identity for a zero `d`).
pub(super) fn z_onto(d: &nalgebra::Vector3<f64>) -> UnitQuaternion<f64> {
    if d.norm() == 0.0 {
        return UnitQuaternion::identity();
    }
    UnitQuaternion::rotation_between(&nalgebra::Vector3::z(), d).unwrap_or_else(|| {
        // Antiparallel: half a turn about x.
        UnitQuaternion::from_axis_angle(&nalgebra::Vector3::x_axis(), std::f64::consts::PI)
    })
}

/// `child`'s pose in `parent`'s frame at log time `ns`.
pub(super) fn transform(
    ns: u64,
    parent: &str,
    child: &str,
    pose: &Isometry3<f64>,
) -> FrameTransform {
    FrameTransform {
        timestamp: Some(timestamp(ns)),
        parent_frame_id: parent.into(),
        child_frame_id: child.into(),
        translation: Some(vector(&pose.translation.vector)),
        rotation: Some(quaternion(&pose.rotation)),
    }
}

pub(super) fn entity(ns: u64, id: String) -> SceneEntity {
    SceneEntity {
        timestamp: Some(timestamp(ns)),
        frame_id: WORLD_FRAME.into(),
        id,
        lifetime: None,
        frame_locked: false,
        ..Default::default()
    }
}

/// A capsule from `p0` to `p1`: a cylinder along the segment and a sphere at each end.
pub(super) fn capsule(
    p0: &nalgebra::Vector3<f64>,
    p1: &nalgebra::Vector3<f64>,
    radius: f64,
    c: Color,
) -> (CylinderPrimitive, [SpherePrimitive; 2]) {
    let d = p1 - p0;
    let diameter = 2.0 * radius;
    let cylinder = CylinderPrimitive {
        pose: Some(pose(&((p0 + p1) / 2.0), &z_onto(&d))),
        size: Some(Vector3 {
            x: diameter,
            y: diameter,
            z: d.norm(),
        }),
        bottom_scale: 1.0,
        top_scale: 1.0,
        color: Some(c),
    };
    (cylinder, [sphere(p0, diameter, c), sphere(p1, diameter, c)])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capsule_cylinders_span_their_keypoints() {
        let d = nalgebra::Vector3::new(0.0, 0.0, -2.0);
        let r = z_onto(&d);
        assert!((r * nalgebra::Vector3::z() - d / 2.0).norm() < 1e-12);
        let d = nalgebra::Vector3::new(1.0, 2.0, 3.0);
        assert!((z_onto(&d) * nalgebra::Vector3::z() - d.normalize()).norm() < 1e-12);
    }
}
