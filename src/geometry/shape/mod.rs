//! Solid shapes in world coordinates, one file per kind behind one trait ([`Solid`]): the
//! solver's signed distance from a segment, with its gradient, and a bounding box.
//!
//! For a segment [a, b] and a solid S, the signed distance is
//! `d = min over s ∈ [0, 1] of sd_S(a + s (b − a))`, where `sd_S` is the signed distance of a
//! point (negative inside). With s* the minimiser and n = ∇sd_S at the nearest point (the unit
//! direction in which moving it increases the distance),
//! `∂d = n · ((1 − s*) ∂a + s* ∂b)` (envelope theorem; a subgradient where the nearest surface is
//! not unique, which happens only inside a shape).
//!
//! | kind | file | s* | n |
//! |---|---|---|---|
//! | sphere | `sphere.rs` | closest point to the centre | from the centre |
//! | capsule | `capsule.rs` | closest points of the two segments | from the axis |
//! | box | `box.rs` | golden-section search (sd is convex along the segment) | the face/edge/corner normal |
//! | cylinder | `cylinder.rs` | golden-section search (likewise) | the side/cap/rim normal |
//! | half-space | `half_space.rs` | the deeper end | the normal |
//!
//! [`Shape`] is the enum the problem holds; it dispatches to the kinds through [`Solid`], so a
//! new kind is one file, one variant, and the `match`es the compiler then points at.

mod r#box;
mod capsule;
mod cylinder;
mod half_space;
mod sphere;

use nalgebra::Vector3;

use super::Aabb;

pub use r#box::Cuboid;
pub use capsule::Capsule;
pub(crate) use capsule::capsule_volume;
pub use cylinder::Cylinder;
pub use half_space::HalfSpace;
pub use sphere::Sphere;

/// What the solver needs of one kind of solid.
pub trait Solid {
    /// The signed distance between the segment [a, b] and the solid, the segment parameter of
    /// the nearest point and the direction away from the solid there (see the module docs).
    fn nearest(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> Nearest;

    /// An axis-aligned box containing the solid; `None` when it is unbounded.
    fn bounds(&self) -> Option<Aabb>;
}

/// The nearest point of a segment to a solid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nearest {
    /// Signed distance (negative: penetration).
    pub distance: f64,
    /// Segment parameter s ∈ [0, 1] of the segment's nearest point.
    pub s: f64,
    /// The direction in which moving that point increases the distance.
    pub away: Away,
}

/// The direction in which the segment's nearest point moves away from a solid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Away {
    /// From the solid's nearest point (or axis) to the segment's: of any length, zero on
    /// contact; normalised only when asked for.
    Offset(Vector3<f64>),
    /// Already a unit vector.
    Unit(Vector3<f64>),
}

impl Away {
    /// The unit direction (`z` for a zero offset, where any direction is a subgradient).
    pub fn unit(self) -> Vector3<f64> {
        match self {
            Away::Offset(v) if v.norm() > 1e-12 => v.normalize(),
            Away::Offset(_) => Vector3::z(),
            Away::Unit(n) => n,
        }
    }
}

/// A solid obstacle shape in world coordinates.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Sphere(Sphere),
    Capsule(Capsule),
    Box(Cuboid),
    Cylinder(Cylinder),
    HalfSpace(HalfSpace),
}

impl Shape {
    /// The nearest point of the segment [a, b] to the shape ([`Solid::nearest`]).
    pub fn nearest(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> Nearest {
        match self {
            Shape::Sphere(s) => s.nearest(a, b),
            Shape::Capsule(c) => c.nearest(a, b),
            Shape::Box(c) => c.nearest(a, b),
            Shape::Cylinder(c) => c.nearest(a, b),
            Shape::HalfSpace(h) => h.nearest(a, b),
        }
    }

    /// An axis-aligned box containing the shape (`None` for a half-space).
    pub fn bounds(&self) -> Option<Aabb> {
        match self {
            Shape::Sphere(s) => s.bounds(),
            Shape::Capsule(c) => c.bounds(),
            Shape::Box(c) => c.bounds(),
            Shape::Cylinder(c) => c.bounds(),
            Shape::HalfSpace(h) => h.bounds(),
        }
    }
}

/// The signed distance between segment [a, b] and a shape (negative: penetration), the segment
/// parameter s of the segment's nearest point, and the unit direction n along which moving that
/// point increases the distance: `∂d = n · ((1 − s) ∂a + s ∂b)` (see the module docs).
pub fn segment_shape_distance(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    shape: &Shape,
) -> (f64, f64, Vector3<f64>) {
    let nearest = shape.nearest(a, b);
    (nearest.distance, nearest.s, nearest.away.unit())
}

/// The signed distance of [`segment_shape_distance`] alone, without normalising a direction.
pub fn segment_shape_signed_distance(a: &Vector3<f64>, b: &Vector3<f64>, shape: &Shape) -> f64 {
    shape.nearest(a, b).distance
}

/// The checks every kind's tests run, against a reference point distance of their own.
#[cfg(test)]
pub(crate) mod check {
    use super::*;
    use crate::testing::{assert_matrix_close, jacobian};
    use nalgebra::DMatrix;

    /// Segments around the unit cube's lower corner: long and short, crossing shapes or not,
    /// and one point.
    pub fn segments() -> Vec<(Vector3<f64>, Vector3<f64>)> {
        let v = Vector3::new;
        vec![
            (v(-0.2, -0.3, 0.4), v(0.6, 0.4, 0.1)),
            (v(0.45, 0.0, 0.6), v(0.55, 0.05, 0.0)),
            (v(0.1, 0.2, 0.3), v(0.1, 0.2, 0.3)),
            (v(0.9, 0.8, 0.6), v(1.1, 0.9, 0.9)),
            (v(-0.6, 0.1, -0.2), v(-0.5, -0.4, 0.1)),
            (v(0.3, 0.7, -0.1), v(0.2, -0.4, 0.25)),
        ]
    }

    /// Checks `shape` on every test segment against `reference`, the signed distance of a
    /// point computed the slow obvious way:
    /// - the distance equals the minimum of `reference` densely sampled along the segment;
    /// - the gradient `[(1 − s) n, s n]` over the six end coordinates matches central
    ///   differences, for every segment that stays clear, and for penetrating ones too when
    ///   `smooth_inside` (the nearest surface is unique inside the shape); not for the point
    ///   segment, where the distance is not differentiable in one end alone (moving it makes a
    ///   segment, whose nearer end then takes over);
    /// - the segment's bounding box is no nearer than the distance.
    ///
    /// Returns how many gradients were checked, so a test can insist on enough of them.
    pub fn check(
        shape: &Shape,
        reference: impl Fn(&Vector3<f64>) -> f64,
        smooth_inside: bool,
    ) -> usize {
        let mut checked = 0;
        for (a, b) in segments() {
            let (d, s, n) = segment_shape_distance(&a, &b, shape);
            let sampled = (0..=4000)
                .map(|i| reference(&(a + (b - a) * (i as f64 / 4000.0))))
                .fold(f64::INFINITY, f64::min);
            assert!((d - sampled).abs() < 2e-4, "{shape:?}: {d} vs {sampled}");
            assert_eq!(d, segment_shape_signed_distance(&a, &b, shape));
            if let Some(bounds) = shape.bounds() {
                let gap2 = Aabb::of_segment(&a, &b).gap_squared(&bounds);
                assert!(
                    gap2 <= d.max(0.0).powi(2) + 1e-15,
                    "{shape:?}: {gap2} vs {d}²"
                );
            }
            if a == b || (d <= 0.0 && !smooth_inside) {
                continue;
            }
            let x: Vec<f64> = a.iter().chain(b.iter()).copied().collect();
            let analytic = DMatrix::from_fn(1, 6, |_, j| {
                if j < 3 {
                    (1.0 - s) * n[j]
                } else {
                    s * n[j - 3]
                }
            });
            let fd = jacobian(
                |x| {
                    let a = Vector3::new(x[0], x[1], x[2]);
                    let b = Vector3::new(x[3], x[4], x[5]);
                    vec![segment_shape_signed_distance(&a, &b, shape)]
                },
                &x,
                1e-6,
            );
            let what = format!("{shape:?} on [{a:?}, {b:?}], s = {s}");
            assert_matrix_close(&analytic, &fd, 1e-6, 1e-8, &what);
            checked += 1;
        }
        checked
    }
}
