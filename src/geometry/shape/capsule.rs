//! A capsule: the points within `radius` of the segment [a, b] (an obstacle, or the swept
//! sphere a link is wrapped in).
//!
//! With (s, t) the closest parameters of the segment [p₀, p₁] and the axis [a, b]
//! ([`closest_segment_parameters`]), `d = |p(s) − q(t)| − r` and n = (p(s) − q(t)) / |p(s) − q(t)|.

use nalgebra::{Isometry3, Point3, Vector3};

use super::{Away, Nearest, Solid};
use crate::geometry::{Aabb, closest_segment_parameters, point_at, segment_distance};

/// The points within `radius` of the segment [a, b].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capsule {
    pub a: Vector3<f64>,
    pub b: Vector3<f64>,
    pub radius: f64,
}

/// Volume of a capsule, π r² L + 4/3 π r³.
pub(crate) fn capsule_volume(radius: f64, length: f64) -> f64 {
    std::f64::consts::PI * radius * radius * (length + 4.0 / 3.0 * radius)
}

impl Capsule {
    /// Distance from `p` to the axis segment.
    pub fn axis_distance(&self, p: &Vector3<f64>) -> f64 {
        segment_distance(p, p, &self.a, &self.b)
    }

    /// Whether `p` is inside, allowing `tol` of rounding.
    pub fn contains(&self, p: &Vector3<f64>, tol: f64) -> bool {
        self.axis_distance(p) <= self.radius + tol
    }

    /// Length of the axis segment.
    pub fn length(&self) -> f64 {
        (self.b - self.a).norm()
    }

    /// Volume π r² L + 4/3 π r³.
    pub fn volume(&self) -> f64 {
        capsule_volume(self.radius, self.length())
    }

    /// The same capsule in another frame: `pose` maps this capsule's frame into it.
    pub fn transformed(&self, pose: &Isometry3<f64>) -> Capsule {
        Capsule {
            a: (pose * Point3::from(self.a)).coords,
            b: (pose * Point3::from(self.b)).coords,
            radius: self.radius,
        }
    }
}

impl Solid for Capsule {
    fn nearest(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> Nearest {
        let (s, t) = closest_segment_parameters(a, b, &self.a, &self.b);
        let offset = point_at(a, b, s) - (self.a + (self.b - self.a) * t);
        Nearest {
            distance: offset.norm() - self.radius,
            s,
            away: Away::Offset(offset),
        }
    }

    fn bounds(&self) -> Option<Aabb> {
        Some(Aabb::of_segment(&self.a, &self.b).grown(self.radius))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shape::{Shape, check::check};

    #[test]
    fn capsule_distances_gradients_and_bounds() {
        let v = Vector3::new;
        let mut checked = 0;
        for (a, b, radius) in [
            (v(0.0, 0.5, 0.0), v(0.4, 0.5, 0.3), 0.05),
            (v(-0.3, 0.0, 0.2), v(0.6, 0.2, 0.3), 0.12),
        ] {
            // The reference: the distance to the axis by projecting onto its line and clamping.
            let axis = |x: &Vector3<f64>| {
                let t = ((x - a).dot(&(b - a)) / (b - a).norm_squared()).clamp(0.0, 1.0);
                (x - (a + (b - a) * t)).norm()
            };
            let shape = Shape::Capsule(Capsule { a, b, radius });
            checked += check(&shape, |x| axis(x) - radius, true);
        }
        assert!(checked >= 10, "{checked} gradients checked");
    }

    #[test]
    fn volume_length_and_transform() {
        let c = Capsule {
            a: Vector3::zeros(),
            b: Vector3::new(0.0, 0.0, 2.0),
            radius: 0.5,
        };
        let pi = std::f64::consts::PI;
        assert!((c.volume() - (pi * 0.25 * 2.0 + 4.0 / 3.0 * pi * 0.125)).abs() < 1e-15);
        assert!(c.contains(&Vector3::new(0.5, 0.0, 1.0), 1e-12));
        assert!(!c.contains(&Vector3::new(0.0, 0.0, 2.6), 1e-12));
        let moved = c.transformed(&Isometry3::translation(1.0, 0.0, 0.0));
        assert_eq!((moved.a.x, moved.b.x, moved.length()), (1.0, 1.0, 2.0));
    }
}
