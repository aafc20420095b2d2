//! A ball: the points within `radius` of `center`.
//!
//! Along the segment the distance to the centre is smallest at the closest point
//! p(s) = a + s (b − a), s = clamp((c − a)·(b − a) / |b − a|², 0, 1), so
//! `d = |p(s) − c| − r` and n = (p(s) − c) / |p(s) − c|.

use nalgebra::Vector3;

use super::{Away, Nearest, Solid};
use crate::geometry::{Aabb, closest_parameter, point_at};

/// The points within `radius` of `center`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    pub center: Vector3<f64>,
    pub radius: f64,
}

impl Solid for Sphere {
    fn nearest(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> Nearest {
        let s = closest_parameter(a, b, &self.center);
        let offset = point_at(a, b, s) - self.center;
        Nearest {
            distance: offset.norm() - self.radius,
            s,
            away: Away::Offset(offset),
        }
    }

    fn bounds(&self) -> Option<Aabb> {
        Some(Aabb::of_point(&self.center).grown(self.radius))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shape::{Shape, check::check};

    #[test]
    fn sphere_distances_gradients_and_bounds() {
        let mut checked = 0;
        for (center, radius) in [
            (Vector3::new(0.3, 0.1, 0.2), 0.1),
            (Vector3::new(0.0, -0.2, 0.5), 0.35),
        ] {
            let shape = Shape::Sphere(Sphere { center, radius });
            checked += check(&shape, |x| (x - center).norm() - radius, true);
        }
        assert!(checked >= 10, "{checked} gradients checked");
    }
}
