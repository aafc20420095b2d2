//! A half-space `normal · (x − point) ≤ 0` (normal unit, pointing to the free side): a table
//! top or a wall.
//!
//! The signed distance of a point is linear, `normal · (x − point)`, so along the segment it is
//! smallest at an end: the deeper one (a when they tie), with n = normal.

use nalgebra::Vector3;

use super::{Away, Nearest, Solid};
use crate::geometry::Aabb;

/// The half-space `normal · (x − point) ≤ 0`; `normal` is a unit vector into free space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HalfSpace {
    pub point: Vector3<f64>,
    pub normal: Vector3<f64>,
}

impl Solid for HalfSpace {
    fn nearest(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> Nearest {
        let (da, db) = (
            self.normal.dot(&(a - self.point)),
            self.normal.dot(&(b - self.point)),
        );
        let (distance, s) = if da <= db { (da, 0.0) } else { (db, 1.0) };
        Nearest {
            distance,
            s,
            away: Away::Unit(self.normal),
        }
    }

    /// Unbounded.
    fn bounds(&self) -> Option<Aabb> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::shape::{Shape, check::check};

    #[test]
    fn half_space_distances_and_gradients() {
        let mut checked = 0;
        for (point, normal) in [
            (Vector3::new(0.0, 0.0, 0.05), Vector3::z()),
            (
                Vector3::new(0.2, 0.1, 0.0),
                Vector3::new(-0.3, 0.5, 0.8).normalize(),
            ),
        ] {
            let shape = Shape::HalfSpace(HalfSpace { point, normal });
            assert_eq!(shape.bounds(), None);
            // The reference: the height above the plane, by projecting onto the normal.
            let height = |x: &Vector3<f64>| {
                let n = normal / normal.norm();
                (x - point).dot(&n)
            };
            checked += check(&shape, height, true);
        }
        assert!(checked >= 10, "{checked} gradients checked");
    }
}
