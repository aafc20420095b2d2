//! Obstacle shapes as the page draws them: unit solids (a sphere of radius 1, a cylinder of
//! radius 1 along z from −½ to ½, a cube of side 1, all centred on the origin) placed by a
//! pose and a per-axis scale. The page knows only these three solids, so a new obstacle shape
//! is one arm of [`draw`] and one small function here that builds it from them (as the MCAP
//! writer builds its scene from Foxglove's primitives).

use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use serde_json::{Value, json};

use crate::geometry::Shape;

/// The unit solids of the page.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Solid {
    Sphere,
    Cylinder,
    Cube,
}

impl Solid {
    fn name(self) -> &'static str {
        match self {
            Solid::Sphere => "sphere",
            Solid::Cylinder => "cylinder",
            Solid::Cube => "cube",
        }
    }
}

/// A unit solid at `world = position + rotation · (scale ∘ local)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Primitive {
    pub solid: Solid,
    pub position: Vector3<f64>,
    pub rotation: UnitQuaternion<f64>,
    pub scale: Vector3<f64>,
}

impl Primitive {
    /// `{"solid", "position", "rotation": [x, y, z, w], "scale"}`.
    pub fn to_json(&self) -> Value {
        let (p, q, s) = (&self.position, &self.rotation, &self.scale);
        json!({
            "solid": self.solid.name(),
            "position": [p.x, p.y, p.z],
            "rotation": [q.i, q.j, q.k, q.w],
            "scale": [s.x, s.y, s.z],
        })
    }
}

/// The part of space the page shows, which an unbounded shape is cut to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extent {
    pub center: Vector3<f64>,
    pub radius: f64,
}

/// Thickness of the slab that shows a half-space, as a fraction of the scene radius.
const SLAB: f64 = 0.01;

/// The shape's kind (its `shape` key in the problem file) and the solids that draw it.
pub fn draw(shape: &Shape, extent: &Extent) -> (&'static str, Vec<Primitive>) {
    match shape {
        Shape::Sphere(s) => ("sphere", vec![ball(&s.center, s.radius)]),
        Shape::Capsule(c) => ("capsule", capsule(&c.a, &c.b, c.radius)),
        Shape::Box(b) => ("box", vec![cuboid(&b.center, &b.half_extents, &b.rotation)]),
        Shape::Cylinder(c) => ("cylinder", vec![cylinder(&c.a, &c.b, c.radius)]),
        Shape::HalfSpace(h) => ("half_space", vec![half_space(&h.point, &h.normal, extent)]),
    }
}

/// The rotation taking local z onto `d` (identity for a zero `d`, half a turn about x for −z).
pub fn z_onto(d: &Vector3<f64>) -> UnitQuaternion<f64> {
    if d.norm() == 0.0 {
        return UnitQuaternion::identity();
    }
    UnitQuaternion::rotation_between(&Vector3::z(), d).unwrap_or_else(|| {
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    })
}

fn ball(center: &Vector3<f64>, radius: f64) -> Primitive {
    Primitive {
        solid: Solid::Sphere,
        position: *center,
        rotation: UnitQuaternion::identity(),
        scale: Vector3::repeat(radius),
    }
}

/// The cylinder of `radius` along the segment [a, b], flat at both ends.
fn cylinder(a: &Vector3<f64>, b: &Vector3<f64>, radius: f64) -> Primitive {
    let d = b - a;
    Primitive {
        solid: Solid::Cylinder,
        position: (a + b) / 2.0,
        rotation: z_onto(&d),
        scale: Vector3::new(radius, radius, d.norm()),
    }
}

/// A cylinder along the segment [a, b] and a sphere at each end.
fn capsule(a: &Vector3<f64>, b: &Vector3<f64>, radius: f64) -> Vec<Primitive> {
    vec![cylinder(a, b, radius), ball(a, radius), ball(b, radius)]
}

fn cuboid(
    center: &Vector3<f64>,
    half_extents: &Vector3<f64>,
    rotation: &Rotation3<f64>,
) -> Primitive {
    Primitive {
        solid: Solid::Cube,
        position: *center,
        rotation: UnitQuaternion::from_rotation_matrix(rotation),
        scale: 2.0 * half_extents,
    }
}

/// A thin square slab on the solid side of the boundary plane, its free face on the plane,
/// centred below the scene's centre and as wide as the scene.
fn half_space(point: &Vector3<f64>, normal: &Vector3<f64>, extent: &Extent) -> Primitive {
    let n = normal.try_normalize(0.0).unwrap_or_else(Vector3::z);
    let foot = extent.center - n * n.dot(&(extent.center - point));
    let side = 2.0 * extent.radius;
    let thickness = SLAB * extent.radius;
    Primitive {
        solid: Solid::Cube,
        position: foot - n * (thickness / 2.0),
        rotation: z_onto(&n),
        scale: Vector3::new(side, side, thickness),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Where the point `local` of a primitive's unit solid lands.
    fn world(p: &Primitive, local: Vector3<f64>) -> Vector3<f64> {
        p.position + p.rotation * p.scale.component_mul(&local)
    }

    const EXTENT: Extent = Extent {
        center: Vector3::new(0.3, 0.1, 0.4),
        radius: 0.8,
    };

    #[test]
    fn a_capsule_is_a_cylinder_between_its_ends_and_two_end_spheres() {
        let (a, b) = (Vector3::new(0.1, 0.2, 0.3), Vector3::new(-0.4, 0.5, 0.9));
        let shape = Shape::Capsule(crate::geometry::Capsule { a, b, radius: 0.05 });
        let (kind, parts) = draw(&shape, &EXTENT);
        assert_eq!(kind, "capsule");
        let cylinder = &parts[0];
        assert_eq!(cylinder.solid, Solid::Cylinder);
        assert!((world(cylinder, Vector3::new(0.0, 0.0, -0.5)) - a).norm() < 1e-12);
        assert!((world(cylinder, Vector3::new(0.0, 0.0, 0.5)) - b).norm() < 1e-12);
        // The side of the cylinder is the radius away from the axis.
        let side = world(cylinder, Vector3::new(1.0, 0.0, 0.0));
        let axis_point = (a + b) / 2.0;
        assert!(((side - axis_point).norm() - 0.05).abs() < 1e-12);
        assert!(((side - axis_point).dot(&(b - a))).abs() < 1e-12);
        assert_eq!((parts[1].position, parts[2].position), (a, b));
        assert_eq!(parts[1].scale, Vector3::repeat(0.05));
    }

    #[test]
    fn a_box_keeps_its_rotation_and_corners() {
        let rotation = Rotation3::from_euler_angles(0.3, -0.2, 1.1);
        let (center, half) = (Vector3::new(0.5, 0.0, 0.2), Vector3::new(0.1, 0.2, 0.05));
        let (kind, parts) = draw(
            &Shape::Box(crate::geometry::Cuboid {
                center,
                half_extents: half,
                rotation,
            }),
            &EXTENT,
        );
        assert_eq!((kind, parts.len(), parts[0].solid), ("box", 1, Solid::Cube));
        let corner = world(&parts[0], Vector3::new(0.5, -0.5, 0.5));
        let expected = center + rotation * Vector3::new(0.1, -0.2, 0.05);
        assert!((corner - expected).norm() < 1e-12);
    }

    #[test]
    fn a_sphere_is_one_scaled_unit_sphere() {
        let c = Vector3::new(0.45, 0.0, 0.28);
        let (kind, parts) = draw(
            &Shape::Sphere(crate::geometry::Sphere {
                center: c,
                radius: 0.055,
            }),
            &EXTENT,
        );
        assert_eq!(kind, "sphere");
        assert_eq!(parts, vec![ball(&c, 0.055)]);
        assert!(
            (world(&parts[0], Vector3::x()) - c - Vector3::new(0.055, 0.0, 0.0)).norm() < 1e-15
        );
    }

    #[test]
    fn a_half_space_is_a_slab_below_its_plane_under_the_scene() {
        let normal = Vector3::new(0.0, 0.6, 0.8);
        let point = Vector3::new(0.0, 0.0, -0.1);
        let (kind, parts) = draw(
            &Shape::HalfSpace(crate::geometry::HalfSpace { point, normal }),
            &EXTENT,
        );
        assert_eq!(kind, "half_space");
        let slab = &parts[0];
        // The top face's centre is on the plane, below the scene centre along the normal.
        let top = world(slab, Vector3::new(0.0, 0.0, 0.5));
        assert!(normal.dot(&(top - point)).abs() < 1e-12);
        assert!((top - EXTENT.center).normalize().dot(&normal) + 1.0 < 1e-12);
        // The bottom face is inside the half-space; the square is wider than the scene.
        let bottom = world(slab, Vector3::new(0.0, 0.0, -0.5));
        assert!(normal.dot(&(bottom - point)) < 0.0);
        assert!(slab.scale.x >= 2.0 * EXTENT.radius && slab.scale.y == slab.scale.x);
    }

    #[test]
    fn z_onto_maps_z_onto_any_direction() {
        for d in [
            Vector3::new(0.0, 0.0, -2.0),
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::z(),
        ] {
            assert!((z_onto(&d) * Vector3::z() - d.normalize()).norm() < 1e-12);
        }
        assert_eq!(z_onto(&Vector3::zeros()), UnitQuaternion::identity());
    }
}
